#!/bin/bash
# timing: a real-time walk of --seconds s: ismpcd (fixed-rate loop at the robot's rate: NAO
# 100 Hz, HRP-4 200 Hz), simd in real time (LIP plant), ismpc-cmd sending a walking command at
# 10 Hz. check_timing.py reads ismpcd's statuses and plans: no deadline miss, tick_max_us below
# the period (x ISMPC_TIMING_SCALE, x10 more in the sanitizer build), p50 / p99 / max printed.
# --tick-budget F: ismpcd's deadline guard at F x the period, and ticks answered by it expected.
# Usage: test_timing.sh COMMON-OPTIONS --robot nao|hrp4 --seconds S [--tick-budget F]
. "$(dirname "$0")/lib.sh"
ROBOT=nao SECONDS_RT=20 BUDGET=() GUARDED=()
set -- "${ARGS[@]}"
while [ $# -gt 0 ]; do
    case "$1" in
    --robot) ROBOT=$2; shift 2 ;;
    --seconds) SECONDS_RT=$2; shift 2 ;;
    --tick-budget) BUDGET=(--tick-budget "$2"); GUARDED=(--guarded); shift 2 ;;
    *) setup_error "unknown option $1" ;;
    esac
done
case "$ROBOT" in
nao) VX=0.1 ;;
hrp4) VX=0.2 ;;
*) setup_error "--robot $ROBOT: nao or hrp4" ;;
esac
require_files "$ISMPCD" "$SIMD" "$CMD"
prepare

# real time: the timeouts are wall-clock bounds on a run of SECONDS_RT s, not x SCALE
start_logger
start ismpcd "$((SECONDS_RT + 30))" "$ISMPCD" --robot "$ROBOT" --duration "$((SECONDS_RT + 10))" "${BUDGET[@]}"
wait_status ismpcd READY 10 && wait_logging 5 || exit 1
start cmd "$((SECONDS_RT + 30))" "$CMD" --vx "$VX" --rate 10 --duration "$((SECONDS_RT + 10))"
start simd "$((SECONDS_RT + 30))" "$SIMD" --plant lip --robot "$ROBOT" --duration "$SECONDS_RT"
finish simd 0
stop ismpcd INT 0
stop cmd INT 0
stop_logger
tail -n 1 "$OUT/simd.err"

check check_timing.py --log "$LOG" --robot "$ROBOT" --seconds "$SECONDS_RT" "${GUARDED[@]}"
exit "$FAILED"
