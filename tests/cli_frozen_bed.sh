#!/usr/bin/env bash
# Gas through a frozen bed loaded from a file: `fictio run` of cases/fixed_sphere_ideal.toml with
# bed.kind = "frozen", bed.file = the bed of cli_pack (argument 3, ctest fixture dem_bed), the
# pack's box, 5 mm cells, no sphere, u0 = 0.5 m/s (below minimum fluidization of 2.3 mm glass,
# ~1 m/s). It converges, the deposit holds the file's solids volume, and the pressure drop over
# [0.2 H, 0.7 H] equals Ergun evaluated with the bed's own plane-mean void fraction within 5 %
# (the in-memory version: tests/test_frozen_bed.cpp, same tolerance), read from fields_final.vti.
# A bed file packed in another box than grid.box is bad input: exit 2, the message names the key
# and the file, nothing written.
set -eu
FICTIO=$1; SRC=$2; BED=$3/packed_bed.fbed
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
[ -s "$BED" ] || { echo "FAIL: no bed $BED (the cli_pack test makes it)"; exit 1; }
scene="$SRC/cases/fixed_sphere_ideal.toml"
frozen=(--set bed.kind=frozen --set "bed.file=$BED" --set bed.particle_diameter=2.3e-3 --set sphere.enabled=false
        --set grid.cell_size=0.005 --set gas.superficial_velocity=0.5 --threads 2 --quiet)
rc=0
"$FICTIO" run "$scene" "${frozen[@]}" --set "grid.box=[0.035, 0.035, 0.12]" --out "$tmp/run" 2> "$tmp/log" || rc=$?
[ $rc -eq 0 ] || { cat "$tmp/log"; echo "FAIL: run exit status $rc"; exit 1; }
PYTHONPATH="$SRC/tests" /usr/bin/python3 - "$tmp/run" "$BED" "$(dirname "$BED")/summary.json" <<'EOF'
import json, math, os, sys
import vti_fields
run, bed, pack_summary = sys.argv[1:4]
s = json.load(open(os.path.join(run, "summary.json")))
H = json.load(open(pack_summary))["bed_height_m"]
raw = open(bed, "rb").read()
n = int(dict(l.partition(" ")[::2] for l in raw[:raw.index(b"\ndata\n")].decode().splitlines())["particles"])
fails = []
def check(ok, what):
    if not ok: fails.append(what)

check(s["converged"] is True and s["trouble"] is None, "converged %s, trouble %s" % (s["converged"], s["trouble"]))
check(s["parameters"]["bed.kind"] == "frozen" and s["parameters"]["bed.file"] == bed, "parameters bed.kind / bed.file")
fb = s.get("frozen_bed", {})
check(fb.get("particles_carved_out") == 0 and fb.get("solids_volume_clipped") == 0, "frozen_bed %s (no sphere)" % fb)
f = vti_fields.read(os.path.join(run, "fields_final.vti"))
check(f.n == (7, 7, 24) and abs(f.h - 0.005) < 1e-12, "grid %s, %s m" % (f.n, f.h))
# cloud-in-cell is conservative: sum of eps_p V_cell = N pi d_p^3 / 6 (docs/numerics.md, frozen bed)
solids = sum(f.cell["particle_fraction"]) * f.h ** 3
exact = n * math.pi / 6 * 2.3e-3 ** 3
check(abs(solids / exact - 1) < 1e-9, "deposited solids volume / file's = %.12f" % (solids / exact))
# Ergun [Eq. 30] as a pressure gradient at superficial velocity u0, per plane, trapezoids between
# cell centres, over the cells between 20 % and 70 % of the bed height (away from floor and top)
mu, rho, dp, u0 = 1.81e-5, 1.205, 2.3e-3, 0.5
def ergun(e):
    return 150 * mu * (1 - e) ** 2 * u0 / (e ** 3 * dp ** 2) + 1.75 * rho * (1 - e) * u0 ** 2 / (e ** 3 * dp)
k1, k2 = math.ceil(0.2 * H / f.h), math.floor(0.7 * H / f.h)
check(k2 > k1, "no cells between 0.2 H and 0.7 H (H = %s m)" % H)
eps = [f.plane_mean("void_fraction", k) for k in range(f.n[2])]
expected = sum(0.5 * (ergun(eps[k]) + ergun(eps[k + 1])) * f.h for k in range(k1, k2))
measured = f.plane_mean("pressure", k1) - f.plane_mean("pressure", k2)
check(abs(measured / expected - 1) <= 0.05, "dp = %.4g Pa over cells %d-%d, Ergun at the measured eps %.4g Pa"
      % (measured, k1, k2, expected))
if fails: sys.exit("FAIL: " + "; ".join(fails))
print("ok: %d steps; dp %.4g Pa, Ergun %.4g Pa (%+.2f %%), eps %.4f; solids volume exact to %.1e"
      % (s["steps"], measured, expected, 100 * (measured / expected - 1), eps[(k1 + k2) // 2], abs(solids / exact - 1)))
EOF
# the bed was packed in 35 x 35 x 120 mm: another grid.box is refused
rc=0
"$FICTIO" run "$scene" "${frozen[@]}" --set "grid.box=[0.04, 0.04, 0.12]" --out "$tmp/bad" > "$tmp/out" 2> "$tmp/err" || rc=$?
[ $rc -eq 2 ] || { cat "$tmp/err"; echo "FAIL: a bed of another box: exit $rc, expected 2"; exit 1; }
grep -q "error:.*key 'bed.file'.*packed in a box of 0.035000 x 0.035000 x 0.120000 m; grid.box must be the same" "$tmp/err" \
  || { cat "$tmp/err"; echo "FAIL: the message does not name the key and the box"; exit 1; }
grep -qF "$BED" "$tmp/err" || { cat "$tmp/err"; echo "FAIL: the message does not name the file"; exit 1; }
[ ! -e "$tmp/bad" ] || { echo "FAIL: output written for bad input"; exit 1; }
echo "ok: another box refused: $(head -1 "$tmp/err")"
