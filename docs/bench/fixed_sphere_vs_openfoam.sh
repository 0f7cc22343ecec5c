#!/usr/bin/env bash
# Side-by-side benchmark: fictio vs OpenFOAM 1912 porousSimpleFoam on the fixed sphere of
# docs/model.md §8.2 (same box, grid, Ergun bed, 2 cores). Runs alternate, REPEATS times each;
# prints every run and the medians.
#   docs/bench/fixed_sphere_vs_openfoam.sh [CELL_SIZE ...]     (default 0.005 0.0025)
# Needs: apt-get install -y --no-install-recommends openfoam ; a built build/bin/fictio.
# fictio's time is the whole `fictio run` process (parse, subdivision, solve, VTK fields,
# summary); porousSimpleFoam's is its solver command (its own script's wall_s).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/../.."
REPEATS=${REPEATS:-3}
THREADS=${THREADS:-2}
FOAM=${FOAM:-../shared/bench/openfoam/run_fixed_sphere.sh}
sizes=("$@"); [ ${#sizes[@]} -gt 0 ] || sizes=(0.005 0.0025)
out=$(mktemp -d)
median() { sort -g | awk '{a[NR]=$1} END {print (NR%2 ? a[(NR+1)/2] : (a[NR/2]+a[NR/2+1])/2)}'; }
for cs in "${sizes[@]}"; do
  : > "$out/foam_$cs"; : > "$out/fictio_$cs"
  for r in $(seq 1 "$REPEATS"); do
    line=$(MALLOC_TUNE=1 SKIP_WAIT=1 "$FOAM" "$cs" "$THREADS" 2>/dev/null | tail -1)
    echo "run $r  $line"
    echo "$line" | sed -E 's/.*wall_s=([0-9.e+-]+).*sphere_force_z_N=([0-9.e+-]+).*/\1 \2/' >> "$out/foam_$cs"
    start=$(date +%s.%N)
    /usr/bin/time -f "%M" -o "$out/rss" build/bin/fictio run cases/fixed_sphere_ideal.toml \
      --set grid.cell_size="$cs" --threads "$THREADS" --quiet --overwrite --out "$out/fictio_run_$cs"
    end=$(date +%s.%N)
    read -r steps force cells < <(/usr/bin/python3 - "$out/fictio_run_$cs/summary.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
print(d["steps"], d["spheres"][0]["fluid_force_N"][2], d["derived"]["cell_count"])
PY
)
    wall=$(echo "$end - $start" | bc -l)
    rss_kb=$(cat "$out/rss")
    echo "run $r  fictio cell_size=$cs cells=$cells iterations=$steps wall_s=$wall sphere_force_z_N=$force peak_rss_MB=$((rss_kb / 1024)) bytes_per_cell=$((rss_kb * 1024 / cells))"
    echo "$wall $force" >> "$out/fictio_$cs"
  done
  fw=$(cut -d' ' -f1 "$out/foam_$cs" | median); ff=$(cut -d' ' -f2 "$out/foam_$cs" | median)
  xw=$(cut -d' ' -f1 "$out/fictio_$cs" | median); xf=$(cut -d' ' -f2 "$out/fictio_$cs" | median)
  printf 'median cell_size=%s  porousSimpleFoam wall_s=%.3f F_z=%.4f N  |  fictio wall_s=%.3f F_z=%.4f N  |  ratio fictio/foam=%.3f\n' \
    "$cs" "$fw" "$ff" "$xw" "$xf" "$(echo "$xw / $fw" | bc -l)"
done
rm -rf "$out"
