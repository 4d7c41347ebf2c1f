#!/usr/bin/env bash
# filterpy side by side with Ascent's Filter<9> on the same linearised
# radar problem (issue 9). Needs network for pip the first time; not in CI.
#
#   benches/peer/run.sh            # from anywhere in the repository
#
# Steps: a virtual environment with filterpy and numpy (PyPI); the default
# scenario simulated (seed 1) by `ascent simulate`; `peer_replay dump` turns
# its radar.csv into the per-measurement problem (dt, y, H, R, Φ, Q); then
# `peer_replay replay` (Rust) and peer.py (filterpy) run that same file,
# the estimates are compared, and the ratio of the times is printed.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
work=${PEER_WORK:-$root/target/peer}
target=${CARGO_TARGET_DIR:-$root/target}
mkdir -p "$work"

if [ ! -x "$work/venv/bin/python" ]; then
    python3 -m venv "$work/venv"
fi
"$work/venv/bin/pip" install --quiet --disable-pip-version-check filterpy numpy

cd "$root"
cargo build --release --quiet -p ascent-cli -p ascent-track --example peer_replay
"$target/release/ascent" scenario default > "$work/scenario.toml"
"$target/release/ascent" simulate --scenario "$work/scenario.toml" --out "$work/sim" --seed 1 >/dev/null
"$target/release/examples/peer_replay" dump "$work/sim" "$work/problem.csv"
rust=$("$target/release/examples/peer_replay" replay "$work/problem.csv" "$work/rust_states.csv" 20)
echo "$rust"
ns=$(echo "$rust" | awk '/^rust_ns_per_row/ {print $2}')
"$work/venv/bin/python" "$root/benches/peer/peer.py" "$work/problem.csv" "$work/rust_states.csv" "$ns" 3
