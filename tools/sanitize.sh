#!/usr/bin/env bash
# The test suite under AddressSanitizer + UndefinedBehaviorSanitizer, outside CI (.ci/run builds
# build/ without them): configures build-sanitize/ with -DFICTIO_SANITIZE=ON (every target
# with -fsanitize=address,undefined, UB not recoverable), builds it niced and runs
# `ctest -LE validation` there. Any sanitizer report fails the test that hit it, but those of
# tools/ubsan.supp (one in oneTBB's headers).
#   tools/sanitize.sh               all tests but validation
#   tools/sanitize.sh -R stability  extra arguments go to ctest
# Expect a build of ~15 min and tests ~3× slower than the Release build on 2 cores.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
build=build-sanitize
launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
cmake -S . -B "$build" -DFICTIO_SANITIZE=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo "${launcher[@]}" >/dev/null
nice -n 10 cmake --build "$build" -j2
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:strict_string_checks=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1:suppressions=$PWD/tools/ubsan.supp
nice -n 10 ctest --test-dir "$build" -LE validation --output-on-failure --timeout 1800 "$@"
