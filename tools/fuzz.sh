#!/usr/bin/env bash
# Fuzzes fictio's input readers with libFuzzer (Debian's clang), outside CI (.ci/run runs
# `ctest -LE validation` only). Each target is built with -fsanitize=fuzzer,address,undefined
# in its own build folder (cmake -DFICTIO_FUZZ=ON, build-fuzz/) and run for SECONDS (default
# 180) on a corpus kept in build-fuzz/fuzz/<target>/corpus between runs, seeded from the
# project's own files; a crash, a sanitizer error, an exception other than the reader's own
# error, an allocation above 1 GiB or a run above 2 GiB RSS is a finding, written as
# build-fuzz/fuzz/<target>/crash-* (rerun one: build-fuzz/bin/fuzz_<target> FILE).
#   tools/fuzz.sh                  every target, 180 s each
#   tools/fuzz.sh -t 60 scene      one target, 60 s
# Targets (tests/fuzz/):
#   scene       TOML text [+ "%%set" and key=value lines] → load_scene, dem_scene, coupled_scene
#   bed_file    a packed-bed file (.fbed) → read_bed_file
#   checkpoint  a checkpoint (.fchk) → parse_checkpoint, its checksum not verified (so that the
#               changed bytes reach the sections' checks); seeds from a tiny run of the fuzz
#               build's own fictio
# Runs niced (nice -n 10), one fuzzing process per target, one target after another.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
secs=180
while getopts "t:" o; do
  case $o in
    t) secs=$OPTARG ;;
    *) echo "usage: tools/fuzz.sh [-t SECONDS] [scene|bed_file|checkpoint]..." >&2; exit 2 ;;
  esac
done
shift $((OPTIND - 1))
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(scene bed_file checkpoint)

if ! command -v clang++ >/dev/null; then
  SUDO=""; [ "$(id -u)" -eq 0 ] || SUDO=sudo
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends clang >/dev/null
fi
build=build-fuzz
launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
cmake -S . -B "$build" -DCMAKE_CXX_COMPILER=clang++ -DFICTIO_FUZZ=ON -DFICTIO_NATIVE=OFF \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo "${launcher[@]}" >/dev/null

# seeds: every scene of cases/, and one with overrides
seeds_scene() {
  local d=$1 f
  for f in cases/*.toml cases/*/*.toml; do cp "$f" "$d/$(echo "$f" | tr / _)"; done
  { cat cases/two_spheres_quick.toml
    printf '\n%%%%set\nsphere.1.density=2000\ngrid.cell_size=0.01\nbed.kind=none\n'; } > "$d/with_sets.toml"
}
# seeds: small packed-bed files in the format of io/dem/bed_file.hpp (with and without histories)
seeds_bed_file() {
  /usr/bin/python3 - "$1" <<'EOF'
import os, struct, sys
d = sys.argv[1]
def bed(name, records, histories, info=b""):
    head = b"fictio-bed 1\nparticles %d\nbox 0.035 0.035 0.12\n" % len(records)
    if histories: head += b"histories %d\n" % len(histories)
    body = b"".join(struct.pack("<5d", *r) for r in records)
    body += b"".join(struct.pack("<2I3f", *h) for h in histories)
    open(os.path.join(d, name), "wb").write(head + info + b"data\n" + body)
rec = [(0.01, 0.01, 0.00115, 0.00115, 2500.0), (0.0123, 0.01, 0.00115, 0.00115, 2500.0),
       (0.011, 0.012, 0.0033, 0.00115, 2500.0)]
bed("three.fbed", rec, [])
bed("histories.fbed", rec, [(0, 1, 1e-5, 0.0, 0.0), (1, 0xF0000000 + 4, 0.0, 2e-6, 0.0)],
    b"packed_by fictio 0.1.0\nseed 42\n")
EOF
}
# seeds: a checkpoint of a tiny coupled run (3 particles, 2 × 2 × 6 cells, 15 KB) written by the
# fuzz build's own fictio (run.end_time stops it with a checkpoint), and one two steps on
seeds_checkpoint() {
  local d=$1 tmp
  tmp=$(mktemp -d)
  nice -n 10 cmake --build "$build" -j2 --target fictio >/dev/null
  /usr/bin/python3 - "$tmp/three.fbed" <<'PY'
import struct, sys
rec = [(0.01, 0.01, 0.00115, 0.00115, 2500.0), (0.0123, 0.01, 0.00115, 0.00115, 2500.0),
       (0.011, 0.012, 0.0033, 0.00115, 2500.0)]
head = b"fictio-bed 1\nparticles %d\nbox 0.04 0.04 0.12\ndata\n" % len(rec)
open(sys.argv[1], "wb").write(head + b"".join(struct.pack("<5d", *r) for r in rec))
PY
  local tiny=(--set "bed.file=$tmp/three.fbed" --set "grid.box=[0.04, 0.04, 0.12]"
              --set grid.cell_size=0.02 --set sphere.diameter=0.01 --set sphere.place=position
              --set "sphere.position=[0.02, 0.02, 0.08]" --quiet)
  ASAN_OPTIONS=detect_leaks=0 "$build/bin/fictio" run cases/bubbling_bed_sphere_quick.toml \
    "${tiny[@]}" --set run.end_time=0.001 --out "$tmp/run" 2>/dev/null || return 1
  cp "$tmp/run/checkpoints/"*.fchk "$d/tiny.fchk"
  ASAN_OPTIONS=detect_leaks=0 "$build/bin/fictio" run cases/bubbling_bed_sphere_quick.toml \
    "${tiny[@]}" --set run.end_time=0.0016 --restart "$tmp/run" 2>/dev/null || return 1
  cp "$(ls "$tmp/run/checkpoints/"*.fchk | sort | tail -1)" "$d/tiny_restarted.fchk"
  rm -rf "$tmp"
}

# a dictionary for the scene target: every key and its last part, and TOML's punctuation
scene_dict() {
  local f=$1
  { grep -o '^| `[a-z0-9_.]*`' docs/scenes.md | tr -d '|` ' | sort -u | while read -r k; do
      printf '"%s"\n"%s"\n' "$k" "${k##*.}"; done
    printf '"[["\n"]]"\n"["\n"]"\n"="\n"true"\n"false"\n"%%%%set\\x0a"\n"1e308"\n"-0.0"\n"nan"\n"inf"\n'
  } | sort -u > "$f"
}

status=0
for t in "${targets[@]}"; do
  if [ "$t" = checkpoint ] && [ ! -f tests/fuzz/fuzz_checkpoint.cpp ]; then
    echo "fuzz: checkpoint: no tests/fuzz/fuzz_checkpoint.cpp yet, skipped"
    continue
  fi
  nice -n 10 cmake --build "$build" -j2 --target "fuzz_$t" >/dev/null
  work=$build/fuzz/$t
  mkdir -p "$work/corpus" "$work/seeds"
  "seeds_$t" "$work/seeds" || { echo "fuzz: $t: no seeds (seeds_$t)"; status=1; continue; }
  opts=(-max_total_time="$secs" -rss_limit_mb=2048 -malloc_limit_mb=1024 -timeout=20 -max_len=65536
        -artifact_prefix="$work/" -print_final_stats=1)
  if [ "$t" = scene ]; then scene_dict "$work/dict"; opts+=(-dict="$work/dict"); fi
  before=$(find "$work" -maxdepth 1 -name 'crash-*' -o -maxdepth 1 -name 'oom-*' -o -maxdepth 1 \
           -name 'timeout-*' -o -maxdepth 1 -name 'leak-*' | wc -l)
  echo "fuzz: $t for $secs s (log: $work/log)"
  rc=0
  t0=$(date +%s)
  UBSAN_OPTIONS=print_stacktrace=1 ASAN_OPTIONS=detect_leaks=1 \
    nice -n 10 "$build/bin/fuzz_$t" "${opts[@]}" "$work/corpus" "$work/seeds" > "$work/log" 2>&1 || rc=$?
  ran=$(($(date +%s) - t0))
  runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$work/log" | grep -o '[0-9]*$' || echo "?")
  cov=$(grep -o 'cov: [0-9]*' "$work/log" | tail -1 || true)
  found=$(find "$work" -maxdepth 1 \( -name 'crash-*' -o -name 'oom-*' -o -name 'timeout-*' -o -name 'leak-*' \) | wc -l)
  echo "fuzz: $t: exit $rc, $runs inputs in $ran s, $cov, corpus $(ls "$work/corpus" | wc -l) files, findings $((found - before)) new ($found in $work)"
  if [ "$rc" -ne 0 ]; then
    grep -m1 -A12 'ERROR\|==ERROR\|runtime error\|uncaught\|deadly signal' "$work/log" || tail -20 "$work/log"
    status=1
  fi
done
exit $status
