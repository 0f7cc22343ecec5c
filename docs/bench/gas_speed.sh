#!/usr/bin/env bash
# Benchmark (not a test): the gas stage, two or more fictio binaries alternating per round
# (A B A B …) so that a drifting host hits them alike. Per run one row:
#   full   docs/bench/gas_full_grid.toml (the gas alone on the full §8.3 grid, 27 × 27 × 108
#          cells, Δt = 2.8e-4 s, 150 steps) with 5 outer iterations forced per step, as the
#          coupled full case takes: gas ms per gas step and per outer iteration;
#   quick  cases/bubbling_bed_sphere_quick.toml coupled for 0.1 s (its pack cached in
#          runs/cache/), output off: gas ms per gas step, outer iterations per step (history.csv).
#   docs/bench/gas_speed.sh ROUNDS label=BINARY [label=BINARY ...]
set -eu
ROUNDS=$1; shift
WORK=${WORKDIR:-/tmp/fictio_gas_bench}
mkdir -p "$WORK"
for r in $(seq "$ROUNDS"); do
  for spec in "$@"; do
    label=${spec%%=*}; bin=${spec#*=}
    nice "$bin" run docs/bench/gas_full_grid.toml --set run.outer_iterations=5 \
      --set run.tolerance=1e-30 --threads 2 --quiet --overwrite --out "$WORK/full_$label"
    # (time.overlap=false: the sequential coupling its recorded figures ran with)
    nice "$bin" run cases/bubbling_bed_sphere_quick.toml --set run.end_time=0.1 \
      --set time.overlap=false --set output.fields=false --set output.particles=false \
      --set output.interval=0 \
      --threads 2 --quiet --overwrite --out "$WORK/quick_$label"
    /usr/bin/python3 - "$WORK" "$label" "$r" <<'PY'
import csv, json, sys
work, label, rnd = sys.argv[1:]
f = json.load(open(f"{work}/full_{label}/summary.json"))
q = json.load(open(f"{work}/quick_{label}/summary.json"))
rows = list(csv.DictReader(open(f"{work}/quick_{label}/history.csv")))
outer = sum(int(x["outer_iterations"]) for x in rows) / len(rows)
fg = 1e3 * f["timings_s"]["step"]["gas"] / f["steps"]
qg = 1e3 * q["timings_s"]["step"]["gas"] / len(rows)
print(f"{label} round={rnd} full_gas_ms_per_step={fg:.2f} full_ms_per_outer={fg / 5:.2f} "
      f"quick_gas_ms_per_step={qg:.2f} quick_outer_per_step={outer:.3f} "
      f"quick_step_total_s={q['timings_s']['step']['total']:.2f}")
PY
  done
done
