#!/usr/bin/env bash
# docs/scenes.md's table of every scene key is `fictio keys --markdown`, between the two marker
# lines below.
#   tools/keys_table.sh [FICTIO [FILE]]           rewrite the table in place
#   tools/keys_table.sh --check [FICTIO [FILE]]   exit 1 when it differs (ctest keys_table)
set -euo pipefail
check=0
if [ "${1:-}" = "--check" ]; then check=1; shift; fi
root=$(cd "$(dirname "$0")/.." && pwd)
fictio=${1:-$root/build/bin/fictio}
doc=${2:-$root/docs/scenes.md}
begin='<!-- fictio keys --markdown: begin (tools/keys_table.sh writes this table) -->'
end='<!-- fictio keys --markdown: end -->'
for m in "$begin" "$end"; do
  if [ "$(grep -cxF -- "$m" "$doc")" != 1 ]; then
    echo "$doc: expected the line '$m' exactly once" >&2; exit 2
  fi
done
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
"$fictio" keys --markdown >"$tmp/table.md"
# the file with the lines between the markers replaced by the table (blank lines around it,
# so that Markdown ends the table before the end marker)
awk -v b="$begin" -v e="$end" -v t="$tmp/table.md" '
  $0 == b { print; print ""; while ((getline l < t) > 0) print l; print ""; skip = 1; next }
  $0 == e { skip = 0 }
  !skip { print }' "$doc" >"$tmp/doc.md"
if [ $check = 1 ]; then
  if ! diff -u "$doc" "$tmp/doc.md" >"$tmp/diff"; then
    head -40 "$tmp/diff"
    echo "FAIL: $doc's key table differs from 'fictio keys --markdown'; run tools/keys_table.sh" >&2
    exit 1
  fi
  echo "ok: $doc's key table equals 'fictio keys --markdown' ($(grep -c '^| `' "$tmp/table.md") keys)"
  exit 0
fi
cp "$tmp/doc.md" "$doc"
echo "wrote the key table of $doc ($(grep -c '^| `' "$tmp/table.md") keys)"
