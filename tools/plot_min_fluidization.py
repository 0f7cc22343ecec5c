#!/usr/bin/python3
"""Bed pressure drop against superficial velocity of a ramped run (cases/min_fluidization.toml),
with the bed weight per area and u_mf from summary.json.  Usage: plot_min_fluidization.py RUN_DIR [PNG]"""
import csv
import json
import os
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt


def main(run, png):
    rows = list(csv.DictReader(open(os.path.join(run, "history.csv"))))
    summ = json.load(open(os.path.join(run, "summary.json")))
    par = summ["parameters"]
    u = [float(r["superficial_velocity_m_per_s"]) for r in rows if r["phase"] == "fluidize"]
    dp = [float(r["inlet_pressure_Pa"]) for r in rows if r["phase"] == "fluidize"]
    box = par["grid.box"]
    weight = par["bed.particle_density"] * summ["solids_volume_m3"]["start"] * 9.81 / (box[0] * box[1])
    fig, ax = plt.subplots(figsize=(6, 4.2))
    ax.plot(u, dp, lw=0.8, label="bed pressure drop (bottom cell layer)")
    ax.axhline(weight, color="k", ls="--", lw=1, label=f"bed weight / area = {weight:.0f} Pa")
    umf = summ.get("u_mf_m_per_s")
    if umf and umf > 0:
        ax.axvline(umf, color="tab:red", lw=1, label=f"u_mf = {umf:.3f} m/s")
    ax.set_xlabel("superficial velocity u0 [m/s]")
    ax.set_ylabel("Δp [Pa]")
    ax.set_title(f"{summ['particles']} particles, ramp over {par['phases.fluidize']} s")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(png, dpi=130)
    print(png)


if __name__ == "__main__":
    run = sys.argv[1]
    main(run, sys.argv[2] if len(sys.argv) > 2 else os.path.join(run, "min_fluidization.png"))
