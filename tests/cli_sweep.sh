#!/usr/bin/env bash
# `fictio sweep`: Cartesian product, one folder per member, sweep.csv with the varied keys,
# headline results and wall times; `fictio check` prints resolved and derived parameters.
set -eu
FICTIO=$1; SRC=$2
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
"$FICTIO" sweep "$SRC/cases/fixed_sphere_ideal.toml" --vary grid.cell_size=0.01 \
  --vary fpm.d_fic_over_dp=1,0.5 --repeats 2 --threads 2 --quiet \
  --set output.fields=false --out "$tmp/sw"
csv="$tmp/sw/sweep.csv"
[ "$(wc -l < "$csv")" -eq 5 ] || { echo "FAIL: expected header + 4 rows"; cat "$csv"; exit 1; }
head -1 "$csv" | grep -q "grid.cell_size,fpm.d_fic_over_dp" || { echo "FAIL: varied keys missing"; exit 1; }
head -1 "$csv" | grep -q "wall_time_s" || { echo "FAIL: wall time missing"; exit 1; }
for m in 000 001 002 003; do [ -f "$tmp/sw/member_$m/summary.json" ] || { echo "FAIL: member_$m"; exit 1; }; done
# a column of sweep.csv by its header name, one value per member row
column() {
  /usr/bin/python3 -c 'import csv, sys
rows = list(csv.DictReader(open(sys.argv[1], newline="")))
if not rows or sys.argv[2] not in rows[0]: sys.exit("FAIL: sweep.csv has no column " + sys.argv[2])
print(" ".join(r[sys.argv[2]] for r in rows))' "$csv" "$1"
}
forces=$(column fluid_force_z_N); dfic=$(column fpm.d_fic_over_dp)  # set -e: a missing column stops here
read -r f1 f2 f3 f4 <<< "$forces"
read -r d1 d2 d3 d4 <<< "$dfic"
[ "$d1 $d2 $d3 $d4" = "1 1 0.5 0.5" ] || { echo "FAIL: member order $d1 $d2 $d3 $d4"; exit 1; }
# repeats of one member give the same force (deterministic reductions)
[ "$f1" = "$f2" ] && [ "$f3" = "$f4" ] || { echo "FAIL: repeats differ: $f1 vs $f2, $f3 vs $f4"; exit 1; }
# d_fic = d_p/2 gives more drag than d_fic = d_p (docs/model.md §6; docs/accuracy-vs-time.md at
# d_s/dx = 4: 0.9028 N against 0.8261 N)
awk -v a="$f1" -v b="$f3" 'BEGIN { exit !(a > 0 && b > a) }' || { echo "FAIL: F(d_p/2)=$f3 <= F(d_p)=$f1"; exit 1; }
out=$("$FICTIO" check "$SRC/cases/fixed_sphere_ideal.toml" --set grid.cell_size=0.01)
echo "$out" | grep -q "cells = 15 x 15 x 60 = 13500" || { echo "FAIL: check cells"; exit 1; }
echo "$out" | grep -q "Re_s = u0 d_s / nu = 3001" || { echo "FAIL: check Re_s"; exit 1; }
echo "$out" | grep -q "(--set grid.cell_size=0.01)" || { echo "FAIL: check origin"; exit 1; }
echo "$out" | grep -q "^    gas: one SIMPLEC iteration (steady)" || { echo "FAIL: check plan"; exit 1; }
echo "ok: sweep.csv and check"
