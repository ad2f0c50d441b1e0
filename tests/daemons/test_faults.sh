#!/bin/bash
# faults: one case of the fault battery (drive_faults.py has the cases). ismpcd --lockstep answers
# a driver that plays the robot and sends the case's bad input; the driver checks ismpcd's own
# status counters (no recording) and that it answered every good state; ismpcd must then still
# stop cleanly on SIGINT (exit 0): it kept running through the faults.
# Usage: test_faults.sh COMMON-OPTIONS --case NAME [ISMPCD-OPTIONS...]
. "$(dirname "$0")/lib.sh"
CASE=
EXTRA=()
set -- "${ARGS[@]}"
while [ $# -gt 0 ]; do
    case "$1" in
    --case) CASE=$2; shift 2 ;;
    *) EXTRA+=("$1"); shift ;;
    esac
done
[ -n "$CASE" ] || setup_error "--case NAME missing"
require_files "$ISMPCD"
prepare

# run_case DRIVER-OPTIONS...: a fresh ismpcd, the driver, ismpcd stopped by SIGINT
MODE=(--lockstep --cmd-timeout 0)
[ "$CASE" = no_states ] && MODE=(--cmd-timeout 1) # real time, the watchdog on
run_case() {
    start ismpcd 120 "$ISMPCD" "${MODE[@]}" --robot nao --stats-interval 0.05 "${EXTRA[@]}"
    wait_status ismpcd READY 10 || exit 1
    start driver 120 "$PY" "$HERE/drive_faults.py" --types "$TYPES" --case "$CASE" \
        --timeout "$(scaled 2)" "$@"
    finish driver 0
    cat "$OUT/driver.out"
    stop ismpcd INT 0
}

if [ "$CASE" = second_publisher ]; then
    # a second ismpcd on the same bus and prefix, for the whole run
    start ismpcd_b 120 "$ISMPCD" "${MODE[@]}" --robot nao --stats-interval 0.05
    wait_status ismpcd READY 10 || exit 1
    run_case
    stop ismpcd_b INT 0
elif [ "$CASE" = time_jump ]; then
    # the reference run without the jump, then the run with it, compared plan by plan
    run_case --phase ref --save "$OUT/plans_ref.json"
    mv "$OUT/driver.out" "$OUT/driver_ref.out"
    run_case --phase jump --compare "$OUT/plans_ref.json"
else
    run_case
fi
exit "$FAILED"
