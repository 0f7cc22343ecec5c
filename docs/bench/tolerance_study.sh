#!/bin/bash
# What run.tolerance costs and gives: the quick case at 1e-4, 3e-4, 1e-3 (0.4 s fluidized), then the
# full §8.3 case alternating 3e-4 and 1e-4 (0.042 s from a packed 333,775-particle bed), 2 threads.
#   BED=runs/bed/packed_bed.fbed docs/bench/tolerance_study.sh      (from the repository root)
set -eu
BED=${BED:-/tmp/bed334k/packed_bed.fbed}
echo "tol,wall_s,wall_s_per_sim_s,gas_s,mean_outer,max_continuity,z_over_Hi_end,mean_dp_Pa"
for tol in 1e-4 3e-4 1e-3; do
  # (time.overlap=false: the sequential coupling its recorded figures ran with)
  out=/tmp/tol_quick_$tol
  build/bin/fictio run cases/bubbling_bed_sphere_quick.toml --set run.tolerance=$tol --set time.overlap=false \
     --set phases.fluidize=0.4 --set phases.settle=0 \
     --set output.interval=0 --set output.fields=false --set output.particles=false --threads 2 --quiet --overwrite --out $out
  python3 - $out $tol <<'PY'
import json, csv, sys
d = json.load(open(sys.argv[1] + "/summary.json")); rows = list(csv.DictReader(open(sys.argv[1] + "/history.csv")))
tr = list(csv.DictReader(open(sys.argv[1] + "/trajectory_sphere0.csv")))
n = len(rows)
print(f'{sys.argv[2]},{d["wall_time_s"]:.1f},{d["wall_s_per_simulated_s"]:.1f},{d["timings_s"]["gas"]:.1f},'
      f'{sum(int(r["outer_iterations"]) for r in rows)/n:.2f},{max(float(r["continuity_residual"]) for r in rows):.2e},'
      f'{float(tr[-1]["z_m"])/d["initial_bed_height_m"]:.4f},{sum(float(r["inlet_pressure_Pa"]) for r in rows[n//4:])/(n-n//4):.1f}')
PY
done
echo "full case, tolerance 3e-4 (A) vs 1e-4 (B), alternating"
for r in 1 2 3; do
  for tol in 3e-4 1e-4; do
    out=/tmp/tol_full_${tol}_$r
    build/bin/fictio run cases/bubbling_bed_sphere.toml --set bed.file=$BED --set phases.fluidize=0.042 \
      --set phases.settle=0 --set output.interval=0 --set output.fields=false --set output.particles=false --set run.tolerance=$tol \
      --threads 2 --quiet --overwrite --out $out
    python3 -c "import json; d=json.load(open('$out/summary.json')); t=d['timings_s']; print('$tol', $r, round(d['wall_s_per_simulated_s'],1), 'dem', round(t['dem'],2), 'gas', round(t['gas'],2), 'coupling', round(t['coupling'],2))"
  done
done
echo done $(date -u +%T)
