#!/bin/bash
# replay: `ismpc-replay LOG --ismpcd ISMPCD --robot R` feeds a recorded walk (the NAO lockstep
# walk's log, a ctest fixture) to a fresh ismpcd and compares every plan with the recorded one;
# it must exit 0 and say "all identical".
# Usage: test_replay.sh COMMON-OPTIONS --log FILE --robot nao|hrp4
. "$(dirname "$0")/lib.sh"

SRC_LOG= ROBOT=nao
set -- "${ARGS[@]}"
while [ $# -gt 0 ]; do
    case "$1" in
    --log) SRC_LOG=$2; shift 2 ;;
    --robot) ROBOT=$2; shift 2 ;;
    *) setup_error "unknown option $1" ;;
    esac
done
require_files "$ISMPCD" "$REPLAY" "$SRC_LOG"
prepare

start replay 120 "$REPLAY" "$SRC_LOG" --ismpcd "$ISMPCD" --robot "$ROBOT"
finish replay 0
cat "$OUT/replay.err" "$OUT/replay.out"
if grep -q "all identical" "$OUT/replay.out" "$OUT/replay.err"; then
    say "ok   replay: $(grep -h 'plans compared' "$OUT/replay.out" "$OUT/replay.err" | tail -n 1); bound: exit 0 and \"all identical\""
else
    fail "ismpc-replay did not report \"all identical\" (bound: every plan bit-identical but seq, qp_us, tick_us)"
fi
exit "$FAILED"
