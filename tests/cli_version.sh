#!/usr/bin/env bash
# cmake/version_info.cmake, the build step behind `fictio --version` and summary.json "program":
# inside the source tree the commit is `git describe --always --dirty --abbrev=12`; outside a
# git tree (a release tarball) it is "unknown"; a second run with the same commit leaves the
# header untouched (nothing recompiles).
# Arguments: CMAKE SRC VERSION
set -u
CMAKE=$1; SRC=$2; VERSION=$3
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail=0
bad() { echo "FAIL: $*"; fail=1; }
script="$SRC/cmake/version_info.cmake"
commit_of() { sed -n 's/^inline constexpr const char\* commit = "\(.*\)";$/\1/p' "$1"; }

mkdir "$tmp/tarball"  # not a git tree: git must not find one above it either
GIT_CEILING_DIRECTORIES="$tmp" "$CMAKE" -DSRC="$tmp/tarball" -DOUT="$tmp/outside.hpp" -DVERSION="$VERSION" \
  -P "$script" || bad "the script failed outside a git tree"
[ "$(commit_of "$tmp/outside.hpp")" = unknown ] || bad "outside a git tree: commit '$(commit_of "$tmp/outside.hpp")'"
grep -qx "inline constexpr const char\* version = \"$VERSION\";" "$tmp/outside.hpp" || bad "version not $VERSION"

"$CMAKE" -DSRC="$SRC" -DOUT="$tmp/inside.hpp" -DVERSION="$VERSION" -P "$script" || bad "the script failed"
if want=$(git -C "$SRC" describe --always --dirty --abbrev=12 2>/dev/null); then
  [ "$(commit_of "$tmp/inside.hpp")" = "$want" ] || bad "commit '$(commit_of "$tmp/inside.hpp")', git says '$want'"
else
  [ "$(commit_of "$tmp/inside.hpp")" = unknown ] || bad "no git here, commit '$(commit_of "$tmp/inside.hpp")'"
fi
touch -d '2000-01-01' "$tmp/inside.hpp"
"$CMAKE" -DSRC="$SRC" -DOUT="$tmp/inside.hpp" -DVERSION="$VERSION" -P "$script" || bad "second run failed"
[ "$(date -r "$tmp/inside.hpp" +%Y)" = 2000 ] || bad "the header was rewritten with the same commit"
[ $fail = 0 ] && echo "ok: commit '$(commit_of "$tmp/inside.hpp")' in the tree, 'unknown' outside; unchanged header kept"
exit $fail
