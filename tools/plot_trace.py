#!/usr/bin/python3
"""One or more steps of a `fictio run --trace FILE` trace as a picture: a row per worker thread,
a bar per stage (start to end), the steps side by side.

    tools/plot_trace.py TRACE.json OUT.png [--steps FIRST LAST] [--title TEXT]

The trace is Chrome trace-event JSON (it opens in https://ui.perfetto.dev too); each event is
one stage of one step, with the step number in args.step. Stages nested in another (the DEM
sub-step's integration, contact_search, contact_forces inside `dem`) are drawn thinner, on top.
"""
import argparse
import json

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

NESTED = {"integration", "contact_search", "contact_forces"}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("trace")
    ap.add_argument("png")
    ap.add_argument("--steps", nargs=2, type=int, metavar=("FIRST", "LAST"))
    ap.add_argument("--title", default="")
    a = ap.parse_args()
    events = json.load(open(a.trace))["traceEvents"]
    steps = sorted({e["args"]["step"] for e in events})
    if not steps:
        raise SystemExit(f"{a.trace}: no events")
    first, last = a.steps if a.steps else (steps[len(steps) // 2], steps[len(steps) // 2])
    chosen = [e for e in events if first <= e["args"]["step"] <= last]
    if not chosen:
        raise SystemExit(f"{a.trace}: no events in steps {first}..{last} (it has {steps[0]}..{steps[-1]})")
    t0 = min(e["ts"] for e in chosen)
    threads = sorted({e["tid"] for e in chosen})
    names = sorted({e["name"] for e in chosen if e["name"] not in NESTED}) + sorted(
        {e["name"] for e in chosen if e["name"] in NESTED})
    colours = {n: plt.cm.tab20(i % 20) for i, n in enumerate(names)}
    fig, ax = plt.subplots(figsize=(12, 1.6 + 0.6 * len(threads)))
    for e in sorted(chosen, key=lambda e: e["name"] in NESTED):
        row = threads.index(e["tid"])
        nested = e["name"] in NESTED
        h = 0.35 if nested else 0.8
        ax.broken_barh([((e["ts"] - t0) / 1e3, e["dur"] / 1e3)], (row - h / 2, h),
                       facecolors=colours[e["name"]], edgecolor="black", linewidth=0.3)
    ax.set_yticks(range(len(threads)))
    ax.set_yticklabels([f"thread {t}" for t in threads])
    ax.set_xlabel("wall time (ms)")
    span = f"step {first}" if first == last else f"steps {first}-{last}"
    ax.set_title(a.title or f"{a.trace}: {span}")
    handles = [plt.Rectangle((0, 0), 1, 1, color=colours[n]) for n in names]
    ax.legend(handles, names, loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8,
              frameon=False, title="stage (thin: within dem)", title_fontsize=8)
    fig.tight_layout()
    fig.savefig(a.png, dpi=130)
    total = {}
    for e in chosen:
        total[e["name"]] = total.get(e["name"], 0.0) + e["dur"] / 1e3
    print(f"{a.png}: {span}, " + ", ".join(f"{n} {total[n]:.2f} ms" for n in names))


if __name__ == "__main__":
    main()
