#!/usr/bin/env bash
# fictio and LIGGGHTS on the same machine in one run, alternating (A B A B A B) so that other
# load on a shared machine hits both alike, then fictio's N-scaling series at THREADS threads.
#
#   core/dem/bench/side_by_side.sh [ROUNDS]        (default 3; medians are over the rounds)
#
# Environment: N=50000 STEPS=1000 (the side-by-side bed), SCALING="50000:1000 150000:500
# 333775:500 1000000:200" (N:steps, fictio only, beds under $WORKDIR/bed_N<N>/packed_bed.fbed,
# see derive_bed.py), THREADS=2, WORKDIR=/tmp/dem_wd_bench, FICTIO=build-dem/bin/fictio,
# BASE_FICTIO=<an older fictio> (optional: run in the same alternation, for a before/after).
set -uo pipefail
HERE=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
ROOT=$(cd "$HERE/../../.." && pwd)
ROUNDS=${1:-3}
N=${N:-50000}; STEPS=${STEPS:-1000}; THREADS=${THREADS:-2}
SCALING=${SCALING:-"50000:1000 150000:500 333775:500 1000000:200"}
export WORKDIR=${WORKDIR:-/tmp/dem_wd_bench} FICTIO=${FICTIO:-$ROOT/build-dem/bin/fictio}
LIG="$ROOT/../shared/bench/liggghts/run_bed.sh"
med() { sort -g | awk '{a[NR]=$1} END {if (NR%2) print a[(NR+1)/2]; else printf "%.6g\n", (a[NR/2]+a[NR/2+1])/2}'; }
pss() { sed -nE 's/.*particle_steps_per_s=([0-9.e+]+).*/\1/p' | head -1; }
echo "# $(date -u +%FT%TZ) $(uptime)"
declare -A V
for r in $(seq "$ROUNDS"); do
  for P in 1 "$THREADS"; do
    f=$(REPEATS=1 "$HERE/bench_dense_bed.sh" "$N" "$STEPS" "$P" | grep 'run=1'); echo "$f"
    V[f$P]+="$(pss <<<"$f") "
    l=$(REPEATS=1 WORKDIR=/tmp/liggghts_bench "$LIG" "$N" "$STEPS" "$P" | grep 'run=1'); echo "$l"
    V[l$P]+="$(pss <<<"$l") "
    if [ -n "${BASE_FICTIO:-}" ]; then
      b=$(FICTIO=$BASE_FICTIO REPEATS=1 "$HERE/bench_dense_bed.sh" "$N" "$STEPS" "$P" | grep 'run=1'); echo "base $b"
      V[b$P]+="$(pss <<<"$b") "
    fi
  done
done
for P in 1 "$THREADS"; do
  fm=$(tr ' ' '\n' <<<"${V[f$P]}" | grep . | med); lm=$(tr ' ' '\n' <<<"${V[l$P]}" | grep . | med)
  echo "SUMMARY N=$N P=$P fictio_median=$fm liggghts_median=$lm ratio=$(python3 -c "print('%.2f' % ($fm/$lm))") fictio=[${V[f$P]}] liggghts=[${V[l$P]}]"
  if [ -n "${BASE_FICTIO:-}" ]; then
    bm=$(tr ' ' '\n' <<<"${V[b$P]}" | grep . | med)
    echo "SUMMARY N=$N P=$P base_median=$bm new/base=$(python3 -c "print('%.2f' % ($fm/$bm))") base_ratio_to_liggghts=$(python3 -c "print('%.2f' % ($bm/$lm))") base=[${V[b$P]}]"
  fi
done
echo "# scaling, fictio, $THREADS threads, $(uptime)"
for item in $SCALING; do
  n=${item%%:*}; s=${item##*:}
  REPEATS=$ROUNDS "$HERE/bench_dense_bed.sh" "$n" "$s" "$THREADS"
done
echo "# $(date -u +%FT%TZ) $(uptime)"
