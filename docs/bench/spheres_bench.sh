#!/usr/bin/env bash
# What an extra sphere costs (issue 12): the quick bubbling bed (cases/bubbling_bed_sphere_quick.toml,
# 44,225 particles from its pack cache) with 1 and with 5 free 15 mm spheres, all starting in
# the freeboard (z = 0.15 m, above the bed surface at 0.078 m), so that no particle is carved
# and both runs hold the same particles; run.end_time = T (default 0.1 s), ROUNDS rounds
# alternating (default 3), THREADS threads (default 2). Prints each run's wall seconds per gas
# step of the step's stages and of subdivision + sphere forces, then the medians.
#   docs/bench/spheres_bench.sh [FICTIO] [T] [ROUNDS] [THREADS]     (from the repository root)
set -euo pipefail
FICTIO=$(realpath "${1:-build/bin/fictio}"); T=${2:-0.1}; ROUNDS=${3:-3}; THREADS=${4:-2}
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
base=cases/bubbling_bed_sphere_quick.toml
# the scene without its [sphere] table, then N [[sphere]] tables
strip() { awk '/^\[sphere\]/{skip=1; next} /^\[/{skip=0} !skip' "$base"; }
positions=("0.03892, 0.03892" "0.015, 0.015" "0.063, 0.015" "0.015, 0.063" "0.063, 0.063")
for n in 1 5; do
  { strip
    for ((j = 0; j < n; ++j)); do
      printf '\n[[sphere]]\ndiameter = 0.015\ndensity = 1530.0\nposition = [%s, 0.15]\nplace = "position"\nfixed = false\n' "${positions[$j]}"
    done; } > "$work/spheres_$n.toml"
done
echo "# $(lscpu | grep 'Model name' | sed 's/  */ /g'), $THREADS threads, run.end_time = $T s"
echo "spheres round gas_steps particles ms_per_step ms_subdivision_and_sphere_forces"
for ((r = 1; r <= ROUNDS; ++r)); do
  for n in 1 5; do
    # (time.overlap=false: the sequential coupling its recorded figures ran with)
    "$FICTIO" run "$work/spheres_$n.toml" --set run.end_time="$T" --set checkpoint.wall_minutes=0 \
      --set time.overlap=false \
      --set output.interval=0 --threads "$THREADS" --out "$work/run_$n" --overwrite --quiet 2>/dev/null
    /usr/bin/python3 - "$work/run_$n/summary.json" "$n" "$r" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
step = d["timings_s"]["step"]
s = step.get("subdivision", 0.0) + step.get("sphere_forces", 0.0)
n = d["gas_steps"]
print(sys.argv[2], sys.argv[3], n, d["particles"], round(1e3 * step["total"] / n, 3), round(1e3 * s / n, 4))
PY
  done
done | tee "$work/table.txt"
/usr/bin/python3 - "$work/table.txt" <<'PY'
import statistics, sys
rows = [l.split() for l in open(sys.argv[1])]
med = {}
for n in ("1", "5"):
    med[n] = [statistics.median(float(r[k]) for r in rows if r[0] == n) for k in (4, 5)]
    print(f"median, {n} sphere(s): {med[n][0]:.3f} ms per gas step, of which subdivision + sphere forces {med[n][1]:.4f} ms")
extra = (med["5"][0] - med["1"][0]) / 4 / med["1"][0]
print(f"each extra sphere: {100 * extra:+.2f} % of a step (whole step), "
      f"{100 * (med['5'][1] - med['1'][1]) / 4 / med['1'][0]:+.3f} % (its own stages)")
PY
