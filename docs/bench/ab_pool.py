#!/usr/bin/env python3
"""Rounds of docs/bench/bubbling_bed_ab.sh, one script's or several pooled.

    docs/bench/ab_pool.py [--base f795] [--label new] [--target R] ROWS.txt [ROWS.txt ...]

ROWS.txt is the rows file a run of bubbling_bed_ab.sh leaves in its WORKDIR. Each round's
ratio is base / label of the wall seconds per simulated second of the two runs of that round
(minutes apart at most, so a drifting host hits both). Prints, per file, both labels' medians
and their ratio, and for each file and for all files together: the rounds' ratios, their
geometric mean with its 95 % interval (Student's t on the logarithms), the median round, and
(with --target) how many rounds reach that ratio. A round without both labels is left out.
"""
import argparse
import math
import re
import statistics

# Student's t, two-sided 95 % (the 0.975 quantile), by degrees of freedom
T975 = {1: 12.706, 2: 4.303, 3: 3.182, 4: 2.776, 5: 2.571, 6: 2.447, 7: 2.365, 8: 2.306,
        9: 2.262, 10: 2.228, 11: 2.201, 12: 2.179, 13: 2.160, 14: 2.145, 15: 2.131, 16: 2.120,
        17: 2.110, 18: 2.101, 19: 2.093, 20: 2.086, 21: 2.080, 22: 2.074, 23: 2.069, 24: 2.064,
        25: 2.060, 26: 2.056, 27: 2.052, 28: 2.048, 29: 2.045, 30: 2.042, 40: 2.021, 60: 2.000,
        120: 1.980}


def t975(df):
    if df in T975:
        return T975[df]
    known = sorted(T975)
    if df > known[-1]:
        return 1.960
    hi = next(k for k in known if k > df)
    lo = max(k for k in known if k < df)
    # linear in 1/df between the table's entries
    w = (1 / df - 1 / hi) / (1 / lo - 1 / hi)
    return T975[hi] + w * (T975[lo] - T975[hi])


def read_rows(path):
    """{label: {round: wall s per simulated s}}"""
    runs = {}
    for line in open(path):
        m = re.match(r"(\S+) round=(\d+) wall_s_per_simulated_s=([0-9.]+)", line)
        if m:
            runs.setdefault(m[1], {})[int(m[2])] = float(m[3])
    return runs


def rounds(runs, base, label):
    a, b = runs.get(base, {}), runs.get(label, {})
    return [a[r] / b[r] for r in sorted(b) if r in a]


def summary(ratios, target):
    n = len(ratios)
    logs = [math.log(x) for x in ratios]
    geo = math.exp(statistics.fmean(logs))
    text = f"{n} rounds, geometric mean {geo:.2f}"
    if n > 1:
        half = t975(n - 1) * statistics.stdev(logs) / math.sqrt(n)
        lo, hi = math.exp(statistics.fmean(logs) - half), math.exp(statistics.fmean(logs) + half)
        text += f" (95 % interval {lo:.2f}-{hi:.2f})"
    text += f", median {statistics.median(ratios):.2f}"
    if target is not None:
        text += f", {sum(x >= target for x in ratios)} of {n} at {target:g} or above"
    return text


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("rows", nargs="+")
    ap.add_argument("--base", default="f795")
    ap.add_argument("--label", default="new")
    ap.add_argument("--target", type=float, help="count the rounds at this ratio or above")
    a = ap.parse_args()
    pooled = []
    for path in a.rows:
        runs = read_rows(path)
        r = rounds(runs, a.base, a.label)
        if not r:
            raise SystemExit(f"{path}: no round with both {a.base!r} and {a.label!r}")
        pooled += r
        med = {k: statistics.median(runs[k].values()) for k in (a.base, a.label)}
        print(f"{path}: medians {a.base} {med[a.base]:.1f}, {a.label} {med[a.label]:.1f} s per"
              f" simulated s, {a.base} / {a.label} {med[a.base] / med[a.label]:.2f} by the medians;"
              f" per round {', '.join(f'{x:.2f}' for x in r)}: {summary(r, a.target)}")
    if len(a.rows) > 1:
        print(f"pooled: {summary(pooled, a.target)}")


if __name__ == "__main__":
    main()
