#!/usr/bin/env bash
# A bed settled and written by LIGGGHTS 3.8 now (../shared/bench/liggghts/export_bed.sh N):
# `fictio import` of its data file and of its dump gives N particles each, in LIGGGHTS id order,
# every coordinate the double of the digits LIGGGHTS printed (the data file: 17 digits; the dump:
# %g, the data file's value printed with 6 digits); export -> import -> export is equal to the
# byte. Needs liggghts and mpirun (apt-get install --no-install-recommends liggghts openmpi-bin):
# exit 77 (skipped) without them. Labelled validation: ~20 s of LIGGGHTS at N = 5000.
set -u
FICTIO=$1; SRC=$2; N=${3:-5000}
EXPORT=$SRC/../shared/bench/liggghts/export_bed.sh
command -v liggghts > /dev/null && command -v mpirun > /dev/null && [ -x "$EXPORT" ] ||
  { echo "skipped: needs liggghts, mpirun and $EXPORT"; exit 77; }
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
WORKDIR=$tmp/work "$EXPORT" "$N" "$tmp/bed" || { echo "FAIL: export_bed.sh"; exit 1; }
"$FICTIO" import "$tmp/bed.data" -o "$tmp/a.fbed" || { echo "FAIL: import of the data file"; exit 1; }
"$FICTIO" import "$tmp/bed.dump" --density 2500 -o "$tmp/d.fbed" || { echo "FAIL: import of the dump"; exit 1; }
"$FICTIO" export "$tmp/a.fbed" -o "$tmp/a.csv" && "$FICTIO" export "$tmp/d.fbed" -o "$tmp/d.csv" &&
  "$FICTIO" import "$tmp/a.csv" --box 0.15,0.15,0.6 -o "$tmp/b.fbed" && "$FICTIO" export "$tmp/b.fbed" -o "$tmp/b.csv" ||
  { echo "FAIL: export / import of the CSV"; exit 1; }
cmp -s "$tmp/a.csv" "$tmp/b.csv" || { echo "FAIL: import -> export -> import -> export differs"; exit 1; }
/usr/bin/python3 - "$tmp/bed.data" "$tmp/bed.dump" "$tmp/a.csv" "$tmp/d.csv" "$N" <<'PY'
import sys
data, dump, a_csv, d_csv, n = sys.argv[1:5] + [int(sys.argv[5])]
lines = open(data).read().splitlines()
announced = int(next(l.split()[0] for l in lines if l.endswith(" atoms")))
at = lines.index("Atoms") + 2
rows = {}
for l in lines[at:at + announced]:
    w = l.split()
    rows[int(w[0])] = w
printed = {}
d = open(dump).read().splitlines()
cols = d[d.index(next(l for l in d if l.startswith("ITEM: ATOMS")))].split()[2:]
for l in d[d.index(next(l for l in d if l.startswith("ITEM: ATOMS"))) + 1:]:
    w = dict(zip(cols, l.split()))
    printed[int(w["id"])] = w
a = [l.split(",") for l in open(a_csv).read().splitlines()[1:]]
b = [l.split(",") for l in open(d_csv).read().splitlines()[1:]]
fails = []
if not (announced == n == len(rows) == len(printed) == len(a) == len(b)):
    fails.append("counts: N %d, announced %d, data %d, dump %d, imported %d / %d" % (n, announced, len(rows), len(printed), len(a), len(b)))
ids = sorted(rows)
data_off = dump_off = digits_off = 0
for i, pid in enumerate(ids[:len(a)]):
    for k, name in enumerate("xyz"):
        data_off += float(a[i][k]) != float(rows[pid][4 + k])
        dump_off += float(b[i][k]) != float(printed[pid][name])
        digits_off += "%g" % float(rows[pid][4 + k]) != printed[pid][name]
    data_off += float(a[i][3]) != float(rows[pid][2]) or float(a[i][4]) != float(rows[pid][3])
if data_off or dump_off or digits_off:
    fails.append("coordinates off: %d vs the data file, %d vs the dump, %d dump digits not %%g of the data file" % (data_off, dump_off, digits_off))
if fails: sys.exit("FAIL: " + "; ".join(fails))
print("ok: LIGGGHTS bed of %d particles: data file and dump imported in id order, every coordinate = the digits printed" % n)
PY
