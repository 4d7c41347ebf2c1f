#!/usr/bin/env bash
# One Markdown table row per target from the logs fuzz/run.sh wrote:
# start time, seconds run, executions (libFuzzer's final #N), corpus
# (libFuzzer's final `corp:` units/size), peak RSS, and the outcome.
#   fuzz/summary.sh [target...]   (default: every log in fuzz/logs)
set -uo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
logs="$root/fuzz/logs"
if [ $# -eq 0 ]; then
  set -- $(cd "$logs" && ls -- *.log | sed 's/\.log$//' | grep -v '^load$')
fi
for t in "$@"; do
  run="$logs/$t.log"
  job="$logs/$t/fuzz-0.log"
  start=$(sed -n 's/^== .* start \([^ ]*\).*/\1/p' "$run" | tail -1)
  rc=$(sed -n 's/^== .* rc=\([0-9]*\).*/\1/p' "$run" | tail -1)
  secs=$(sed -n 's/^Done [0-9]* runs in \([0-9]*\) second.*/\1/p' "$job" | tail -1)
  last=$(grep -E '^#[0-9]+' "$job" | tail -1)
  execs=$(echo "$last" | sed -n 's/^#\([0-9]*\).*/\1/p')
  corp=$(echo "$last" | sed -n 's/.*corp: \([^ ]*\).*/\1/p')
  rss=$(sed -n 's/^stat::peak_rss_mb: *//p' "$job" | tail -1)
  if grep -qE '^==[0-9]+== ERROR|panicked at|deadly signal|SUMMARY: libFuzzer' "$job"; then
    outcome="crash: $(grep -m1 -oE 'panicked at [^ ]*|ERROR: libFuzzer: [a-z-]*' "$job")"
  elif [ "$rc" = 0 ]; then
    outcome="no crash"
  else
    outcome="rc=$rc"
  fi
  echo "| \`$t\` | $start | ${secs:-?} | ${execs:-?} | ${corp:-?} | ${rss:-?} MB | $outcome |"
done
