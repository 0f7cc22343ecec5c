#!/usr/bin/env bash
# fictio import / export through the CLI: the LIGGGHTS 3.8 bed of tests/data imported from its
# data file and its dump, exported and imported again (the CSVs equal to the byte), run by a DEM
# scene for a few steps; bad inputs each exit 2 with one message naming the file and line, and
# leave no output file.
set -u
FICTIO=$1; SRC=$2
DATA=$SRC/tests/data/liggghts_bed_200.data; DUMP=$SRC/tests/data/liggghts_bed_200.dump
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail=0
bad() { echo "FAIL: $*"; fail=1; }

# good input: data → fbed → csv → fbed → csv
"$FICTIO" import "$DATA" -o "$tmp/a.fbed" > "$tmp/a.out" || bad "import of the data file"
grep -q "imported .*liggghts-data): 200 particles, diameter 0.0023 m" "$tmp/a.out" || bad "summary: $(cat "$tmp/a.out")"
"$FICTIO" export "$tmp/a.fbed" -o "$tmp/a.csv" > /dev/null || bad "export"
[ "$(wc -l < "$tmp/a.csv")" -eq 201 ] || bad "a.csv: expected a header and 200 rows"
"$FICTIO" import "$tmp/a.csv" --box 0.15,0.15,0.6 -o "$tmp/b.fbed" > /dev/null || bad "import of the CSV"
"$FICTIO" export "$tmp/b.fbed" -o "$tmp/b.csv" > /dev/null || bad "export again"
cmp -s "$tmp/a.csv" "$tmp/b.csv" || bad "import -> export -> import -> export: the CSVs differ"
# the dump: the same ids in the same order; its masses have 6 digits, so the densities are near
# 2500 kg/m3, which a DEM scene of 2500 refuses, naming what the file holds; --density fixes it
"$FICTIO" import "$DUMP" -o "$tmp/d.fbed" > "$tmp/d.out" || bad "import of the dump"
grep -q "note: densities from the mass column" "$tmp/d.out" || bad "dump: no note on the mass column"
scene=(run "$SRC/cases/dem_small_bed.toml" --set "grid.box=[0.15, 0.15, 0.6]" --set dem.steps=20
       --threads 1 --quiet)
rc=0; "$FICTIO" "${scene[@]}" --set "bed.file=$tmp/d.fbed" --out "$tmp/run_d" 2> "$tmp/d.err" || rc=$?
[ $rc -eq 2 ] || bad "a DEM run of the dump's densities: exit $rc, expected 2"
grep -q "the file holds 200 particles" "$tmp/d.err" || bad "the refusal does not say what the file holds: $(cat "$tmp/d.err")"
"$FICTIO" import "$DUMP" --density 2500 -o "$tmp/d.fbed" --overwrite > /dev/null || bad "import --density"
rc=0; "$FICTIO" "${scene[@]}" --set "bed.file=$tmp/a.fbed" --out "$tmp/run_a" 2> "$tmp/run.err" || rc=$?
[ $rc -eq 0 ] || bad "a DEM run of the imported bed: exit $rc: $(tail -3 "$tmp/run.err")"
grep -q '"particles": 200' "$tmp/run_a/summary.json" 2>/dev/null || bad "the DEM run has not 200 particles"
"$FICTIO" export "$tmp/d.fbed" -o "$tmp/d.csv" > /dev/null || bad "export of the dump's bed"
/usr/bin/python3 - "$tmp/a.csv" "$tmp/d.csv" <<'EOF' || fail=1
import sys
a = [l.split(",") for l in open(sys.argv[1]).read().splitlines()[1:]]
d = [l.split(",") for l in open(sys.argv[2]).read().splitlines()[1:]]
# the dump prints 6 significant digits (%g): each coordinate of the dump's bed is the data
# file's coordinate printed so
off = [(i, k) for i in range(len(a)) for k in range(3) if float("%g" % float(a[i][k])) != float(d[i][k])]
if len(a) != 200 or len(d) != 200 or off:
    sys.exit("FAIL: data vs dump: %d / %d rows, %d coordinates differ beyond %%g" % (len(a), len(d), len(off)))
print("ok: data file and dump: 200 particles, the dump's coordinates = the data file's to %g")
EOF

# bad input: exit 2, "error:" naming the place, no output
expect_2() {  # description, expected text in the message, then the arguments
  local what=$1 want=$2; shift 2
  local out="$tmp/out_$RANDOM.fbed"
  "$FICTIO" "$@" -o "$out" > "$tmp/stdout" 2> "$tmp/stderr"; local rc=$?
  [ $rc -eq 2 ] || bad "$what: exit $rc, expected 2"
  [ -e "$out" ] && bad "$what: $out was written"
  ls "$tmp" | grep -q "\.tmp" && bad "$what: a temporary file was left"
  grep -q "^error: .*$want" "$tmp/stderr" || bad "$what: expected '$want' in: $(cat "$tmp/stderr")"
  echo "ok ($what): $(head -1 "$tmp/stderr")"
}
csv() { printf "$2" > "$tmp/$1"; echo "$tmp/$1"; }
box=(--box 1,1,1)
expect_2 "missing column" "missing.csv:1: missing column z" import "$(csv missing.csv 'x,y,diameter,density\n0.1,0.1,0.01,2500\n')" "${box[@]}"
expect_2 "non-numeric" "word.csv:3: column 2 ('y'): expected a number, got 'abc'" import \
  "$(csv word.csv 'x,y,z,diameter,density\n0.1,0.1,0.1,0.01,2500\n0.1,abc,0.1,0.01,2500\n')" "${box[@]}"
expect_2 "NaN" "nan.csv:2: column 1 ('x'): expected a finite number" import "$(csv nan.csv 'x,y,z,diameter,density\nNaN,0.1,0.1,0.01,2500\n')" "${box[@]}"
expect_2 "negative radius" "neg.csv:2: column 4 ('radius'): expected a value > 0" import \
  "$(csv neg.csv 'x,y,z,radius,density\n0.1,0.1,0.1,-0.005,2500\n')" "${box[@]}"
expect_2 "outside the box" "out.csv:2: particle at (0.1, 0.1, 1.5) m is outside the box" import \
  "$(csv out.csv 'x,y,z,diameter,density\n0.1,0.1,1.5,0.01,2500\n')" "${box[@]}"
expect_2 "duplicate id" "dup.csv:3: id 7 again" import \
  "$(csv dup.csv 'id,x,y,z,diameter,density\n7,0.1,0.1,0.1,0.01,2500\n7,0.2,0.1,0.1,0.01,2500\n')" "${box[@]}"
expect_2 "CSV without a box" "nobox.csv: a csv file has no box" import "$(csv nobox.csv 'x,y,z,diameter,density\n0.1,0.1,0.1,0.01,2500\n')"
expect_2 "no density" "rho.csv:1: no density or mass column" import "$(csv rho.csv 'x,y,z,diameter\n0.1,0.1,0.1,0.01\n')" "${box[@]}"
head -n 100 "$DATA" > "$tmp/cut.data"
expect_2 "truncated data file" "cut.data:100: truncated: the file ends after 89 of the 200 atoms" import "$tmp/cut.data"
head -c 9000 "$DUMP" > "$tmp/cut.dump"
expect_2 "truncated dump" "cut.dump:[0-9]*: .*truncated" import "$tmp/cut.dump"
sed 's/^Atoms$/Atoms # atomic/' "$DATA" > "$tmp/atomic.data"
expect_2 "wrong atom style" "atomic.data:10: Atoms of atom style 'atomic'; expected granular" import "$tmp/atomic.data"
printf 'hello\n' > "$tmp/what.txt"
expect_2 "unknown format (file)" "what.txt: cannot tell the format" import "$tmp/what.txt"
expect_2 "unknown format (flag)" "--format" import "$DATA" --format xyz
expect_2 "dump read as a data file" "no 'N atoms' line" import "$DUMP" --format liggghts-data
expect_2 "bad --box" "--box 1,1: expected Lx,Ly,Lz" import "$DATA" --box 1,1
expect_2 "missing source" "cannot open $tmp/none.data" import "$tmp/none.data"
expect_2 "export of a text file" "not a fictio packed-bed file" export "$DATA"
head -c 300 "$tmp/a.fbed" > "$tmp/cut.fbed"
expect_2 "export of a truncated bed" "cut.fbed: truncated" export "$tmp/cut.fbed"
sed '1s/fictio-bed 2/fictio-bed 9/' "$tmp/a.fbed" > "$tmp/v9.fbed"
expect_2 "export of another version" "version '9'" export "$tmp/v9.fbed"
# an existing output is kept unless --overwrite
cp "$tmp/a.csv" "$tmp/keep.csv"
rc=0; "$FICTIO" export "$tmp/b.fbed" -o "$tmp/keep.csv" 2> "$tmp/stderr" || rc=$?
[ $rc -eq 2 ] && grep -q "keep.csv exists: --overwrite" "$tmp/stderr" || bad "an existing output: exit $rc"
exit $fail
