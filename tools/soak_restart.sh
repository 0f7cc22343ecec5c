#!/usr/bin/env bash
# Soak of checkpoints and restart (issue 11): a coupled scene run once uninterrupted, and once
# stopped by SIGTERM N times at random moments and continued with --restart each time; the two
# folders must end equal byte for byte (every file but run.log, summary.json and the
# checkpoints) and summary.json's results equal. Not part of ctest (minutes).
#   tools/soak_restart.sh [FICTIO] [N] [SCENE] [--set key=value ...]
# Defaults: build/bin/fictio, 20, cases/bubbling_bed_sphere_quick.toml (run from the folder
# whose runs/cache holds its packed bed, or it packs one first). WORK=DIR keeps the folders.
set -u
FICTIO=$(realpath "${1:-build/bin/fictio}"); N=${2:-20}
SCENE=${3:-cases/bubbling_bed_sphere_quick.toml}
shift $(($# < 3 ? $# : 3))
extra=("$@")
work=${WORK:-$(mktemp -d)}
mkdir -p "$work"
echo "soak: $N interrupts of $SCENE ${extra[*]}; folders in $work"

t0=$(date +%s.%N)
"$FICTIO" run "$SCENE" "${extra[@]}" --out "$work/ref" --overwrite --quiet 2> "$work/ref.err" ||
  { cat "$work/ref.err"; echo "FAIL: the uninterrupted run failed"; exit 1; }
t_ref=$(echo "$(date +%s.%N) - $t0" | bc)
echo "uninterrupted: $t_ref s"

# each part runs a random 0.1 … 1.1 × (T_ref / (N + 1)) s of wall time before its signal (a
# restart costs its start-up too, so that N signals fall before the end)
rm -rf "$work/soak"
stops=0 rc=0 k=0
while :; do
  if [ $k = 0 ]; then
    "$FICTIO" run "$SCENE" "${extra[@]}" --out "$work/soak" 2> "$work/part_$k.err" &
  else
    "$FICTIO" run "$SCENE" "${extra[@]}" --restart "$work/soak" 2> "$work/part_$k.err" &
  fi
  pid=$!
  if [ $stops -lt "$N" ]; then
    sleep "$(echo "scale=3; $t_ref / ($N + 1) * (0.1 + 1.0 * $RANDOM / 32767)" | bc)"
    kill -s TERM $pid 2> /dev/null
  fi
  rc=0; wait $pid || rc=$?
  step=$(grep -o "gas step [0-9]*" "$work/part_$k.err" | tail -1)
  if [ "$rc" = 143 ]; then
    stops=$((stops + 1)); echo "part $k: stopped at $step"
  elif [ "$rc" = 0 ]; then
    echo "part $k: finished (${step:-no step line})"; break
  else
    cat "$work/part_$k.err"; echo "FAIL: part $k exited $rc"; exit 1
  fi
  k=$((k + 1))
done

fail=0
for f in $(cd "$work/ref" && ls | grep -v -e '^checkpoints$' -e '^run.log$' -e '^summary.json$'); do
  cmp -s "$work/ref/$f" "$work/soak/$f" || { echo "FAIL: $f differs"; fail=1; }
done
/usr/bin/python3 - "$work/ref/summary.json" "$work/soak/summary.json" <<'PY' || fail=1
import json, sys
skip = {"timings_s", "command", "date", "peak_memory_MiB", "peak_memory_bytes", "restarts",
        "wall_time_s", "wall_s_per_simulated_s",
        "dem_contact_kernel_prefetch",  # chosen by timing in each process, not a result
        "dem_contact_kernel_stream_prefetch"}
def strip(x):
    if isinstance(x, dict):
        return {k: strip(v) for k, v in x.items() if k not in skip}
    return [strip(v) for v in x] if isinstance(x, list) else x
a, b = (json.load(open(p)) for p in sys.argv[1:])
bad = [k for k in strip(a) if strip(a).get(k) != strip(b).get(k)]
print(f"summary.json: {len(b['restarts'])} restarts listed" + (f"; FAIL: differs in {bad}" if bad else ""))
sys.exit(1 if bad else 0)
PY
[ $fail = 0 ] && echo "ok: $stops interrupts and restarts end equal to the uninterrupted run, byte for byte"
exit $fail
