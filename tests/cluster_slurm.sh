#!/usr/bin/env bash
# cluster (ctest -L cluster; not in the default `-LE validation` run): a small coupled sweep
# through a one-node Slurm cluster on this machine, against the same sweep run here.
#  - installs slurm-wlm and munge when missing (Debian 12, needs root and apt);
#  - starts munged, slurmctld and slurmd of its own: every file under a temporary folder, the
#    node at 127.0.0.1, ports 16817/16818, so that all traffic stays on the loopback;
#  - `fictio sweep --emit slurm`, submitted as emit prints it (the member that packs the bed
#    first, the others after it), then `fictio sweep --collect`;
#  - the same sweep locally: sweep.csv equal but for wall times and threads, trajectories byte
#    for byte;
#  - one member's folder removed, another cancelled by Slurm while it runs (its run catches the
#    SIGTERM and ends "interrupted"): collect lists both and
#    prints the resubmit line, which is run; the collection is then complete and equal again;
#  - stops the daemons it started (trap).
# Usage: cluster_slurm.sh FICTIO SOURCE_DIR        exit 77 (skipped) when not root
set -eu
FICTIO=$(readlink -f "$1"); SRC=$(readlink -f "$2")
[ "$(id -u)" -eq 0 ] || { echo "SKIP: needs root (installs slurm-wlm and munge, starts their daemons)"; exit 77; }
say() { echo "[cluster $(date +%H:%M:%S)] $*"; }
fail() { say "FAIL: $*"; for f in "$tmp"/log/*.log; do echo "--- $f"; tail -20 "$f"; done; exit 1; }

if ! command -v slurmctld > /dev/null || ! command -v slurmd > /dev/null || ! command -v munged > /dev/null; then
  say "installing slurm-wlm and munge"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends slurm-wlm munge > /dev/null
fi
say "$(slurmctld -V), munge $(munged --version 2>&1 | head -1 | awk '{print $2}')"

tmp=$(mktemp -d /tmp/fictio_cluster.XXXXXX)
pids=()
cleanup() {
  set +e
  if [ -n "${SLURM_CONF:-}" ] && [ -f "$SLURM_CONF" ]; then
    scancel --quiet --user=root 2> /dev/null
    for _ in $(seq 20); do [ -z "$(squeue -h 2> /dev/null)" ] && break; sleep 1; done
  fi
  for ((i = ${#pids[@]} - 1; i >= 0; i--)); do kill "${pids[i]}" 2> /dev/null; done
  for p in "${pids[@]}"; do
    for _ in $(seq 20); do kill -0 "$p" 2> /dev/null || break; sleep 0.5; done
  done
  say "daemons stopped: ${pids[*]}"
  rm -rf "$tmp"
}
trap cleanup EXIT
mkdir -p "$tmp"/{munge,state,spool,log,run}
chmod 700 "$tmp/munge"

# munged of its own: key, socket, pid, log under $tmp
dd if=/dev/urandom of="$tmp/munge/munge.key" bs=1024 count=1 status=none
chmod 400 "$tmp/munge/munge.key"
munged --foreground --force --key-file="$tmp/munge/munge.key" --socket="$tmp/munge/munge.socket" \
  --pid-file="$tmp/munge/munged.pid" --log-file="$tmp/log/munged.log" --seed-file="$tmp/munge/seed" \
  > "$tmp/log/munged.stdout" 2>&1 &
pids+=($!)
for _ in $(seq 50); do [ -S "$tmp/munge/munge.socket" ] && break; sleep 0.2; done
[ -S "$tmp/munge/munge.socket" ] || fail "munged did not start"

host=$(hostname -s)
cpus=$(nproc)
mem_mb=$(($(awk '/MemTotal/ {print $2}' /proc/meminfo) / 1024 - 1024))
export SLURM_CONF="$tmp/slurm.conf"
cat > "$SLURM_CONF" <<EOF
ClusterName=fictiotest
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=16817
SlurmdPort=16818
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$tmp/munge/munge.socket
SlurmUser=root
SlurmdUser=root
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/run/slurmctld.pid
SlurmdPidFile=$tmp/run/slurmd.pid
SlurmctldLogFile=$tmp/log/slurmctld.log
SlurmdLogFile=$tmp/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
SchedulerType=sched/backfill
MpiDefault=none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
ReturnToService=2
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$mem_mb State=UNKNOWN
PartitionName=local Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
slurmctld -D -i -f "$SLURM_CONF" > "$tmp/log/slurmctld.stdout" 2>&1 &
pids+=($!)
slurmd -D -f "$SLURM_CONF" -N "$host" > "$tmp/log/slurmd.stdout" 2>&1 &
pids+=($!)
for _ in $(seq 60); do [ "$(sinfo -h -o %T 2> /dev/null)" = idle ] && break; sleep 1; done
[ "$(sinfo -h -o %T 2> /dev/null)" = idle ] || fail "node not idle: $(sinfo 2>&1)"
say "cluster up: $(sinfo -h -o '%N %c cpus %m MB %T')"

# wait until this cluster has no job left (every one we submit is ours)
drain() {
  for _ in $(seq 900); do [ -z "$(squeue -h)" ] && return 0; sleep 1; done
  fail "jobs still queued: $(squeue)"
}

# the sweep: the quick bubbling bed, thinned to 3,000 particles and 0.06 s simulated
scene="$SRC/cases/bubbling_bed_sphere_quick.toml"
args=(--vary sphere.density=1148,1530,2463 --set bed.particle_count=3000 --set "bed.pack_cache=$tmp/cache/bed.fbed"
      --set phases.fluidize=0.04 --set phases.settle=0.02 --set output.interval=0.03)
"$FICTIO" sweep "$scene" "${args[@]}" --emit slurm "$tmp/array" --cpus 1 > "$tmp/emit.out"
cat "$tmp/emit.out"
grep -E '^#SBATCH' "$tmp/array/job.sh"
submit=$(grep -E '^  (jid=|sbatch )' "$tmp/emit.out" | sed 's/^  //')
[ -n "$submit" ] || fail "emit printed no submission"
say "submitting: $submit"
(cd "$tmp" && eval "$submit")
drain
for m in 000 001 002; do
  [ -s "$tmp/array/member_$m/summary.json" ] || { cat "$tmp/array/member_$m/slurm.err"; fail "member_$m did not finish"; }
done
say "array done; member_001/slurm.err ends: $(tail -1 "$tmp/array/member_001/slurm.err")"
"$FICTIO" sweep --collect "$tmp/array" || fail "collect"

# the same sweep here, 2 threads per member (the array ran 1 per task)
"$FICTIO" sweep "$scene" "${args[@]}" --threads 2 --jobs 1 --quiet --out "$tmp/local" || fail "local sweep"
results() {  # sweep.csv without the columns that may differ: wall_time_s, threads
  /usr/bin/python3 -c 'import csv, sys
rows = list(csv.DictReader(open(sys.argv[1], newline="")))
if len(rows) != 3: sys.exit("FAIL: " + sys.argv[1] + ": expected 3 rows")
keys = [k for k in rows[0] if k not in ("wall_time_s", "threads")]
print(",".join(keys))
for r in rows: print(",".join(r[k] for k in keys))' "$1"
}
compare() {
  diff <(results "$tmp/local/sweep.csv") <(results "$tmp/array/sweep.csv") || fail "sweep.csv: Slurm differs from local"
  for m in 000 001 002; do
    cmp "$tmp/local/member_$m/trajectory_sphere0.csv" "$tmp/array/member_$m/trajectory_sphere0.csv" \
      || fail "member_$m trajectory differs"
  done
  cmp "$tmp/local/series.csv" "$tmp/array/series.csv" || fail "series.csv differs"
  say "equal: sweep.csv result columns, series.csv, trajectory_sphere0.csv of 3 members ($(wc -l < "$tmp/array/member_000/trajectory_sphere0.csv") rows each)"
}
compare
echo "--- sweep.csv (Slurm)"; cat "$tmp/array/sweep.csv"
ls "$tmp/array"/*.png > /dev/null || fail "no plots"

# one member removed, another cancelled by Slurm while it runs
rm -rf "$tmp/array/member_001"
rm "$tmp/array/member_002/summary.json"
jid=$(sbatch --parsable --array=2 "$tmp/array/job.sh")
for _ in $(seq 240); do [ "$(squeue -h -j "$jid" -o %T 2> /dev/null | head -1)" = RUNNING ] && break; sleep 0.25; done
scancel "$jid"  # at once: the member runs ~2 s on a fast CPU (a 2 s wait let it finish first)
drain
set +e; "$FICTIO" sweep --collect "$tmp/array" --quiet > "$tmp/collect.out"; rc=$?; set -e
cat "$tmp/collect.out"
[ $rc -eq 3 ] || fail "collect exit $rc, expected 3"
grep -q "member_001  missing" "$tmp/collect.out" || fail "member_001 not listed"
# scancel sends SIGTERM first: the run stops between steps and writes summary.json "interrupted"
# (a run killed before its handler acts has none and is listed "cancelled")
grep -qE 'member_002  (cancelled|stopped: summary.json status "interrupted")' "$tmp/collect.out" \
  || fail "member_002 not listed as cancelled or interrupted"
resubmit=$(grep -E '^  sbatch --array=' "$tmp/collect.out" | sed 's/^  //')
[ "$resubmit" = "sbatch --array=1-2 $tmp/array/job.sh" ] || fail "resubmit line: $resubmit"
say "resubmitting: $resubmit"
$resubmit
drain
"$FICTIO" sweep --collect "$tmp/array" --quiet || fail "collect after the resubmission"
compare
say "ok: the sweep through Slurm equals the local one, before and after a removed and a cancelled member were resubmitted"
