"""Writes Orekit's UTC-TAI.history (the leap seconds since 1972, IERS
Bulletin C) to the path given, for the Orekit scripts beside this one: the
machine has no network to fetch Orekit's data.

    python3 utc_tai_history.py DATA_DIR/UTC-TAI.history
"""
import sys

# The months a leap second began (TAI - UTC = 10 s from 1972 Jan., then +1 s
# at each step; the last, 37 s, from 2017 Jan.).
STEPS = ["1972 Jan.", "1972 Jul.", "1973 Jan.", "1974 Jan.", "1975 Jan.", "1976 Jan.",
         "1977 Jan.", "1978 Jan.", "1979 Jan.", "1980 Jan.", "1981 Jul.", "1982 Jul.",
         "1983 Jul.", "1985 Jul.", "1988 Jan.", "1990 Jan.", "1991 Jan.", "1992 Jul.",
         "1993 Jul.", "1994 Jul.", "1996 Jan.", "1997 Jul.", "1999 Jan.", "2006 Jan.",
         "2009 Jan.", "2012 Jul.", "2015 Jul.", "2017 Jan."]
FIRST_OFFSET_S = 10

with open(sys.argv[1], "w") as f:
    for i, s in enumerate(STEPS):
        y, m = s.split()
        end = " ".join(STEPS[i + 1].split()).replace(" ", "  ") + "  1" if i + 1 < len(STEPS) else ""
        f.write(f" {y}  {m}  1 - {end:<14} {FIRST_OFFSET_S + i}s\n")
