#!/bin/bash
# tests/run_ctest.sh on a tiny CMake project with one passing and one skipping test (exit 77,
# SKIP_RETURN_CODE 77): the skip fails the run (exit 1, the test named), unless ISMPC_ALLOW_SKIP
# names it or says `all`; a failing test keeps ctest's status.
# Usage: test_run_ctest.sh RUN_CTEST WORKDIR
set -u
run=$1 work=$2
rm -rf "$work" && mkdir -p "$work/src" || exit 2
cat >"$work/src/CMakeLists.txt" <<'CM'
cmake_minimum_required(VERSION 3.13)
project(skiptest NONE)
enable_testing()
add_test(NAME passes COMMAND true)
add_test(NAME skips COMMAND sh -c "exit 77")
set_tests_properties(skips PROPERTIES SKIP_RETURN_CODE 77)
add_test(NAME fails COMMAND false)
CM
cmake -S "$work/src" -B "$work/build" >/dev/null || exit 2
failed=0
expect() { # WANT_RC PATTERN ALLOW CTEST_ARGS...
    local want=$1 pat=$2 allow=$3 rc out
    shift 3
    out=$(ISMPC_ALLOW_SKIP=$allow "$run" "$work/build" "$@" 2>&1)
    rc=$?
    if [ "$rc" = "$want" ] && grep -q -- "$pat" <<<"$out"; then
        echo "ok   ALLOW_SKIP='$allow' ctest $* -> exit $rc ($pat)"
    else
        echo "FAIL ALLOW_SKIP='$allow' ctest $* -> exit $rc, expected $want and '$pat'; output:"
        echo "$out"
        failed=1
    fi
}
expect 1 "1 test(s) skipped: skips" "" -R "passes|skips"
expect 0 "skipped as allowed: skips" "skips" -R "passes|skips"
expect 0 "skipped as allowed: skips" "all" -R "passes|skips"
expect 1 "skipped: skips" "other,tests" -R "passes|skips"
expect 0 "100% tests passed" "" -R passes
expect 8 "fails" "" -R "passes|fails"
exit "$failed"
