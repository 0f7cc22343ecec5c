#!/usr/bin/env bash
# output.particle_forces through `fictio run` (docs/output.md, "A coupled run"): the same
# short coupled run with the key off and on. Off: particles.vtp holds the arrays it always
# held. On: it also holds fluid_force and contact_force, float32, 3 components, one tuple per
# particle and sphere, finite, the gas pushing every particle after the first gas step. Either
# way the run is the same: history.csv, the trajectory and every fields_*.vti equal to the byte.
# The gas fields hold solids_velocity and drag_force_density. The bed of cli_pack (argument 3,
# ctest fixture dem_bed) with the quick scene's physics and a 20 mm sphere resting on it.
set -eu
FICTIO=$1; SRC=$2; BED=$3/packed_bed.fbed
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
[ -s "$BED" ] || { echo "FAIL: no bed $BED (the cli_pack test makes it)"; exit 1; }
common=(--set "bed.file=$BED" --set "grid.box=[0.035, 0.035, 0.12]" --set grid.cell_size=0.005
        --set sphere.diameter=0.02 --set "sphere.position=[0.0175, 0.0175, 0.06]"
        --set phases.fluidize=0.006 --set phases.settle=0 --set output.interval=0.003 --threads 2)
for on in false true; do
  "$FICTIO" run "$SRC/cases/bubbling_bed_sphere_quick.toml" "${common[@]}" \
    --set output.particle_forces=$on --out "$tmp/$on" 2> "$tmp/err_$on" ||
    { cat "$tmp/err_$on"; echo "FAIL: run (output.particle_forces = $on)"; exit 1; }
done
PYTHONPATH="$SRC/tests" /usr/bin/python3 - "$tmp" <<'EOF'
import glob, json, math, os, sys
import vti_fields
tmp = sys.argv[1]
off, on = os.path.join(tmp, "false"), os.path.join(tmp, "true")
fails = []
def check(ok, what):
    if not ok: fails.append(what)

def same_bytes(name):
    a, b = open(os.path.join(off, name), "rb").read(), open(os.path.join(on, name), "rb").read()
    return len(a) > 0 and a == b

s = json.load(open(os.path.join(on, "summary.json")))
total = s["particles"] + len(s["spheres"])
check(s["gas_steps"] > 0 and s["parameters"]["output.particle_forces"] is True, "summary: %s steps" % s["gas_steps"])
for name in ("history.csv", "trajectory_sphere0.csv"):
    check(same_bytes(name), name + " differs between the runs")
fields = sorted(os.path.basename(f) for f in glob.glob(os.path.join(off, "fields_*.vti")))
check(len(fields) >= 3 and fields == sorted(os.path.basename(f) for f in glob.glob(os.path.join(on, "fields_*.vti"))),
      "fields files %s" % fields)
for name in fields:
    check(same_bytes(name), name + " differs between the runs")
labels = [f[len("fields_"):-len(".vti")] for f in fields]

before = [("radius", "Float64", 1), ("diameter", "Float64", 1), ("velocity", "Float64", 3),
          ("angular_velocity", "Float64", 3), ("kind", "UInt8", 1), ("id", "Int64", 1)]
forces = [("fluid_force", "Float32", 3), ("contact_force", "Float32", 3)]
for label in labels:
    name = "particles_%s.vtp" % label
    check(vti_fields.array_info(os.path.join(off, name)) == before,
          "off: %s arrays %s" % (name, vti_fields.array_info(os.path.join(off, name))))
    check(vti_fields.array_info(os.path.join(on, name)) == before + forces,
          "on: %s arrays %s" % (name, vti_fields.array_info(os.path.join(on, name))))
    p = vti_fields.read_points(os.path.join(on, name))
    q = vti_fields.read_points(os.path.join(off, name))
    check(p["Points"] == q["Points"] and p["velocity"] == q["velocity"], name + ": the bodies differ")
    for a in ("fluid_force", "contact_force"):
        check(len(p[a]) == 3 * total and all(math.isfinite(x) for x in p[a]), "%s %s: %d values" % (name, a, len(p[a])))
    kind = p["kind"]
    pushed = sum(1 for i in range(total) if kind[i] == 0 and any(p["fluid_force"][3 * i + d] != 0 for d in range(3)))
    touching = sum(1 for i in range(total) if kind[i] == 0 and any(p["contact_force"][3 * i + d] != 0 for d in range(3)))
    # the first snapshot is written before any gas step: no fluid force yet
    check(pushed == (0 if label == "0000" else s["particles"]), "%s: %d particles with a fluid force" % (name, pushed))
    check(touching > s["particles"] // 2, "%s: %d particles touching" % (name, touching))
    if label == "final":  # fluidized (u0 above u_mf): the gas carries about the bed's weight
        up = sum(p["fluid_force"][3 * i + 2] for i in range(total) if kind[i] == 0)
        rho, g = s["parameters"]["bed.particle_density"], -s["parameters"]["dem.gravity"][2]
        weight = sum(rho * 4 / 3 * math.pi * p["radius"][i] ** 3 * g for i in range(total) if kind[i] == 0)
        print("final: the particles' fluid_force z sums to %.4g N, %.3f times their weight" % (up, up / weight))
        check(0.7 <= up / weight <= 1.5, "fluid force %.4g N against the weight %.4g N" % (up, weight))

info = dict((n, (t, c)) for n, t, c in vti_fields.array_info(os.path.join(on, fields[-1])))
check(info.get("solids_velocity") == ("Float32", 3) and info.get("drag_force_density") == ("Float64", 3)
      and info.get("gas_velocity") == ("Float32", 3) and info.get("pressure") == ("Float64", 1),
      "fields arrays %s" % info)
if fails: sys.exit("FAIL: " + "; ".join(fails))
print("ok: %d snapshots; particles.vtp with fluid_force and contact_force (float32) only when asked; "
      "history, trajectory and fields equal to the byte" % len(labels))
EOF
