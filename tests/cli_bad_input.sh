#!/usr/bin/env bash
# Bad input through the CLI: exit status 2, one message naming the place, nothing written.
set -u
FICTIO=$1; SRC=$2
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail=0
expect_2() {  # description, then the command's arguments
  local what=$1; shift
  local out="$tmp/out_$RANDOM"
  "$FICTIO" "$@" --out "$out" >"$tmp/stdout" 2>"$tmp/stderr"; local rc=$?
  if [ $rc -ne 2 ]; then echo "FAIL ($what): exit $rc, expected 2"; fail=1; fi
  if [ -e "$out" ]; then echo "FAIL ($what): $out was written"; fail=1; fi
  if ! grep -q "error:" "$tmp/stderr"; then echo "FAIL ($what): no error message"; fail=1; fi
  echo "ok ($what): $(head -1 "$tmp/stderr")"
}
printf '[fpm]\neps_fik = 0.7\n' > "$tmp/unknown.toml"
printf '[grid]\ncell_size = "big"\n' > "$tmp/type.toml"
printf '[fpm]\neps_fic = 1.2\n' > "$tmp/range.toml"
printf '[sphere]\nposition = [0.01, 0.075, 0.2]\n' > "$tmp/outside.toml"
printf '[grid]\ncell_size = 0.007\n' > "$tmp/tile.toml"
bed='[bed]\nkind = "particles"\nparticle_count = 100\n'
printf "$bed"'[[bed.species]]\nfraction = 0.6\n[[bed.species]]\nfraction = 0.3\n' > "$tmp/species_sum.toml"
printf "$bed"'[[bed.species]]\ndensty = 3.0\n' > "$tmp/species_key.toml"
printf "$bed"'[bed.size_distribution]\nkind = "list"\ndiameters = [1e-3, 2e-3]\nfractions = [1.0]\n' > "$tmp/sizes.toml"
expect_2 "species fractions" run "$tmp/species_sum.toml"
expect_2 "unknown species key" run "$tmp/species_key.toml"
expect_2 "size lists of unequal lengths" run "$tmp/sizes.toml"
expect_2 "unknown key" run "$tmp/unknown.toml"
expect_2 "wrong type" run "$tmp/type.toml"
expect_2 "out of range" run "$tmp/range.toml"
expect_2 "sphere outside" run "$tmp/outside.toml"
expect_2 "cell size does not tile" run "$tmp/tile.toml"
expect_2 "non-numeric --set" run "$SRC/cases/fixed_sphere_ideal.toml" --set grid.cell_size=abc
expect_2 "missing scene file" run "$tmp/does_not_exist.toml"
expect_2 "bad flag" run "$SRC/cases/fixed_sphere_ideal.toml" --threads 0
expect_2 "sweep with bad value" sweep "$SRC/cases/fixed_sphere_ideal.toml" --vary fpm.eps_fic=0.5,2
exit $fail
