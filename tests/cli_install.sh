#!/usr/bin/env bash
# `cmake --install` into a temporary prefix, then the INSTALLED binary, run from a folder outside
# the source and build trees on an installed case, makes a tiny coupled density sweep with its
# plots: tools/plot_series.py is found relative to the binary (PREFIX/share/fictio/tools,
# app/resources.cpp). Without the installed script the binary makes no plots and says where it
# looked: it does not reach back into the source tree.
set -eu
CMAKE=$1; BUILD=$2
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
prefix="$tmp/prefix"
"$CMAKE" --install "$BUILD" --prefix "$prefix" > "$tmp/install.log" || { cat "$tmp/install.log"; echo "FAIL: install"; exit 1; }
for f in bin/fictio share/fictio/tools/plot_series.py share/fictio/tools/merge_sweeps.py \
         share/fictio/tools/pv_render_run.py share/fictio/cases/bubbling_bed_sphere_quick.toml \
         share/fictio/cases/fixed_sphere_ideal.toml share/doc/fictio/LICENSE; do
  [ -s "$prefix/$f" ] || { echo "FAIL: $f not installed"; find "$prefix"; exit 1; }
done
[ -x "$prefix/share/fictio/tools/plot_series.py" ] || { echo "FAIL: plot_series.py not executable"; exit 1; }
mkdir "$tmp/work" && cd "$tmp/work"  # relative outputs (runs/, the pack cache) land here
sweep() {
  "$prefix/bin/fictio" sweep "$prefix/share/fictio/cases/bubbling_bed_sphere_quick.toml" \
    --set bed.particle_count=3000 --set bed.pack_cache=cache/bed.fbed --set phases.fluidize=0.01 \
    --set phases.settle=0 --set output.fields=false --set output.particles=false --threads 2 \
    --vary sphere.density=1148,2463 --out "$1"
}
sweep sw 2> "$tmp/log" || { cat "$tmp/log"; echo "FAIL: installed sweep"; exit 1; }
for f in sweep.csv series.csv series_settled_height.png series_height_vs_time.png series_forces_rho1.png; do
  [ -s "sw/$f" ] || { cat "$tmp/log"; echo "FAIL: sw/$f missing (plot script not found from the binary?)"; exit 1; }
done
head -c 8 sw/series_settled_height.png | od -An -c | grep -q "P   N   G" || { echo "FAIL: not a PNG"; exit 1; }
# the installed binary knows the version and commit it was built from (compiled in): the build
# tree's binary says the same, and so do the members' summary.json
v=$("$prefix/bin/fictio" --version) || { echo "FAIL: installed fictio --version"; exit 1; }
[ "$v" = "$("$BUILD/bin/fictio" --version)" ] || { echo "FAIL: installed --version '$v'"; exit 1; }
/usr/bin/python3 - "$v" sw/member_000/summary.json <<'PY' || exit 1
import json, sys
v, path = sys.argv[1:3]
p = json.load(open(path))["program"]
if v != "%s %s (commit %s)" % (p["name"], p["version"], p["commit"]):
    sys.exit("FAIL: summary.json program %r, --version %r" % (p, v))
PY
# the scripts removed from the prefix: no plots, a message naming where it looked
rm -r "$prefix/share/fictio/tools"
sweep sw2 2> "$tmp/log2" || { cat "$tmp/log2"; echo "FAIL: second sweep"; exit 1; }
grep -q "plots not made: tools/plot_series.py not found (looked at $prefix/share/fictio/tools/plot_series.py)" \
  "$tmp/log2" || { cat "$tmp/log2"; echo "FAIL: no 'not found' message"; exit 1; }
[ ! -e sw2/series_settled_height.png ] || { echo "FAIL: plots made without the installed script"; exit 1; }
echo "ok: installed binary found its plot script in $prefix/share/fictio/tools"
