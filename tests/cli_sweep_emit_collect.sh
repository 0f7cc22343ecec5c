#!/usr/bin/env bash
# `fictio sweep --emit slurm DIR` and `fictio sweep --collect DIR` without Slurm: the job array's
# script is run here as Slurm would run each task (SLURM_ARRAY_TASK_ID, SLURM_CPUS_PER_TASK), the
# collected sweep.csv equals a local sweep's (but wall times and threads), and a folder with a
# removed member, a member killed at its time limit, one with trouble and one stopped is listed
# with the array spec that reruns just those; after the rerun the collection is complete again.
set -eu
FICTIO=$1; SRC=$2
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
scene="$SRC/cases/fixed_sphere_ideal.toml"
args=(--vary fpm.d_fic_over_dp=1,0.75,0.5 --set grid.cell_size=0.01 --set output.fields=false)
fail() { echo "FAIL: $*"; exit 1; }

# emit: the folders, the scenes, the script, the sbatch line
"$FICTIO" sweep "$scene" "${args[@]}" --emit slurm "$tmp/em" --cpus 1 --sbatch=--partition=debug > "$tmp/emit.out"
em="$tmp/em"
grep -qx "  sbatch $em/job.sh" "$tmp/emit.out" || { cat "$tmp/emit.out"; fail "no sbatch line"; }
for m in 000 001 002; do [ -s "$em/member_$m/scene.toml" ] || fail "member_$m/scene.toml"; done
[ -s "$em/members.toml" ] || fail "members.toml"
[ -x "$em/job.sh" ] || fail "job.sh not executable"
for line in "#SBATCH --array=0-2" "#SBATCH --ntasks=1" "#SBATCH --cpus-per-task=1" "#SBATCH --signal=B:TERM@120" \
            "#SBATCH --output=$em/member_%3a/slurm.out" "#SBATCH --error=$em/member_%3a/slurm.err" \
            "#SBATCH --partition=debug"; do
  grep -qxF -- "$line" "$em/job.sh" || { cat "$em/job.sh"; fail "job.sh lacks '$line'"; }
done
grep -qE '^#SBATCH --time=[0-9]{2}:[0-9]{2}:00$' "$em/job.sh" || fail "job.sh --time"
grep -qE '^#SBATCH --mem=[0-9]+M$' "$em/job.sh" || fail "job.sh --mem"
grep -qE '^exec .* run "\$member/scene.toml" --threads "\$\{SLURM_CPUS_PER_TASK:-1\}" --out "\$member" --overwrite$' "$em/job.sh" \
  || fail "job.sh exec line"
# a coupled scene's members: their scene.toml leaves out the keys the coupled plan refuses
# (run.dt, gas.mode), so that `fictio check` and `fictio run` of it accept it
"$FICTIO" sweep "$SRC/cases/bubbling_bed_sphere_quick.toml" --vary sphere.density=1148,1530 \
  --emit slurm "$tmp/emc" --quiet > /dev/null || fail "emit of a coupled sweep"
for m in 000 001; do
  "$FICTIO" check "$tmp/emc/member_$m/scene.toml" > /dev/null 2> "$tmp/emc.err" \
    || { cat "$tmp/emc.err"; fail "check of a coupled member's scene.toml"; }
  awk '/^\[/ { run = ($0 == "[run]") } run && /^dt = / { found = 1 } END { exit !found }' \
    "$tmp/emc/member_$m/scene.toml" && fail "run.dt written into a coupled member"
  grep -q "^# not used by this member's coupled plan: .*run\.dt" "$tmp/emc/member_$m/scene.toml" \
    || fail "the left-out keys not named"
done
# the requests are overridable
"$FICTIO" sweep "$scene" "${args[@]}" --emit slurm "$tmp/em2" --time 1-02:00:00 --mem 3G --quiet > /dev/null
grep -qx "#SBATCH --time=1-02:00:00" "$tmp/em2/job.sh" && grep -qx "#SBATCH --mem=3G" "$tmp/em2/job.sh" \
  || fail "--time/--mem not in job.sh"

# each member's scene.toml resolves to the member's keys: `fictio check` of it = of the scene with
# the member's --set, value for value (origins differ)
values() { "$FICTIO" check "$@" | sed -n '/^parameters:/,/^$/p' | sed -E 's/ +(\[[^]]*\] )?\([^()]*\)$//'; }
diff <(values "$em/member_001/scene.toml") \
     <(values "$scene" --set grid.cell_size=0.01 --set output.fields=false --set fpm.d_fic_over_dp=0.75) \
  || fail "member_001/scene.toml resolves differently"

# the array's tasks, run as Slurm runs them (logs into the member folder, as #SBATCH says)
task() {
  SLURM_ARRAY_TASK_ID=$1 SLURM_CPUS_PER_TASK=1 bash "$em/job.sh" \
    > "$(printf '%s/member_%03d/slurm.out' "$em" "$1")" 2> "$(printf '%s/member_%03d/slurm.err' "$em" "$1")"
}
for t in 0 1 2; do task $t || fail "task $t"; done
"$FICTIO" sweep --collect "$em" --quiet > "$tmp/collect.out" || { cat "$tmp/collect.out"; fail "collect of a complete folder"; }
# the same sweep run here: the same members, the same results
"$FICTIO" sweep "$scene" "${args[@]}" --threads 2 --quiet --out "$tmp/local"
results() {  # sweep.csv without the columns that may differ: wall_time_s, threads
  /usr/bin/python3 -c 'import csv, sys
rows = list(csv.DictReader(open(sys.argv[1], newline="")))
if len(rows) == 0: sys.exit("FAIL: " + sys.argv[1] + " has no rows")
keys = [k for k in rows[0] if k not in ("wall_time_s", "threads")]
print(",".join(keys))
for r in rows: print(",".join(r[k] for k in keys))' "$1"
}
diff <(results "$tmp/local/sweep.csv") <(results "$em/sweep.csv") || fail "collected sweep.csv differs from the local one"
[ "$(wc -l < "$em/sweep.csv")" -eq 4 ] || fail "sweep.csv rows"
cp "$em/member_001/scene.toml" "$tmp/scene_001.toml"

# member_001 removed, member_002 killed by Slurm at its time limit (no summary.json)
rm -rf "$em/member_001"
rm "$em/member_002/summary.json"
echo "slurmstepd: error: *** JOB 42 ON node1 CANCELLED AT 2026-12-16T18:00:00 DUE TO TIME LIMIT ***" >> "$em/member_002/slurm.err"
set +e; "$FICTIO" sweep --collect "$em" --quiet > "$tmp/collect.out"; rc=$?; set -e
[ $rc -eq 3 ] || { cat "$tmp/collect.out"; fail "collect exit $rc, expected 3"; }
grep -q "1 of 3 members finished" "$tmp/collect.out" || fail "count"
grep -q "member_001  missing: its folder is gone" "$tmp/collect.out" || { cat "$tmp/collect.out"; fail "member_001 not listed"; }
grep -q "member_002  out of time: .*DUE TO TIME LIMIT" "$tmp/collect.out" || { cat "$tmp/collect.out"; fail "member_002 not listed"; }
grep -qx "  sbatch --array=1-2 $em/job.sh" "$tmp/collect.out" || { cat "$tmp/collect.out"; fail "resubmit line"; }
# the removed member's scene is back, the same file, so that the resubmitted task can run
cmp "$tmp/scene_001.toml" "$em/member_001/scene.toml" || fail "member_001/scene.toml not restored"
[ "$(wc -l < "$em/sweep.csv")" -eq 2 ] || fail "sweep.csv of the finished member only"
# the resubmission, then the collection is complete and equal to the local sweep again
for t in 1 2; do task $t || fail "task $t again"; done
"$FICTIO" sweep --collect "$em" --quiet > "$tmp/collect.out" || { cat "$tmp/collect.out"; fail "collect after rerun"; }
diff <(results "$tmp/local/sweep.csv") <(results "$em/sweep.csv") || fail "sweep.csv after the rerun differs"

# a member with numerical trouble is listed but not resubmitted (it would repeat it); a summary
# whose status says the run did not end (issue 11's field) is resubmitted
sed -i 's/"trouble": null/"trouble": "velocity guard"/' "$em/member_000/summary.json"
sed -i 's/^{$/{\n  "status": "interrupted",/' "$em/member_002/summary.json"
set +e; "$FICTIO" sweep --collect "$em" > "$tmp/collect.out" 2> /dev/null; rc=$?; set -e
[ $rc -eq 3 ] || fail "collect with trouble: exit $rc"
grep -q "member_000  failed: numerical trouble: velocity guard (not resubmitted" "$tmp/collect.out" \
  || { cat "$tmp/collect.out"; fail "trouble not listed"; }
grep -q 'member_002  stopped: summary.json status "interrupted"' "$tmp/collect.out" || { cat "$tmp/collect.out"; fail "status"; }
grep -qx "  sbatch --array=2 $em/job.sh" "$tmp/collect.out" || { cat "$tmp/collect.out"; fail "resubmit with trouble"; }
grep -q "^member_000,.*" "$em/sweep.csv" || fail "a trouble member keeps its row"

# bad input: exit 2, nothing written
expect2() {
  set +e; "$FICTIO" sweep "$@" > "$tmp/bad.out" 2>&1; rc=$?; set -e
  [ $rc -eq 2 ] || { cat "$tmp/bad.out"; fail "exit $rc for: $*"; }
}
expect2 --collect "$tmp/local/member_000"; grep -q "members.toml" "$tmp/bad.out" || fail "collect message"
expect2 "$scene" "${args[@]}" --emit slurm "$em"; grep -q "not empty" "$tmp/bad.out" || fail "non-empty message"
expect2 "$scene" "${args[@]}" --emit slurm "$tmp/bad" --time 2h; grep -q -- "--time 2h" "$tmp/bad.out" || fail "--time message"
expect2 "$scene" "${args[@]}" --emit slurm "$tmp/bad" --mem 4GB; grep -q -- "--mem 4GB" "$tmp/bad.out" || fail "--mem message"
expect2 "$scene" "${args[@]}" --emit pbs "$tmp/bad"; grep -q "expected --emit slurm DIR" "$tmp/bad.out" || fail "--emit message"
expect2 "$scene" "${args[@]}" --emit slurm "$tmp/bad" --threads 2; grep -q -- "--threads" "$tmp/bad.out" || fail "--threads message"
expect2 "$scene" "${args[@]}" --mem 4G --out "$tmp/bad"; grep -q "only with --emit" "$tmp/bad.out" || fail "--mem alone"
expect2 "$scene" --vary fpm.d_fic_over_dp=1,-1 --emit slurm "$tmp/bad"; grep -q "fpm.d_fic_over_dp" "$tmp/bad.out" || fail "bad --vary value"
expect2 "$scene" "${args[@]}" --emit slurm "$tmp/bad" --cost-particle-step 0; grep -q "expected core-seconds > 0" "$tmp/bad.out" || fail "--cost message"
[ ! -e "$tmp/bad" ] || fail "bad input wrote $tmp/bad"
# the cost model's constants are overridable: steady members cost cells × run.max_iterations
"$FICTIO" sweep "$scene" "${args[@]}" --emit slurm "$tmp/em3" --cost-cell-iteration 2e-6 > /dev/null
iters=$("$FICTIO" check "$scene" | sed -n 's/^  run.max_iterations = \([0-9]*\).*/\1/p')
expect=$(awk -v n="$iters" 'BEGIN { printf "%.3g", 13500 * n * 2e-6 }')
grep -q "= $expect core-s" "$tmp/em3/job.sh" || { grep "^# Req" "$tmp/em3/job.sh"; fail "cost not $expect core-s"; }

# a coupled scene whose bed is not packed yet: its paths made absolute in the members' scenes,
# and the first member packs the bed before the others start (a dependent second submission)
(cd "$tmp" && "$FICTIO" sweep "$SRC/cases/bubbling_bed_sphere_quick.toml" --vary sphere.density=1148,1530,2463 \
  --set bed.particle_count=3000 --set bed.pack_cache=cache/bed.fbed --emit slurm cpl > "$tmp/cpl.out")
grep -qx "bed.pack_cache = \"$tmp/cache/bed.fbed\"" <(sed -n '/^\[bed\]/,/^\[/s/^pack_cache/bed.pack_cache/p' "$tmp/cpl/member_002/scene.toml") \
  || { grep -n pack_cache "$tmp/cpl/member_002/scene.toml"; fail "pack_cache not absolute"; }
grep -qF "jid=\$(sbatch --parsable --array=0 $tmp/cpl/job.sh) && sbatch --dependency=afterok:\${jid%%;*} --array=1-2 $tmp/cpl/job.sh" \
  "$tmp/cpl.out" || { cat "$tmp/cpl.out"; fail "pack-first submission"; }
echo "ok: emit, array tasks, collect = local sweep, removed/killed/trouble/stopped members listed and rerun"
