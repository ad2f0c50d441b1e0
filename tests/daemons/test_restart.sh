#!/bin/bash
# restart: a lockstep NAO walk (tests/daemons/nao_restart.scn played by ismpc-cmd); at robot
# time 4 s ismpcd gets SIGKILL (sent by lcmwait.py the moment it sees that state); simd, with
# --lockstep-timeout-ms 500, reports FAULT_LOCKSTEP_TIMEOUT and republishes the same state; once
# its status shows the fault a fresh ismpcd starts, answers the republished state from the
# measured state, and ismpc-cmd's heartbeat gives it the command again. check_restart.py checks
# the protocol across the restart, the faults, and that the robot walks on without falling.
# Usage: test_restart.sh COMMON-OPTIONS
. "$(dirname "$0")/lib.sh"
[ ${#ARGS[@]} -eq 0 ] || setup_error "unknown option ${ARGS[0]}"
require_files "$ISMPCD" "$SIMD" "$CMD"
prepare
SCENARIO=$HERE/nao_restart.scn DURATION=12 KILL_AT=4.0

start_logger
NICE=$LOCKSTEP_NICE start ismpcd1 60 "$ISMPCD" --lockstep --robot nao --duration "$((DURATION + 2))"
wait_status ismpcd READY 10 && wait_logging 5 || exit 1
pid1=$(child_pid ismpcd1)
[ -n "$pid1" ] || setup_error "cannot find the pid of the first ismpcd"
start killer 60 "$PY" "$HERE/lcmwait.py" --types "$TYPES" --timeout "$(scaled 20)" state --at "$KILL_AT" \
    --kill "$pid1" --signal KILL
wait_line killer listening 10 || exit 1
start cmd 60 "$CMD" --scenario "$SCENARIO"
NICE=$LOCKSTEP_NICE start simd 60 "$SIMD" --lockstep --plant lip --robot nao --duration "$DURATION" \
    --lockstep-timeout-ms 500
finish killer 0 && cat "$OUT/killer.out"
finish ismpcd1 137 # killed
wait_status simd FAULT 10 FAULT_LOCKSTEP_TIMEOUT || exit 1
NICE=$LOCKSTEP_NICE start ismpcd2 60 "$ISMPCD" --lockstep --robot nao --duration "$((DURATION + 2))"
finish simd 0
finish cmd 0
stop ismpcd2 INT 0
stop_logger

check check_restart.py --log "$LOG" --scenario "$SCENARIO" --duration "$DURATION"
exit "$FAILED"
