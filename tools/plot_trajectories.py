#!/usr/bin/python3
"""The spheres of one coupled run: height / H_i against time, one line per sphere.

    tools/plot_trajectories.py RUN_DIR OUT.png [--title TEXT]

Reads RUN_DIR/summary.json (H_i, each sphere's density ratio and settled height) and
RUN_DIR/trajectory_sphere<j>.csv; the gas-off time (end of the fluidize/defluidize phases) is
drawn as a dashed line.
"""
import argparse
import csv
import json
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("run")
    ap.add_argument("png")
    ap.add_argument("--title", default="")
    a = ap.parse_args()
    summary = json.load(open(os.path.join(a.run, "summary.json")))
    hi = summary["initial_bed_height_m"]
    fig, ax = plt.subplots(figsize=(8, 4.5))
    gas_off = None
    for j, sphere in enumerate(summary["spheres"]):
        path = os.path.join(a.run, sphere.get("trajectory_file") or f"trajectory_sphere{j}.csv")
        rows = list(csv.DictReader(open(path)))
        t = [float(r["t_s"]) for r in rows]
        z = [float(r["z_m"]) / hi for r in rows]
        ratio = sphere.get("density_over_nominal_bulk_density", sphere["density_over_bulk_density"])
        ax.plot(t, z, label=f"sphere {j}: ρ_s/ρ_b = {ratio:.2f}, settled {z[-1]:.3f} H_i")
        for r0, r1 in zip(rows, rows[1:]):
            if gas_off is None and r0["phase"] in ("fluidize", "defluidize") and r1["phase"] == "settle":
                gas_off = float(r1["t_s"])
    if gas_off is not None:
        ax.axvline(gas_off, color="grey", linestyle="--", linewidth=1)
        ax.text(gas_off, ax.get_ylim()[1], " gas off", va="top", color="grey", fontsize=8)
    ax.axhline(1.0, color="black", linewidth=0.6)
    ax.set_xlabel("t (s)")
    ax.set_ylabel("sphere centre height / H_i")
    ax.set_title(a.title or a.run)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(a.png, dpi=130)
    print(f"{a.png}: {len(summary['spheres'])} spheres, H_i = {hi:.4f} m")


if __name__ == "__main__":
    main()
