#!/usr/bin/env bash
# fictio, LIGGGHTS 3.8 and LAMMPS (Debian 20220106, GRANULAR) on the same dense bed, in one run:
# the bed LIGGGHTS settles (../shared/bench/liggghts/bed.in), exported once and imported by
# fictio and LAMMPS, so that all three time the same particles (fictio's own packing is looser).
# Same law on all three: 2.3 mm glass, k_n 800 / k_t 200 N/m, e 0.9, μ 0.5, Δt 7e-5 s, skin
# 0.5 d, walls x0 x1 y0 y1 z0; tangential springs start empty in fictio and LAMMPS.
#
#   core/dem/bench/peers.sh [ROUNDS]       (default 3; the three codes alternate in each round)
#
# Environment: SIZES="50000:1000 333775:300" (N:steps), THREADS="1 2", FICTIO=build/bin/fictio,
#   WORKDIR=/tmp/dem_peers (beds and logs; LIGGGHTS's restarts under $WORKDIR/liggghts).
# Prints one line per run and per (N, threads): the medians, fictio/LIGGGHTS and fictio/LAMMPS.
# Requires: apt-get install --no-install-recommends liggghts lammps openmpi-bin
set -euo pipefail
HERE=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
ROOT=$(cd "$HERE/../../.." && pwd)
SHARED=${SHARED:-$ROOT/../shared/bench}
ROUNDS=${1:-3}
SIZES=${SIZES:-"50000:1000 333775:300"}
THREADS=${THREADS:-"1 2"}
FICTIO=${FICTIO:-$ROOT/build/bin/fictio}
WORKDIR=${WORKDIR:-/tmp/dem_peers}
LIGDIR=$WORKDIR/liggghts
mkdir -p "$WORKDIR" "$LIGDIR"
med() {
  sort -g | awk '{a[NR]=$1} END {if (NR%2) print a[(NR+1)/2];
                               else printf "%.6g\n", (a[NR/2]+a[NR/2+1])/2}'
}
pss() { sed -nE 's/.*particle_steps_per_s=([0-9.e+]+).*/\1/p' | tail -n 1; }
echo "# $(date -u +%FT%TZ) $(lscpu | sed -nE 's/^Model name: +//p'), $(nproc) CPUs; $(uptime)"

# the beds: settled by LIGGGHTS (cached), exported, imported into a fictio bed file
for item in $SIZES; do
  n=${item%%:*}
  if [ ! -s "$WORKDIR/bed_N$n.fbed" ]; then
    WORKDIR=$LIGDIR "$SHARED/liggghts/export_bed.sh" "$n" "$WORKDIR/lig_N$n" >&2
    "$FICTIO" import "$WORKDIR/lig_N$n.data" --out "$WORKDIR/bed_N$n.fbed" --box 0.15,0.15,0.6 \
      --overwrite
  fi
  mkdir -p "$WORKDIR/lammps"
  [ -s "$WORKDIR/lammps/bed_N$n.data" ] || cp "$WORKDIR/lig_N$n.data" "$WORKDIR/lammps/bed_N$n.data"
done

fictio_run() {  # N STEPS THREADS
  local out="$WORKDIR/fictio_N$1_T$3"
  "$FICTIO" run "$ROOT/cases/bench/dem_dense_bed.toml" --set bed.file="$WORKDIR/bed_N$1.fbed" \
    --set dem.steps="$2" --threads "$3" --out "$out" --overwrite --quiet
  /usr/bin/python3 -c "
import json, sys
s = json.load(open(sys.argv[1])); t = s['timings_s']['step']
print('fictio N=%s threads=%s particle_steps_per_s=%.6g forces_s=%.3f search_s=%.3f '
      'integration_s=%.3f rebuilds=%d contacts_per_particle=%.2f' % (
  sys.argv[2], sys.argv[3], s['particle_steps_per_s'], t['contact_forces'], t['contact_search'],
  t['integration'], s['neighbour_rebuilds'], s['contacts_per_particle']))" \
    "$out/summary.json" "$1" "$3"
}

declare -A V
for r in $(seq "$ROUNDS"); do
  for item in $SIZES; do
    n=${item%%:*}; steps=${item##*:}
    for P in $THREADS; do
      f=$(fictio_run "$n" "$steps" "$P"); echo "round $r $f"; V[f$n.$P]+="$(pss <<<"$f") "
      l=$(REPEATS=1 WORKDIR=$LIGDIR "$SHARED/liggghts/run_bed.sh" "$n" "$steps" "$P" | grep 'run=1')
      echo "round $r $l"; V[l$n.$P]+="$(pss <<<"$l") "
      m=$(REPEATS=1 WORKDIR=$WORKDIR/lammps LIGGGHTS_WORKDIR=$LIGDIR "$SHARED/lammps/run_bed.sh" \
        "$n" "$steps" "$P" | grep 'run=1')
      echo "round $r $m"; V[m$n.$P]+="$(pss <<<"$m") "
    done
  done
done
for item in $SIZES; do
  n=${item%%:*}
  for P in $THREADS; do
    fm=$(tr ' ' '\n' <<<"${V[f$n.$P]}" | grep . | med)
    lm=$(tr ' ' '\n' <<<"${V[l$n.$P]}" | grep . | med)
    mm=$(tr ' ' '\n' <<<"${V[m$n.$P]}" | grep . | med)
    echo "SUMMARY N=$n threads=$P fictio=$fm liggghts=$lm lammps=$mm" \
      "fictio/liggghts=$(awk -v a="$fm" -v b="$lm" 'BEGIN{printf "%.2f", a/b}')" \
      "fictio/lammps=$(awk -v a="$fm" -v b="$mm" 'BEGIN{printf "%.2f", a/b}')" \
      "runs: fictio [${V[f$n.$P]}] liggghts [${V[l$n.$P]}] lammps [${V[m$n.$P]}]"
  done
done
echo "# $(date -u +%FT%TZ) $(uptime)"
