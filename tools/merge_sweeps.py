#!/usr/bin/python3
"""Merge coupled density sweeps into one (e.g. seeds 1-3 from one sweep, 4-5 from another):
OUT gets links to every member folder (renamed member_000, ...), sweep.csv and series.csv in the
format `fictio sweep` writes (mean, sample standard deviation, min, max of the settled height /
H_i per sphere.density; rho_s/rho_b with the paper's 1530 kg/m3), then the plots.
Usage: merge_sweeps.py OUT SWEEP_DIR [SWEEP_DIR ...]"""
import csv
import math
import os
import subprocess
import sys

KEY = "sphere.density"


def main(out, sweeps):
    os.makedirs(out, exist_ok=True)
    rows = []
    for sw in sweeps:
        for m in csv.DictReader(open(os.path.join(sw, "sweep.csv"))):
            seed = m.get("run.seed") or m["seed"]
            rows.append(dict(src=os.path.join(os.path.abspath(sw), m["member"]), density=m[KEY], seed=seed,
                             h=m["settled_height_over_Hi"], phase=m["final_phase"], sim=m["simulated_time_s"],
                             steps=m["gas_steps"], wall=m["wall_time_s"], threads=m["threads"], trouble=m["trouble"]))
    rows.sort(key=lambda r: (float(r["density"]), int(r["seed"])))
    with open(os.path.join(out, "sweep.csv"), "w") as f:
        f.write(f"member,repeat,seed,{KEY},settled_height_over_Hi,final_phase,simulated_time_s,gas_steps,wall_time_s,threads,trouble\n")
        for i, r in enumerate(rows):
            name = f"member_{i:03d}"
            link = os.path.join(out, name)
            if os.path.islink(link):
                os.remove(link)
            os.symlink(r["src"], link)
            f.write(f"{name},{int(r['seed']) - 1},{r['seed']},{r['density']},{r['h']},{r['phase']},{r['sim']},{r['steps']},"
                    f"{r['wall']},{r['threads']},{r['trouble']}\n")
    with open(os.path.join(out, "series.csv"), "w") as f:
        f.write(f"{KEY},rho_s_over_rho_b,runs,settled_height_over_Hi_mean,settled_height_over_Hi_std,"
                "settled_height_over_Hi_min,settled_height_over_Hi_max\n")
        for d in sorted({r["density"] for r in rows}, key=float):
            h = [float(r["h"]) for r in rows if r["density"] == d and not r["trouble"] and r["h"] not in ("", "nan")]
            mean = sum(h) / len(h)
            sd = math.sqrt(sum((x - mean) ** 2 for x in h) / (len(h) - 1)) if len(h) > 1 else 0.0
            f.write(f"{d},{float(d) / 1530.0:.6g},{len(h)},{mean:.6g},{sd:.6g},{min(h):.6g},{max(h):.6g}\n")
    subprocess.run(["/usr/bin/python3", os.path.join(os.path.dirname(os.path.abspath(__file__)), "plot_series.py"), out],
                   check=True)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2:])
