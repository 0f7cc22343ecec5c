#!/usr/bin/env bash
# `fictio run` of a DEM scene (no gas) from a packed bed: cases/dem_small_bed.toml with bed.file
# = the bed of cli_pack (argument 3, ctest fixture dem_bed), 2000 steps of 7e-5 s. Exit 0,
# summary.json (io/dem/dem_summary.cpp) with the file's particle count kept, the steps asked
# for, the file's contact histories placed, no particle outside the box, and the bed still at
# rest: a settled bed left alone stays settled.
set -eu
FICTIO=$1; SRC=$2; BED=$3/packed_bed.fbed
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
[ -s "$BED" ] || { echo "FAIL: no bed $BED (the cli_pack test makes it)"; exit 1; }
rc=0
"$FICTIO" run "$SRC/cases/dem_small_bed.toml" --set "bed.file=$BED" --threads 2 --quiet --out "$tmp/run" \
  2> "$tmp/log" || rc=$?
[ $rc -eq 0 ] || { cat "$tmp/log"; echo "FAIL: run exit status $rc"; exit 1; }
/usr/bin/python3 - "$tmp/run" "$BED" "$(dirname "$BED")/summary.json" <<'EOF'
import json, os, sys
run, bed, pack_summary = sys.argv[1:4]
s = json.load(open(os.path.join(run, "summary.json")))
packed = json.load(open(pack_summary))
raw = open(bed, "rb").read()
header = dict(l.partition(" ")[::2] for l in raw[:raw.index(b"\ndata\n")].decode().splitlines())
keys = {k: v["value"] for k, v in s["keys"].items()}
fails = []
def check(ok, what):
    if not ok: fails.append(what)

for k in ["kind", "particles", "steps", "dt_s", "simulated_time_s", "kinetic_energy_J", "bed_height_m",
          "packing_fraction", "particles_outside_box", "contact_histories", "bed_file", "particles_pvd"]:
    check(k in s, "summary.json lacks " + k)
if fails: sys.exit("FAIL: " + "; ".join(fails))
n = int(header["particles"])
check(s["kind"] == "dem" and s["bed_file"] == bed, "kind %s, bed_file %s" % (s["kind"], s["bed_file"]))
check(s["particles"] == n == 4000, "particles %s, the file holds %d" % (s["particles"], n))
check(s["steps"] == int(keys["dem.steps"]) == 2000, "steps %s, dem.steps %s" % (s["steps"], keys["dem.steps"]))
check(abs(s["simulated_time_s"] - s["steps"] * s["dt_s"]) <= 1e-9, "simulated time %s" % s["simulated_time_s"])
check(s["particles_outside_box"] == 0, "particles outside the box: %s" % s["particles_outside_box"])
# the file's tangential springs are put back in place (all of them: same particles, same contacts)
check(s["contact_histories"] == int(header["histories"]) > 0,
      "contact histories placed %s of %s" % (s["contact_histories"], header["histories"]))
# at rest: KE / N stays below the threshold the pack settled to (pack.kinetic_energy_per_particle)
threshold = float(keys["pack.kinetic_energy_per_particle"])
ke = s["kinetic_energy_J"] / s["particles"]
check(ke < threshold, "KE/N = %.3g J after %d steps, above %.3g J" % (ke, s["steps"], threshold))
# and it has not moved: the bed height within 0.01 d_p (23 um, a few wall overlaps of ~4 um) and
# the packing fraction within 1e-3 (one particle in the measuring slab is 2.8e-4) of the pack's
dp = float(keys["bed.particle_diameter"])
check(abs(s["bed_height_m"] - packed["bed_height_m"]) <= 0.01 * dp,
      "bed height %s m, packed %s m" % (s["bed_height_m"], packed["bed_height_m"]))
check(abs(s["packing_fraction"] - packed["packing_fraction"]) <= 1e-3,
      "packing fraction %s, packed %s" % (s["packing_fraction"], packed["packing_fraction"]))
pvd = open(os.path.join(run, "particles.pvd")).read()
for label in ("initial", "final"):
    f = "particles_%s.vtp" % label
    check(f in pvd and os.path.getsize(os.path.join(run, f)) > 0, f + " missing")
if fails: sys.exit("FAIL: " + "; ".join(fails))
print("ok: %d particles, %d steps, KE/N = %.2g J (< %.0e), height change %.2g m"
      % (s["particles"], s["steps"], ke, threshold, s["bed_height_m"] - packed["bed_height_m"]))
EOF
# a bed packed in another box than grid.box: exit 2, the key and the file named, nothing written
rc=0
"$FICTIO" run "$SRC/cases/dem_small_bed.toml" --set "bed.file=$BED" --set "grid.box=[0.04, 0.04, 0.12]" --quiet \
  --out "$tmp/bad" 2> "$tmp/err" || rc=$?
[ $rc -eq 2 ] || { cat "$tmp/err"; echo "FAIL: a bed of another box: exit $rc, expected 2"; exit 1; }
grep -q "key 'bed.file' = .*packed in a box of" "$tmp/err" || { cat "$tmp/err"; echo "FAIL: message names no key"; exit 1; }
[ ! -e "$tmp/bad" ] || { echo "FAIL: output written for bad input"; exit 1; }
echo "ok: another box refused, nothing written"
