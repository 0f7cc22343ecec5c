#!/usr/bin/env bash
# One summary.json schema for every kind of run, the plan in `fictio check`, and the scene
# checks made against the plan (io/summary.hpp, io/plan_scene.hpp, io/dem/bed_file.hpp):
#  - `fictio --version` prints name, the CMake project version and a commit;
#  - gas, dem, pack and coupled runs write the common header with the right JSON types: schema,
#    program, command, date, scene, threads, kind, status, plan (= the plan `fictio check`
#    prints), parameters (every key of `fictio keys`, typed as it says), timings_s (nested, step
#    timings named by the plan's stage ids), peak_memory_MiB;
#  - run.end_time stops a coupled run (and a DEM run) at the first step at or past it;
#  - `fictio check` shows the gas Δt in every mode and writes the plan as Graphviz (--dot);
#  - keys the plan does not use: refused (exit 2, named, nothing written) or flagged (warning);
#  - a bed file of another diameter or density is refused by a coupled run;
#  - the pack cache's name changes with density and contact laws, not with the gas velocity.
# Arguments: FICTIO SRC BED_DIR (the dem_bed fixture: cli_pack's packed bed) VERSION
set -u
FICTIO=$1; SRC=$2; BED_DIR=$3; VERSION=$4
BED="$BED_DIR/packed_bed.fbed"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail=0
bad() { echo "FAIL: $*"; fail=1; }
quick="$SRC/cases/bubbling_bed_sphere_quick.toml"
small=(--set "bed.file=$BED" --set "grid.box=[0.035, 0.035, 0.12]" --set grid.cell_size=0.005
       --set sphere.diameter=0.02 --set "sphere.position=[0.0175, 0.0175, 0.06]" --set output.fields=false
       --set output.particles=false)

# --version
v=$("$FICTIO" --version) || bad "fictio --version: exit $?"
echo "$v" | grep -Eqx "fictio $VERSION \(commit [0-9a-zA-Z._-]+\)" || bad "fictio --version printed '$v'"

# one run of each kind (pack: the fixture's own summary.json)
"$FICTIO" run "$SRC/cases/fixed_sphere_ideal.toml" --set grid.cell_size=0.01 --set run.max_iterations=12 \
  --threads 2 --quiet --out "$tmp/gas" 2>"$tmp/gas.err" || bad "gas run: exit $?, $(cat "$tmp/gas.err")"
"$FICTIO" run "$SRC/cases/dem_small_bed.toml" --set "bed.file=$BED" --set run.end_time=0.01 --threads 1 --quiet \
  --out "$tmp/dem" 2>"$tmp/dem.err" || bad "dem run: exit $?, $(cat "$tmp/dem.err")"
"$FICTIO" run "$quick" "${small[@]}" --set run.end_time=0.01 --threads 2 --quiet --out "$tmp/coupled" \
  2>"$tmp/coupled.err" || bad "coupled run: exit $?, $(cat "$tmp/coupled.err")"
"$FICTIO" keys >"$tmp/keys.txt" || bad "fictio keys: exit $?"
"$FICTIO" check "$SRC/cases/fixed_sphere_ideal.toml" --dot "$tmp/gas.dot" >"$tmp/gas.check" 2>/dev/null ||
  bad "check gas: exit $?"
"$FICTIO" check "$SRC/cases/dem_small_bed.toml" >"$tmp/dem.check" 2>/dev/null || bad "check dem: exit $?"
"$FICTIO" check "$quick" "${small[@]}" --dot "$tmp/coupled.dot" >"$tmp/coupled.check" 2>/dev/null ||
  bad "check coupled: exit $?"

/usr/bin/python3 - "$tmp" "$BED_DIR/summary.json" "$VERSION" "$FICTIO" <<'EOF' || fail=1
import csv, json, math, os, re, sys
tmp, pack_summary, version, fictio = sys.argv[1:5]
fails = []
def check(ok, what):
    if not ok: fails.append(what)

# fictio keys: "key type default ..." after a header line
types = {}
for line in open(os.path.join(tmp, "keys.txt")).read().splitlines()[1:]:
    f = line.split()
    types[f[0]] = "3 numbers" if f[1:3] == ["3", "numbers"] else f[1]
check(len(types) > 100, "fictio keys lists %d keys" % len(types))
is_real = lambda v: isinstance(v, float)
want_type = {"number": is_real, "integer": lambda v: isinstance(v, int) and not isinstance(v, bool),
             "bool": lambda v: isinstance(v, bool), "string": lambda v: isinstance(v, str),
             "3 numbers": lambda v: isinstance(v, list) and len(v) == 3 and all(map(is_real, v)),
             "numbers": lambda v: isinstance(v, list) and len(v) >= 1 and all(map(is_real, v))}

def plan_of_check(text):
    """the stage ids under 'each step:' of the plan `fictio check` prints"""
    lines = text.splitlines()
    start = next((i for i, l in enumerate(lines) if l.startswith("plan (")), None)
    if start is None: return []
    at = next((i for i in range(start, len(lines)) if lines[i] == "  each step:"), len(lines))
    ids = []
    for l in lines[at + 1:]:
        m = re.match(r"^    ([a-z_]+): ", l)
        if not m: break
        ids.append(m.group(1))
    return ids

def header(name, s, kind, threads, status, check_text=None):
    w = name + ": "
    check(s.get("schema") == "fictio.summary/1", w + "schema %r" % s.get("schema"))
    p = s.get("program", {})
    check(p.get("name") == "fictio" and p.get("version") == version, w + "program %r" % p)
    check(isinstance(p.get("commit"), str) and p["commit"] != "", w + "commit %r" % p.get("commit"))
    cmd = s.get("command")
    check(isinstance(cmd, str) and cmd.split()[0] == fictio, w + "command %r" % cmd)
    check(isinstance(s.get("date"), str) and re.fullmatch(r"\d{4}-\d\d-\d\dT\d\d:\d\d:\d\dZ", s["date"]),
          w + "date %r" % s.get("date"))
    check(isinstance(s.get("scene"), str) and s["scene"].endswith(".toml"), w + "scene %r" % s.get("scene"))
    check(s.get("threads") == threads, w + "threads %r, ran with %d" % (s.get("threads"), threads))
    check(s.get("kind") == kind, w + "kind %r, expected %s" % (s.get("kind"), kind))
    check(s.get("status") == status, w + "status %r, expected %s" % (s.get("status"), status))
    plan = s.get("plan", {})
    check(plan.get("kind") == kind, w + "plan kind %r" % plan.get("kind"))
    stages = plan.get("setup", []) + plan.get("first_step", []) + plan.get("step", [])
    check(len(plan.get("step", [])) >= 4 and all(
        isinstance(st.get("id"), str) and isinstance(st.get("label"), str) and isinstance(st.get("after"), list)
        for st in stages), w + "plan stages %r" % plan.get("step"))
    ids = [st["id"] for st in plan.get("step", [])]
    for st in plan.get("step", []):
        check(all(a in ids[:ids.index(st["id"])] for a in st["after"]), w + "stage %s waits for a later one" % st["id"])
    if check_text is not None:
        check(plan_of_check(check_text) == ids, w + "plan %s, fictio check prints %s" % (ids, plan_of_check(check_text)))
    par = s.get("parameters", {})
    check(set(par) == set(types), w + "parameters differ from fictio keys: %s" % sorted(set(par) ^ set(types))[:5])
    wrong = [k for k in types if k in par and not want_type[types[k]](par[k])]
    check(not wrong, w + "parameters of the wrong JSON type: %s" % ["%s=%r (%s)" % (k, par[k], types[k]) for k in wrong[:5]])
    t = s.get("timings_s", {})
    def ok_timing(x): return isinstance(x, float) and x >= 0 or isinstance(x, dict) and "total" in x and all(map(ok_timing, x.values()))
    check(all(k in t for k in ("total", "setup", "step", "output")) and ok_timing(t), w + "timings_s %r" % t)
    step = t.get("step", {})
    named = [k for k in (step if isinstance(step, dict) else {}) if k != "total"]
    check(named and all(part in ids for k in named for part in k.split("+")),
          w + "step timings %s not named by the plan's stage ids %s" % (named, ids))
    check(is_real(s.get("peak_memory_MiB")) and 1 < s["peak_memory_MiB"] < 1e5, w + "peak_memory_MiB %r" % s.get("peak_memory_MiB"))
    return s

load = lambda d: json.load(open(os.path.join(tmp, d, "summary.json")))
text = lambda f: open(os.path.join(tmp, f)).read()
gas = header("gas", load("gas"), "gas", 2, "not_converged", text("gas.check"))
dem = header("dem", load("dem"), "dem", 1, "done", text("dem.check"))
pack = header("pack", json.load(open(pack_summary)), "pack", 2, "done")
cpl = header("coupled", load("coupled"), "coupled", 2, "done", text("coupled.check"))
# the results of each kind are still there
check(gas.get("converged") is False and gas.get("steps") == 12 and len(gas.get("spheres", [])) == 1, "gas results")
check(pack.get("particles") == 4000 and pack.get("pack", {}).get("settled") is True, "pack results")
check("spheres" in cpl and "gas_steps" in cpl and cpl.get("coupled") is True, "coupled results")
check(dem.get("timings_s", {}).get("step", {}).get("contact_forces", -1) > 0, "dem step timings %r" % dem.get("timings_s"))
check(cpl["timings_s"]["step"].get("dem", {}).get("contact_forces", -1) > 0, "coupled dem timings %r" % cpl["timings_s"])
# the contact kernel's prefetch choice, a JSON boolean in DEM and coupled summaries
check(isinstance(dem.get("contact_kernel_prefetch"), bool), "dem contact_kernel_prefetch %r" % dem.get("contact_kernel_prefetch"))
check(isinstance(cpl.get("dem_contact_kernel_prefetch"), bool),
      "coupled dem_contact_kernel_prefetch %r" % cpl.get("dem_contact_kernel_prefetch"))
for key, d in (("contact_kernel_stream_prefetch", dem), ("dem_contact_kernel_stream_prefetch", cpl)):
    check(isinstance(d.get(key), bool), "%s %r" % (key, d.get(key)))

# run.end_time = 0.01 s stops the coupled run in its fluidization phase (phases.fluidize = 1 s)
gas_dt = cpl["parameters"]["dem.dt"] * cpl["parameters"]["time.dem_substeps"]
t_end = cpl["simulated_time_s"]
check(0.01 - 1e-9 <= t_end < 0.01 + gas_dt, "coupled run stopped at %r s, run.end_time = 0.01 s, gas dt %g" % (t_end, gas_dt))
check(cpl.get("stopped_by") == "run.end_time" and cpl.get("final_phase") == "fluidize",
      "stopped_by %r in phase %r" % (cpl.get("stopped_by"), cpl.get("final_phase")))
check(cpl["gas_steps"] == math.ceil(0.01 / gas_dt - 1e-6), "gas steps %r" % cpl["gas_steps"])
rows = list(csv.DictReader(open(os.path.join(tmp, "coupled", "trajectory_sphere0.csv"))))
check(rows and abs(float(rows[-1]["t_s"]) - t_end) < 1e-9 and len(rows) == cpl["gas_steps"],
      "trajectory: %d rows, last t %s" % (len(rows), rows[-1]["t_s"] if rows else None))
# and a DEM run: dem.steps = 2000 cut to ceil(0.01 / dem.dt) = 143 steps
check(dem["steps"] == math.ceil(0.01 / dem["dt_s"] - 1e-6) and 0.01 <= dem["simulated_time_s"] < 0.01 + dem["dt_s"],
      "dem run: %r steps to %r s" % (dem["steps"], dem["simulated_time_s"]))

# the gas dt in every mode; the .dot files
check(re.search(r"^  gas dt = dem\.dt x time\.dem_substeps = 7e-05 s x 4 = 0\.00028 s$", text("coupled.check"), re.M),
      "coupled check shows no gas dt")
check(re.search(r"^  gas dt: none \(steady", text("gas.check"), re.M), "gas check shows no gas dt")
check(re.search(r"^  gas dt: none \(DEM alone\)$", text("dem.check"), re.M), "dem check shows no gas dt")
for name, s in (("gas", gas), ("coupled", cpl)):
    dot = text(name + ".dot")
    check(dot.startswith("digraph plan {") and all(("step_%s " % st["id"]) in dot for st in s["plan"]["step"]),
          name + ".dot lacks a stage of the plan")
if fails: sys.exit("FAIL: " + "\n  ".join(fails))
print("ok: gas, dem, pack and coupled summaries share the header; run.end_time stops coupled and DEM runs")
EOF

# a transient gas scene shows its gas dt
"$FICTIO" check "$SRC/cases/fixed_sphere_ideal.toml" --set gas.mode=transient --set run.end_time=0.01 \
  --set run.dt=1e-4 2>/dev/null | grep -qx "  gas dt = run.dt = 0.0001 s, to run.end_time = 0.01 s" ||
  bad "a transient gas check shows no gas dt"

# refused keys: exit 2, the place, the key and why, nothing written
refused() {  # what, pattern of the message, arguments
  local what=$1 pattern=$2; shift 2
  local rc=0
  "$FICTIO" run "$@" --quiet --out "$tmp/refused" >/dev/null 2>"$tmp/err" || rc=$?
  [ $rc = 2 ] || bad "$what: exit $rc, expected 2: $(cat "$tmp/err")"
  grep -q "^error: .*$pattern" "$tmp/err" || bad "$what: message '$(grep error "$tmp/err")'"
  [ ! -e "$tmp/refused" ] || { bad "$what: output written"; rm -rf "$tmp/refused"; }
}
refused "run.dt in a coupled run" "--set run.dt=1e-4: key 'run.dt': not used by a coupled run: its gas time step is dem.dt" \
  "$quick" "${small[@]}" --set run.dt=1e-4
refused "gas.mode = steady in a coupled run" "key 'gas.mode': a coupled run's gas is transient" \
  "$quick" "${small[@]}" --set gas.mode=steady
refused "dem.periodic in a coupled run" "key 'dem.periodic': the coupled gas has walls" \
  "$quick" "${small[@]}" --set dem.periodic=xy
# a sweep validates its members before any runs: a refused key is refused there
rc=0
"$FICTIO" sweep "$quick" "${small[@]}" --vary run.dt=1e-4,2e-4 --quiet --out "$tmp/refused" >/dev/null 2>"$tmp/err" || rc=$?
[ $rc = 2 ] && grep -q "^error: --set run.dt=1e-4: key 'run.dt': not used by a coupled run" "$tmp/err" ||
  bad "sweep of run.dt in a coupled scene: exit $rc, $(cat "$tmp/err")"
[ ! -e "$tmp/refused" ] || { bad "sweep: output written for a refused key"; rm -rf "$tmp/refused"; }
# a bed file of another diameter or density than the scene's
refused "a bed of another diameter" "key 'bed.file' = $BED: its particles have a mean diameter of 0.0023 m; expected bed.particle_diameter = 0.002 m (--set bed.particle_diameter=2e-3)" \
  "$quick" "${small[@]}" --set bed.particle_diameter=2e-3
refused "a bed of another density" "key 'bed.file' = $BED: particle 0 has a density of 2500 kg/m3; expected bed.particle_density = 2600 kg/m3" \
  "$quick" "${small[@]}" --set bed.particle_density=2600
refused "a DEM run of a bed of another density" "key 'bed.file' = $BED: particle 0 has a density of 2500 kg/m3" \
  "$SRC/cases/dem_small_bed.toml" --set "bed.file=$BED" --set bed.particle_density=2600

# flagged keys: a warning naming the place and the key, in check and in run; the run goes on
"$FICTIO" check "$SRC/cases/fixed_sphere_ideal.toml" --set run.dt=1e-4 >/dev/null 2>"$tmp/err" || bad "check with an idle key: exit $?"
grep -qx "warning: --set run.dt=1e-4: key 'run.dt': not used by this gas run: transient runs only (gas.mode = \"steady\")" "$tmp/err" ||
  bad "check: no warning for run.dt in a steady run: $(cat "$tmp/err")"
"$FICTIO" run "$SRC/cases/dem_small_bed.toml" --set "bed.file=$BED" --set dem.steps=10 --set gas.density=1.0 --quiet \
  --out "$tmp/flagged" 2>"$tmp/err" || bad "run with an idle key: exit $?"
grep -q "^warning: --set gas.density=1.0: key 'gas.density': not used by this dem run" "$tmp/err" ||
  bad "run: no warning for gas.density in a DEM run: $(cat "$tmp/err")"
[ -s "$tmp/flagged/summary.json" ] || bad "the run with a flagged key wrote no summary"

# the pack cache: another file for anything that shapes the bed, the same for the gas or sphere
cache_of() {
  "$FICTIO" check "$quick" "$@" 2>/dev/null | sed -n 's/^pack cache: \([^ ]*\) .*/\1/p'
}
base=$(cache_of)
[ -n "$base" ] || bad "check prints no pack cache"
echo "$base" | grep -q "^runs/cache/bubbling_bed_sphere_quick_N44226_[0-9a-f]\{16\}\.fbed$" || bad "pack cache name $base"
for set in bed.particle_density=2600 contact.particle_particle.stiffness_normal=900 \
           contact.wall_z0.stiffness_normal=900 contact.particle_wall.friction=0.3 dem.dt=6e-5 \
           pack.settle_friction=0.3 bed.seed=2 "dem.walls=x0 x1 y0 y1 z0 z1" bed.particle_diameter=2.2e-3; do
  [ "$(cache_of --set "$set")" != "$base" ] || bad "--set $set keeps the pack cache $base"
done
for set in gas.superficial_velocity=2.0 sphere.density=2000 phases.fluidize=0.5 run.seed=3 output.fields=false; do
  [ "$(cache_of --set "$set")" = "$base" ] || bad "--set $set changes the pack cache"
done

[ $fail = 0 ] && echo "ok: version, summaries, plan, end time, refused and flagged keys, bed checks, pack cache"
exit $fail
