#!/usr/bin/env bash
# Seed corpora for the cargo-fuzz targets, from testdata/ (and, for the
# scenario and the stream, from the CLI). Writes fuzz/corpus/<target>/,
# which git ignores. Run from anywhere; re-running refreshes the seeds and
# leaves what the fuzzer added.
#   fuzz/seed.sh            every target
#   SKIP_CLI=1 fuzz/seed.sh  all but scenario_toml and stream_line (no build)
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
td="$root/testdata"
c="$root/fuzz/corpus"
max=60000 # bytes kept of large files; the runs use -max_len=65536

seed() { # seed TARGET FILE...
  local t="$1"
  shift
  mkdir -p "$c/$t"
  cp "$@" "$c/$t/"
}

# Text readers: the files as they are.
seed nominal_csv "$td"/nominal/*.csv
seed stations_csv "$td"/radar/stations.csv
seed radar_csv "$td"/radar/radar_small.csv
seed tdm_kvn "$td"/ccsds/TDM*.txt
seed tdm_xml "$td"/ccsds/TDM*.xml
seed opm "$td"/ccsds/OPM*.txt

mkdir -p "$c/stations_toml"
cat >"$c/stations_toml/two.toml" <<'TOML'
[[station]]
name = "Tyuratam"
lat_deg = 45.9646
lon_deg = 63.3052
alt_m = 100.0
sigma_range_m = 20.0
sigma_az_rad = 3e-4
sigma_el_rad = 3e-4
min_el_deg = 2.0

[[station]]
name = "Karaganda"
lat_deg = 49.8
lon_deg = 73.1
alt_m = 550.0
TOML

# GNSS: the start of each real file, whole lines, plain and gzip (the
# readers take either), and for SP3 a complete file of two epochs.
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
head_lines() { # head_lines BYTES FILE: the first BYTES, cut at a line end
  head -c "$1" "$2" | sed '$d'
}
nav="$tmp/nav.rnx"
obs="$td/gnss/ESBC00DNK_R_20201770000_01D_30S_MO.first30min.rnx"
sp3="$tmp/orb.sp3"
gzip -dc "$td/gnss/ESBC00DNK_R_20201770000_01D_MN.rnx.gz" >"$nav"
gzip -dc "$td/gnss/GRG0MGXFIN_20201770000_01D_15M_ORB.SP3.gz" >"$sp3"
mkdir -p "$c/rinex_nav" "$c/rinex_obs" "$c/sp3"
head_lines "$max" "$nav" >"$c/rinex_nav/nav_head.rnx"
head_lines 8000 "$nav" | gzip -9 >"$c/rinex_nav/nav_small.rnx.gz"
# One record of each system present, after the header.
awk '/END OF HEADER/ {print; h=1; next}
  !h {print; next}
  /^[A-Z]/ {s=substr($0,1,1); keep=!(s in seen); seen[s]=1}
  keep {print}' "$nav" >"$c/rinex_nav/nav_one_per_system.rnx"
head_lines "$max" "$obs" >"$c/rinex_obs/obs_head.rnx"
# The header and the first three epochs, and a gzip copy of it.
awk '/^>/ {n++} n > 3 {exit} {print}' "$obs" >"$c/rinex_obs/obs_3_epochs.rnx"
gzip -9c "$c/rinex_obs/obs_3_epochs.rnx" >"$c/rinex_obs/obs_3_epochs.rnx.gz"
# RINEX 2, Hatanaka (CRINEX 1 and 3) and .Z forms (issue 20).
cp "$td/gnss/hatanaka_sample.crx" "$td/gnss/14601736.18o" "$td/gnss/ac660270.18o.Z" "$c/rinex_obs/"
head -n 400 "$td/gnss/york0440.first100.15d" >"$c/rinex_obs/york_head.15d"
head_lines "$max" "$td/gnss/york0440.first100.15o" >"$c/rinex_obs/york_head.15o"
head -n 80 "$td/gnss/p1462100.18g" >"$c/rinex_nav/glonass_v2_head.18g"
head -n 120 "$td/gnss/brdc2800.15n" >"$c/rinex_nav/gps_v2_head.15n"
awk '/^\*/ {n++} n > 2 {exit} {print} END {print "EOF"}' "$sp3" |
  sed '1s/^\(.\{32\}\).\{7\}/\1      2/' >"$c/sp3/sp3_2_epochs.sp3"
gzip -9c "$c/sp3/sp3_2_epochs.sp3" >"$c/sp3/sp3_2_epochs.sp3.gz"
head_lines "$max" "$sp3" >"$c/sp3/sp3_head.sp3"

# The readers alone (the *_parse targets) start from their whole
# target's corpus: its seeds and what the fuzzer has found.
copy_corpus() { # copy_corpus FROM TO
  mkdir -p "$c/$2"
  cp "$c/$1"/* "$c/$2/"
}
for t in sp3 rinex_nav rinex_obs; do copy_corpus "$t" "${t}_parse"; done

[ "${SKIP_CLI:-}" = 1 ] && exit 0

# Scenario and stream: the default scenario and the start of the stream of
# one simulated launch, one line of each kind, and the contract's examples.
cd "$root"
cargo run -q -p ascent-cli -- scenario default >"$tmp/default.toml"
mkdir -p "$c/scenario_toml" "$c/stream_line"
cp "$tmp/default.toml" "$c/scenario_toml/default.toml"
cargo run -q -p ascent-cli -- simulate --scenario "$tmp/default.toml" --out "$tmp/sim" --seed 1 >/dev/null
mkdir -p "$c/pvt_csv"
head -n 40 "$tmp/sim/pvt.csv" >"$c/pvt_csv/sim_head.csv"
cat >"$c/pvt_csv/sigmas_only.csv" <<'CSV'
# epoch: 2020-06-25T06:00:00 UTC
time_s,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps,sigma_pos_m
1,6.5e6,0,0,0,7500,0,3
2,6.5e6,7500,0,0,7500,0,
CSV
s="$tmp/sim/stream.ndjson"
head -n 40 "$s" >"$c/stream_line/sim_head.ndjson"
for k in radar pseudorange pseudorange_rate pvt; do
  grep -m 3 "\"kind\":\"$k\"" "$s" >"$c/stream_line/sim_$k.ndjson" || true
done
cat >"$c/stream_line/contract.ndjson" <<'NDJSON'
{"kind":"radar","t_s":12.5,"station":"Baikonur","range_m":15000.0,"az_rad":1.2,"el_rad":0.6}
{"kind":"radar","t_s":13.0,"station":"Baikonur","el_rad":0.61}
{"kind":"pseudorange","t_s":20.0,"sat":"G05","pr_m":21000000.5}
{"kind":"pseudorange_rate","t_s":20.0,"sat":"R12","prr_mps":-512.25}
{"kind":"pvt","t_s":21.0,"x_m":1.0e6,"y_m":4.0e6,"z_m":4.5e6,"vx_mps":100.0,"vy_mps":200.0,"vz_mps":300.0,"sigma_pos_m":2.5,"sigma_vel_mps":0.1}
{not json
{"kind":"teleport","t_s":5}
NDJSON
copy_corpus stream_line stream_line_parse
