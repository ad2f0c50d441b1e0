#!/bin/bash
# bad_states: ismpcd --lockstep answers a driver that plays the robot (drive_bad_states.py:
# standing states with bad ones between them: time going back, repeated, NaN, garbage, a time
# jump); check_bad_states.py checks from the log that each was counted and dropped (or, for the
# jump, reported and used) and that every good state was answered.
# Usage: test_bad_states.sh COMMON-OPTIONS
. "$(dirname "$0")/lib.sh"
[ ${#ARGS[@]} -eq 0 ] || setup_error "unknown option ${ARGS[0]}"
require_files "$ISMPCD"
prepare

start_logger
start ismpcd 60 "$ISMPCD" --lockstep --robot nao --duration 5 # robot time: the states end at 2.19 s
wait_status ismpcd READY 10 && wait_logging 5 || exit 1
start driver 60 "$PY" "$HERE/drive_bad_states.py" --types "$TYPES" --manifest "$OUT/sent.json" \
    --timeout "$(scaled 2)"
finish driver 0
stop ismpcd INT 0
stop_logger
cat "$OUT/driver.out"

check check_bad_states.py --log "$LOG" --manifest "$OUT/sent.json"
exit "$FAILED"
