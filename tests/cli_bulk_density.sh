#!/usr/bin/env bash
# The bed bulk density ρ_b of a coupled run (summary.json bulk_density_kg_m3): equal to
# Σ m_p / (A H_i) recomputed here from the loaded bed as the run wrote it (particles_0000.vtp,
# the particles at t = 0; m_p = ρ_p 4/3 π r³, A = grid.box x × y, H_i = the 99.5th percentile of
# z + r as core/dem/packing.hpp defines it), and within the range of random packings of glass.
# The bed of cli_pack (argument 3, ctest fixture dem_bed: 4,000 particles of 2.3 mm, 2500 kg/m³,
# in a 35 mm box) with the quick scene's physics and a 20 mm sphere resting on it.
set -eu
FICTIO=$1; SRC=$2; BED=$3/packed_bed.fbed
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
[ -s "$BED" ] || { echo "FAIL: no bed $BED (the cli_pack test makes it)"; exit 1; }
"$FICTIO" run "$SRC/cases/bubbling_bed_sphere_quick.toml" --set "bed.file=$BED" --set "grid.box=[0.035, 0.035, 0.12]" \
  --set grid.cell_size=0.005 --set sphere.diameter=0.02 --set "sphere.position=[0.0175, 0.0175, 0.06]" \
  --set phases.fluidize=0.005 --set phases.settle=0 --set output.fields=false --set bed.nominal_bulk_density=1600 \
  --threads 2 --out "$tmp/run" 2> "$tmp/log" || { cat "$tmp/log"; echo "FAIL: run"; exit 1; }
PYTHONPATH="$SRC/tests" /usr/bin/python3 - "$tmp/run" "$3/summary.json" <<'PY'
import json, math, os, sys
import vti_fields
run = sys.argv[1]
s = json.load(open(os.path.join(run, "summary.json")))
par = s["parameters"]
p = vti_fields.read_points(os.path.join(run, "particles_0000.vtp"))
xyz, r, kind = p["Points"], p["radius"], p["kind"]
idx = [i for i in range(len(r)) if kind[i] == 0]  # particles (kind 1: the sphere)
n = len(idx)
fails = []
def check(ok, what):
    if not ok: fails.append(what)
check(n == s["particles"] == 4000 and s["particles_carved_for_spheres"] == 0, "particles %d, summary %s" % (n, s["particles"]))
top = sorted(xyz[3 * i + 2] + r[i] for i in idx)
H = top[min(n - 1, int(0.995 * n))]
mass = sum(par["bed.particle_density"] * 4 / 3 * math.pi * r[i] ** 3 for i in idx)
box = par["grid.box"]
rho_b = mass / (box[0] * box[1] * H)
got = s["bulk_density_kg_m3"]
check(abs(s["initial_bed_height_m"] - H) <= 1e-9 * H, "initial_bed_height_m %s, from the file %s" % (s["initial_bed_height_m"], H))
check(abs(got - rho_b) <= 1e-9 * rho_b, "bulk_density_kg_m3 %s, from the file %s" % (got, rho_b))
# ρ_b = ρ_p (1 − ε): random packings of equal spheres lie between random loose packing, 1 − ε =
# 0.555 (Onoda & Liniger, Phys. Rev. Lett. 64, 2727 (1990)), and random close packing, 0.637
# (Scott & Kilgour, J. Phys. D 2, 863 (1969)); glass at 2500 kg/m³ → 1387–1593 kg/m³ (the paper's
# bed: 1530, ε = 0.39). The walls and the rough top loosen this 15 d_p bed: near the lower end
rho_p = par["bed.particle_density"]
check(0.555 * rho_p <= got <= 0.637 * rho_p, "bulk density %.1f kg/m3 outside [%.0f, %.0f]" % (got, 0.555 * rho_p, 0.637 * rho_p))
# the whole column (its floor layer and rough top included) is looser than the interior slab
# [0.2 H, 0.7 H] whose packing fraction `fictio pack` measured
phi = json.load(open(sys.argv[2]))["packing_fraction"]
check(got / rho_p < phi, "bulk %.4f rho_p not below the slab's packing fraction %.4f" % (got / rho_p, phi))
# the ratios: ρ_s over the measured and over the nominal ρ_b (bed.nominal_bulk_density = 1600 here)
sp = s["spheres"][0]
check(abs(sp["density_over_bulk_density"] - sp["density_kg_m3"] / got) <= 1e-8, "density_over_bulk_density %s" % sp["density_over_bulk_density"])
check(s["nominal_bulk_density_kg_m3"] == 1600 and abs(sp["density_over_nominal_bulk_density"] - sp["density_kg_m3"] / 1600) <= 1e-8,
      "nominal: %s, ratio %s" % (s["nominal_bulk_density_kg_m3"], sp["density_over_nominal_bulk_density"]))
if fails: sys.exit("FAIL: " + "; ".join(fails))
print("ok: bulk density %.2f kg/m3 = %.4f rho_p (H_i = %.5f m, %d particles)" % (got, got / rho_p, H, n))
PY
