#!/usr/bin/python3
"""Copy the results of a sweep's finished members into a lighter folder of the same sweep, for
docs/: each member's summary.json and its sphere trajectories, every Nth row (the first and the
last always kept); no snapshots, no fields, no particles. DST is a folder emitted by the same
`fictio sweep ... --emit slurm DST` command as SRC; a member is copied only when its scene.toml
in SRC resolves to the same keys as in DST (the files equal but for their header comments), so
a folder of another scene or other values is refused. "Finished": summary.json says done or
trouble. Members SRC has not finished are listed and left as they are in DST (results copied
there by hand stay). Then `fictio sweep --collect DST` makes sweep.csv, series.csv and the plots.
Usage: publish_sweep.py SRC DST [--every N] (N: 4 unless given)"""
import json
import os
import shutil
import sys


def keys_text(path):
    """scene.toml without its comment lines (the header names the folder and the command)"""
    with open(path) as f:
        return [line for line in f if not line.lstrip().startswith("#")]


def finished(member_dir):
    """a run that ended with its result: done, or stopped by numerical trouble (collect lists it)"""
    try:
        with open(os.path.join(member_dir, "summary.json")) as f:
            return json.load(f).get("status") in ("done", "trouble")
    except (OSError, ValueError):
        return False


def copy_every(src, dst, every):
    """the header, then rows 0, N, 2N, ... and the last row"""
    with open(src) as f:
        lines = f.readlines()
    header, rows = (lines[0], lines[1:]) if lines else ("", [])
    kept = rows[::every]
    if rows and (len(rows) - 1) % every != 0:
        kept.append(rows[-1])
    with open(dst + ".tmp", "w") as f:
        f.write(header)
        f.writelines(kept)
    os.replace(dst + ".tmp", dst)
    return len(rows), len(kept)


def main(argv):
    args = argv[1:]
    every = 4
    if "--every" in args:
        k = args.index("--every")
        try:
            every = int(args[k + 1])
        except (IndexError, ValueError):
            every = 0
        del args[k:k + 2]
        if every < 1:
            print("publish_sweep.py: --every expects an integer >= 1", file=sys.stderr)
            return 2
    if len(args) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    src, dst = args
    if not os.path.isdir(src) or not os.path.isdir(dst):
        print(f"publish_sweep.py: {src if not os.path.isdir(src) else dst}: not a folder",
              file=sys.stderr)
        return 2
    names = sorted(n for n in os.listdir(dst) if n.startswith("member_"))
    if not names:
        print(f"publish_sweep.py: {dst}: no member folders (emit the sweep into it first)",
              file=sys.stderr)
        return 2
    missing = []
    for name in names:
        s, d = os.path.join(src, name), os.path.join(dst, name)
        if not os.path.exists(os.path.join(d, "scene.toml")):
            print(f"publish_sweep.py: {d}/scene.toml: missing (emit the sweep into {dst})",
                  file=sys.stderr)
            return 2
        if not os.path.exists(os.path.join(s, "scene.toml")):
            missing.append(name)
            continue
        if keys_text(os.path.join(s, "scene.toml")) != keys_text(os.path.join(d, "scene.toml")):
            print(f"publish_sweep.py: {s}/scene.toml and {d}/scene.toml differ: not the same "
                  "member", file=sys.stderr)
            return 2
        if not finished(s):
            missing.append(name)
            continue
        shutil.copyfile(os.path.join(s, "summary.json"), os.path.join(d, "summary.json"))
        for f in sorted(os.listdir(s)):
            if f.startswith("trajectory") and f.endswith(".csv"):
                n, k = copy_every(os.path.join(s, f), os.path.join(d, f), every)
                print(f"{name}: summary.json, {f} ({k} of {n} rows)")
    if missing:
        print("not finished in " + src + ": " + ", ".join(missing))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
