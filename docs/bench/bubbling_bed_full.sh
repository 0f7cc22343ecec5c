#!/usr/bin/env bash
# Benchmark (not a test): the full §8.3 case (cases/bubbling_bed_sphere.toml: 333,775 particles,
# 27 × 27 × 108 cells, Δt 7e-5 s, 4 DEM sub-steps per gas step), fluidized from the packed bed
# for SIM seconds, sequential and overlapped graphs alternating (A B A B A B), 2 threads.
# Prints wall seconds per simulated second and the DEM / gas / coupling split per run; the
# medians are computed by the caller from the printed rows.
#   docs/bench/bubbling_bed_full.sh BED.fbed [SIM=0.042] [REPEATS=3]
set -eu
BED=$1; SIM=${2:-0.042}; REPEATS=${3:-3}
FICTIO=${FICTIO:-build/bin/fictio}; WORK=${WORKDIR:-/tmp/fictio_full_bench}
mkdir -p "$WORK"
echo "mode,run,wall_s,simulated_s,wall_s_per_simulated_s,dem_s,gas_s,coupling_s,output_s,peak_memory_bytes"
for r in $(seq 1 "$REPEATS"); do
  for mode in sequential overlap; do
    ov=false; [ "$mode" = overlap ] && ov=true
    out="$WORK/${mode}_$r"
    "$FICTIO" run cases/bubbling_bed_sphere.toml --set "bed.file=$BED" --set phases.fluidize="$SIM" \
      --set phases.settle=0 --set output.interval=0 --set output.fields=false --set output.particles=false \
      --set time.overlap=$ov --threads 2 --quiet --out "$out"
    /usr/bin/python3 - "$out/summary.json" "$mode" "$r" <<'PY'
import json, sys
d = json.load(open(sys.argv[1])); t = d["timings_s"]
print(f'{sys.argv[2]},{sys.argv[3]},{d["wall_time_s"]:.2f},{d["simulated_time_s"]:.4f},{d["wall_s_per_simulated_s"]:.1f},'
      f'{t["dem"]:.2f},{t["gas"]:.2f},{t["coupling"]:.2f},{t["output"]:.2f},{d["peak_memory_bytes"]}')
PY
  done
done
