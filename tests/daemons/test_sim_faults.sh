#!/bin/bash
# sim_faults: one simd case of the fault battery (drive_sim_faults.py sends the input,
# check_sim_faults.py checks the daemons' own counters and exit codes).
# Usage: test_sim_faults.sh COMMON-OPTIONS --case reset|reset_paths|push|stall|second_publisher
#        [--realtime]
#        [--plant lip|ode] [--duration S] [--at T] [--stall S]
. "$(dirname "$0")/lib.sh"
CASE= REALTIME=0 PLANT=lip DURATION=4 AT=2.0 STALL=0.2
set -- "${ARGS[@]}"
while [ $# -gt 0 ]; do
    case "$1" in
    --case) CASE=$2; shift 2 ;;
    --realtime) REALTIME=1; shift ;;
    --plant) PLANT=$2; shift 2 ;;
    --duration) DURATION=$2; shift 2 ;;
    --at) AT=$2; shift 2 ;;
    --stall) STALL=$2; shift 2 ;;
    *) setup_error "unknown option $1" ;;
    esac
done
[ -n "$CASE" ] || setup_error "--case NAME missing"
require_files "$ISMPCD" "$SIMD"
prepare

MODE=(--lockstep)
[ "$REALTIME" = 1 ] && MODE=()
GEN_NICE=$LOCKSTEP_NICE
[ "$REALTIME" = 1 ] && GEN_NICE=0
# --realtime: simd paces itself to the wall clock. ismpcd stays in lockstep (one tick per state,
# as in daemon_stale_command) except for the stall, which is about its real-time loop: its own
# timer would make the run depend on the machine's load (a stalled tick is a fall)
GEN_MODE=(--lockstep)
[ "$CASE" = stall ] && GEN_MODE=()
if [ "$CASE" = second_publisher ]; then
    NICE=$GEN_NICE start ismpcd_b 120 "$ISMPCD" "${GEN_MODE[@]}" --robot nao --cmd-timeout 0 --stats-interval 0.1
    wait_status ismpcd READY 10 || exit 1
fi
NICE=$GEN_NICE start ismpcd 120 "$ISMPCD" "${GEN_MODE[@]}" --robot nao --cmd-timeout 0 --stats-interval 0.1
wait_status ismpcd READY 10 || exit 1
pid=$(child_pid ismpcd)
[ -n "$pid" ] || setup_error "cannot find the pid of ismpcd"
start driver 120 "$PY" "$HERE/drive_sim_faults.py" --types "$TYPES" --case "$CASE" --at "$AT" \
    --dir "$OUT" --scenario "$HERE/nao_restart.scn" --pid "$pid" --stall "$STALL" --timeout "$(scaled 60)" \
    --result "$OUT/result.json"
wait_line driver listening 10 || exit 1
NICE=$GEN_NICE start simd 120 "$SIMD" "${MODE[@]}" --plant "$PLANT" --robot nao --duration "$DURATION" \
    --lockstep-timeout-ms 2000 --stats-interval 0.2
finish simd 0 3
finish driver 0
cat "$OUT/driver.out"
stop ismpcd INT 0 3
[ "$CASE" = second_publisher ] && stop ismpcd_b INT 0
RT_OPT=()
[ "$REALTIME" = 1 ] && RT_OPT=(--realtime)
check check_sim_faults.py --case "$CASE" --result "$OUT/result.json" --simd-rc "$RC_simd" \
    --ismpcd-rc "$RC_ismpcd" "${RT_OPT[@]}"
exit "$FAILED"
