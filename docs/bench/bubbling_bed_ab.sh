#!/usr/bin/env bash
# Benchmark (not a test): the full §8.3 case (cases/bubbling_bed_sphere.toml, 333,775 particles,
# 27 × 27 × 108 cells, 4 DEM sub-steps per gas step, sequential graph, 2 threads) fluidized from
# the packed bed for SIM seconds, two or more fictio binaries alternating per round (A B A B …),
# so that a drifting host hits them alike. One row per run: wall s per simulated s and the split.
#   docs/bench/bubbling_bed_ab.sh BED.fbed SIM ROUNDS label=BINARY [label=BINARY ...]
#   e.g. docs/bench/bubbling_bed_ab.sh runs/bed/packed_bed.fbed 0.042 3 old=/tmp/fictio_old new=build/bin/fictio
set -eu
BED=$1; SIM=$2; ROUNDS=$3; shift 3
WORK=${WORKDIR:-/tmp/fictio_ab_bench}
mkdir -p "$WORK"
for r in $(seq "$ROUNDS"); do
  for spec in "$@"; do
    label=${spec%%=*}; bin=${spec#*=}
    out="$WORK/$label"
    "$bin" run cases/bubbling_bed_sphere.toml --set "bed.file=$BED" --set phases.fluidize="$SIM" \
      --set phases.settle=0 --set output.interval=0 --set output.fields=false --set output.particles=false \
      --threads 2 --quiet --out "$out"
    /usr/bin/python3 - "$out/summary.json" "$label" "$r" <<'PY'
import json, sys
d = json.load(open(sys.argv[1])); t = d["timings_s"]
print(f'{sys.argv[2]} round={sys.argv[3]} wall_s_per_simulated_s={d["wall_s_per_simulated_s"]:.1f} '
      f'min_per_simulated_s={d["wall_s_per_simulated_s"] / 60:.2f} dem={t["dem"]:.2f} '
      f'(search {t["dem_contact_search"]:.2f} forces {t["dem_contact_forces"]:.2f} integration {t["dem_integration"]:.2f}) '
      f'gas={t["gas"]:.2f} coupling={t["coupling"]:.2f} peak_memory_MB={d["peak_memory_bytes"] / 1e6:.0f}')
PY
  done
done
