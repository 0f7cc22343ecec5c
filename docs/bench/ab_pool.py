#!/usr/bin/env python3
"""Rounds of docs/bench/bubbling_bed_ab.sh, one script's or several pooled.

    docs/bench/ab_pool.py [--base f795] [--label L ...] [--target R] ROWS.txt [ROWS.txt ...]

ROWS.txt is the rows file a run of bubbling_bed_ab.sh leaves in its WORKDIR (one line per run:
label, round, wall seconds per simulated second). Per file: each label's median and its number
of rounds; then, for each label against the base (--label, repeatable; by default every other
label of the file), over the rounds that hold both: the ratio of their medians, each round's
ratio base / label (its two runs ran minutes apart at most, so a drifting host hits both),
the rounds' geometric mean with its 95 % interval (Student's t on the logarithms), the median
round and (with --target) how many rounds reach that ratio. With several files, a pooled line
per label that every file compares, over all their rounds. The pooled interval takes the
rounds as independent; where the host's state differs between scripts, the scripts' own
figures spread more than that (see each file's line).
"""
import argparse
import math
import re
import statistics
import sys

# Student's t, two-sided 95 % (the 0.975 quantile), by degrees of freedom
T975 = {1: 12.706, 2: 4.303, 3: 3.182, 4: 2.776, 5: 2.571, 6: 2.447, 7: 2.365, 8: 2.306,
        9: 2.262, 10: 2.228, 11: 2.201, 12: 2.179, 13: 2.160, 14: 2.145, 15: 2.131, 16: 2.120,
        17: 2.110, 18: 2.101, 19: 2.093, 20: 2.086, 21: 2.080, 22: 2.074, 23: 2.069, 24: 2.064,
        25: 2.060, 26: 2.056, 27: 2.052, 28: 2.048, 29: 2.045, 30: 2.042, 40: 2.021, 60: 2.000,
        120: 1.980}
T975_INF = 1.960


def t975(df):
    if df in T975:
        return T975[df]
    known = sorted(T975)
    if df > known[-1]:  # towards the normal's 1.960, linear in 1/df
        return T975_INF + (T975[known[-1]] - T975_INF) * known[-1] / df
    hi = next(k for k in known if k > df)
    lo = max(k for k in known if k < df)
    w = (1 / df - 1 / hi) / (1 / lo - 1 / hi)  # linear in 1/df between the table's entries
    return T975[hi] + w * (T975[lo] - T975[hi])


def read_rows(path):
    """{label: {round: wall s per simulated s}}, labels in the file's order"""
    runs = {}
    with open(path) as f:
        for line in f:
            m = re.match(r"(\S+) round=(\d+) wall_s_per_simulated_s=([0-9.]+)", line)
            if m:
                runs.setdefault(m[1], {})[int(m[2])] = float(m[3])
    return runs


def plural(n, word):
    return f"{n} {word}" + ("" if n == 1 else "s")


def summary(ratios, target):
    n = len(ratios)
    logs = [math.log(x) for x in ratios]
    text = f"{plural(n, 'round')}, geometric mean {math.exp(statistics.fmean(logs)):.3f}"
    if n > 1:
        half = t975(n - 1) * statistics.stdev(logs) / math.sqrt(n)
        lo = math.exp(statistics.fmean(logs) - half)
        hi = math.exp(statistics.fmean(logs) + half)
        text += f" (95 % interval {lo:.3f}-{hi:.3f})"
    text += f", median round {statistics.median(ratios):.3f}"
    if target is not None:
        text += f", {sum(x >= target for x in ratios)} of {n} at {target:g} or above"
    return text


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("rows", nargs="+")
    ap.add_argument("--base", default="f795")
    ap.add_argument("--label", action="append", help="compare this label (repeatable)")
    ap.add_argument("--target", type=float, help="count the rounds at this ratio or above")
    a = ap.parse_args()
    pooled = {}  # label -> [ratios], [files that compare it]
    for path in a.rows:
        runs = read_rows(path)
        if not runs:
            sys.exit(f"{path}: no rows")
        print(path + ": " + "; ".join(
            f"{k} median {statistics.median(v.values()):.1f} s per simulated s"
            f" ({plural(len(v), 'round')})" for k, v in runs.items()))
        labels = a.label or [k for k in runs if k != a.base]
        for label in labels:
            if label == a.base:
                sys.exit(f"--label {label}: the base itself")
            both = sorted(set(runs.get(a.base, {})) & set(runs.get(label, {})))
            if not both:
                print(f"  {a.base} / {label}: no round holds both (left out)")
                continue
            base_t = [runs[a.base][r] for r in both]
            label_t = [runs[label][r] for r in both]
            ratios = [x / y for x, y in zip(base_t, label_t)]
            rs, files = pooled.setdefault(label, ([], []))
            rs += ratios
            files.append(path)
            by_medians = statistics.median(base_t) / statistics.median(label_t)
            print(f"  {a.base} / {label}: {by_medians:.2f} by the medians; per round"
                  f" {', '.join(f'{x:.2f}' for x in ratios)}")
            print(f"    {summary(ratios, a.target)}")
    if len(a.rows) > 1:
        for label, (rs, files) in pooled.items():
            if len(files) == len(a.rows):
                print(f"pooled {a.base} / {label}: {summary(rs, a.target)}")


if __name__ == "__main__":
    main()
