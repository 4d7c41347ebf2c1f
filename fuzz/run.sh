#!/usr/bin/env bash
# Runs fuzz targets one after the other, each for $SECS seconds (600 by
# default), one job, one worker; logs to fuzz/logs/<target>.log (libFuzzer's
# job log, fuzz-0.log, goes to fuzz/logs/<target>/), or after $RUNS
# executions. The
# binaries are the ones `cargo +nightly fuzz build` leaves under
# $CARGO_TARGET_DIR (default fuzz/target); build first. Equivalent to
#   cargo +nightly fuzz run <target> -- <the same flags>
# but never rebuilds in the middle of a queue.
#   fuzz/run.sh nominal_csv radar_csv ...
set -uo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
bin="${CARGO_TARGET_DIR:-$root/fuzz/target}/x86_64-unknown-linux-gnu/release"
secs="${SECS:-600}"
# RUNS: stop a target after this many executions (libFuzzer's -runs), or at
# $SECS, whichever comes first.
runs="${RUNS:--1}"
mkdir -p "$root/fuzz/logs"
for t in "$@"; do
  mkdir -p "$root/fuzz/corpus/$t" "$root/fuzz/artifacts/$t"
  log="$root/fuzz/logs/$t.log"
  mkdir -p "$root/fuzz/logs/$t"
  cd "$root/fuzz/logs/$t" || exit 1
  echo "== $t start $(date -u +%FT%TZ) secs=$secs" >"$log"
  "$bin/$t" "$root/fuzz/corpus/$t" \
    -artifact_prefix="$root/fuzz/artifacts/$t/" \
    -max_total_time="$secs" -runs="$runs" -max_len=65536 -timeout=10 -rss_limit_mb=2048 \
    -jobs=1 -workers=1 -print_final_stats=1 >>"$log" 2>&1
  echo "== $t end $(date -u +%FT%TZ) rc=$?" >>"$log"
done
