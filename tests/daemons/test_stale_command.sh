#!/bin/bash
# stale_command: ismpcd --lockstep --cmd-timeout 0.5 with simd in real time (so that robot time
# is wall time and the timeout is reached by simply stopping the commands); ismpc-cmd sends one
# walking command at 20 Hz for 2 s (one-command mode, --duration), then nothing.
# check_stale.py checks that FAULT_CMD_STALE is raised once, 0.5 s of robot time after the last
# command, and that the robot stops through the gait: back to STANDING, at rest, never fallen.
# Usage: test_stale_command.sh COMMON-OPTIONS
. "$(dirname "$0")/lib.sh"
[ ${#ARGS[@]} -eq 0 ] || setup_error "unknown option ${ARGS[0]}"
require_files "$ISMPCD" "$SIMD" "$CMD"
prepare
TIMEOUT=0.5 DURATION=6

start_logger
start ismpcd 60 "$ISMPCD" --lockstep --robot nao --cmd-timeout "$TIMEOUT" --duration "$((DURATION + 2))"
wait_status ismpcd READY 10 && wait_logging 5 || exit 1
start simd 60 "$SIMD" --plant lip --robot nao --duration "$DURATION"
wait_status simd RUNNING 10 || exit 1
start cmd 30 "$CMD" --vx 0.1 --rate 20 --duration 2
finish cmd 0
finish simd 0
stop ismpcd INT 0
stop_logger

check check_stale.py --log "$LOG" --cmd-timeout "$TIMEOUT"
exit "$FAILED"
