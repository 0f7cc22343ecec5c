#!/usr/bin/env bash
# `fictio pack` of cases/dem_small_bed.toml (4,000 glass particles, d_p = 2.3 mm, in a 35 mm
# box; ~4 s): exit 0 (settled), packed_bed.fbed complete (header count = the scene's
# bed.particle_count, size = header + records), every particle in the box, the metrics of
# summary.json equal a brute-force evaluation from the file, the packing fraction within the
# range of random packings of spheres, and a second pack of the same scene (on one thread
# instead of two) writes the same file byte for byte (docs/dem-engine.md, "Packing" and
# "Parallelism": seeded by bed.seed; 1 and 2 threads give the same bed bit for bit).
# The bed is left in OUT (argument 3) for the tests that load it (ctest fixture dem_bed).
set -eu
FICTIO=$1; SRC=$2; OUT=$3
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
rm -rf "$OUT"
scene="$SRC/cases/dem_small_bed.toml"
rc=0
"$FICTIO" pack "$scene" --threads 2 --quiet --out "$OUT" 2> "$tmp/log" || rc=$?
[ $rc -eq 0 ] || { cat "$tmp/log"; echo "FAIL: pack exit status $rc (4: not settled)"; exit 1; }
/usr/bin/python3 - "$OUT" <<'EOF'
import json, math, os, struct, sys
out = sys.argv[1]
s = json.load(open(os.path.join(out, "summary.json")))
path = os.path.join(out, "packed_bed.fbed")
raw = open(path, "rb").read()
end = raw.index(b"\ndata\n") + len(b"\ndata\n")
header = {}
for line in raw[:end].decode().splitlines():
    k, _, v = line.partition(" ")
    header[k] = v
fails = []
def check(ok, what):
    if not ok: fails.append(what)

# complete: the header's counts and the file's size agree, N = the scene's particle count
n = int(header["particles"]); m = int(header.get("histories", "0"))
count = int(s["keys"]["bed.particle_count"]["value"])
check(header.get("fictio-bed") == "2", "format line")
check(n == count == s["particles"] == 4000, "particles: file %d, scene %d, summary %s" % (n, count, s["particles"]))
# version 2: 40-byte records, then one species byte per particle, then the histories
check(len(raw) == end + 41 * n + 20 * m, "file size %d, expected %d" % (len(raw), end + 41 * n + 20 * m))
check(raw[end + 40 * n:end + 41 * n] == bytes(n), "species: expected 0 for every particle")
check(m == s["contact_histories"] and m > 0, "histories: file %d, summary %s" % (m, s["contact_histories"]))
box = [float(v) for v in header["box"].split()]
check(box == [0.035, 0.035, 0.12], "box %s" % box)
rec = struct.unpack_from("<%dd" % (5 * n), raw, end)
p = [rec[5 * i:5 * i + 5] for i in range(n)]

# every particle in the box: walls x0 x1 y0 y1 z0, open top. Soft contacts overlap a wall: the
# floor carries the bed's weight, 4000 m g = 0.62 N, on ~190 particles (a layer of 15 x 15 at
# ~0.85 coverage): 3.3e-3 N / k_n (800 N/m) = 4 um on average; force chains carry up to ~5 times
# the mean (exponential force tail: Mueth, Jaeger & Nagel, Phys. Rev. E 57, 3164 (1998)), ~20 um.
# Allowed: 0.05 r = 57 um, the centre strictly inside
r = 1.15e-3
tol = 0.05 * r
for i, (x, y, z, ri, rho) in enumerate(p):
    if not (ri == r and rho == 2500.0):
        fails.append("particle %d: radius %g, density %g" % (i, ri, rho)); break
    if not (0 < x < box[0] and 0 < y < box[1] and 0 < z < box[2] and x - ri >= -tol and
            x + ri <= box[0] + tol and y - ri >= -tol and y + ri <= box[1] + tol and z - ri >= -tol):
        fails.append("particle %d at (%g, %g, %g) outside the box" % (i, x, y, z)); break
check(s["particles_outside_box"] == 0, "particles_outside_box %s" % s["particles_outside_box"])
for k in range(m):
    a, b = struct.unpack_from("<2I", raw, end + 41 * n + 20 * k)
    wall = b >= 0xFFFFFF00
    if a >= n or (not wall and (b >= n or b == a)) or (wall and b - 0xFFFFFF00 >= 6):
        fails.append("history %d names (%d, %d)" % (k, a, b)); break

# the metrics, brute force from the file (core/dem/packing.hpp): H = 99.5th percentile of z + r,
# packing fraction = solid volume of the centres in [0.2 H, 0.7 H] over the slab volume
top = sorted(z + ri for (_, _, z, ri, _) in p)
H = top[min(n - 1, int(0.995 * n))]
vol = sum(4 / 3 * math.pi * ri ** 3 for (_, _, z, ri, _) in p if 0.2 * H <= z < 0.7 * H)
phi = vol / (box[0] * box[1] * 0.5 * H)
check(abs(s["bed_height_m"] - H) <= 1e-9 * H, "bed_height_m %s, from the file %s" % (s["bed_height_m"], H))
check(abs(float(header["bed_height_m"]) - H) <= 1e-6, "header bed_height_m %s" % header["bed_height_m"])
check(abs(s["packing_fraction"] - phi) <= 1e-8 * phi, "packing_fraction %s, from the file %s" % (s["packing_fraction"], phi))
# random packings of equal spheres lie between random loose packing, 0.555 (Onoda & Liniger,
# Phys. Rev. Lett. 64, 2727 (1990)) and random close packing, 0.637 (Scott & Kilgour, J. Phys.
# D 2, 863 (1969)); the 15 d_p box's walls loosen the bed, so its value is near the lower end
check(0.555 <= phi <= 0.637, "packing fraction %.4f outside [0.555, 0.637]" % phi)
# settled: KE / N below pack.kinetic_energy_per_particle
threshold = float(s["keys"]["pack.kinetic_energy_per_particle"]["value"])
check(s["pack"]["settled"] is True and s["kinetic_energy_J"] / n < threshold,
      "not settled: KE/N = %s J, threshold %s" % (s["kinetic_energy_J"] / n, threshold))
if fails: sys.exit("FAIL: " + "; ".join(fails))
print("ok: %d particles, %d histories, H = %.5f m, packing fraction %.4f" % (n, m, H, phi))
EOF
# deterministic: the same scene packed again, on one thread, gives the same file
"$FICTIO" pack "$scene" --threads 1 --quiet --out "$tmp/again" 2> "$tmp/log" || { cat "$tmp/log"; echo "FAIL: second pack"; exit 1; }
cmp "$OUT/packed_bed.fbed" "$tmp/again/packed_bed.fbed" || { echo "FAIL: a second pack differs"; exit 1; }
echo "ok: the second pack (1 thread) is identical"
