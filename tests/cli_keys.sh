#!/usr/bin/env bash
# fictio keys against the validator through the command line: the keys it lists are the keys
# `fictio check` resolves, with the same defaults; all of them are accepted through --set; an
# unknown key or prefix exits 2; every key literal the sources read is listed.
set -u
FICTIO=$1; SRC=$2
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail=0
bad() { echo "FAIL: $*"; fail=1; }
printf '# every key at its default\n' >"$tmp/empty.toml"

"$FICTIO" keys >"$tmp/keys.txt" || bad "fictio keys: exit $?"
"$FICTIO" keys --markdown >"$tmp/keys.md" || bad "fictio keys --markdown: exit $?"
"$FICTIO" check "$tmp/empty.toml" >"$tmp/check.txt" || bad "fictio check of an empty scene: exit $?"
awk 'NR > 1 { print $1 }' "$tmp/keys.txt" >"$tmp/listed"
awk '/^parameters:/ { on = 1; next } on && NF == 0 { exit } on { print $1 }' "$tmp/check.txt" >"$tmp/checked"
n=$(wc -l <"$tmp/listed")
[ "$n" -gt 100 ] || bad "fictio keys lists $n keys"
diff "$tmp/listed" "$tmp/checked" >/dev/null || bad "fictio keys and fictio check list different keys: $(diff "$tmp/listed" "$tmp/checked" | head -5)"
[ "$(grep -c '^| `' "$tmp/keys.md")" = "$n" ] || bad "the Markdown table has $(grep -c '^| `' "$tmp/keys.md") rows, not $n"

# key and default from the Markdown rows (| `key` | type | `default` | ...) against check's
# "  key = value  [unit] (default)" lines
sed -n 's/^| `\([^`]*\)` | [^|]* | `\([^`]*\)` | .*/\1\t\2/p' "$tmp/keys.md" >"$tmp/defaults"
awk -F'\t' 'NR == FNR { line = $0; sub(/^  /, "", line); k = substr(line, 1, index(line, " = ") - 1)
                        v = substr(line, index(line, " = ") + 3); sub(/  .*/, "", v); got[k] = v; next }
             got[$1] != $2 { print "FAIL: " $1 ": fictio keys says default " $2 ", fictio check " got[$1]; bad = 1 }
             END { exit bad }' "$tmp/check.txt" "$tmp/defaults" || fail=1
sets=()
while IFS=$'\t' read -r key def; do sets+=(--set "$key=$def"); done <"$tmp/defaults"
[ "${#sets[@]}" -gt 100 ] || bad "only ${#sets[@]} defaults read from the Markdown table"
"$FICTIO" check "$tmp/empty.toml" "${sets[@]}" >"$tmp/set.txt" 2>&1 || bad "defaults through --set refused: $(head -2 "$tmp/set.txt")"
[ "$(grep -c '(--set ' "$tmp/set.txt")" = "$((${#sets[@]} / 2))" ] || bad "not every --set default took effect"

"$FICTIO" check "$tmp/empty.toml" --set gas.no_such_key=1 >/dev/null 2>"$tmp/err"; rc=$?
[ $rc = 2 ] && grep -q "gas.no_such_key" "$tmp/err" || bad "unknown key: exit $rc, $(cat "$tmp/err")"
"$FICTIO" keys nosuch >/dev/null 2>"$tmp/err"; rc=$?
[ $rc = 2 ] && grep -q "no scene key starts with 'nosuch'" "$tmp/err" || bad "unknown prefix: exit $rc, $(cat "$tmp/err")"
[ "$("$FICTIO" keys contact.wall_x0 | tail -n +2 | wc -l)" = 8 ] || bad "fictio keys contact.wall_x0 does not list its 8 keys"

# every "section.key" literal in the sources is a listed key or the start of one ("contact.")
sections=$(cut -d. -f1 "$tmp/listed" | sort -u | paste -sd'|')
grep -rhoE "\"($sections)\.[A-Za-z_0-9.]*\"" "$SRC/io" "$SRC/app" "$SRC/core" --include='*.cpp' --include='*.hpp' |
  tr -d '"' | sort -u >"$tmp/read"
awk 'NR == FNR { listed[$0] = 1; n++; keys[n] = $0; next }
     !($0 in listed) { ok = 0
       if ($0 ~ /[._]$/) for (i = 1; i <= n; ++i) if (index(keys[i], $0) == 1) { ok = 1; break }
       if (!ok) { print "FAIL: the sources read \047" $0 "\047, which fictio keys does not list"; bad = 1 } }
     END { exit bad }' "$tmp/listed" "$tmp/read" || fail=1
[ "$(wc -l <"$tmp/read")" -gt 50 ] || bad "only $(wc -l <"$tmp/read") key literals found in the sources"
[ $fail = 0 ] && echo "ok: $n keys, listed = checked = accepted; $(wc -l <"$tmp/read") key literals in the sources listed"
exit $fail
