#!/usr/bin/env bash
# tools/mutants.sh — mutation check of the test suite (issue 9, item 4). Label: mutation, manual.
#
# What it is: one small deliberate bug at a time (a "mutant": the Di Felice exponent, half the
# drag in the bottom cell layer, the sign of the fluid torque, ...) is put into a COPY of the
# tree, the copy is rebuilt incrementally and `ctest -LE validation` is run on it; the report
# says which ctest entries (and, for the doctest executables, which TEST CASEs) failed, i.e.
# caught the bug. A mutant nothing catches is a "survivor": a behaviour no test checks.
#
# The mutations themselves are listed in tools/mutants_list.sh (sourced below).
#
# It runs outside CI's default path: it is NOT a ctest entry (a full run rebuilds and reruns the
# suite once per mutation, tens of minutes on 2 cores). Run it by hand:
#
#   tools/mutants.sh                      all mutations, work dir /tmp/fictio-mutants
#   tools/mutants.sh --list               the mutation names
#   tools/mutants.sh --check              does each "before" text occur exactly once? (no build)
#   tools/mutants.sh --only NAME[,NAME]   some of them
#   tools/mutants.sh --work DIR           another work dir (DIR/src, DIR/build, DIR/mutants.md)
#   tools/mutants.sh --jobs N             build jobs (default: nproc)
#   tools/mutants.sh --timeout S          ctest --timeout per test (default: 3 x the slowest
#                                         baseline test, at least 120 s)
#
# How: the tracked and untracked-not-ignored files (`git ls-files -co --exclude-standard`, so
# tests not yet committed are included) are synced into DIR/src (a file whose content is
# unchanged keeps its time stamp, so the build dir is reused incrementally), configured once
# (`cmake -S src -B build -DCMAKE_BUILD_TYPE=Release`), built, and the baseline suite is run; a
# failing baseline stops the check (exit 2). Then per mutation: the "before" text must occur
# EXACTLY ONCE in its file (else "NOT APPLIED (pattern matched N times)": such a mutation is
# never counted as caught or survived), it is replaced by the "after" text, the copy is rebuilt
# (a build failure is "build failed", not a catch), ctest runs, and the file is restored from a
# pristine copy, touched and rebuilt (so each row's time holds its own recompilation and the
# build dir ends pristine). Builds and tests run under `nice -n 10`. The working tree itself is
# never modified.
#
# Output: a markdown table (mutation | file | caught by (tests) | time (s)) on stdout and in
# DIR/mutants.md, logs in DIR/logs/, and a last line "N of M caught" (M: mutations that applied
# and built). Exit 0 when every selected mutation was caught, 1 when any survived (or did not
# apply or build), 2 when the setup or the baseline failed.
set -euo pipefail

ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
WORK=/tmp/fictio-mutants
JOBS=$(nproc)
ONLY=""
LIST=0
TIMEOUT=""

usage() { sed -n '2,/^set -euo/p' "${BASH_SOURCE[0]}" | sed '$d' | sed 's/^# \{0,1\}//'; }
while [ $# -gt 0 ]; do
  case "$1" in
    --list) LIST=1 ;;
    --check) LIST=2 ;;
    --only) ONLY=${2:?--only NAME[,NAME]}; shift ;;
    --only=*) ONLY=${1#--only=} ;;
    --work) WORK=${2:?--work DIR}; shift ;;
    --work=*) WORK=${1#--work=} ;;
    --jobs|-j) JOBS=${2:?--jobs N}; shift ;;
    --jobs=*) JOBS=${1#--jobs=} ;;
    --timeout) TIMEOUT=${2:?--timeout SECONDS}; shift ;;
    --timeout=*) TIMEOUT=${1#--timeout=} ;;
    -h|--help) usage; exit 0 ;;
    *) echo "mutants.sh: unknown option '$1' (--help)" >&2; exit 2 ;;
  esac
  shift
done

# ---------------------------------------------------------------------------------------------
# The mutations: name, file (several candidates as "a|b": the text must occur exactly once over
# all of them), the exact "before" text, the "after" text, and the bug in words.
NAMES=() FILES=() BEFORE=() AFTER=() WHAT=()
mutation() { NAMES+=("$1"); FILES+=("$2"); BEFORE+=("$3"); AFTER+=("$4"); WHAT+=("$5"); }
# shellcheck source=tools/mutants_list.sh
source "$ROOT/tools/mutants_list.sh"

# ---------------------------------------------------------------------------------------------

# occurrences of mutation M's "before" text over its candidate files under DIR: sets TOTAL, FILE
locate() {
  local m=$1 dir=$2 c n cands
  IFS='|' read -r -a cands <<< "${FILES[$m]}"
  TOTAL=0 FILE=""
  for c in "${cands[@]}"; do
    [ -f "$dir/$c" ] || continue
    n=$(BEFORE_TEXT=${BEFORE[$m]} python3 -c 'import os, sys; print(open(sys.argv[1], encoding="utf-8").read().count(os.environ["BEFORE_TEXT"]))' "$dir/$c")
    TOTAL=$((TOTAL + n))
    [ "$n" -gt 0 ] && FILE=$c
  done
  return 0
}

if [ "$LIST" = 1 ]; then
  for m in "${!NAMES[@]}"; do printf '%-26s %-36s %s\n' "${NAMES[$m]}" "${FILES[$m]}" "${WHAT[$m]}"; done
  exit 0
fi
if [ "$LIST" = 2 ]; then
  bad=0
  for m in "${!NAMES[@]}"; do
    locate "$m" "$ROOT"
    if [ "$TOTAL" -eq 1 ]; then printf '%-26s ok   %s\n' "${NAMES[$m]}" "$FILE"
    else printf '%-26s NOT APPLIED (pattern matched %s times) in %s\n' "${NAMES[$m]}" "$TOTAL" "${FILES[$m]}"; bad=1; fi
  done
  exit $bad
fi

SELECTED=()
if [ -n "$ONLY" ]; then
  IFS=, read -r -a wanted <<< "$ONLY"
  for w in "${wanted[@]}"; do
    found=""
    for m in "${!NAMES[@]}"; do [ "${NAMES[$m]}" = "$w" ] && found=$m; done
    [ -n "$found" ] || { echo "mutants.sh: no mutation '$w' (--list)" >&2; exit 2; }
    SELECTED+=("$found")
  done
else
  SELECTED=("${!NAMES[@]}")
fi

SRC=$WORK/src BUILD=$WORK/build LOGS=$WORK/logs PRISTINE=$WORK/pristine
mkdir -p "$SRC" "$LOGS" "$PRISTINE"
log() { echo "mutants: $*" >&2; }
now() { date +%s.%N; }
secs() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.0f", b - a }'; }

# --- the copy: sync by content (unchanged files keep their stamps; changed ones get new ones) ---
log "syncing $ROOT -> $SRC"
# what the report names: the commit and the time of the copy (not of the report's end)
COPIED_HEAD=$(git -C "$ROOT" rev-parse --short HEAD 2>/dev/null || echo '?')
COPIED_AT=$(date '+%Y-%m-%d %H:%M')
python3 - "$ROOT" "$SRC" <<'PY'
import os, shutil, subprocess, sys
root, dst = sys.argv[1], sys.argv[2]
files = subprocess.run(["git", "-C", root, "ls-files", "-co", "--exclude-standard", "-z"],
                       check=True, capture_output=True).stdout.decode().split("\0")
files = sorted({f for f in files if f and os.path.isfile(os.path.join(root, f))})
keep = set(files)
for f in files:
    s, d = os.path.join(root, f), os.path.join(dst, f)
    data = open(s, "rb").read()
    if os.path.isfile(d) and open(d, "rb").read() == data:
        continue
    os.makedirs(os.path.dirname(d), exist_ok=True)
    with open(d, "wb") as out:
        out.write(data)
    shutil.copymode(s, d)
for dirpath, _, names in os.walk(dst):
    for n in names:
        rel = os.path.relpath(os.path.join(dirpath, n), dst)
        if rel not in keep:
            os.remove(os.path.join(dirpath, n))
print(f"{len(files)} files", file=sys.stderr)
PY
# a run stopped mid-mutation: its file may be restored with content older than its object
if [ -f "$WORK/.mutating" ]; then
  f=$(cat "$WORK/.mutating"); [ -f "$SRC/$f" ] && touch "$SRC/$f"; rm -f "$WORK/.mutating"
fi

build() {  # build LOGFILE
  nice -n 10 cmake --build "$BUILD" -j "$JOBS" > "$1" 2>&1
}
run_tests() {  # run_tests LOGFILE
  local t=()
  [ -n "$TIMEOUT" ] && t=(--timeout "$TIMEOUT")
  (cd "$WORK" && nice -n 10 ctest --test-dir "$BUILD" -LE validation --output-on-failure "${t[@]}") > "$1" 2>&1
}
# "name [TEST CASE; ...] (status)" per failed ctest entry, from a ctest --output-on-failure log
failures() {
  python3 - "$1" <<'PY'
import re, sys
cur, case, failed, order = None, None, {}, []
for line in open(sys.argv[1], errors="replace"):
    m = re.match(r"\s*\d+/\d+ Test\s+#\d+: (\S+) \.*\s*(\*\*\*)?(.*?)\s+[\d.]+ sec", line)
    if m:
        cur = m.group(1)
        if m.group(2) or "Failed" in m.group(3) or "Timeout" in m.group(3):
            failed[cur] = {"status": m.group(3).strip() or "Failed", "cases": []}
            order.append(cur)
        continue
    if re.match(r"\s*Start\s+\d+: ", line):
        cur = None
        continue
    # doctest prints a TEST CASE header for MESSAGE output too: a case counts only when an
    # ERROR / FATAL ERROR / THREW line follows its header (blocks are separated by "=====")
    if line.startswith("====="):
        case = None
        continue
    m = re.match(r"TEST CASE:\s+(.*\S)", line)
    if m:
        case = m.group(1)
        continue
    if case and cur in failed and re.search(r"\b(ERROR|THREW)\b", line) and case not in failed[cur]["cases"]:
        failed[cur]["cases"].append(case)
# entries listed as failed at the end but not seen above (e.g. "Not Run")
tail = False
for line in open(sys.argv[1], errors="replace"):
    if line.startswith("The following tests FAILED"):
        tail = True
        continue
    m = re.match(r"\s*\d+ - (\S+) \((.*)\)", line) if tail else None
    if m and m.group(1) not in failed:
        failed[m.group(1)] = {"status": m.group(2), "cases": []}
        order.append(m.group(1))
out = []
for n in order:
    f = failed[n]
    s = n
    if f["cases"]:
        s += " [" + "; ".join(f["cases"]) + "]"
    if f["status"] not in ("Failed", ""):
        s += " (" + f["status"] + ")"
    out.append(s)
print(", ".join(out).replace("|", "\\|"))
PY
}

# --- configure, build, baseline ---
if [ ! -f "$BUILD/CMakeCache.txt" ]; then
  log "configuring $BUILD"
  (cd "$WORK" && cmake -S src -B build -DCMAKE_BUILD_TYPE=Release) > "$LOGS/configure.log" 2>&1 ||
    { log "configure failed: $LOGS/configure.log"; tail -20 "$LOGS/configure.log" >&2; exit 2; }
fi
log "building the baseline (-j $JOBS)"
t0=$(now)
build "$LOGS/baseline.build.log" || { log "baseline build failed: $LOGS/baseline.build.log"; tail -30 "$LOGS/baseline.build.log" >&2; exit 2; }
log "baseline built in $(secs "$t0" "$(now)") s; running the baseline suite"
t0=$(now)
if ! run_tests "$LOGS/baseline.ctest.log"; then
  log "BASELINE FAILS (${TIMEOUT:+timeout $TIMEOUT s, }$(secs "$t0" "$(now)") s): $(failures "$LOGS/baseline.ctest.log")"
  log "no mutation can be judged against a failing suite; see $LOGS/baseline.ctest.log"
  exit 2
fi
baseline_s=$(secs "$t0" "$(now)")
slowest=$(grep -oE 'Passed +[0-9.]+ sec' "$LOGS/baseline.ctest.log" | awk '{ if ($2 > m) m = $2 } END { printf "%.0f", m }')
if [ -z "$TIMEOUT" ]; then
  TIMEOUT=$(awk -v s="$slowest" 'BEGIN { t = 3 * s; if (t < 120) t = 120; printf "%.0f", t }')
fi
log "baseline passes in $baseline_s s (slowest test ${slowest} s); per-test timeout $TIMEOUT s"

# --- the mutations ---
ROWS=() caught=0 judged=0 survivors=()
escape() { printf '%s' "$1" | sed 's/|/\\|/g'; }
for m in "${SELECTED[@]}"; do
  name=${NAMES[$m]}
  locate "$m" "$SRC"  # where the "before" text is: exactly once over the candidate files
  total=$TOTAL file=$FILE
  shown=${file:-${FILES[$m]}}
  if [ "$total" -ne 1 ]; then
    log "$name: NOT APPLIED (pattern matched $total times)"
    ROWS+=("| $name | $(escape "$shown") | NOT APPLIED (pattern matched $total times) | – |")
    continue
  fi
  mkdir -p "$(dirname "$PRISTINE/$file")"
  cp -p "$SRC/$file" "$PRISTINE/$file"
  echo "$file" > "$WORK/.mutating"
  BEFORE_TEXT=${BEFORE[$m]} AFTER_TEXT=${AFTER[$m]} python3 -c '
import os, sys
p = sys.argv[1]
s = open(p, encoding="utf-8").read()
open(p, "w", encoding="utf-8").write(s.replace(os.environ["BEFORE_TEXT"], os.environ["AFTER_TEXT"], 1))' "$SRC/$file"
  touch "$SRC/$file"
  diff -u "$PRISTINE/$file" "$SRC/$file" > "$LOGS/$name.diff" || true
  log "$name: ${WHAT[$m]} ($file)"
  t0=$(now)
  result=""
  if ! build "$LOGS/$name.build.log"; then
    result="build failed"
    tb=$(secs "$t0" "$(now)") tt=0
  else
    tb=$(secs "$t0" "$(now)")
    t1=$(now)
    if run_tests "$LOGS/$name.ctest.log"; then
      result="**survived**"
      survivors+=("$name")
    else
      result=$(failures "$LOGS/$name.ctest.log")
      [ -n "$result" ] || result="ctest failed (no failed entry parsed: see logs/$name.ctest.log)"
      caught=$((caught + 1))
    fi
    tt=$(secs "$t1" "$(now)")
    judged=$((judged + 1))
  fi
  # restore and touch, and rebuild now: the next mutation starts from the pristine build, and
  # each row's time holds its own recompilation
  cp -p "$PRISTINE/$file" "$SRC/$file"
  touch "$SRC/$file"
  t1=$(now)
  build "$LOGS/$name.restore.log" || { log "$name: the restored tree does not build: $LOGS/$name.restore.log"; exit 2; }
  tr=$(secs "$t1" "$(now)")
  rm -f "$WORK/.mutating"
  log "$name: $result (build $tb s, tests $tt s, rebuild after restore $tr s)"
  ROWS+=("| $name | $(escape "$file") | $result | $((tb + tt + tr)) (build $tb + tests $tt + restore $tr) |")
done

{
  echo "Mutation check of $COPIED_HEAD (working tree as copied $COPIED_AT); baseline suite ${baseline_s} s, per-test timeout ${TIMEOUT} s, ctest -LE validation"
  echo
  echo "| mutation | file | caught by (tests) | time (s) |"
  echo "|---|---|---|---|"
  printf '%s\n' "${ROWS[@]}"
  echo
  not_judged=$(( ${#SELECTED[@]} - judged ))
  [ "$not_judged" -gt 0 ] && echo "$not_judged mutation(s) not applied or not built: neither caught nor survived."
  [ ${#survivors[@]} -gt 0 ] && echo "survived: ${survivors[*]}"
  echo "$caught of $judged caught"
} | tee "$WORK/mutants.md"

[ "$caught" -eq "${#SELECTED[@]}" ] && exit 0
exit 1
