#!/usr/bin/env bash
# fictio dense-bed DEM throughput (docs/model.md §8.3 bed), the counterpart of
# ../shared/bench/liggghts/run_bed.sh.
#
#   core/dem/bench/bench_dense_bed.sh N STEPS THREADS [THREADS...]
#
# Packs a bed of N particles once (cases/bench/dem_dense_bed.toml, kept under $WORKDIR),
# then runs STEPS timed dense-bed steps REPEATS times per thread count and prints one line
# per run and, per thread count, the median:
#   fictio N=.. threads=.. particle_steps_per_s=<median> (search/forces/integration s of that run)
# Environment: REPEATS=3, WORKDIR=/tmp/fictio_bench, FICTIO=build-dem/bin/fictio,
#   SET="key=value ..." extra --set options of the timed runs (e.g. grid.box=[0.45,0.15,0.6]
#   for a bed tiled by derive_bed.py --tile-x 3)
set -euo pipefail
if [ $# -lt 3 ]; then echo "usage: $0 N STEPS THREADS [THREADS...]" >&2; exit 2; fi
N=$1; STEPS=$2; shift 2
HERE=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
ROOT=$(cd "$HERE/../../.." && pwd)
SCENE="$ROOT/cases/bench/dem_dense_bed.toml"
FICTIO=${FICTIO:-$ROOT/build-dem/bin/fictio}
REPEATS=${REPEATS:-3}
WORKDIR=${WORKDIR:-/tmp/fictio_bench}
BED="$WORKDIR/bed_N$N/packed_bed.fbed"
mkdir -p "$WORKDIR"
if [ ! -s "$BED" ]; then
  echo "# packing N=$N -> $BED"
  "$FICTIO" pack "$SCENE" --set bed.particle_count="$N" --out "$WORKDIR/bed_N$N" --quiet
  python3 -c "import json,sys; s=json.load(open(sys.argv[1])); print('# packed: height %.4f m, packing %.3f, %s + %s steps, %.0f s' % (s['bed_height_m'], s['packing_fraction'], s['pack']['steps_stage_a'], s['pack']['steps_stage_b'], s['timings_s']['pack']))" "$WORKDIR/bed_N$N/summary.json"
fi
for T in "$@"; do
  vals=()
  for r in $(seq 1 "$REPEATS"); do
    out="$WORKDIR/run_N${N}_T${T}_r$r"
    load0=$(cut -d' ' -f1 /proc/loadavg)
    extra=()
    for kv in ${SET:-}; do extra+=(--set "$kv"); done
    "$FICTIO" run "$SCENE" --set bed.file="$BED" --set dem.steps="$STEPS" "${extra[@]}" --threads "$T" --out "$out" --quiet
    line=$(python3 -c "
import json,sys
s=json.load(open(sys.argv[1])); t=s['timings_s']
print('particle_steps_per_s=%.6g ms_per_step=%.4g search_s=%.3f forces_s=%.3f integration_s=%.3f rebuilds=%d contacts_per_particle=%.2f packing=%.3f solver_B_per_particle=%.0f peak_rss_B_per_particle=%.0f' % (
  s['particle_steps_per_s'], 1e3*s['wall_time_s']/s['steps'], t['contact_search'], t['contact_forces'], t['integration'],
  s['neighbour_rebuilds'], s['contacts_per_particle'], s['packing_fraction'], s['memory']['solver_bytes_per_particle'], s['memory']['peak_rss_bytes_per_particle']))" "$out/summary.json")
    echo "fictio run=$r N=$N threads=$T $line loadavg_before=$load0 loadavg_after=$(cut -d' ' -f1 /proc/loadavg)"
    vals+=("$(sed -E 's/^particle_steps_per_s=([^ ]+).*/\1/' <<<"$line")")
  done
  med=$(printf '%s\n' "${vals[@]}" | sort -g | awk '{a[NR]=$1} END {if (NR%2) print a[(NR+1)/2]; else printf "%.6g\n", (a[NR/2]+a[NR/2+1])/2}')
  echo "fictio N=$N threads=$T particle_steps_per_s=$med (median of $REPEATS)"
done
