#!/bin/bash
# run_realtime: one real-time closed-loop run, as a user starts the daemons: ismpcd --robot R and
# simd --robot R --plant P without --lockstep (ismpcd ticks on its own timer at 1/delta on the
# latest state, simd paces its physics to the wall clock), ismpc-cmd playing the scenario's
# commands in robot time, everything recorded by ismpc-record; check_closed_loop.py --realtime
# checks the log (no fall, no soft fallback, no deadline miss in ismpcd, every simd tick given a
# fresh plan, the CoM tracking, ZMP, landing and end checks of the lockstep runs) and writes
# OUT/result.json. Both daemons load the robot's configuration (models/<robot>/*.conf) themselves.
#
# Usage: run_realtime.sh COMMON-OPTIONS --robot nao|hrp4 --scenario FILE [--plant lip|ode]
#          [--config FILE] [--duration SEC]
# COMMON-OPTIONS: see tests/daemons/lib.sh. Run inside tools/netns-run; exit 0 pass, 1 fail,
# 2 set-up error.
. "$(dirname "$0")/../daemons/lib.sh"

ROBOT= SCENARIO= PLANT=ode CONFIG= DURATION=
set -- "${ARGS[@]}"
while [ $# -gt 0 ]; do
    case "$1" in
    --robot) ROBOT=$2; shift 2 ;;
    --scenario) SCENARIO=$2; shift 2 ;;
    --plant) PLANT=$2; shift 2 ;;
    --config) CONFIG=$2; shift 2 ;;
    --duration) DURATION=$2; shift 2 ;;
    *) setup_error "unknown option $1" ;;
    esac
done
[ -n "$SCENARIO" ] || setup_error "--scenario FILE is needed"
[ -n "$ROBOT" ] || setup_error "--robot is needed"
require_files "$ISMPCD" "$SIMD" "$CMD" "$SCENARIO" ${CONFIG:+"$CONFIG"}
TEST_NAME="$TEST_NAME[$(basename "$SCENARIO" .scn), $PLANT, real time]"
if [ -z "$DURATION" ]; then
    DURATION=$(sed -n 's/^[[:space:]]*duration[[:space:]]*=[[:space:]]*\([0-9.]*\).*/\1/p' "$SCENARIO" | head -n 1)
fi
[ -n "$DURATION" ] || setup_error "no --duration and no 'duration' in $SCENARIO"
prepare
SCN="$OUT/scenario.scn"
cp "$SCENARIO" "$SCN"
CONFIG_OPT=(${CONFIG:+--config "$CONFIG"})
WALL=$(awk -v d="$DURATION" 'BEGIN { printf "%d", 30 + 2 * d }') # s wall (x SCALE)

start_logger
# ismpcd first, READY before simd starts; the player listens before simd publishes
start ismpcd "$WALL" "$ISMPCD" --robot "$ROBOT" "${CONFIG_OPT[@]}"
wait_status ismpcd READY 10 && wait_logging 5 || exit 1
start cmd "$WALL" "$CMD" --scenario "$SCN"
start simd "$WALL" "$SIMD" --plant "$PLANT" --robot "$ROBOT" --scenario "$SCN" "${CONFIG_OPT[@]}" \
    --duration "$DURATION"
t0=$(date +%s.%N)
finish simd 0
WALK_WALL=$(awk -v a="$t0" -v b="$(date +%s.%N)" 'BEGIN { printf "%.2f", b - a }')
say "real-time run of $DURATION s robot time ($PLANT plant) took $WALK_WALL s wall"
if [ "${RC_simd:-0}" = 0 ]; then finish cmd 0; else stop cmd INT 0; fi
stop ismpcd INT 0
stop_logger

check ../sim/check_closed_loop.py --realtime --plan-bin "$(dirname "$ISMPCD")/ismpc-plan" --log "$LOG" \
    --robot "$ROBOT" --plant "$PLANT" --scenario "$SCN" "${CONFIG_OPT[@]}" --duration "$DURATION" \
    --simd-rc "${RC_simd:-}" --wall "$WALK_WALL" --name "$(basename "$SCENARIO" .scn) (real time)" \
    --result "$OUT/result.json"
exit "$FAILED"
