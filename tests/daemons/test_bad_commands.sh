#!/bin/bash
# bad_commands: ismpcd --lockstep --cmd-timeout 0 and simd --lockstep walk while
# drive_bad_commands.py publishes valid, rejected and clamped commands on ISMPC_GAIT_CMD (its
# docstring has the schedule); check_bad_commands.py checks from the log that ismpcd answered
# every state, counted each fault, never applied a rejected command and walked as documented.
# The stale-command watchdog is off here (--cmd-timeout 0): the driver sends each command once,
# so what the robot does follows from the last accepted one only; test_stale_command.sh covers
# the watchdog.
# Usage: test_bad_commands.sh COMMON-OPTIONS
. "$(dirname "$0")/lib.sh"
[ ${#ARGS[@]} -eq 0 ] || setup_error "unknown option ${ARGS[0]}"
require_files "$ISMPCD" "$SIMD"
prepare
DURATION=12

start_logger
NICE=$LOCKSTEP_NICE start ismpcd 60 "$ISMPCD" --lockstep --robot nao --cmd-timeout 0 --duration "$((DURATION + 2))"
wait_status ismpcd READY 10 && wait_logging 5 || exit 1
NICE=$LOCKSTEP_NICE start driver 60 "$PY" "$HERE/drive_bad_commands.py" --types "$TYPES" --manifest "$OUT/sent.json" \
    --timeout "$(scaled 10)"
wait_line driver listening 10 || exit 1
NICE=$LOCKSTEP_NICE start simd 60 "$SIMD" --lockstep --plant lip --robot nao --duration "$DURATION" \
    --lockstep-timeout-ms 2000
finish simd 0
finish driver 0
stop ismpcd INT 0
stop_logger
cat "$OUT/driver.out"

check check_bad_commands.py --log "$LOG" --manifest "$OUT/sent.json" --duration "$DURATION"
exit "$FAILED"
