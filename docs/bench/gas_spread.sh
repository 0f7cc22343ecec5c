#!/usr/bin/env bash
# What a change of the gas solver moves, against the spread that run.tolerance already makes:
# the quick coupled scene (cases/bubbling_bed_sphere_quick.toml, pack cached in runs/cache/)
# fluidized 0.2 s by REF at tolerance 1e-4 and 1e-5 and by NEW at 1e-4; over 0.1–0.2 s the
# sphere's height and the bed pressure drop (history.csv inlet_pressure_Pa) of each run against
# REF at 1e-4: mean and largest |Δz|, mean Δp and its RMS difference, outer iterations per step.
#   docs/bench/gas_spread.sh REF_BINARY NEW_BINARY
set -eu
REF=$1; NEW=$2
WORK=${WORKDIR:-/tmp/fictio_gas_spread}
mkdir -p "$WORK"
run() {  # label binary tolerance
  # (time.overlap=false: the sequential coupling its recorded figures ran with)
  nice "$2" run cases/bubbling_bed_sphere_quick.toml --set run.end_time=0.2 \
    --set run.tolerance="$3" --set time.overlap=false \
    --set output.fields=false --set output.particles=false --set output.interval=0 \
    --threads 2 --quiet --overwrite --out "$WORK/$1"
}
run ref_1e-4 "$REF" 1e-4
run ref_1e-5 "$REF" 1e-5
run new_1e-4 "$NEW" 1e-4
/usr/bin/python3 - "$WORK" <<'PY'
import csv, math, sys
work = sys.argv[1]
def load(label):
    tr = [r for r in csv.DictReader(open(f"{work}/{label}/trajectory_sphere0.csv"))
          if 0.1 <= float(r["t_s"]) <= 0.2 + 1e-9]
    hi = [r for r in csv.DictReader(open(f"{work}/{label}/history.csv"))
          if 0.1 <= float(r["t_s"]) <= 0.2 + 1e-9]
    return ([float(r["z_m"]) for r in tr], [float(r["inlet_pressure_Pa"]) for r in hi],
            sum(int(r["outer_iterations"]) for r in hi) / len(hi))
z0, p0, o0 = load("ref_1e-4")
print(f"ref_1e-4: mean z {1e3 * sum(z0) / len(z0):.3f} mm, mean dp {sum(p0) / len(p0):.2f} Pa, "
      f"outer/step {o0:.3f}")
for label in ("ref_1e-5", "new_1e-4"):
    z, p, o = load(label)
    dz = [abs(a - b) for a, b in zip(z, z0)]
    dp = [a - b for a, b in zip(p, p0)]
    print(f"{label} vs ref_1e-4: mean |dz| {1e3 * sum(dz) / len(dz):.4f} mm, max |dz| "
          f"{1e3 * max(dz):.4f} mm, mean dp {sum(p) / len(p):.2f} Pa "
          f"(diff {sum(dp) / len(dp):+.3f}), "
          f"rms dp diff {math.sqrt(sum(x * x for x in dp) / len(dp)):.3f} Pa, "
          f"outer/step {o:.3f}")
PY
