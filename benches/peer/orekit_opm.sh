#!/usr/bin/env bash
# Orekit's CCSDS parser on the cutoff OPMs and trajectory OEMs of `ascent demo` (issue 17).
# Needs PyPI (orekit-jpype) and Java 17 the first time; not in CI.
#   benches/peer/orekit_opm.sh
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
work=${PEER_WORK:-$root/target/peer-orekit}
mkdir -p "$work/data"
if [ ! -x "$work/venv/bin/python" ]; then
  python3 -m venv "$work/venv"
  "$work/venv/bin/pip" install -q orekit-jpype==13.1.2
fi
# Leap seconds from 1972 (IERS Bulletin C), in Orekit's UTC-TAI.history form.
python3 "$root/benches/peer/utc_tai_history.py" "$work/data/UTC-TAI.history"
cargo build --release --quiet -p ascent-cli
rm -rf "$work/run"
"$root/target/release/ascent" demo --out "$work/run" > /dev/null
"$work/venv/bin/python" "$root/benches/peer/orekit_opm.py" "$work/data" "$work/run"
"$work/venv/bin/python" "$root/benches/peer/orekit_oem.py" "$work/data" "$work/run"
