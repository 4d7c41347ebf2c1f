#!/usr/bin/env python3
"""Batch memory on radar files of one station after another (issue 18/21):
`ascent process` in radar mode on the default flight's radar rows written
as station blocks, on the same blocks with each row interpolated 400x in
time (about 0.5 M rows), and on the simulator's KVN TDM (a segment per
station) with each epoch interpolated 100x (about 0.3 M lines), and the
same two TDMs in XML; wall time and peak RSS (GNU time).

    python3 benches/scaling/station_blocks.py [--ascent target/release/ascent] [--compare OLD_BINARY]
        [--cases blocks,long_blocks,tdm,long_tdm,xml,long_xml] [--gzip] [--copies N]

With --gzip, each file is gzipped first. With --copies N (radar CSV
cases), each station's block is written N times, copy c under the name
`STATION-c` (a station of its own at the same place), for files of more
stations than the flight has. With --compare, the same runs with another binary, and its measurement,
deviation and trajectory tables compared byte for byte.
"""
import argparse
import collections
import datetime
import re
import filecmp
import gzip
import os
import subprocess
import tempfile

p = argparse.ArgumentParser()
p.add_argument("--ascent", default="target/release/ascent")
p.add_argument("--compare", default=None)
p.add_argument("--interpolate", type=int, default=400)
p.add_argument("--cases", default="blocks,long_blocks,tdm,long_tdm,xml,long_xml")
p.add_argument("--gzip", action="store_true")
p.add_argument("--copies", type=int, default=1)
args = p.parse_args()


def copied(name, c):
    return name if c == 0 else f"{name}-{c}"


def blocks(src, dst, k):
    """The rows of `src` grouped by station (first appearance), each pair
    of a station's consecutive rows interpolated k times (k = 1: as is),
    each block written `args.copies` times."""
    head, rows = [], collections.OrderedDict()
    for line in open(src):
        if not line[:1].isdigit():
            head.append(line)
            continue
        cells = line.rstrip("\n").split(",")
        rows.setdefault(cells[1], []).append(cells)
    out = []
    for copy in range(args.copies):
        for station, cells in rows.items():
            name = copied(station, copy)
            if k == 1:
                out += [",".join([c[0], name] + c[2:]) + "\n" for c in cells]
                continue
            for a, b in zip(cells, cells[1:]):
                ta, tb = float(a[0]), float(b[0])
                for i in range(k):
                    f = i / k
                    vals = ["" if x == "" or y == "" else repr(float(x) + (float(y) - float(x)) * f)
                            for x, y in zip(a[2:], b[2:])]
                    out.append("%.4f,%s,%s\n" % (ta + (tb - ta) * f, name, ",".join(vals)))
    with open(dst, "w") as f:
        f.write("".join(head) + "".join(out))
    return len(out)


def dense_tdm(src, dst, k):
    """The TDM `src` with each pair of consecutive epochs of a segment
    interpolated k times (RANGE, ANGLE_1, ANGLE_2)."""
    out, rows, in_data = [], [], False
    for line in open(src).read().split("\n"):
        t = line.strip()
        if t == "DATA_START":
            in_data, rows = True, []
        elif t == "DATA_STOP":
            in_data = False
            for (ta, a), (tb, b) in zip(rows, rows[1:]):
                for i in range(k):
                    f = i / k
                    stamp = (ta + (tb - ta) * f).strftime("%Y-%m-%dT%H:%M:%S.%f")
                    out += [f"{kw} = {stamp} {a[kw] + (b[kw] - a[kw]) * f!r}"
                            for kw in ("RANGE", "ANGLE_1", "ANGLE_2") if kw in a and kw in b]
        elif in_data:
            m = re.match(r"(\w+) = (\S+) (\S+)", t)
            if m:
                kw, stamp, value = m.groups()
                epoch = datetime.datetime.fromisoformat(stamp[:26])
                if not rows or rows[-1][0] != epoch:
                    rows.append((epoch, {}))
                rows[-1][1][kw] = float(value)
            continue
        out.append(line)
    with open(dst, "w") as f:
        f.write("\n".join(out))
    return len(out)


def kvn_to_xml(src, dst):
    """The TDM in KVN `src` (as Ascent writes it) in XML, each observation
    an element of its own (CCSDS 505.0-B NDM/XML)."""
    out = ['<?xml version="1.0" encoding="UTF-8"?>']
    in_header, in_data = True, False
    for line in open(src):
        t = line.strip()
        if not t:
            continue
        key, _, value = (x.strip() for x in t.partition("="))
        if key == "CCSDS_TDM_VERS":
            out += [f'<tdm id="CCSDS_TDM_VERS" version="{value}">', "<header>"]
        elif key == "META_START":
            out += (["</header>", "<body>"] if in_header else []) + ["<segment>", "<metadata>"]
            in_header = False
        elif key == "META_STOP":
            out.append("</metadata>")
        elif key == "DATA_START":
            out.append("<data>")
            in_data = True
        elif key == "DATA_STOP":
            out += ["</data>", "</segment>"]
            in_data = False
        elif t.startswith("COMMENT"):
            out.append(f"<COMMENT>{t[7:].strip()}</COMMENT>")
        elif in_data:
            stamp, v = value.split()
            out += ["<observation>", f"<EPOCH>{stamp}</EPOCH>", f"<{key}>{v}</{key}>", "</observation>"]
        else:
            out.append(f"<{key}>{value}</{key}>")
    out += ["</body>", "</tdm>", ""]
    with open(dst, "w") as f:
        f.write("\n".join(out))
    return len(out)


def copy_stations(src, dst):
    """The stations CSV `src` with each station `args.copies` times."""
    head, *rows = open(src).read().splitlines()
    out = [head] + [",".join([copied(r.split(",")[0], c)] + r.split(",")[1:])
                    for c in range(args.copies) for r in rows]
    with open(dst, "w") as f:
        f.write("\n".join(out) + "\n")


def run(binary, sim, radar, out):
    cmd = ["/usr/bin/time", "-f", "%e %M", binary, "process", "--nominal",
           os.path.join(sim, "nominal.csv"), "--stations", os.path.join(sim, "stations_copies.csv"),
           "--radar", radar, "--mode", "radar", "--out", out]
    r = subprocess.run(cmd, capture_output=True, text=True, check=True)
    wall, kb = r.stderr.strip().splitlines()[-1].split()
    return float(wall), int(kb) / 1000.0


with tempfile.TemporaryDirectory() as tmp:
    scenario = os.path.join(tmp, "s.toml")
    with open(scenario, "w") as f:
        subprocess.run([args.ascent, "scenario", "default"], stdout=f, check=True)
    sim = os.path.join(tmp, "sim")
    subprocess.run([args.ascent, "simulate", "--scenario", scenario, "--out", sim],
                   capture_output=True, check=True)
    copy_stations(os.path.join(sim, "stations.csv"), os.path.join(sim, "stations_copies.csv"))
    cases = (("blocks", 1), ("long_blocks", args.interpolate), ("tdm", 1), ("long_tdm", 100),
             ("xml", 1), ("long_xml", 100))
    wanted = args.cases.split(",")
    for name, k in cases:
        if name not in wanted:
            continue
        if name.endswith("tdm") or name.endswith("xml"):
            radar = os.path.join(tmp, name + ".tdm")
            n = dense_tdm(os.path.join(sim, "radar.tdm"), radar, k) if k > 1 else None
            if n is None:
                radar = os.path.join(sim, "radar.tdm")
                n = sum(1 for _ in open(radar))
            if name.endswith("xml"):
                kvn, radar = radar, os.path.join(tmp, name + ".xml")
                n = kvn_to_xml(kvn, radar)
        else:
            radar = os.path.join(tmp, name + ".csv")
            n = blocks(os.path.join(sim, "radar.csv"), radar, k)
        if args.gzip:
            with open(radar, "rb") as f, gzip.open(radar + ".gz", "wb", compresslevel=6) as g:
                g.write(f.read())
            radar += ".gz"
            name += "_gz"
        for label, binary in (("this", args.ascent), ("compare", args.compare)):
            if binary is None:
                continue
            out = os.path.join(tmp, f"{label}_{name}")
            wall, mb = run(binary, sim, radar, out)
            print(f"{name}: {n} lines, {label}: {wall:.2f} s, peak RSS {mb:.1f} MB")
        if args.compare:
            tables = ["measurements_radar.csv", "deviations_radar.csv", "trajectory_radar.csv"]
            same = all(filecmp.cmp(os.path.join(tmp, f"this_{name}", t),
                                   os.path.join(tmp, f"compare_{name}", t), shallow=False)
                       for t in tables)
            print(f"{name}: tables byte for byte the same: {same}")
