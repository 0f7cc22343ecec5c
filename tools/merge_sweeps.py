#!/usr/bin/python3
"""Merge coupled density sweeps into one (e.g. seeds 1-3 from one sweep, 4-5 from another):
OUT gets links to every member folder (renamed member_000, ...), sweep.csv and series.csv in the
format `fictio sweep` writes (mean, sample standard deviation, min, max of the settled height /
H_i per sphere.density; rho_s/rho_b with the nominal rho_b and with each run's measured one), then
the plots. rho_b comes from the sources: sweep.csv's columns, else each member's summary.json,
else (the nominal ratio of sweeps older than those columns) the source's series.csv; what none
of them holds is left empty. sweep.csv adds `bed_seed` after `seed`: each run's bed.seed (the
varied one, else the member's summary.json; one seed packs other beds on other CPUs), and
`repeat` counts the runs of each density.
Usage: merge_sweeps.py OUT SWEEP_DIR [SWEEP_DIR ...]"""
import csv
import json
import math
import os
import subprocess
import sys

KEY = "sphere.density"


def number(x):
    try:
        v = float(x)
    except (TypeError, ValueError):
        return None
    return v if math.isfinite(v) else None


def summary(member_dir):
    try:
        with open(os.path.join(member_dir, "summary.json")) as f:
            return json.load(f)
    except (OSError, ValueError):
        return {}


def stats(values):
    """mean, sample s.d., min, max of the finite values (nan, 0, nan, nan when none)"""
    v = [x for x in values if x is not None]
    if not v:
        return math.nan, 0.0, math.nan, math.nan
    mean = sum(v) / len(v)
    sd = math.sqrt(sum((x - mean) ** 2 for x in v) / (len(v) - 1)) if len(v) > 1 else 0.0
    return mean, sd, min(v), max(v)


def fmt(x):
    return "nan" if x is None or not math.isfinite(x) else f"{x:.6g}"


def main(out, sweeps):
    os.makedirs(out, exist_ok=True)
    rows = []
    for sw in sweeps:
        nominal_of = {}  # density -> nominal ratio, from the source's series.csv
        if os.path.exists(os.path.join(sw, "series.csv")):
            for s in csv.DictReader(open(os.path.join(sw, "series.csv"))):
                if KEY in s and number(s.get("rho_s_over_rho_b")) is not None:
                    nominal_of[s[KEY]] = float(s["rho_s_over_rho_b"])
        for m in csv.DictReader(open(os.path.join(sw, "sweep.csv"))):
            seed = m.get("run.seed") or m["seed"]
            src = os.path.join(os.path.abspath(sw), m["member"])
            summ = summary(src)
            # the bed: a varied bed.seed, else the member's own (its summary.json), else unknown
            bed_seed = m.get("bed.seed") or m.get("bed_seed") or \
                str(summ.get("parameters", {}).get("bed.seed", ""))
            rho_s = float(m[KEY])
            rho_b = number(m.get("bulk_density_kg_m3")) or number(summ.get("bulk_density_kg_m3"))
            rho_b_nominal = number(summ.get("nominal_bulk_density_kg_m3"))
            nominal = number(m.get("rho_s_over_rho_b")) or (rho_s / rho_b_nominal if rho_b_nominal else None) \
                or nominal_of.get(m[KEY])
            rows.append(dict(src=src, density=m[KEY], seed=seed, bed_seed=bed_seed,
                             h=m["settled_height_over_Hi"], rho_b=rho_b,
                             nominal=nominal, measured=rho_s / rho_b if rho_b else None, phase=m["final_phase"],
                             sim=m["simulated_time_s"], steps=m["gas_steps"], wall=m["wall_time_s"],
                             threads=m["threads"], trouble=m["trouble"]))
    seed_key = lambda x: (0, int(x)) if str(x).isdigit() else (1, str(x))  # noqa: E731
    rows.sort(key=lambda r: (float(r["density"]), seed_key(r["bed_seed"]), int(r["seed"])))
    with open(os.path.join(out, "sweep.csv"), "w") as f:
        f.write(f"member,repeat,seed,bed_seed,{KEY},settled_height_over_Hi,bulk_density_kg_m3,rho_s_over_rho_b,"
                "rho_s_over_rho_b_measured,final_phase,simulated_time_s,gas_steps,wall_time_s,threads,trouble\n")
        runs_of = {}  # density -> runs written so far (rows are sorted by density)
        for i, r in enumerate(rows):
            name = f"member_{i:03d}"
            link = os.path.join(out, name)
            if os.path.islink(link):
                os.remove(link)
            os.symlink(r["src"], link)
            repeat = runs_of.get(r["density"], 0)  # the n-th run of its density
            runs_of[r["density"]] = repeat + 1
            f.write(f"{name},{repeat},{r['seed']},{r['bed_seed']},{r['density']},{r['h']},"
                    f"{fmt(r['rho_b'])},"
                    f"{fmt(r['nominal'])},{fmt(r['measured'])},{r['phase']},{r['sim']},{r['steps']},"
                    f"{r['wall']},{r['threads']},{r['trouble']}\n")
    with open(os.path.join(out, "series.csv"), "w") as f:
        f.write(f"{KEY},rho_s_over_rho_b,runs,settled_height_over_Hi_mean,settled_height_over_Hi_std,"
                "settled_height_over_Hi_min,settled_height_over_Hi_max,rho_s_over_rho_b_measured_mean,"
                "rho_s_over_rho_b_measured_std,bulk_density_kg_m3_mean,nominal_bulk_density_kg_m3\n")
        for d in sorted({r["density"] for r in rows}, key=float):
            group = [r for r in rows if r["density"] == d]
            h = [number(r["h"]) for r in group if not r["trouble"]]
            mean, sd, lo, hi = stats(h)
            ratio, ratio_sd, _, _ = stats([r["measured"] for r in group])  # every run: rho_b is the loaded bed's
            rho_b, _, _, _ = stats([r["rho_b"] for r in group])
            nominal = group[0]["nominal"]
            f.write(f"{d},{fmt(nominal)},{len([x for x in h if x is not None])},{fmt(mean)},{fmt(sd)},{fmt(lo)},"
                    f"{fmt(hi)},{fmt(ratio)},{fmt(ratio_sd)},{fmt(rho_b)},"
                    f"{fmt(float(d) / nominal if nominal else None)}\n")
    subprocess.run(["/usr/bin/python3", os.path.join(os.path.dirname(os.path.abspath(__file__)), "plot_series.py"), out],
                   check=True)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2:])
