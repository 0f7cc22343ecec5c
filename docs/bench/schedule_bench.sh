#!/usr/bin/env bash
# Benchmark (not a test): seconds per gas step of a coupled scene under each schedule, thread
# count and coupling scheme, the configurations alternating within each round so that a
# drifting host hits them alike; medians over the rounds at the end.
#   docs/bench/schedule_bench.sh SCENE SIM ROUNDS [THREADS ...]
#     SCENE    a coupled scene (cases/bubbling_bed_sphere_quick.toml, cases/bubbling_bed_sphere.toml)
#     SIM      simulated seconds of fluidization per run (phases.fluidize; no settling, no output)
#     ROUNDS   rounds (3 for medians of 3)
#     THREADS  thread counts beside 1 (default: 2); each gives serial and graph rows
#   extra scene keys for every run: SETS="--set bed.file=/path/bed.fbed" docs/bench/schedule_bench.sh …
# Per run: the steps' wall seconds (summary.json wall_time_s, which starts after the bed is
# loaded or packed, less timings_s.output) / gas steps. FICTIO (default build/bin/fictio) picks the
# binary, WORKDIR (default /tmp/fictio_schedule_bench) the scratch folder.
set -eu
SCENE=$1; SIM=$2; ROUNDS=$3; shift 3
THREADS=("$@"); [ ${#THREADS[@]} -gt 0 ] || THREADS=(2)
FICTIO=${FICTIO:-build/bin/fictio}
WORK=${WORKDIR:-/tmp/fictio_schedule_bench}
mkdir -p "$WORK"
configs=("serial 1")
for t in "${THREADS[@]}"; do configs+=("serial $t" "graph $t"); done
rows="$WORK/rows.csv"
echo "round,scheme,schedule,threads,gas_steps,s_per_gas_step,wall_s" > "$rows"
# the bed once (packing or loading it is not what is measured)
"$FICTIO" run "$SCENE" ${SETS:-} --set phases.fluidize=0 --set phases.settle=0 --quiet \
  --threads "${THREADS[0]}" --overwrite --out "$WORK/warm" > /dev/null 2>&1 || true
for r in $(seq "$ROUNDS"); do
  for scheme in sequential explicit; do
    overlap=false; [ $scheme = explicit ] && overlap=true
    for c in "${configs[@]}"; do
      set -- $c; schedule=$1; threads=$2
      out="$WORK/$scheme-$schedule-$threads"
      "$FICTIO" run "$SCENE" ${SETS:-} --set phases.fluidize="$SIM" --set phases.settle=0 \
        --set output.interval=0 --set output.fields=false --set output.particles=false \
        --set time.overlap=$overlap --schedule "$schedule" --threads "$threads" --quiet --overwrite --out "$out" \
        > "$out.log" 2>&1 || { cat "$out.log"; exit 1; }
      /usr/bin/python3 - "$out/summary.json" "$r,$scheme,$schedule,$threads" >> "$rows" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
# the steps' wall time (the stages' seconds would count stages that ran side by side twice)
step = d["wall_time_s"] - d["timings_s"]["output"]
print(f'{sys.argv[2]},{d["gas_steps"]},{step / d["gas_steps"]:.6f},{d["wall_time_s"]:.2f}')
PY
      tail -1 "$rows"
    done
  done
done
/usr/bin/python3 - "$rows" <<'PY'
import csv, statistics, sys
rows = list(csv.DictReader(open(sys.argv[1])))
groups = {}
for r in rows:
    groups.setdefault((r["scheme"], r["schedule"], int(r["threads"])), []).append(float(r["s_per_gas_step"]))
base = statistics.median(groups[("sequential", "serial", 1)])
print("\nscheme      schedule threads  ms per gas step (median; runs)            speed-up vs sequential serial 1")
for (scheme, schedule, threads), v in groups.items():
    m = statistics.median(v)
    runs = ", ".join(f"{x * 1e3:.1f}" for x in v)
    print(f"{scheme:<11} {schedule:<8} {threads:>7}  {m * 1e3:8.2f} ({runs}){'':<8} {base / m:.2f}x")
PY
