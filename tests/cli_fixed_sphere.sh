#!/usr/bin/env bash
# `fictio run` of the docs/model.md §8.2 fixed sphere on the coarsest grid of the accuracy study
# (cases/fixed_sphere_ideal.toml, grid.cell_size = 0.01: d_s/Δx = 4, Re_s = 3000,
# d_fic = d_p/2): the run converges without trouble, F_D lies in the study's band, and
# summary.json holds its keys with values consistent with each other and with history.csv.
# `fictio run` exits 0 also when a steady run did not converge: hence summary.json is read.
set -eu
FICTIO=$1; SRC=$2
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
rc=0
"$FICTIO" run "$SRC/cases/fixed_sphere_ideal.toml" --set grid.cell_size=0.01 --threads 2 --quiet \
  --out "$tmp/run" 2> "$tmp/log" || rc=$?
[ $rc -eq 0 ] || { cat "$tmp/log"; echo "FAIL: run exit status $rc"; exit 1; }
/usr/bin/python3 - "$tmp/run" <<'EOF'
import csv, json, math, os, sys
run = sys.argv[1]
s = json.load(open(os.path.join(run, "summary.json")))
fails = []
def check(ok, what):
    if not ok: fails.append(what)

required = ["scene", "steps", "simulated_time_s", "wall_time_s", "threads", "converged",
            "continuity_residual", "trouble", "bed_dpdz_Pa_per_m", "fields_pvd", "timings_s",
            "parameters", "derived", "spheres"]
missing = [k for k in required if k not in s]
if missing: sys.exit("FAIL: summary.json lacks %s" % missing)
derived_keys = ["cells", "cell_count", "sphere_reynolds", "particle_reynolds", "beta_inside_kg_m3_s",
                "d_fic_m", "sphere_cells_across", "ergun_dpdz_Pa_per_m"]
sphere_keys = ["fluid_force_N", "fluid_torque_Nm", "last_fluid_force_N", "max_uz_inside_over_u0",
               "volume_from_fractions_over_exact"]
check(all(k in s["derived"] for k in derived_keys), "derived lacks a key: %s" % list(s["derived"]))
check(len(s["spheres"]) == 1, "one sphere expected, got %d" % len(s["spheres"]))
if fails or not s["spheres"]: sys.exit("FAIL: " + "; ".join(fails))
sp = s["spheres"][0]
check(all(k in sp for k in sphere_keys), "sphere lacks a key: %s" % list(sp))
if fails: sys.exit("FAIL: " + "; ".join(fails))
p = s["parameters"]

# the run itself
check(s["converged"] is True, "not converged after %s steps" % s["steps"])
check(s["trouble"] is None, "trouble: %s" % s["trouble"])
check(s["threads"] == 2, "threads %s, ran with --threads 2" % s["threads"])

# parameters echo the scene and --set
check(p["grid.cell_size"] == 0.01, "parameters grid.cell_size = %s, --set 0.01" % p["grid.cell_size"])
check(p["fpm.d_fic_over_dp"] == 0.5 and p["gas.mode"] == "steady", "scene keys not echoed")
check(p["sphere.diameter"] == 0.04 and p["bed.particle_diameter"] == 2e-3, "sphere / bed keys not echoed")

# steps within the iteration limits; residual within the tolerance of a converged run
check(p["run.min_iterations"] <= s["steps"] <= p["run.max_iterations"],
      "steps %s outside [run.min_iterations, run.max_iterations]" % s["steps"])
check(0 <= s["continuity_residual"] <= p["run.tolerance"],
      "continuity residual %s > run.tolerance %s" % (s["continuity_residual"], p["run.tolerance"]))

# derived values follow from the parameters: 0.15 x 0.15 x 0.60 m box in 0.01 m cells
d = s["derived"]
check(d["cells"] == [15, 15, 60] and d["cell_count"] == 13500, "cells %s" % d["cells"])
check(abs(d["sphere_cells_across"] - 4.0) < 1e-12, "d_s/dx = %s" % d["sphere_cells_across"])
check(abs(d["d_fic_m"] - 1e-3) < 1e-15, "d_fic = %s m, expected d_p/2 = 1e-3 m" % d["d_fic_m"])
re_s = p["gas.superficial_velocity"] * p["sphere.diameter"] * p["gas.density"] / p["gas.viscosity"]
check(abs(d["sphere_reynolds"] / re_s - 1) < 1e-9, "Re_s %s, u0 d_s / nu = %s" % (d["sphere_reynolds"], re_s))

# F_D: docs/accuracy-vs-time.md line 29 (Re_s = 3000, d_fic = d_p/2) gives F_D = 0.9028 N at
# d_s/dx = 4 and a spread of 3.3 % over d_s/dx = 4 ... 32; the band is 0.9028 N +- 3.3 %
fx, fy, fz = sp["fluid_force_N"]
lo, hi = 0.9028 * (1 - 0.033), 0.9028 * (1 + 0.033)
check(lo <= fz <= hi, "F_D = %.5g N outside [%.4f, %.4f] N (docs/accuracy-vs-time.md:29)" % (fz, lo, hi))
# the box and grid are symmetric about the sphere's axis: no transverse force beyond 1e-3 F_D
check(abs(fx) <= 1e-3 * abs(fz) and abs(fy) <= 1e-3 * abs(fz), "transverse force (%g, %g) N" % (fx, fy))
# a converged force changed < run.force_tolerance over the last tenth: the last and the mean agree
last = sp["last_fluid_force_N"][2]
check(abs(last - fz) <= p["run.force_tolerance"] * abs(fz), "last F_D %s vs mean %s" % (last, fz))
# beta inside = 1e3 beta_Ergun: the gas barely enters the sphere; the beta table of
# docs/accuracy-vs-time.md has max u_z inside / u0 = 0.0051 at 1e3 and 0.048 at 1e2 (d_s/dx = 8)
check(0 <= sp["max_uz_inside_over_u0"] < 0.05, "max u_z inside / u0 = %s" % sp["max_uz_inside_over_u0"])
# subdivision counting: within 0.13 % of the exact volume at d_s/dx = 4 (the study), checked to 0.2 %
v = sp["volume_from_fractions_over_exact"]
check(abs(v - 1) <= 2e-3, "volume from fractions / exact = %s" % v)

# history.csv: one row per iteration, its last monitor value is the last F_D
with open(os.path.join(run, "history.csv"), newline="") as f:
    rows = list(csv.DictReader(f))
check(len(rows) == s["steps"], "history.csv has %d rows, steps = %s" % (len(rows), s["steps"]))
if rows:
    check(int(rows[-1]["step"]) == s["steps"], "last history step %s" % rows[-1]["step"])
    check(abs(float(rows[-1]["monitor"]) - last) <= 1e-8 * abs(last), "history monitor %s vs last F_D %s"
          % (rows[-1]["monitor"], last))
# the fields the summary names exist
check(s["fields_pvd"] == "fields.pvd" and os.path.isfile(os.path.join(run, "fields.pvd")), "fields.pvd")
check(os.path.isfile(os.path.join(run, "fields_final.vti")), "fields_final.vti missing")
# timings_s: total, setup, step (per stage id of the plan: beta, gas, ...), output
t = s["timings_s"]
step_ids = {st["id"] for st in s["plan"]["step"]}
check(s["wall_time_s"] > 0 and t["total"] > 0 and t["setup"]["total"] >= 0 and t["output"] >= 0,
      "timings %s" % t)
# the set-up's parts are the plan's set-up stages (subdivision, solids, fractions)
check(set(k for k in t["setup"] if k != "total") == {st["id"] for st in s["plan"]["setup"]},
      "setup timings %s against the plan's %s" % (list(t["setup"]), s["plan"]["setup"]))
check("gas" in t["step"] and "beta" in t["step"] and all(v >= 0 for v in t["step"].values()),
      "step timings %s" % t["step"])
check(all(p in step_ids for k in t["step"] if k != "total" for p in k.split("+")),
      "step timings %s not named by the plan's stage ids %s" % (list(t["step"]), sorted(step_ids)))

if fails: sys.exit("FAIL: " + "; ".join(fails))
print("ok: F_D = %.5g N in [%.4f, %.4f], %d steps, residual %.2e, volume ratio %.5f"
      % (fz, lo, hi, s["steps"], s["continuity_residual"], v))
EOF
