#!/usr/bin/env bash
# Benchmark (not a test): the full §8.3 case (cases/bubbling_bed_sphere.toml, 333,775 particles,
# 27 × 27 × 108 cells, 4 DEM sub-steps per gas step, sequential graph, 2 threads) fluidized from
# the packed bed for SIM seconds, two or more fictio binaries alternating per round (A B A B …),
# so that a drifting host hits them alike. One row per run: wall s per simulated s and the split.
#   docs/bench/bubbling_bed_ab.sh BED.fbed SIM ROUNDS label=BINARY [label=BINARY ...]
#   e.g. docs/bench/bubbling_bed_ab.sh runs/bed/packed_bed.fbed 0.042 3 old=/tmp/fictio_old \
#          new=build/bin/fictio
# Builds before the species (f795e73 and older) read bed files of version 1 only:
# docs/bench/bed_to_v1.py writes one (the same particles and springs). SCENE picks another scene
# (default cases/bubbling_bed_sphere.toml; the quick scene with its own bed).
# THREADS (default 2) sets the threads, SETS more scene keys for every run (e.g. SETS="--set
# output.interval=0.01 --set output.particles=true": output on). coupling = the step's stages
# but the DEM and the gas (deposit, subdivision, fractions, exchange, forces, monitor).
# ORDER=abba runs the even rounds in reverse order (A B, B A, A B, …), so that a host whose
# speed drifts within a round favours neither build. The last lines (docs/bench/ab_pool.py) sum
# up: each label's median and rounds, and against the first label the ratio of the medians and
# the rounds' own ratios with their geometric mean and its 95 % interval (each round's pair ran
# minutes apart at most: the steadier figure on a drifting host).
set -euo pipefail
BED=$1; SIM=$2; ROUNDS=$3; shift 3
[ $# -ge 1 ] ||
  { echo "usage: $0 BED.fbed SIM ROUNDS label=BINARY [label=BINARY ...]" >&2; exit 2; }
WORK=${WORKDIR:-/tmp/fictio_ab_bench}
mkdir -p "$WORK"
ROWS="$WORK/rows.txt"
for r in $(seq "$ROUNDS"); do
  specs=("$@")
  if [ "${ORDER:-}" = abba ] && [ $((r % 2)) -eq 0 ]; then
    specs=()
    for ((a = $#; a >= 1; a--)); do specs+=("${!a}"); done
  fi
  for spec in "${specs[@]}"; do
    label=${spec%%=*}; bin=${spec#*=}
    out="$WORK/$label"
    rm -rf "$out"  # (builds before the runner have no --overwrite)
    "$bin" run "${SCENE:-cases/bubbling_bed_sphere.toml}" --set "bed.file=$BED" \
      --set phases.fluidize="$SIM" --set phases.settle=0 --set output.interval=0 \
      --set output.fields=false --set output.particles=false \
      --threads "${THREADS:-2}" ${SETS:-} --quiet --out "$out"
    /usr/bin/python3 - "$out/summary.json" "$label" "$r" <<'PY'
import json, sys
d = json.load(open(sys.argv[1])); t = d["timings_s"]
if "step" in t:  # the summary schema since the runner (2026-12-20)
    step = t["step"]; dem = step["dem"]; gas = step["gas"]
    coupling = step["total"] - dem["total"] - gas  # deposit, subdivision, fractions, forces, …
else:  # the flat keys of builds before it (e.g. f795e73)
    dem = {"total": t["dem"], "contact_search": t["dem_contact_search"],
           "contact_forces": t["dem_contact_forces"], "integration": t["dem_integration"]}
    gas, coupling = t["gas"], t["coupling"]
print(f'{sys.argv[2]} round={sys.argv[3]} wall_s_per_simulated_s={d["wall_s_per_simulated_s"]:.1f} '
      f'min_per_simulated_s={d["wall_s_per_simulated_s"] / 60:.2f} dem={dem["total"]:.2f} '
      f'(search {dem["contact_search"]:.2f} forces {dem["contact_forces"]:.2f} '
      f'integration {dem["integration"]:.2f}) '
      f'gas={gas:.2f} coupling={coupling:.2f} output={t["output"]:.2f} '
      f'peak_memory_MB={d["peak_memory_bytes"] / 1e6:.0f}')
PY
  done
done | tee "$ROWS" || status=$?  # (a run that failed: the summary of the rounds before it)
# each label's median and rounds, and every other label against the first (ab_pool.py)
/usr/bin/python3 "$(dirname "${BASH_SOURCE[0]}")/ab_pool.py" --base "${1%%=*}" "$ROWS" ||
  status=${status:-$?}
exit "${status:-0}"
