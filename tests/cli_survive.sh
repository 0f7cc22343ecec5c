#!/usr/bin/env bash
# Runs that survive (issue 11, app/signals.hpp, app/out_dir.hpp, the guard in
# core/step/coupled_monitor.cpp), on the bed of cli_pack (argument 3, ctest fixture dem_bed)
# with the quick scene's physics in the pack's box and a 20 mm sphere:
#  - SIGTERM mid-run (sent once history.csv has rows and a snapshot past the first is written):
#    exit 143, summary.json status "interrupted" (stopped_by SIGTERM), history.csv and
#    trajectory_sphere0.csv with one whole row per gas step up to the stop (= summary gas_steps,
#    the last row at simulated_time_s), every .pvd valid XML naming files that exist, the final
#    snapshot in them, run.log with the progress and the interrupted line; SIGINT: exit 130; a
#    transient gas run and a DEM run likewise (143, status "interrupted", the final snapshot);
#  - a second signal right after the first: exits at once (143), the files still consistent;
#  - a second run into the same folder: exit 2, the message names the folder and --overwrite,
#    the first run's files untouched (byte for byte); --overwrite replaces them (stale
#    snapshots gone);
#  - an error mid-run (a snapshot that cannot be written): exit 1, status "error", rows kept;
#  - each guard key trips its check on a scene made to trip it: exit 3, status "trouble", the
#    message names the key, the state at the trouble (or the last good one) on disk;
#  - an output folder that cannot be made (a path through a file): exit 2, nothing written;
#  - a sweep into a folder that holds one: exit 2; --overwrite runs it.
set -u
FICTIO=$1; SRC=$2; BED=$3/packed_bed.fbed
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail=0
bad() { echo "FAIL: $*"; fail=1; }
[ -s "$BED" ] || { echo "FAIL: no bed $BED (the cli_pack test makes it)"; exit 1; }
quick="$SRC/cases/bubbling_bed_sphere_quick.toml"
small=(--set "bed.file=$BED" --set "grid.box=[0.035, 0.035, 0.12]" --set grid.cell_size=0.005
       --set sphere.diameter=0.02 --set "sphere.position=[0.0175, 0.0175, 0.06]" --threads 2)
long=(--set phases.fluidize=20 --set output.interval=0.01)

# a long run, stopped by signal $1 once it has history rows and its third snapshot
stopped_run() {
  local sig=$1 dir=$2 twice=${3:-}
  "$FICTIO" run "$quick" "${small[@]}" "${long[@]}" --out "$dir" 2> "$dir.err" &
  local pid=$! waited=0
  while [ $waited -lt 600 ]; do
    if [ -f "$dir/particles_0002.vtp" ] && [ "$(wc -l < "$dir/history.csv" 2>/dev/null || echo 0)" -gt 5 ]; then break; fi
    sleep 0.1; waited=$((waited + 1))
  done
  kill -s "$sig" $pid
  [ -n "$twice" ] && kill -s "$sig" $pid
  local rc=0
  wait $pid || rc=$?
  echo $rc
}

rc=$(stopped_run TERM "$tmp/term")
[ "$rc" = 143 ] || { cat "$tmp/term.err"; bad "SIGTERM: exit $rc, expected 143"; }
grep -q "interrupted by SIGTERM" "$tmp/term.err" || bad "SIGTERM: no 'interrupted by SIGTERM' line"
grep -q -- "--restart $tmp/term" "$tmp/term.err" || bad "SIGTERM: the message does not say how to continue (--restart DIR)"
rc=$(stopped_run INT "$tmp/int")
[ "$rc" = 130 ] || { cat "$tmp/int.err"; bad "SIGINT: exit $rc, expected 130"; }
rc=$(stopped_run TERM "$tmp/twice" twice)
[ "$rc" = 143 ] || { cat "$tmp/twice.err"; bad "two SIGTERMs: exit $rc, expected 143"; }

PYTHONPATH="$SRC/tests" /usr/bin/python3 - "$tmp" <<'PY' || fail=1
import json, os, sys
import xml.etree.ElementTree as ET
tmp = sys.argv[1]
fails = []
def check(ok, what):
    if not ok: fails.append(what)

def consistent(run, where):
    """every .pvd parses and names files that exist; CSVs hold whole rows"""
    files = os.listdir(run)
    pvds = [f for f in files if f.endswith(".pvd")]
    check({"fields.pvd", "particles.pvd", "spheres.pvd"} <= set(pvds), where + "pvd files %s" % pvds)
    for p in pvds:
        try:
            root = ET.parse(os.path.join(run, p)).getroot()
        except ET.ParseError as e:
            check(False, where + p + " is not valid XML: %s" % e); continue
        for d in root.iter("DataSet"):
            check(os.path.exists(os.path.join(run, d.get("file"))), where + p + " names a missing " + d.get("file"))
    rows = {}
    for c in ("history.csv", "trajectory_sphere0.csv"):
        text = open(os.path.join(run, c)).read()
        check(text.endswith("\n"), where + c + " ends inside a line")
        lines = text.splitlines()
        width = lines[0].count(",")
        check(all(l.count(",") == width for l in lines), where + c + ": a row of another width")
        rows[c] = lines[1:]
    return rows

for name, status_by in (("term", "SIGTERM"), ("int", "SIGINT")):
    run = os.path.join(tmp, name)
    where = name + ": "
    s = json.load(open(os.path.join(run, "summary.json")))
    check(s["status"] == "interrupted", where + "status %r" % s["status"])
    check(s["stopped_by"] == status_by, where + "stopped_by %r" % s["stopped_by"])
    check(s["trouble"] is None, where + "trouble %r" % s["trouble"])
    rows = consistent(run, where)
    n = s["gas_steps"]
    check(n > 5, where + "only %d gas steps" % n)
    check(len(rows["history.csv"]) == n, where + "history.csv %d rows, %d gas steps" % (len(rows["history.csv"]), n))
    check(len(rows["trajectory_sphere0.csv"]) == n, where + "trajectory %d rows" % len(rows["trajectory_sphere0.csv"]))
    steps = [int(l.split(",")[0]) for l in rows["history.csv"]]
    check(steps == list(range(1, n + 1)), where + "history.csv steps not 1..%d" % n)
    t_last = float(rows["history.csv"][-1].split(",")[1])
    check(abs(t_last - s["simulated_time_s"]) < 1e-9, where + "last row t %g, summary %g" % (t_last, s["simulated_time_s"]))
    check(abs(float(rows["trajectory_sphere0.csv"][-1].split(",")[0]) - t_last) < 1e-9, where + "trajectory's last t")
    for f in ("fields_final.vti", "particles_final.vtp", "spheres_final.vtp"):
        check(os.path.exists(os.path.join(run, f)), where + f + " missing")
    check("particles_final.vtp" in open(os.path.join(run, "particles.pvd")).read(), where + "final snapshot not in particles.pvd")
    log = open(os.path.join(run, "run.log")).read()
    check("interrupted by " + status_by in log, where + "run.log lacks the interrupted line")
    check("t = " in log and "gas steps/s" in log, where + "run.log lacks progress lines")
    check("output: " in log, where + "run.log lacks the final line")
# the second signal: out at once, whatever was written is consistent
run = os.path.join(tmp, "twice")
consistent(run, "twice: ")
if os.path.exists(os.path.join(run, "summary.json")):
    json.load(open(os.path.join(run, "summary.json")))  # complete if there
if fails: sys.exit("FAIL: " + "; ".join(fails))
print("ok: SIGTERM 143, SIGINT 130, status interrupted, rows up to the stop, valid .pvd, run.log")
PY

# a gas run (transient, long): SIGTERM ends it between steps with its final snapshot
"$FICTIO" run "$SRC/cases/fixed_sphere_ideal.toml" --set grid.cell_size=0.01 --set gas.mode=transient \
  --set run.end_time=1000 --set run.dt=1e-3 --set output.interval=0.01 --threads 2 --out "$tmp/gas" 2> "$tmp/gas.err" &
pid=$!; waited=0
while [ ! -f "$tmp/gas/fields_step_20.vti" ] && [ $waited -lt 600 ]; do sleep 0.1; waited=$((waited + 1)); done
kill -TERM $pid; rc=0; wait $pid || rc=$?
[ $rc -eq 143 ] || { cat "$tmp/gas.err"; bad "gas run, SIGTERM: exit $rc, expected 143"; }
grep -q '"status": "interrupted"' "$tmp/gas/summary.json" 2>/dev/null || bad "gas run, SIGTERM: summary.json status"
# the last step's state in fields.pvd: fields_final.vti, or the snapshot of that very step when
# the signal came in the step that wrote one
last=$(/usr/bin/python3 -c 'import json, sys; print(json.load(open(sys.argv[1]))["steps"])' "$tmp/gas/summary.json" 2>/dev/null || echo none)
grep -qE "fields_(final|step_$last)\.vti" "$tmp/gas/fields.pvd" 2>/dev/null \
  || bad "gas run, SIGTERM: the last step ($last) not in fields.pvd"
grep -q "interrupted by SIGTERM" "$tmp/gas/run.log" || bad "gas run, SIGTERM: run.log"

# a DEM run (long): SIGTERM ends it between chunks of steps with its final snapshot
"$FICTIO" run "$SRC/cases/dem_small_bed.toml" --set "bed.file=$BED" --set dem.steps=10000000 --threads 2 \
  --out "$tmp/dem" 2> "$tmp/dem.err" &
pid=$!; waited=0
while [ ! -f "$tmp/dem/particles_initial.vtp" ] && [ $waited -lt 600 ]; do sleep 0.1; waited=$((waited + 1)); done
sleep 0.5; kill -TERM $pid; rc=0; wait $pid || rc=$?
[ $rc -eq 143 ] || { cat "$tmp/dem.err"; bad "DEM run, SIGTERM: exit $rc, expected 143"; }
grep -q '"status": "interrupted"' "$tmp/dem/summary.json" 2>/dev/null || bad "DEM run, SIGTERM: summary.json status"
grep -q 'particles_final.vtp' "$tmp/dem/particles.pvd" 2>/dev/null || bad "DEM run, SIGTERM: no final snapshot"
grep -q "interrupted by SIGTERM" "$tmp/dem/run.log" || bad "DEM run, SIGTERM: run.log"

# a second run into a used folder: refused, the first run untouched; --overwrite replaces it
( cd "$tmp/term" && find . -type f | sort | xargs md5sum ) > "$tmp/before.md5"
rc=0
"$FICTIO" run "$quick" "${small[@]}" --set run.end_time=0.005 --out "$tmp/term" > "$tmp/again.out" 2>&1 || rc=$?
[ $rc -eq 2 ] || bad "a run into a used folder: exit $rc, expected 2"
grep -q "$tmp/term: the folder already holds a run (summary.json, run.log).*--overwrite" "$tmp/again.out" \
  || { cat "$tmp/again.out"; bad "the refusal does not name the folder and --overwrite"; }
( cd "$tmp/term" && find . -type f | sort | xargs md5sum ) | cmp -s - "$tmp/before.md5" \
  || bad "the refused run changed the first run's files"
rc=0
"$FICTIO" run "$quick" "${small[@]}" --set run.end_time=0.005 --set output.interval=0 --quiet --overwrite \
  --out "$tmp/term" 2> "$tmp/over.err" || rc=$?
[ $rc -eq 0 ] || { cat "$tmp/over.err"; bad "--overwrite: exit $rc"; }
grep -q '"status": "done"' "$tmp/term/summary.json" || bad "--overwrite: summary.json is not the new run's"
[ ! -e "$tmp/term/particles_0002.vtp" ] || bad "--overwrite left the old run's snapshots"
steps=$(grep -o '"gas_steps": [0-9]*' "$tmp/term/summary.json" | grep -o '[0-9]*$')
[ "$(wc -l < "$tmp/term/history.csv")" -eq $((steps + 1)) ] || bad "--overwrite: history.csv is not the new run's"
grep -q "interrupted" "$tmp/term/run.log" && bad "--overwrite: run.log is the old run's"

# an error mid-run (its third snapshot cannot be written: a folder where its temporary file
# goes): exit 1, summary.json status "error" naming it, the rows up to the error kept
mkdir -p "$tmp/err/fields_0002.vti.tmp.vti"
rc=0
"$FICTIO" run "$quick" "${small[@]}" "${long[@]}" --out "$tmp/err" > "$tmp/err.out" 2>&1 || rc=$?
[ $rc -eq 1 ] && grep -q "^error: .*fields_0002" "$tmp/err.out" || { cat "$tmp/err.out"; bad "a failed write: exit $rc"; }
/usr/bin/python3 - "$tmp/err" <<'PY' || fail=1
import json, os, sys
run = sys.argv[1]
s = json.load(open(os.path.join(run, "summary.json")))
rows = open(os.path.join(run, "history.csv")).read().splitlines()[1:]
ok = (s["status"] == "error" and "fields_0002" in (s["error"] or "") and s["stopped_by"] == "error"
      and s["gas_steps"] > 0 and len(rows) == s["gas_steps"])
if not ok: sys.exit("FAIL: after an error: status %r, error %r, %d rows, %d gas steps" %
                    (s["status"], s["error"], len(rows), s["gas_steps"]))
PY

# the guard: each key on a scene made to trip it
guard() {  # key=value, the text its message must hold
  local set=$1 dir="$tmp/guard_${1%%=*}" rc=0
  "$FICTIO" run "$quick" "${small[@]}" --set phases.fluidize=0.01 --set phases.settle=0 --set "$set" \
    --out "$dir" 2> "$dir.err" || rc=$?
  [ $rc -eq 3 ] || { cat "$dir.err"; bad "$set: exit $rc, expected 3"; return; }
  grep -q "^error: numerical trouble.*${set%%=*}" "$dir.err" || { cat "$dir.err"; bad "$set: the message names no ${set%%=*}"; }
  grep -q '"status": "trouble"' "$dir/summary.json" || bad "$set: summary.json status is not trouble"
  grep -q "\"trouble\": \".*${set%%=*}" "$dir/summary.json" || bad "$set: summary.json trouble names no key"
  ls "$dir"/particles_last_good.vtp "$dir"/particles_at_trouble.vtp 2>/dev/null | grep -q . \
    || bad "$set: no last good / at-trouble state on disk"
  [ -s "$dir/run.log" ] && grep -q "numerical trouble" "$dir/run.log" || bad "$set: run.log lacks the trouble"
}
guard guard.max_speed=0.01                           # the gas (and any particle) is faster at once
guard guard.min_void_fraction=0.5                    # a packed bed has ε ≈ 0.4
guard guard.max_kinetic_energy_per_particle=1e-30    # the bed moves under gravity at the first step
grep -q "in cell (" "$tmp/guard_guard.min_void_fraction.err" || bad "the ε check names no cell"

# an output folder that cannot be made: exit 2, nothing written
: > "$tmp/a_file"
rc=0
"$FICTIO" run "$quick" "${small[@]}" --out "$tmp/a_file/run" > "$tmp/unwritable.out" 2>&1 || rc=$?
[ $rc -eq 2 ] || { cat "$tmp/unwritable.out"; bad "unwritable --out: exit $rc, expected 2"; }
grep -q "a_file/run: cannot make the output folder" "$tmp/unwritable.out" || { cat "$tmp/unwritable.out"; bad "unwritable --out: message"; }
[ ! -s "$tmp/a_file" ] || bad "unwritable --out wrote into the file"

# a sweep into a folder holding one: refused; --overwrite runs it
gas=(--set grid.cell_size=0.01 --set run.max_iterations=12 --vary fpm.d_fic_over_dp=1,0.5 --threads 2 --quiet)
"$FICTIO" sweep "$SRC/cases/fixed_sphere_ideal.toml" "${gas[@]}" --out "$tmp/sw" >/dev/null 2>&1  # 3: not converged
rc=0
"$FICTIO" sweep "$SRC/cases/fixed_sphere_ideal.toml" "${gas[@]}" --out "$tmp/sw" > "$tmp/sw.out" 2>&1 || rc=$?
[ $rc -eq 2 ] && grep -q "already holds a sweep" "$tmp/sw.out" || { cat "$tmp/sw.out"; bad "a sweep into a used folder: exit $rc"; }
[ -s "$tmp/sw/member_001/summary.json" ] || bad "sweep: no member summary"
echo stale > "$tmp/sw/member_001/fields_step_999.vti"
rc=0
"$FICTIO" sweep "$SRC/cases/fixed_sphere_ideal.toml" "${gas[@]}" --overwrite --out "$tmp/sw" >/dev/null 2>&1 || rc=$?
[ $rc -ne 2 ] && [ -s "$tmp/sw/member_001/summary.json" ] || bad "sweep --overwrite: exit $rc, no member summary"
[ ! -e "$tmp/sw/member_001/fields_step_999.vti" ] || bad "sweep --overwrite kept a member's old file"

[ $fail -eq 0 ] && echo "ok: interrupts, used folders, the guard keys, an unwritable folder"
exit $fail
