#!/usr/bin/env bash
# Checkpoints and restart (issue 11; io/checkpoint.hpp, app/restart.hpp), on the bed of cli_pack
# (argument 3, ctest fixture dem_bed) with the quick scene's physics in the pack's box:
#  - a run to t = 0.2 s with checkpoint.interval = 0.05 s and checkpoint.keep = 2 keeps two
#    checkpoints; it is the reference;
#  - a run stopped by run.end_time = 0.1 s and restarted to 0.2 s, and a run stopped by SIGTERM
#    at whatever step the signal finds it (exit 143, the message says how to continue) and
#    restarted: every file of their folders (history.csv, trajectories, snapshots, .pvd) equal
#    to the reference's byte for byte, and summary.json's results equal (all but timings,
#    command, date, memory and the restarts list);
#  - the newest checkpoint damaged: the restart passes over it to the one before, says so, and
#    still ends equal to the reference; every checkpoint damaged: exit 2, the checksum named;
#  - a changed key that shapes the run: exit 2 naming the key; no checkpoint: exit 2;
#    --restart with --overwrite, with another --out, or for a gas scene: exit 2.
set -u
KEEP=${KEEP:-}
FICTIO=$1; SRC=$2; BED=$3/packed_bed.fbed
tmp=$(mktemp -d); [ -n "$KEEP" ] || trap 'rm -rf "$tmp"' EXIT; echo "folder: $tmp"
fail=0
bad() { echo "FAIL: $*"; fail=1; }
[ -s "$BED" ] || { echo "FAIL: no bed $BED (the cli_pack test makes it)"; exit 1; }
quick="$SRC/cases/bubbling_bed_sphere_quick.toml"
scene=(--set "bed.file=$BED" --set "grid.box=[0.035, 0.035, 0.12]" --set grid.cell_size=0.005
       --set sphere.diameter=0.02 --set "sphere.position=[0.0175, 0.0175, 0.06]"
       --set output.interval=0.02 --set run.end_time=0.2)
run() { "$FICTIO" run "$quick" "${scene[@]}" --threads 2 "$@"; }

# the folder's files equal to the reference's (all but run.log, summary.json), and the results
same_as_reference() {
  local dir=$1 what=$2 f
  for f in $(cd "$tmp/ref" && ls | grep -v -e '^checkpoints$' -e '^run.log$' -e '^summary.json$'); do
    cmp -s "$tmp/ref/$f" "$dir/$f" || bad "$what: $f differs from the uninterrupted run's"
  done
  /usr/bin/python3 - "$tmp/ref/summary.json" "$dir/summary.json" "$what" <<'PY' || fail=1
import json, sys
skip = {"timings_s", "command", "date", "peak_memory_MiB", "peak_memory_bytes", "restarts",
        "wall_time_s", "wall_s_per_simulated_s",
        "dem_contact_kernel_prefetch",  # chosen by timing in each process, not a result
        "dem_contact_kernel_stream_prefetch"}
may_change = ("run.end_time", "checkpoint.")  # keys a restart may change
def strip(x):
    if isinstance(x, dict):
        return {k: strip(v) for k, v in x.items()
                if k not in skip and not k.startswith(may_change)}
    return [strip(v) for v in x] if isinstance(x, list) else x
a, b = (json.load(open(p)) for p in sys.argv[1:3])
if strip(a) != strip(b):
    diff = [k for k in strip(a) if strip(a).get(k) != strip(b).get(k)]
    print(f"FAIL: {sys.argv[3]}: summary.json results differ in {diff}")
    sys.exit(1)
if not b.get("restarts"):
    print(f"FAIL: {sys.argv[3]}: summary.json lists no restart")
    sys.exit(1)
PY
}

run --set checkpoint.interval=0.05 --set checkpoint.keep=2 --out "$tmp/ref" --quiet ||
  bad "the reference run failed"
n=$(ls "$tmp/ref/checkpoints" | wc -l)
[ "$n" = 2 ] || bad "checkpoint.keep = 2 kept $n checkpoints"

# stopped by run.end_time, then continued with a later one
run --set run.end_time=0.1 --out "$tmp/end" 2> "$tmp/end.err" || bad "the run to 0.1 s failed"
grep -q -- "--restart $tmp/end" "$tmp/end.err" || bad "run.end_time: no line saying how to continue"
run --restart "$tmp/end" 2> "$tmp/end2.err" || { cat "$tmp/end2.err"; bad "the restart failed"; }
grep -q "restart from $tmp/end/checkpoints/checkpoint_" "$tmp/end/run.log" ||
  bad "run.log does not say where the run restarted from"
same_as_reference "$tmp/end" "run.end_time then --restart"

# stopped by SIGTERM at whatever step it finds (after some rows), then continued
"$FICTIO" run "$quick" "${scene[@]}" --threads 2 --out "$tmp/sig" 2> "$tmp/sig.err" &
pid=$! waited=0
rows=$((60 + RANDOM % 200))
while [ $waited -lt 600 ] && [ "$(cat "$tmp/sig/history.csv" 2>/dev/null | wc -l)" -lt $rows ]; do
  sleep 0.05; waited=$((waited + 1))
done
kill -s TERM $pid
rc=0; wait $pid || rc=$?
[ "$rc" = 143 ] || { cat "$tmp/sig.err"; bad "SIGTERM: exit $rc, expected 143"; }
grep -q -- "--restart $tmp/sig" "$tmp/sig.err" || bad "SIGTERM: no line saying how to continue"
stopped_at=$(ls "$tmp/sig/checkpoints")
run --restart "$tmp/sig" 2> "$tmp/sig2.err" || { cat "$tmp/sig2.err"; bad "the restart after SIGTERM failed"; }
echo "SIGTERM checkpoint: $stopped_at"
same_as_reference "$tmp/sig" "SIGTERM then --restart"

# the newest checkpoint damaged: the one before it is used
cp -r "$tmp/end" "$tmp/damaged"
newest=$(ls "$tmp/damaged/checkpoints" | sort | tail -1)
printf 'X' | dd of="$tmp/damaged/checkpoints/$newest" bs=1 seek=5000 conv=notrunc status=none
run --restart "$tmp/damaged" 2> "$tmp/damaged.err" || { cat "$tmp/damaged.err"; bad "restart past a damaged checkpoint failed"; }
grep -q "passed over: .*$newest: checksum mismatch" "$tmp/damaged.err" ||
  bad "the damaged checkpoint is not named as passed over"
same_as_reference "$tmp/damaged" "a damaged newest checkpoint"
for f in "$tmp/damaged/checkpoints"/*; do
  printf 'X' | dd of="$f" bs=1 seek=300 conv=notrunc status=none
done
rc=0; run --restart "$tmp/damaged" 2> "$tmp/all.err" || rc=$?
[ "$rc" = 2 ] || bad "every checkpoint damaged: exit $rc, expected 2"
grep -q "no checkpoint in it reads back" "$tmp/all.err" || bad "every checkpoint damaged: unclear message"

# refused: a changed key, no checkpoint, --overwrite, another --out, a gas scene
rc=0; run --set gas.superficial_velocity=1.5 --restart "$tmp/end" 2> "$tmp/key.err" || rc=$?
[ "$rc" = 2 ] || bad "a changed key: exit $rc, expected 2"
grep -q "gas.superficial_velocity: " "$tmp/key.err" || { cat "$tmp/key.err"; bad "a changed key is not named"; }
mkdir -p "$tmp/empty"
rc=0; run --restart "$tmp/empty" 2> "$tmp/none.err" || rc=$?
[ "$rc" = 2 ] && grep -q "no checkpoint in" "$tmp/none.err" || bad "no checkpoint: exit $rc"
rc=0; run --restart "$tmp/end" --overwrite 2> /dev/null || rc=$?
[ "$rc" = 2 ] || bad "--restart --overwrite: exit $rc, expected 2"
rc=0; run --restart "$tmp/end" --out "$tmp/other" 2> /dev/null || rc=$?
[ "$rc" = 2 ] || bad "--restart with another --out: exit $rc, expected 2"
rc=0; "$FICTIO" run "$SRC/cases/fixed_sphere_ideal.toml" --restart "$tmp/end" 2> "$tmp/gas.err" || rc=$?
[ "$rc" = 2 ] && grep -q "only coupled runs" "$tmp/gas.err" || bad "--restart of a gas scene: exit $rc"

[ $fail = 0 ] && echo "ok: restarts after run.end_time, SIGTERM ($stopped_at) and a damaged checkpoint equal the uninterrupted run; bad restarts refused"
exit $fail
