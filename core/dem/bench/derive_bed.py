#!/usr/bin/env python3
"""Derive benchmark beds from one packed fictio bed (fictio-bed 1 format) without re-packing.

  derive_bed.py IN.fbed OUT.fbed N [--tile-x K]

N <= n_in: keeps the N lowest particles (a packed bed with its top layers removed).
--tile-x K: K copies side by side along x in a box K times as wide (run the scene with
           --set grid.box=[K Lx, Ly, Lz]); each copy was packed against flat walls, so the
           copies meet flat face to flat face (where each had its wall) and the bed stays at rest; the N
           lowest particles are kept. The way to a settled bed of any N without re-packing.
N >  n_in: stacks copies of the bed on top of each other (each shifted up by the bed top plus
           1 µm, so that no two overlap) and keeps the N lowest particles; the copies settle
           onto each other in the first dense-bed steps (a dense bed, not a re-packed one).
"""
import sys
from array import array

src, dst, n = sys.argv[1], sys.argv[2], int(sys.argv[3])
tile = int(sys.argv[5]) if len(sys.argv) > 5 and sys.argv[4] == "--tile-x" else 0
with open(src, "rb") as f:
    header = []
    while True:
        line = f.readline().decode()
        if line.strip() == "data":
            break
        header.append(line.rstrip("\n"))
    count = int(next(l.split()[1] for l in header if l.startswith("particles")))
    flat = array("d")
    flat.frombytes(f.read(count * 5 * 8))
rec = [flat[5 * i:5 * i + 5] for i in range(count)]
box = [float(v) for v in next(l for l in header if l.startswith("box")).split()[1:]]
top = max(r[2] + r[3] for r in rec)
out, k = [], 0
if tile:
    for k in range(tile):
        out += [array("d", (r[0] + k * box[0], r[1], r[2], r[3], r[4])) for r in rec]
    box[0] = tile * box[0]
    k = tile
    if len(out) < n:
        sys.exit("not enough particles in %d tiles" % tile)
while len(out) < n:
    out += [array("d", (r[0], r[1], r[2] + k * (top + 1e-6), r[3], r[4])) for r in rec]
    k += 1
out.sort(key=lambda r: r[2])
out = out[:n]
new_top = max(r[2] + r[3] for r in out)
if new_top > box[2]:
    sys.exit("derived bed does not fit the box")
with open(dst, "wb") as f:
    f.write(("fictio-bed 1\nparticles %d\nbox %r %r %r\nderived_from %s (%d copies)\ndata\n" % (n, box[0], box[1], box[2], src, k)).encode())
    for r in out:
        f.write(r.tobytes())
print("wrote %s: %d particles, top %.4f m, %d copies" % (dst, n, new_top, k))
