#!/usr/bin/env bash
# Orekit's extended Kalman filter beside Ascent on the same radar file (the
# peer-ballistic case, made and processed by Orekit): accuracy and scalar
# measurement components per second, both measured in this one run.
# Needs PyPI (orekit-jpype) and Java 17 the first time; not in CI. Uses the
# existing target/release/ascent (it does not build it).
#   benches/peer/orekit_ekf.sh
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
work=${PEER_WORK:-$root/target/peer-orekit}
case_dir=${PEER_CASE:-$root/testdata/peer-ballistic}
ascent=$root/target/release/ascent
components=5409  # 1,803 rows x (range + az + el)
runs=7           # Ascent runs; Orekit's 5 repeats are in one JVM (orekit_ekf.py)
[ -x "$ascent" ] || { echo "no $ascent: build it first (cargo build --release -p ascent-cli)" >&2; exit 1; }

# The venv orekit_opm.sh uses.
mkdir -p "$work/data"
if [ ! -x "$work/venv/bin/python" ]; then
  python3 -m venv "$work/venv"
  "$work/venv/bin/pip" install -q orekit-jpype==13.1.2
fi
# Orekit's data: leap seconds from 1972 (IERS Bulletin C) as UTC-TAI.history,
# as orekit_opm.sh writes it; EOP are zero (orekit_ekf.py's loader).
python3 "$root/benches/peer/utc_tai_history.py" "$work/data/UTC-TAI.history"

echo "== Orekit $(basename "$work"/venv/lib/python3*/site-packages/orekit_jpype/jars/orekit-*.jar .jar) (load average:$(uptime | sed 's/.*load average://'))"
orekit_log=$work/ekf-orekit.txt
"$work/venv/bin/python" "$root/benches/peer/orekit_ekf.py" "$work/data" "$case_dir" 5 | tee "$orekit_log"
orekit=$(awk '/^orekit_best_components_per_s/ {print $2}' "$orekit_log")

echo "== Ascent $("$ascent" --version) (load average:$(uptime | sed 's/.*load average://'))"
out=$work/ekf-ascent
times=$work/ekf-ascent-times.txt
: > "$times"
for i in $(seq "$runs"); do
  rm -rf "$out"
  start=$(date +%s.%N)
  "$ascent" process --nominal "$case_dir/nominal.csv" --stations "$case_dir/stations.csv" \
    --radar "$case_dir/radar.csv" --mode radar --out "$out" > /dev/null
  end=$(date +%s.%N)
  # wall time of the whole command, and the tracking loop's own time
  python3 -c 'import json, sys
s = json.load(open(sys.argv[1] + "/summary.json"))
print(float(sys.argv[3]) - float(sys.argv[2]), s["modes"]["radar"]["timing"]["process_s"])' \
    "$out" "$start" "$end" >> "$times"
done

# Best and median of each; components/s and the ratios Ascent/Orekit.
python3 - "$times" "$components" "$orekit" << 'PY'
import statistics, sys
rows = [list(map(float, line.split())) for line in open(sys.argv[1])]
components, orekit = float(sys.argv[2]), float(sys.argv[3])
print(f"ascent runs: " + ", ".join(f"wall {w:.3f} s / process_s {p:.4f} s" for w, p in rows))
for name, col in (("wall time of the command", 0), ("process_s (tracking loop)", 1)):
    values = [r[col] for r in rows]
    best, median = min(values), statistics.median(values)
    print(f"ascent {name}: best {best:.4f} s ({components / best:.0f} components/s), "
          f"median {median:.4f} s ({components / median:.0f} components/s)")
    print(f"  ratio Ascent/Orekit (Orekit best {orekit:.0f} components/s): "
          f"best {components / best / orekit:.1f}x, median {components / median / orekit:.1f}x")
PY
