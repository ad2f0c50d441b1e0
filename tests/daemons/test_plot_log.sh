#!/bin/bash
# plot smoke test: ismpc-plot (the wrapper tools/CMakeLists.txt writes into the build tree: the
# venv's Python on tools/ismpc_plot.py with this build's types) on the NAO lockstep walk's log
# writes OUT/walk_{top,xy,timing}.png, each a non-trivial PNG. Reads a file only: no LCM traffic,
# so no network namespace.
# Usage: test_plot_log.sh --out DIR --plot PATH --log FILE
set -u
OUT= PLOT= LOG=
while [ $# -gt 0 ]; do
    case "$1" in
    --out) OUT=$2; shift 2 ;;
    --plot) PLOT=$2; shift 2 ;;
    --log) LOG=$2; shift 2 ;;
    *) echo "test_plot_log: unknown option $1" >&2; exit 2 ;;
    esac
done
for f in "$PLOT" "$LOG"; do
    [ -n "$f" ] && [ -e "$f" ] || { echo "test_plot_log: set-up error: missing '$f'" >&2; exit 2; }
done
rm -rf "$OUT" && mkdir -p "$OUT" || exit 2
t0=$(date +%s.%N)
"$PLOT" "$LOG" -o "$OUT/walk" >"$OUT/plot.out" 2>"$OUT/plot.err"
rc=$?
failed=0
[ "$rc" = 0 ] || { echo "test_plot_log: FAIL: ismpc-plot exited $rc:"; cat "$OUT/plot.err"; failed=1; }
for k in top xy timing; do
    f="$OUT/walk_$k.png"
    size=$(stat -c %s "$f" 2>/dev/null || echo 0)
    magic=$(head -c 8 "$f" 2>/dev/null | od -An -tx1 | tr -d ' \n')
    if [ "$magic" = 89504e470d0a1a0a ] && [ "$size" -gt 10000 ]; then
        echo "  ok   $f: PNG of $size bytes; bound: PNG signature, > 10000 bytes"
    else
        echo "  FAIL $f: signature '$magic', $size bytes; bound: PNG signature, > 10000 bytes"
        failed=1
    fi
done
echo "test_plot_log: $([ $failed = 0 ] && echo PASS || echo FAIL) in $(awk -v a="$t0" -v b="$(date +%s.%N)" 'BEGIN { printf "%.1f", b - a }') s"
exit $failed
