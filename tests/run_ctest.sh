#!/bin/bash
# run_ctest.sh BUILD_DIR CTEST_ARGS...: ctest in BUILD_DIR, and a skipped test is a failure.
#
# ctest counts a skipped test (exit 77: tools/netns-run without user namespaces, a missing
# renderer) as passed; a suite that skips half its tests would still pass. Here a skip fails the
# run unless ISMPC_ALLOW_SKIP names it: a comma-separated list of test names, or `all` (for a
# machine known to lack user namespaces). The output is also kept in BUILD_DIR/ctest.out.
# Exit: ctest's status when it is not 0, else 1 if a test was skipped unexpectedly, else 0.
set -u
[ $# -ge 1 ] || { echo "usage: $0 BUILD_DIR [CTEST_ARGS...]" >&2; exit 2; }
build=$1
shift
cd "$build" || exit 2
ctest "$@" 2>&1 | tee ctest.out
rc=${PIPESTATUS[0]}
[ "$rc" = 0 ] || exit "$rc"
# ctest's result lines: "  3/102 Test  #17: name ....***Skipped   0.01 sec"
mapfile -t skipped < <(sed -n 's/^ *[0-9]*\/[0-9]* Test *#[0-9]*: \([^ ]*\) .*\*\*\*Skipped.*/\1/p' ctest.out)
unexpected=()
for t in "${skipped[@]}"; do
    case ",${ISMPC_ALLOW_SKIP:-}," in
    *,all,* | *,"$t",*) ;;
    *) unexpected+=("$t") ;;
    esac
done
if [ ${#unexpected[@]} -gt 0 ]; then
    echo "run_ctest: ${#unexpected[@]} test(s) skipped: ${unexpected[*]}" >&2
    echo "run_ctest: a skip counts as a failure; if this machine is known to lack what they need" >&2
    echo "run_ctest: (e.g. user namespaces for tools/netns-run), set ISMPC_ALLOW_SKIP=all or a list" >&2
    exit 1
fi
[ ${#skipped[@]} -eq 0 ] || echo "run_ctest: ${#skipped[@]} test(s) skipped as allowed: ${skipped[*]}"
exit 0
