#!/usr/bin/env bash
# The trouble path of a coupled run (app/coupled_run.cpp): exit status 3, summary.json with the
# trouble text, the last good state or the state at the trouble on disk, as docs/output.md promises.
# Trouble is provoked with an absurd inflow: u0 = 30 m/s through the packed bed (ε ≈ 0.41) is
# an interstitial velocity u0/ε ≈ 73 m/s, above the coupled guard |u| ≤ 50 m/s
# (CoupledConfig::velocity_limit_m_s): any gas solution trips it at the first gas step.
# The bed of cli_pack (argument 3, ctest fixture dem_bed) with the quick scene's physics in the
# pack's box, a 20 mm sphere resting on the bed.
#   time.overlap = false: the gas fails before the solids move; *_last_good.* are written and
#     the particles in them are those of the start, bit for bit
#   time.overlap = true: the same, for the explicit scheme's first step is sequential (its DEM
#     waits for a solved gas field), so the solids have not moved either
set -eu
FICTIO=$1; SRC=$2; BED=$3/packed_bed.fbed
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
[ -s "$BED" ] || { echo "FAIL: no bed $BED (the cli_pack test makes it)"; exit 1; }
common=(--set "bed.file=$BED" --set "grid.box=[0.035, 0.035, 0.12]" --set grid.cell_size=0.005
        --set sphere.diameter=0.02 --set "sphere.position=[0.0175, 0.0175, 0.06]" --set phases.fluidize=0.01
        --set phases.settle=0 --set gas.superficial_velocity=30 --threads 2)
for overlap in false true; do
  rc=0
  "$FICTIO" run "$SRC/cases/bubbling_bed_sphere_quick.toml" "${common[@]}" --set time.overlap=$overlap \
    --out "$tmp/$overlap" 2> "$tmp/err_$overlap" || rc=$?
  [ $rc -eq 3 ] || { cat "$tmp/err_$overlap"; echo "FAIL (overlap $overlap): exit $rc, expected 3"; exit 1; }
  grep -q "^error: numerical trouble" "$tmp/err_$overlap" || { cat "$tmp/err_$overlap"; echo "FAIL: no error line"; exit 1; }
done
grep -q "last good state: .*_last_good\.\*" "$tmp/err_false" || { cat "$tmp/err_false"; echo "FAIL: stderr names no last good state"; exit 1; }
grep -q "last good state: .*_last_good\.\*" "$tmp/err_true" || { cat "$tmp/err_true"; echo "FAIL: stderr (overlap) names no last good state"; exit 1; }
PYTHONPATH="$SRC/tests" /usr/bin/python3 - "$tmp" <<'EOF'
import json, math, os, sys
import vti_fields
tmp = sys.argv[1]
fails = []
def check(ok, what):
    if not ok: fails.append(what)

for overlap, label, other in (("false", "last_good", "at_trouble"), ("true", "last_good", "at_trouble")):
    run = os.path.join(tmp, overlap)
    where = "overlap %s: " % overlap
    s = json.load(open(os.path.join(run, "summary.json")))
    t = s.get("trouble")
    check(s.get("coupled") is True, where + "summary.json is not the coupled one")
    check(isinstance(t, str) and t.startswith("numerical trouble") and "gas step 1," in t,
          where + "trouble %r" % t)
    check(s["gas_steps"] == 0, where + "gas_steps %s, the first step failed" % s["gas_steps"])
    files = set(os.listdir(run))
    for stem, pvd in (("fields", "fields.pvd"), ("particles", "particles.pvd"), ("spheres", "spheres.pvd")):
        ext = "vti" if stem == "fields" else "vtp"
        f = "%s_%s.%s" % (stem, label, ext)
        check(f in files and os.path.getsize(os.path.join(run, f)) > 0, where + f + " missing")
        check(f in open(os.path.join(run, pvd)).read(), where + f + " not in " + pvd)
        check("%s_%s.%s" % (stem, other, ext) not in files, where + "%s_%s.%s written" % (stem, other, ext))
        check("%s_final.%s" % (stem, ext) not in files, where + "%s_final.%s written after trouble" % (stem, ext))
    for f in ("history.csv", "trajectory_sphere0.csv", "fields_0000.vti"):
        check(f in files, where + f + " missing")
    if fails: break
    g = vti_fields.read(os.path.join(run, "fields_%s.vti" % label))
    check(all(math.isfinite(x) for a in g.cell.values() for x in a), where + "non-finite values in the fields")
    if True:  # the gas restored to the start of the failed first step: the start's fields
        g0 = vti_fields.read(os.path.join(run, "fields_0000.vti"))
        for name in sorted(g0.cell):
            check(g.cell[name] == g0.cell[name], where + "fields_last_good.vti " + name + " differs from the start's")
    p = vti_fields.read_points(os.path.join(run, "particles_%s.vtp" % label))
    start = vti_fields.read_points(os.path.join(run, "particles_0000.vtp"))
    check(p["NumberOfPoints"] == s["particles"] + len(s["spheres"]) == 4001,
          where + "%d points, %s particles + %d spheres" % (p["NumberOfPoints"], s["particles"], len(s["spheres"])))
    moved = p["Points"] != start["Points"] or p["velocity"] != start["velocity"]
    # the solids never moved: the last good particles are the start's, bit for bit (the explicit
    # scheme's first step runs its DEM after the gas, as the sequential one does)
    check(not moved, where + "the particles moved")
if fails: sys.exit("FAIL: " + "; ".join(fails))
print("ok: exit 3, trouble in summary.json, *_last_good.* (solids as at the start) in both schemes")
EOF
