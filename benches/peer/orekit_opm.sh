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
python3 - "$work/data/UTC-TAI.history" << 'PY'
import sys
steps = ["1972 Jan.", "1972 Jul.", "1973 Jan.", "1974 Jan.", "1975 Jan.", "1976 Jan.",
         "1977 Jan.", "1978 Jan.", "1979 Jan.", "1980 Jan.", "1981 Jul.", "1982 Jul.",
         "1983 Jul.", "1985 Jul.", "1988 Jan.", "1990 Jan.", "1991 Jan.", "1992 Jul.",
         "1993 Jul.", "1994 Jul.", "1996 Jan.", "1997 Jul.", "1999 Jan.", "2006 Jan.",
         "2009 Jan.", "2012 Jul.", "2015 Jul.", "2017 Jan."]
with open(sys.argv[1], "w") as f:
    for i, s in enumerate(steps):
        y, m = s.split()
        end = " ".join(steps[i + 1].split()).replace(" ", "  ") + "  1" if i + 1 < len(steps) else ""
        f.write(f" {y}  {m}  1 - {end:<14} {10 + i}s\n")
PY
cargo build --release --quiet -p ascent-cli
rm -rf "$work/run"
"$root/target/release/ascent" demo --out "$work/run" > /dev/null
"$work/venv/bin/python" "$root/benches/peer/orekit_opm.py" "$work/data" "$work/run"
"$work/venv/bin/python" "$root/benches/peer/orekit_oem.py" "$work/data" "$work/run"
