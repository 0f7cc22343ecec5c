#!/usr/bin/env bash
# One hard case of cases/stability/ in its short form (docs/stability.md), checked by
# tests/stability_check.py from what the run wrote.
#   cli_stability.sh FICTIO SRC WORK pack        packs the shared bed into WORK/bed (fixture)
#   cli_stability.sh FICTIO SRC WORK CASE        runs cases/stability/CASE.toml with its "# ci:"
#                                                line's --set overrides on that bed, and checks it
# CASE high_inflow_open: high_inflow.toml with the top open (dem.walls without z1).
# The run's folder is kept in WORK/CASE (the ctest build folder), its check line in
# WORK/CASE/check.txt.
set -euo pipefail
FICTIO=$1; SRC=$2; WORK=$3; CASE=$4
mkdir -p "$WORK"
if [ "$CASE" = pack ]; then
  "$FICTIO" pack "$SRC/cases/stability/base.toml" --set bed.pack_cache= --set sphere.enabled=false --out "$WORK/bed" --overwrite \
    --threads 2 --quiet 2> "$WORK/pack.log" || { cat "$WORK/pack.log"; echo "FAIL: pack"; exit 1; }
  [ -s "$WORK/bed/packed_bed.fbed" ] || { echo "FAIL: no packed_bed.fbed"; exit 1; }
  echo "ok: the shared bed in $WORK/bed (packed without the sphere, as a coupled run packs its cache)"
  exit 0
fi
BED=$WORK/bed/packed_bed.fbed
[ -s "$BED" ] || { echo "FAIL: no bed $BED (the stability_pack test makes it)"; exit 1; }
scene=$CASE; extra=()
if [ "$CASE" = high_inflow_open ]; then  # longer: past the start, when the bed leaves the box
  scene=high_inflow; extra=(--set "dem.walls=x0 x1 y0 y1 z0" --set run.end_time=0.3)
fi
toml=$SRC/cases/stability/$scene.toml
[ -f "$toml" ] || { echo "FAIL: no scene $toml"; exit 1; }
read -r -a short <<< "$(sed -n 's/^# ci: //p' "$toml")"
[ "${#short[@]}" -gt 0 ] || { echo "FAIL: $toml has no '# ci:' line"; exit 1; }
box=$(sed -n 's/^box = \(\[[^]]*\]\).*/\1/p' "$toml")
bed_args=(--set "bed.file=$BED")
if [ "$box" != "[0.04448, 0.04448, 0.16680]" ]; then  # another box: its own bed (packed once)
  bed_args=(--set "bed.pack_cache=$WORK/cache/$scene.fbed")
fi
out=$WORK/$CASE
start=$(date +%s.%N)
rc=0
"$FICTIO" run "$toml" "${short[@]}" "${extra[@]}" "${bed_args[@]}" --out "$out" --overwrite --threads 2 \
  --quiet 2> "$WORK/$CASE.log" || rc=$?
wall=$(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN { printf "%.1f", b - a }')
if [ $rc -ne 0 ]; then tail -5 "$WORK/$CASE.log"; echo "FAIL: $CASE: exit $rc"; fi
/usr/bin/python3 "$SRC/tests/stability_check.py" "$out" "$CASE" | tee "$out/check.txt"
[ $rc -eq 0 ] || exit 1
echo "($CASE: $wall s wall with ${short[*]} ${extra[*]})"
