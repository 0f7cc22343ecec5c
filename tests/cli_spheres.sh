#!/usr/bin/env bash
# Several spheres through the command line (issue 12), on cases/two_spheres_quick.toml:
# `fictio check` shows each sphere's own keys; a short coupled run writes a trajectory per
# sphere, spheres.vtp with an id array and summary.json spheres[] for both; a sweep varies one
# sphere's key (its members' scene.toml resolve to it); overlapping spheres, a sphere outside
# the box and an unknown per-sphere key are refused with file:line and key, exit 2, nothing
# written.
set -u
FICTIO=$1; SRC=$2
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
scene="$SRC/cases/two_spheres_quick.toml"
fail=0
bad() { echo "FAIL: $*"; fail=1; }

# check: both spheres' keys, where each came from
"$FICTIO" check "$scene" >"$tmp/check.txt" 2>&1 || bad "check: exit $?: $(head -3 "$tmp/check.txt")"
grep -qE "^  sphere\.0\.density = 1148 .*\(.*two_spheres_quick.toml:[0-9]+\)$" "$tmp/check.txt" || bad "check lacks sphere.0.density"
grep -qE "^  sphere\.1\.density = 2463 .*\(.*two_spheres_quick.toml:[0-9]+\)$" "$tmp/check.txt" || bad "check lacks sphere.1.density"
grep -qE "^  sphere\.1\.velocity = \[0, 0, 0\] .*\(inherited from sphere\.velocity\)$" "$tmp/check.txt" || bad "check lacks sphere.1.velocity"

# a short run on a thin bed: both spheres in every output
"$FICTIO" run "$scene" --set bed.particle_count=2000 --set "bed.pack_cache=$tmp/cache/bed.fbed" \
  --set phases.fluidize=0.02 --set phases.settle=0 --set output.interval=0.01 --set output.fields=false \
  --set output.particles=false --threads 2 --quiet --out "$tmp/run" 2>"$tmp/run.log" || bad "run: exit $?: $(tail -3 "$tmp/run.log")"
for f in trajectory_sphere0.csv trajectory_sphere1.csv trajectory_sphere0.vtp trajectory_sphere1.vtp spheres_final.vtp; do
  [ -s "$tmp/run/$f" ] || bad "$f missing"
done
grep -q 'Name="id"' "$tmp/run/spheres_final.vtp" || bad "spheres_final.vtp has no id array"
python3 - "$tmp/run" <<'EOF' || fail=1
import csv, json, os, sys
d = sys.argv[1]
s = json.load(open(os.path.join(d, "summary.json")))
sp = s.get("spheres", [])
ok = True
def check(c, what):
    global ok
    if not c: print("FAIL: " + what); ok = False
check(len(sp) == 2, "summary.json spheres[] has %d entries" % len(sp))
if len(sp) == 2:
    check([x["id"] for x in sp] == [0, 1], "ids %r" % [x.get("id") for x in sp])
    check([x["density_kg_m3"] for x in sp] == [1148.0, 2463.0] or
          all(abs(a - b) < 1e-9 * b for a, b in zip([x["density_kg_m3"] for x in sp], [1148.0, 2463.0])),
          "densities %r" % [x["density_kg_m3"] for x in sp])
    check([x["trajectory_file"] for x in sp] == ["trajectory_sphere0.csv", "trajectory_sphere1.csv"], "trajectory files")
    for x in sp:
        for k in ("fixed", "place", "start_position_m", "final_position_m", "min_height_over_Hi",
                  "max_height_over_Hi", "final_fluid_force_N", "final_contact_force_N", "settled_height_over_Hi"):
            check(k in x, "spheres[%d] lacks %s" % (x["id"], k))
    check(sp[0]["place"] == "bed-surface" and sp[1]["place"] == "bed-surface", "place")
    check(abs(sp[0]["start_position_m"][0] - 0.03892) < 1e-12 and abs(sp[1]["start_position_m"][0] - 0.11676) < 1e-12,
          "start x %r %r" % (sp[0]["start_position_m"], sp[1]["start_position_m"]))
    for j in (0, 1):
        rows = list(csv.DictReader(open(os.path.join(d, "trajectory_sphere%d.csv" % j))))
        check(len(rows) == s["gas_steps"], "trajectory %d: %d rows, %d gas steps" % (j, len(rows), s["gas_steps"]))
        check(abs(float(rows[-1]["x_m"]) - sp[j]["final_position_m"][0]) < 1e-6, "trajectory %d ends where summary says" % j)
sys.exit(0 if ok else 1)
EOF

# a sweep over one sphere's density: each member's scene.toml resolves to its value
"$FICTIO" sweep "$scene" --vary sphere.1.density=1989,2463 --emit slurm "$tmp/em" --quiet >/dev/null 2>"$tmp/em.err" \
  || bad "sweep --vary sphere.1.density: exit $?: $(head -3 "$tmp/em.err")"
# (the sweep reads each scene.toml back and refuses one that resolves otherwise)
m0="$tmp/em/member_000/scene.toml"
[ "$(awk '/^\[sphere\.1\]$/ { on = 1; next } /^\[/ { on = 0 } on && $1 == "density" { print $3 }' "$m0")" = 1989 ] \
  || bad "member_000: [sphere.1] density not 1989"
[ "$(awk '/^\[sphere\.0\]$/ { on = 1; next } /^\[/ { on = 0 } on && $1 == "density" { print $3 }' "$m0")" = 1148 ] \
  || bad "member_000: [sphere.0] density not 1148"

# bad input: exit 2, file:line (or the flag) and the key named, nothing written
expect_2() {  # description, the text the message must hold, then the arguments
  local what=$1 want=$2; shift 2
  local out="$tmp/out_$RANDOM"
  "$FICTIO" run "$@" --out "$out" >/dev/null 2>"$tmp/err"; local rc=$?
  [ $rc = 2 ] || bad "$what: exit $rc, expected 2"
  [ -e "$out" ] && bad "$what: $out was written"
  grep -qF -- "$want" "$tmp/err" || bad "$what: message lacks '$want': $(head -2 "$tmp/err")"
  echo "ok ($what): $(head -1 "$tmp/err")"
}
line=$(grep -n 'position = \[0.11676' "$scene" | cut -d: -f1)
sed 's/position = \[0.11676, 0.03892, 0.1\]/position = [0.06, 0.03892, 0.1]/' "$scene" >"$tmp/overlap.toml"
expect_2 "overlapping spheres" "overlap.toml:$line: key 'sphere.1.position': sphere 1 overlaps sphere 0 at the start" "$tmp/overlap.toml"
expect_2 "sphere outside the box" "--set sphere.0.position=[0.01, 0.03892, 0.1]: key 'sphere.0.position': sphere outside the box (sphere 0)" \
  "$scene" --set "sphere.0.position=[0.01, 0.03892, 0.1]"
dline=$(grep -n 'density = 2463' "$scene" | cut -d: -f1)
sed 's/density = 2463.0 /densty = 2463.0 /' "$scene" >"$tmp/typo.toml"
expect_2 "unknown per-sphere key" "typo.toml:$dline: key 'sphere.1.densty': unknown key (did you mean 'sphere.1.density'?)" "$tmp/typo.toml"
expect_2 "a sphere the scene lacks" "key 'sphere.2.density': unknown key: the scene has 2 spheres" "$scene" --set sphere.2.density=1000
[ $fail = 0 ] && echo "ok: two spheres checked, run, swept; bad input refused"
exit $fail
