#!/usr/bin/env bash
# Study (not a test): what accuracy costs in the coupled run (issue 13; docs/accuracy-vs-time.md,
# "The coupled bed"). The quick scene (ρ_s/ρ_b = 1) at its defaults and with one setting
# changed at a time, each on the same beds, so that a change is read against the bed-to-bed
# spread; each run's wall time beside its results. Re-running skips the runs already done
# (a summary.json with status "done"), so the study can be stopped and continued.
#   docs/bench/coupled_accuracy.sh OUTDIR BEDS [JOBS]
#     OUTDIR  the study's folder: one run folder per setting and bed, study.csv, the plots
#     BEDS    bed seeds, comma-separated (bed.seed: each packs its own bed once, ~1 min)
#     JOBS    runs at a time (default 1), each with THREADS/JOBS threads (THREADS default 2)
#   ONLY="default|tolerance" (an extended regex) runs only the settings whose names match
# then:  /usr/bin/python3 tools/plot_coupled_accuracy.py OUTDIR
# Settings (the Courant check, gas Δt ≤ cell / 10 m/s, refuses 8 sub-steps at 5.56 mm cells and
# 4 at 2.78 mm, so the half cell runs with 2). Every run starts from the study's baseline, the
# scene with run.tolerance 1e-4 and the sequential coupling (its defaults until the study chose
# 1e-3 and the corrected explicit coupling), so that "default" stays the setting the study
# compares against:
set -eu
OUT=$1; IFS=, read -r -a BEDS <<< "$2"; JOBS=${3:-1}
THREADS=${THREADS:-2}; FICTIO=${FICTIO:-build/bin/fictio}
SCENE=cases/bubbling_bed_sphere_quick.toml
PLAIN_LAG="--set time.overlap_correction=false"
settings=(
  "default|"
  "tolerance 1e-3|--set run.tolerance=1e-3"
  "tolerance 3e-3|--set run.tolerance=3e-3"
  "tolerance 1e-2|--set run.tolerance=1e-2"
  "tolerance 1e-5|--set run.tolerance=1e-5"
  "explicit coupling|--set run.tolerance=1e-3 --set time.overlap=true $PLAIN_LAG"
  "corrected explicit coupling|--set run.tolerance=1e-3 --set time.overlap=true"
  "substeps 1|--set time.dem_substeps=1"
  "substeps 2|--set time.dem_substeps=2"
  "substeps 7|--set time.dem_substeps=7"
  "subdivisions 4|--set fpm.subdivisions=4"
  "subdivisions 16|--set fpm.subdivisions=16"
  "cell 2.78 mm|--set grid.cell_size=0.00278 --set time.dem_substeps=2"
)
mkdir -p "$OUT"
per=$(( THREADS / JOBS )); [ "$per" -ge 1 ] || per=1
# the beds first, one at a time (a bed packed twice at once would be packed twice)
for b in "${BEDS[@]}"; do
  "$FICTIO" run "$SCENE" --set bed.seed="$b" --set run.end_time=0.0003 --quiet \
    --threads "$THREADS" --overwrite --out "$OUT/bed$b" > "$OUT/bed$b.log" 2>&1 \
    || { cat "$OUT/bed$b.log"; exit 1; }
done
run_one() {  # NAME SETS SEED
  local dir="$OUT/$(echo "$1" | tr ' .' '__')_bed$3"
  if [ -f "$dir/summary.json" ] && grep -q '"status": "done"' "$dir/summary.json"; then return; fi
  # shellcheck disable=SC2086
  "$FICTIO" run "$SCENE" --set run.tolerance=1e-4 --set time.overlap=false $2 --set bed.seed="$3" \
    --set output.interval=0 --set output.particles=false --quiet --threads "$per" --overwrite \
    --out "$dir" >"$dir.log" 2>&1 \
    || echo "failed: $dir (see $dir.log)"
  echo "$(date -u +%H:%M:%S) done: $1, bed $3"
}
n=0
for b in "${BEDS[@]}"; do
  for s in "${settings[@]}"; do
    [ -z "${ONLY:-}" ] || echo "${s%%|*}" | grep -Eq "$ONLY" || continue
    run_one "${s%%|*}" "${s#*|}" "$b" &
    n=$((n + 1)); [ $((n % JOBS)) -ne 0 ] || wait
  done
done
wait
/usr/bin/python3 "$(dirname "$0")/../../tools/plot_coupled_accuracy.py" "$OUT"
