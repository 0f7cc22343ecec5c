#!/usr/bin/python3
"""Plots of the accuracy-vs-time study (docs/accuracy-vs-time.md).

usage: tools/plot_accuracy.py RESOLUTION_SWEEP_DIR BETA_SWEEP_DIR OUT_DIR
Reads each folder's sweep.csv (written by `fictio sweep`) and writes PNGs to OUT_DIR.
"""
import csv
import sys
from collections import defaultdict

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

D_S = 0.04
NU = 1.81e-5 / 1.205


def rows(folder):
    with open(f"{folder}/sweep.csv") as f:
        return list(csv.DictReader(f))


def fic_label(x):
    return {1.0: "d_p", 0.5: "d_p/2", 0.333: "d_p/3", 0.1: "d_p/10"}.get(round(float(x), 3), x)


def resolution_plots(folder, out):
    data = rows(folder)
    groups = defaultdict(lambda: defaultdict(list))  # Re -> d_fic -> [(res, F, wall)]
    for r in data:
        re = int(float(f"{float(r['gas.superficial_velocity']) * D_S / NU:.2g}"))
        res = D_S / float(r["grid.cell_size"])
        groups[re][float(r["fpm.d_fic_over_dp"])].append(
            (res, float(r["fluid_force_z_N"]), float(r["wall_time_s"])))
    res_values = sorted({D_S / float(r["grid.cell_size"]) for r in data})
    fig, axes = plt.subplots(1, len(groups), figsize=(6 * len(groups), 4.5))
    if len(groups) == 1:
        axes = [axes]
    for ax, re in zip(axes, sorted(groups, reverse=True)):
        for fic in sorted(groups[re], reverse=True):
            pts = sorted(groups[re][fic])
            ax.plot([p[0] for p in pts], [p[1] for p in pts], "o-", label=f"d_fic = {fic_label(fic)}")
        ax.set_xscale("log", base=2)
        ax.set_xticks(res_values, [f"{v:g}" for v in res_values])
        ax.set_xlabel("d_s / Δx")
        ax.set_ylabel("F_D (N)")
        ax.set_title(f"Fixed sphere in ideal bed, Re_s = {re}")
        ax.grid(alpha=0.3)
        ax.legend()
    fig.tight_layout()
    fig.savefig(f"{out}/force_vs_resolution.png", dpi=120)

    # wall time per resolution (median over d_fic and Re), and force vs time
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.5))
    cells = {}
    for r in data:
        cells[D_S / float(r["grid.cell_size"])] = int(r["cells"])
    for re in sorted(groups, reverse=True):
        for fic in sorted(groups[re], reverse=True):
            pts = sorted(groups[re][fic])
            axes[0].plot([cells[p[0]] for p in pts], [p[2] for p in pts], "o-",
                         label=f"Re_s={re}, d_fic={fic_label(fic)}")
            ref = pts[-1][1]
            axes[1].plot([p[2] for p in pts], [abs(p[1] - ref) / ref * 100 + 1e-3 for p in pts[:-1]] + [None],
                         "o-", label=f"Re_s={re}, d_fic={fic_label(fic)}")
    axes[0].set_xscale("log")
    axes[0].set_yscale("log")
    axes[0].set_xlabel("cells")
    axes[0].set_ylabel("wall time of the run (s), 2 threads")
    axes[0].set_title("What resolution costs")
    axes[0].grid(alpha=0.3, which="both")
    axes[0].legend(fontsize=7)
    axes[1].set_xscale("log")
    axes[1].set_yscale("log")
    axes[1].set_xlabel("wall time (s)")
    axes[1].set_ylabel("|F_D − F_D(finest)| / F_D(finest)  (%)")
    axes[1].set_title("Force error against cost")
    axes[1].grid(alpha=0.3, which="both")
    fig.tight_layout()
    fig.savefig(f"{out}/cost_vs_resolution.png", dpi=120)


def beta_plots(folder, out):
    data = sorted(rows(folder), key=lambda r: float(r["fpm.beta_inside_factor"]))
    f = [float(r["fpm.beta_inside_factor"]) for r in data]
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.5))
    axes[0].semilogx(f, [float(r["fluid_force_z_N"]) for r in data], "o-")
    axes[0].set_xlabel("β(α_s = 1) / β_Ergun(0.4, d_p)")
    axes[0].set_ylabel("F_D (N)")
    axes[0].set_title("Drag on the fixed sphere (§8.1 conditions, ideal bed)")
    axes[1].loglog(f, [max(float(r["max_uz_inside_over_u0"]), 1e-8) for r in data], "o-")
    axes[1].set_xlabel("β(α_s = 1) / β_Ergun(0.4, d_p)")
    axes[1].set_ylabel("max u_z inside / u0")
    axes[1].set_title("Gas penetration into the sphere")
    for ax in axes:
        ax.grid(alpha=0.3, which="both")
    fig.tight_layout()
    fig.savefig(f"{out}/beta_inside_factor.png", dpi=120)


if __name__ == "__main__":
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    resolution_plots(sys.argv[1], sys.argv[3])
    beta_plots(sys.argv[2], sys.argv[3])


def tables(res_folder, beta_folder):
    """Markdown tables of both sweeps (printed; docs/accuracy-vs-time.md quotes them)."""
    data = rows(res_folder)
    by = defaultdict(dict)
    res_values = sorted({round(D_S / float(r["grid.cell_size"])) for r in data})
    for r in data:
        re = int(float(f"{float(r['gas.superficial_velocity']) * D_S / NU:.2g}"))
        by[(re, float(r["fpm.d_fic_over_dp"]))][round(D_S / float(r["grid.cell_size"]))] = r
    out = ["| Re_s | d_fic | " + " | ".join(f"d_s/Δx = {v}: F_D (N), wall (s), iterations" for v in res_values)
           + " | spread of F_D |",
           "|---|---|" + "---|" * len(res_values) + "---|"]
    for (re, fic) in sorted(by, key=lambda k: (-k[0], -k[1])):
        cells = by[(re, fic)]
        forces = [float(cells[v]["fluid_force_z_N"]) for v in res_values]
        spread = (max(forces) - min(forces)) / forces[-1] * 100
        out.append(f"| {re} | {fic_label(fic)} | " + " | ".join(
            f"{float(cells[v]['fluid_force_z_N']):.4g}, {float(cells[v]['wall_time_s']):.3g}, {cells[v]['steps']}"
            for v in res_values) + f" | {spread:.1f} % |")
    out.append("")
    out.append("| β(α_s = 1) / β_Ergun(0.4, d_p) | F_D (N) | max u_z inside / u0 | iterations | wall (s) |")
    out.append("|---|---|---|---|---|")
    for r in sorted(rows(beta_folder), key=lambda r: float(r["fpm.beta_inside_factor"])):
        out.append(f"| {float(r['fpm.beta_inside_factor']):g} | {float(r['fluid_force_z_N']):.4f} | "
                   f"{float(r['max_uz_inside_over_u0']):.3g} | {r['steps']} | {float(r['wall_time_s']):.3g} |")
    return "\n".join(out)


if __name__ == "__main__" and len(sys.argv) == 4:
    text = tables(sys.argv[1], sys.argv[2])
    with open(f"{sys.argv[3]}/data/tables.md", "w") as f:
        f.write(text + "\n")
    print(text)
