#!/bin/bash
# walk_lockstep: ismpcd --lockstep and simd --lockstep (LIP plant) walk a scenario played by
# ismpc-cmd, everything recorded by ismpc-record; check_walk.py checks the log (every state answered
# by one plan in order, no decode errors, no faults, QPs solved, never fallen, the final CoM
# against the scenario's template displacement).
# Usage: test_walk.sh COMMON-OPTIONS --robot nao|hrp4 --scenario FILE --duration SEC
# (COMMON-OPTIONS: see lib.sh). The log stays in OUT/log.lcm for the replay and plot tests.
. "$(dirname "$0")/lib.sh"

ROBOT=nao SCENARIO= DURATION=
set -- "${ARGS[@]}"
while [ $# -gt 0 ]; do
    case "$1" in
    --robot) ROBOT=$2; shift 2 ;;
    --scenario) SCENARIO=$2; shift 2 ;;
    --duration) DURATION=$2; shift 2 ;;
    *) setup_error "unknown option $1" ;;
    esac
done
[ -n "$SCENARIO" ] && [ -n "$DURATION" ] || setup_error "--scenario and --duration are needed"
require_files "$ISMPCD" "$SIMD" "$CMD" "$SCENARIO"
prepare

start_logger
# ismpcd's own bound is a little past simd's: its --duration counts robot time from the first
# state, and simd's last state is one period before its --duration; it is stopped by SIGINT
NICE=$LOCKSTEP_NICE start ismpcd 60 "$ISMPCD" --lockstep --robot "$ROBOT" --duration "$((DURATION + 2))"
wait_status ismpcd READY 10 && wait_logging 5 || exit 1
# the player first: it only publishes on states, so it must be listening before simd starts
start cmd 60 "$CMD" --scenario "$SCENARIO"
NICE=$LOCKSTEP_NICE start simd 60 "$SIMD" --lockstep --plant lip --robot "$ROBOT" --duration "$DURATION" --lockstep-timeout-ms 2000
t0=$(date +%s.%N)
finish simd 0
say "lockstep walk of $DURATION s robot time took $(awk -v a="$t0" -v b="$(date +%s.%N)" 'BEGIN { printf "%.2f", b - a }') s wall"
finish cmd 0
stop ismpcd INT 0
stop_logger

check check_walk.py --log "$LOG" --robot "$ROBOT" --scenario "$SCENARIO" --duration "$DURATION"
exit "$FAILED"
