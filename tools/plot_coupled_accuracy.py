#!/usr/bin/python3
"""What accuracy costs in the coupled run: the study of docs/bench/coupled_accuracy.sh.

usage: tools/plot_coupled_accuracy.py STUDY_DIR
Reads every run folder NAME_bedSEED/ (summary.json, history.csv, trajectory_sphere0.csv) and
writes STUDY_DIR/study.csv (one row per run) and STUDY_DIR/coupled_accuracy.png: per setting,
the settled height, the sphere's mean height while fluidized, the bed pressure drop, the bubble
fraction (mean over time) and the wall time, each bed a point and the beds' mean a bar.
While fluidized means from 0.2 s (the start-up) to the end of phases.fluidize.
"""
import csv
import glob
import json
import os
import statistics
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

T0 = 0.2  # s: the bed's start-up is left out of the time means

ORDER = ["default", "tolerance 1e-4", "tolerance 1e-3", "tolerance 3e-3", "tolerance 1e-2",
         "explicit coupling", "corrected explicit coupling", "tolerance 1e-5",
         "substeps 1",
         "substeps 2", "substeps 7", "subdivisions 4", "subdivisions 16", "cell 2.78 mm"]


def read_csv(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def run_row(folder):
    path = os.path.join(folder, "summary.json")
    if not os.path.exists(path):  # a run still going, or one that never started
        return None
    s = json.load(open(path))
    if s.get("status") != "done":
        return None
    name, bed = os.path.basename(folder).rsplit("_bed", 1)
    h_i = s["initial_bed_height_m"]
    fluidize = float(s["parameters"]["phases.fluidize"])
    hist = [r for r in read_csv(os.path.join(folder, "history.csv"))
            if T0 <= float(r["t_s"]) <= fluidize]
    traj = [r for r in read_csv(os.path.join(folder, "trajectory_sphere0.csv"))
            if T0 <= float(r["t_s"]) <= fluidize]
    bubbles = [float(r["bubble_fraction"]) for r in hist]
    return {
        "setting": name.replace("_", " ").replace("2 78 mm", "2.78 mm"),
        "bed": int(bed),
        "settled_height_over_Hi": s["spheres"][0]["settled_height_over_Hi"],
        "mean_height_over_Hi": statistics.fmean(float(r["z_m"]) for r in traj) / h_i,
        "bed_pressure_drop_Pa": statistics.fmean(float(r["inlet_pressure_Pa"]) for r in hist),
        "bubble_fraction_mean": statistics.fmean(bubbles),
        "bubble_fraction_sd": statistics.pstdev(bubbles),
        "outer_iterations_mean": statistics.fmean(float(r["outer_iterations"]) for r in hist),
        "wall_time_s": s["wall_time_s"],
        "gas_steps": s["gas_steps"],
    }


def main(study):
    rows = [r for f in sorted(glob.glob(os.path.join(study, "*_bed*"))) if os.path.isdir(f)
            for r in [run_row(f)] if r]
    if not rows:
        sys.exit(f"{study}: no finished runs")
    with open(os.path.join(study, "study.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(sorted(rows, key=lambda r: (r["setting"], r["bed"])))
    settings = [s for s in ORDER if any(r["setting"] == s for r in rows)]
    settings += sorted({r["setting"] for r in rows} - set(settings))
    panels = [("settled_height_over_Hi", "settled height / H_i"),
              ("mean_height_over_Hi", "mean height while fluidized / H_i"),
              ("bed_pressure_drop_Pa", "bed pressure drop [Pa]"),
              ("bubble_fraction_mean", "bubble fraction (ε > 0.8, below the surface)"),
              ("outer_iterations_mean", "SIMPLE iterations per gas step"),
              ("wall_time_s", "wall time [s]")]
    fig, axes = plt.subplots(len(panels), 1, figsize=(8, 2.2 * len(panels)), sharex=True)
    x = range(len(settings))
    for ax, (key, label) in zip(axes, panels):
        means = []
        for i, s in enumerate(settings):
            v = [r[key] for r in rows if r["setting"] == s]
            ax.plot([i] * len(v), v, "o", color="tab:blue", ms=4)
            means.append(statistics.fmean(v))
        if key == "wall_time_s":
            ax.bar(x, means, color="tab:blue", alpha=0.25)
        else:  # the beds' mean as a bar across, not a column from an axis that is not 0
            ax.plot(x, means, "_", color="tab:blue", ms=22, mew=2)
        base = [r[key] for r in rows if r["setting"] == "default"]
        if len(base) > 1:  # the defaults' bed-to-bed spread
            ax.axhspan(min(base), max(base), color="tab:orange", alpha=0.2, lw=0)
        ax.set_ylabel(label, fontsize=8)
        lo = min(min(r[key] for r in rows), 0 if key == "wall_time_s" else 1e300)
        hi = max(r[key] for r in rows)
        ax.set_ylim(lo - 0.1 * (hi - lo + 1e-12), hi + 0.1 * (hi - lo + 1e-12))
    axes[-1].set_xticks(list(x), settings, rotation=30, ha="right", fontsize=8)
    axes[0].set_title("quick scene, ρ_s/ρ_b = 1: one setting changed at a time "
                      "(points: beds; band: the defaults' bed-to-bed range)", fontsize=9)
    fig.tight_layout()
    fig.savefig(os.path.join(study, "coupled_accuracy.png"), dpi=110)
    print(f"{study}/study.csv, {study}/coupled_accuracy.png: {len(rows)} runs")


if __name__ == "__main__":
    main(sys.argv[1])
