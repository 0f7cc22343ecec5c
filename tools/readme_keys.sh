#!/usr/bin/env bash
# README.md's scene-key table is `fictio keys --markdown`, between the two marker lines below.
#   tools/readme_keys.sh [FICTIO [README]]           rewrite the table in place
#   tools/readme_keys.sh --check [FICTIO [README]]   exit 1 when it differs (ctest readme_keys)
set -euo pipefail
check=0
if [ "${1:-}" = "--check" ]; then check=1; shift; fi
root=$(cd "$(dirname "$0")/.." && pwd)
fictio=${1:-$root/build/bin/fictio}
readme=${2:-$root/README.md}
begin='<!-- fictio keys --markdown: begin (tools/readme_keys.sh writes this table) -->'
end='<!-- fictio keys --markdown: end -->'
for m in "$begin" "$end"; do
  if [ "$(grep -cxF -- "$m" "$readme")" != 1 ]; then
    echo "$readme: expected the line '$m' exactly once" >&2; exit 2
  fi
done
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
"$fictio" keys --markdown >"$tmp/table.md"
# the README with the lines between the markers replaced by the table (blank lines around it,
# so that Markdown ends the table before the end marker)
awk -v b="$begin" -v e="$end" -v t="$tmp/table.md" '
  $0 == b { print; print ""; while ((getline l < t) > 0) print l; print ""; skip = 1; next }
  $0 == e { skip = 0 }
  !skip { print }' "$readme" >"$tmp/README.md"
if [ $check = 1 ]; then
  if ! diff -u "$readme" "$tmp/README.md" >"$tmp/diff"; then
    head -40 "$tmp/diff"
    echo "FAIL: $readme's key table differs from 'fictio keys --markdown'; run tools/readme_keys.sh" >&2
    exit 1
  fi
  echo "ok: $readme's key table equals 'fictio keys --markdown' ($(grep -c '^| `' "$tmp/table.md") keys)"
  exit 0
fi
cp "$tmp/README.md" "$readme"
echo "wrote the key table of $readme ($(grep -c '^| `' "$tmp/table.md") keys)"
