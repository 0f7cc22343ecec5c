#!/usr/bin/env bash
# Smoke run of the quick bubbling-bed scene (cases/bubbling_bed_sphere_quick.toml): a thin bed of
# 3000 particles packed on the fly, a few hundred DEM steps of fluidization and settling; every
# output the scene promises exists, summary.json has its keys, the exchange is conservative,
# and a coupled sweep writes series.csv (ρ_s/ρ_b nominal and measured).
set -eu
FICTIO=$1; SRC=$2
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
scene="$SRC/cases/bubbling_bed_sphere_quick.toml"
common=(--set bed.particle_count=3000 --set "bed.pack_cache=$tmp/cache/bed.fbed" --set phases.fluidize=0.03
        --set phases.settle=0.02 --set output.interval=0.015 --threads 2)
"$FICTIO" run "$scene" "${common[@]}" --out "$tmp/run" 2> "$tmp/log" || { cat "$tmp/log"; echo "FAIL: run"; exit 1; }
r="$tmp/run"
for f in summary.json history.csv fields.pvd void_iso.pvd particles.pvd spheres.pvd trajectory_sphere0.csv \
         trajectory_sphere0.vtp fields_final.vti void_iso_final.vtp particles_final.vtp spheres_final.vtp; do
  [ -s "$r/$f" ] || { echo "FAIL: $f missing"; ls "$r"; exit 1; }
done
for k in settled_height_over_Hi final_position_m final_velocity_m_per_s trajectory_file kinetic_energy_J \
         wall_s_per_simulated_s '"dem"' '"gas"' '"deposit"' '"fractions"'; do
  grep -q "$k" "$r/summary.json" || { echo "FAIL: summary.json lacks $k"; exit 1; }
done
grep -q '"trouble": null' "$r/summary.json" || { echo "FAIL: trouble"; grep trouble "$r/summary.json"; exit 1; }
# DEM steps = 4 × gas steps (time.dem_substeps = 4): 0.05 s / 7e-5 s ≈ 714 DEM steps at most
steps=$(grep -o '"dem_steps": [0-9]*' "$r/summary.json" | grep -o '[0-9]*$')
[ "$steps" -ge 200 ] || { echo "FAIL: only $steps DEM steps"; exit 1; }
# momentum exchange: the imbalance is round-off (≤ 1e-9 of the exchange)
imb=$(grep -o '"max_imbalance_N": [^}]*' "$r/summary.json" | grep -o '[-0-9.e+]*$')
mx=$(grep -o '"max_abs_N": [^,]*' "$r/summary.json" | grep -o '[-0-9.e+]*$')
awk -v i="$imb" -v m="$mx" 'BEGIN { exit !(m > 0 && i <= 1e-9 * m) }' || { echo "FAIL: exchange $imb of $mx N"; exit 1; }
# the trajectory has one row per gas step
rows=$(($(wc -l < "$r/trajectory_sphere0.csv") - 1))
[ "$rows" -ge 50 ] || { echo "FAIL: trajectory rows $rows"; exit 1; }
# a coupled sweep with repeats: series.csv with mean and standard deviation per density
"$FICTIO" sweep "$scene" "${common[@]}" --set phases.fluidize=0.01 --set phases.settle=0 --set output.fields=false \
  --set output.particles=false --vary sphere.density=1148,2463 --repeats 2 --quiet --out "$tmp/sw"
[ "$(wc -l < "$tmp/sw/series.csv")" -eq 3 ] || { echo "FAIL: series.csv"; cat "$tmp/sw/series.csv"; exit 1; }
head -1 "$tmp/sw/series.csv" | grep -qx "sphere.density,rho_s_over_rho_b,runs,settled_height_over_Hi_mean,settled_height_over_Hi_std,settled_height_over_Hi_min,settled_height_over_Hi_max,rho_s_over_rho_b_measured_mean,rho_s_over_rho_b_measured_std,bulk_density_kg_m3_mean,nominal_bulk_density_kg_m3" \
  || { echo "FAIL: series.csv header"; head -1 "$tmp/sw/series.csv"; exit 1; }
# ρ_s/ρ_b: nominal with bed.nominal_bulk_density (1530), measured with each member's ρ_b (summary.json)
/usr/bin/python3 - "$tmp/sw" <<'EOF'
import csv, json, os, sys
sw = sys.argv[1]
rows = list(csv.DictReader(open(os.path.join(sw, "sweep.csv"))))
fails = []
for s in csv.DictReader(open(os.path.join(sw, "series.csv"))):
    d = float(s["sphere.density"])
    group = [m for m in rows if float(m["sphere.density"]) == d]
    rho_b = [json.load(open(os.path.join(sw, m["member"], "summary.json")))["bulk_density_kg_m3"] for m in group]
    for m, r in zip(group, rho_b):
        if abs(float(m["bulk_density_kg_m3"]) - r) > 1e-8 * r or abs(float(m["rho_s_over_rho_b_measured"]) - d / r) > 1e-8:
            fails.append("sweep.csv %s: rho_b %s, ratio %s" % (m["member"], m["bulk_density_kg_m3"], m["rho_s_over_rho_b_measured"]))
    want = sum(d / r for r in rho_b) / len(rho_b)
    if abs(float(s["rho_s_over_rho_b_measured_mean"]) - want) > 1e-5 * want:
        fails.append("measured mean %s, want %s" % (s["rho_s_over_rho_b_measured_mean"], want))
    if abs(float(s["rho_s_over_rho_b"]) - d / 1530) > 1e-5 or float(s["nominal_bulk_density_kg_m3"]) != 1530:
        fails.append("nominal %s, rho_b %s" % (s["rho_s_over_rho_b"], s["nominal_bulk_density_kg_m3"]))
if fails: sys.exit("FAIL: " + "; ".join(fails))
EOF
# repeats differ by seed: run.seed 1 and 2
grep -q "member_001,1,2," "$tmp/sw/sweep.csv" || { echo "FAIL: seeds"; cat "$tmp/sw/sweep.csv"; exit 1; }
# the pack cache's beds are packed at dem.skin's default whatever the scene's (its name holds
# the default): a scene at another skin fills a cache of the same name with the same particles
"$FICTIO" run "$scene" --set bed.particle_count=3000 --set "bed.pack_cache=$tmp/cache2/bed.fbed" \
  --set dem.skin=0.35 --set phases.fluidize=0.0006 --set phases.settle=0 --set output.interval=0 \
  --threads 2 --quiet --out "$tmp/run2" 2> "$tmp/log2" || { cat "$tmp/log2"; echo "FAIL: run at skin 0.35"; exit 1; }
a=$(ls "$tmp/cache"); b=$(ls "$tmp/cache2")
[ "$a" = "$b" ] || { echo "FAIL: cache names differ with the skin: $a, $b"; exit 1; }
/usr/bin/python3 - "$tmp/cache/$a" "$tmp/cache2/$b" <<'EOF'
import sys
d = [open(p, "rb").read() for p in sys.argv[1:3]]
body = [x[x.index(b"\ndata\n"):] for x in d]
if body[0] != body[1]: sys.exit("FAIL: the caches packed at skins 0.5 and 0.35 hold different beds")
EOF
echo "ok: coupled smoke run and sweep"
