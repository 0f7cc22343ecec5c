#!/usr/bin/env bash
# The contact-force kernel of a one-species bed before and after the per-species law table
# (issue 12, item 2): the quick bubbling bed's packed bed (cases/bubbling_bed_sphere_quick.toml,
# its pack cache BED: 44,226 particles at rest) as a DEM run of STEPS steps (default 700, the
# 0.05 s of a coupled run's sub-steps) with two binaries, OLD and NEW, ROUNDS rounds alternating
# (default 3), THREADS threads (default 2). Prints each run's contact-forces stage
# (summary.json timings_s.step.contact_forces) in ms per step, then the medians.
#   docs/bench/species_bench.sh OLD NEW BED [STEPS] [ROUNDS] [THREADS]   (from the repository root)
set -euo pipefail
OLD=$(realpath "$1"); NEW=$(realpath "$2"); BED=$(realpath "$3")
STEPS=${4:-700}; ROUNDS=${5:-3}; THREADS=${6:-2}
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
echo "# $(lscpu | grep 'Model name' | sed 's/  */ /g'), $THREADS threads, $STEPS steps"
echo "binary round ms_contact_forces_per_step ms_step_per_step"
for ((r = 1; r <= ROUNDS; ++r)); do
  for b in old new; do
    bin=$OLD; [ $b = new ] && bin=$NEW
    "$bin" run cases/bubbling_bed_sphere_quick.toml --set coupling.enabled=false \
      --set sphere.enabled=false --set bed.file="$BED" --set dem.steps="$STEPS" \
      --threads "$THREADS" --out "$work/run_$b" --overwrite --quiet >/dev/null 2>&1
    /usr/bin/python3 - "$work/run_$b/summary.json" "$b" "$r" "$STEPS" <<'PY'
import json, sys
step = json.load(open(sys.argv[1]))["timings_s"]["step"]
n = int(sys.argv[4])
print(sys.argv[2], sys.argv[3], round(1e3 * step["contact_forces"] / n, 4),
      round(1e3 * step["total"] / n, 4))
PY
  done
done | tee "$work/table.txt"
/usr/bin/python3 - "$work/table.txt" <<'PY'
import statistics, sys
rows = [l.split() for l in open(sys.argv[1])]
med = {b: statistics.median(float(r[2]) for r in rows if r[0] == b) for b in ("old", "new")}
for b in ("old", "new"):
    print(f"median, {b}: contact forces {med[b]:.4f} ms per step")
print(f"new / old: {med['new'] / med['old']:.4f}")
PY
