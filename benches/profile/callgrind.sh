#!/usr/bin/env bash
# Instruction counts (valgrind's callgrind) of tracking the default launch,
# one mode at a time: the profile behind docs/performance.md. Counts do not
# depend on the load of the machine, unlike the benchmarks' timings.
#
#   benches/profile/callgrind.sh [radar|loose|tight ...]   (default: all three)
#
# Only `ascent_sim::launch::Prepared::track` is counted (the simulation of
# the launch happens before it, outside the count). Writes
# $OUT/callgrind.<mode> (OUT defaults to target/profile) for
# callgrind_annotate and prints the total and the largest inclusive costs.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
target=${CARGO_TARGET_DIR:-$root/target}
out=${OUT:-$target/profile}
mkdir -p "$out"
cd "$root"
bin=$(cargo bench --no-run -p ascent-sim --bench launch --message-format=json 2>/dev/null \
    | sed -n 's/.*"executable":"\([^"]*\)".*/\1/p' | tail -1)
modes=("$@")
[ ${#modes[@]} -eq 0 ] && modes=(radar loose tight)
for mode in "${modes[@]}"; do
    valgrind --tool=callgrind --callgrind-out-file="$out/callgrind.$mode" \
        --toggle-collect='ascent_sim::launch::Prepared::track' \
        "$bin" "track_$mode" --sample-count 1 --sample-size 1 >/dev/null 2>"$out/callgrind.$mode.log"
    echo "== $mode: $(grep -o 'refs: *[0-9,]*' "$out/callgrind.$mode.log") instructions"
    callgrind_annotate --inclusive=yes "$out/callgrind.$mode" 2>/dev/null \
        | grep -E '^ *[0-9,]+ \( *[0-9.]+%\)  [^ ]*crates/' \
        | sed -E 's| \[[^]]*\]$||; s|/[^ ]*/crates/|crates/|' \
        | grep -v 'benches/' \
        | awk '{ k = $0; sub(/^ *[0-9,]+ \( *[0-9.]+%\) +/, "", k); if (!seen[k]++) print }' \
        | head -${TOP:-25}
done
