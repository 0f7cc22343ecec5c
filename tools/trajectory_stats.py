#!/usr/bin/python3
"""What each sphere did in the runs of a coupled sweep, as one Markdown table (stdout), read from
each member's summary.json and trajectory_sphere0.csv (every Nth row is enough):
  rho_s/rho_b   the sphere's density over the run's measured bulk density
  H_i, rho_b    the run's initial bed height and measured bulk density
  mean, min, max  height / H_i while fluidized, from t = T0 (0.3 s unless --from) to the gas stop
  period        the mean time between the height's upward crossings of its fluidized mean
                (crossings closer than 0.1 s to the previous one are taken for noise)
  floor from    the first time after which the sphere's bottom stays within 2 d_p of the floor
                until the gas stops ("-": it does not)
  settled       summary.json's settled_height_over_Hi; and the sphere's speed when the run ended
Usage: trajectory_stats.py SWEEP_DIR [--from T0]"""
import csv
import json
import math
import os
import sys


def load(member_dir):
    with open(os.path.join(member_dir, "summary.json")) as f:
        s = json.load(f)
    with open(os.path.join(member_dir, "trajectory_sphere0.csv")) as f:
        rows = list(csv.DictReader(f))
    return s, rows


def stats(s, rows, t0):
    H = s["initial_bed_height_m"]
    sphere = s["spheres"][0]
    p = s["parameters"]
    radius = 0.5 * p["sphere.diameter"]
    d_p = p["bed.particle_diameter"]
    fl = [r for r in rows if r["phase"] == "fluidize"]
    t_end = float(fl[-1]["t_s"]) if fl else 0.0
    t = [float(r["t_s"]) for r in fl if float(r["t_s"]) >= t0]
    h = [float(r["z_m"]) / H for r in fl if float(r["t_s"]) >= t0]
    out = {"rho": sphere["density_over_bulk_density"], "H": H, "rho_b": s["bulk_density_kg_m3"]}
    if h:
        mean = sum(h) / len(h)
        out.update(mean=mean, min=min(h), max=max(h))
        ups = []
        for k in range(1, len(h)):
            if h[k - 1] < mean <= h[k] and (not ups or t[k] - ups[-1] > 0.1):
                ups.append(t[k])
        out["period"] = (ups[-1] - ups[0]) / (len(ups) - 1) if len(ups) >= 2 else None
    on_floor = None
    for r in reversed(fl):
        if float(r["z_m"]) - radius > 2.0 * d_p:
            break
        on_floor = float(r["t_s"])
    out["floor"] = on_floor if on_floor is not None and on_floor < t_end else None
    out["settled"] = sphere["settled_height_over_Hi"]
    out["speed"] = math.sqrt(sum(v * v for v in sphere["final_velocity_m_per_s"]))
    return out


def main(argv):
    args = argv[1:]
    t0 = 0.3
    if "--from" in args:
        k = args.index("--from")
        t0 = float(args[k + 1])
        del args[k:k + 2]
    if len(args) != 1:
        print(__doc__, file=sys.stderr)
        return 2
    sweep = args[0]
    print("| member | ρ_s/ρ_b | bed seed | H_i (m) | ρ_b (kg/m³) | mean / H_i | min | max "
          "| period (s) | on the floor from (s) | settled / H_i | final speed (cm/s) |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    f = lambda x, fmt: "–" if x is None else fmt.format(x)  # noqa: E731
    for name in sorted(n for n in os.listdir(sweep) if n.startswith("member_")):
        d = os.path.join(sweep, name)
        try:
            s, rows = load(d)
            o = stats(s, rows, t0)
        except (OSError, ValueError, KeyError, IndexError, TypeError) as e:
            print(f"trajectory_stats.py: {name} left out ({type(e).__name__}: {e})",
                  file=sys.stderr)
            continue
        print(f"| {name} | {f(o['rho'], '{:.3f}')} | {s['parameters']['bed.seed']} "
              f"| {o['H']:.4f} | {f(o['rho_b'], '{:.1f}')} | {f(o.get('mean'), '{:.3f}')} "
              f"| {f(o.get('min'), '{:.3f}')} | {f(o.get('max'), '{:.3f}')} "
              f"| {f(o.get('period'), '{:.2f}')} | {f(o['floor'], '{:.2f}')} "
              f"| {f(o['settled'], '{:.3f}')} | {f(100 * o['speed'], '{:.1f}')} |")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
