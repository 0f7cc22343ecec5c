#!/usr/bin/env python3
"""A packed-bed file (.fbed) of version 2 rewritten as version 1 (no species bytes: every
particle species 0), for benchmarks against builds older than the species (commit f795e73 and
before), which read version 1 only. Same positions, radii, densities and springs, bit for bit.
    docs/bench/bed_to_v1.py IN.fbed OUT.fbed
"""
import sys

src, dst = sys.argv[1], sys.argv[2]
data = open(src, "rb").read()
head_end = data.index(b"\ndata\n") + len(b"\ndata\n")
header = data[:head_end].decode().split("\n")
if header[0] == "fictio-bed 1":
    open(dst, "wb").write(data)
    sys.exit(0)
if header[0] != "fictio-bed 2":
    sys.exit(f"{src}: not a version 1 or 2 packed-bed file")
n = next(int(l.split()[1]) for l in header if l.startswith("particles "))
species = data[head_end + 40 * n: head_end + 41 * n]
if any(species):
    sys.exit(f"{src}: particles of several species cannot be written as version 1")
header[0] = "fictio-bed 1"
body = data[head_end: head_end + 40 * n] + data[head_end + 41 * n:]
open(dst, "wb").write("\n".join(header).encode() + body)
