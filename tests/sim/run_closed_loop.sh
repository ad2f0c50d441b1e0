#!/bin/bash
# run_closed_loop: one closed-loop scenario run. ismpcd --lockstep and simd --lockstep (plant
# --plant: lip, or ode with a robot model) walk a scenario played by ismpc-cmd, with optional
# pushes, everything recorded by ismpc-record; check_closed_loop.py checks the log (protocol, no
# fall, CoM tracking, ZMP in the support polygon, feet landing on the planned footsteps, where
# the robot ends) and writes OUT/result.json.
#
# Usage: run_closed_loop.sh COMMON-OPTIONS --robot nao|hrp4 --scenario FILE [--plant lip|ode]
#          [--config FILE] [--duration SEC] [--push "T FX FY DT"]... [--expect-fall] [--open-loop]
#   --robot      must match the scenario's `robot` (default: the scenario's)
#   --plant      simd's plant (default lip)
#   --config     overrides given to both ismpcd and simd on top of the robot's configuration
#                (a push search's `beta = inf`, say)
#   --duration   robot time simd runs (default: the scenario's `duration`)
#   --push       a push on the torso (the CoM for the LIP plant): start T (s, robot time), force
#                FX FY (N, world frame), for DT s; repeatable. Given to simd as `push` lines of a
#                copy of the scenario (OUT/scenario.scn), which both simd and ismpc-cmd read.
#   --expect-fall  a fall is the expected outcome (the push search probing past the limit): the
#                run still fails, but a fall is not reported as simd misbehaving
#   --open-loop  ismpcd --open-loop: the MPC runs on its own model, not on the measured CoM
# Both daemons load the robot's configuration (models/<robot>/*.conf) themselves, as a user's
# `ismpcd --robot R` and `simd --robot R` do: this driver sets no gain or option of its own.
# COMMON-OPTIONS: see tests/daemons/lib.sh. Run inside tools/netns-run; exit 0 pass, 1 fail,
# 2 set-up error.
. "$(dirname "$0")/../daemons/lib.sh"

ROBOT= SCENARIO= PLANT=lip CONFIG= DURATION= EXPECT_FALL=0 OPEN_LOOP=()
PUSHES=()
set -- "${ARGS[@]}"
while [ $# -gt 0 ]; do
    case "$1" in
    --robot) ROBOT=$2; shift 2 ;;
    --scenario) SCENARIO=$2; shift 2 ;;
    --plant) PLANT=$2; shift 2 ;;
    --config) CONFIG=$2; shift 2 ;;
    --duration) DURATION=$2; shift 2 ;;
    --push) PUSHES+=("$2"); shift 2 ;;
    --expect-fall) EXPECT_FALL=1; shift ;;
    --open-loop) OPEN_LOOP=(--open-loop); shift ;; # ismpcd on its own model, not the measured CoM
    *) setup_error "unknown option $1" ;;
    esac
done
[ -n "$SCENARIO" ] || setup_error "--scenario FILE is needed"
require_files "$ISMPCD" "$SIMD" "$CMD" "$SCENARIO" ${CONFIG:+"$CONFIG"}
TEST_NAME="$TEST_NAME[$(basename "$SCENARIO" .scn)${PUSHES[*]:+ +push}, $PLANT${OPEN_LOOP[*]:+, open loop}]"

# `key = value` of the scenario (first occurrence), comments stripped
scenario_key() {
    sed -n "s/^[[:space:]]*$1[[:space:]]*=[[:space:]]*\([^#]*\).*/\1/p" "$SCENARIO" | head -n 1 |
        sed 's/[[:space:]]*$//'
}
SCN_ROBOT=$(scenario_key robot)
[ -n "$ROBOT" ] || ROBOT=$SCN_ROBOT
[ "$ROBOT" = "$SCN_ROBOT" ] || setup_error "--robot $ROBOT, but $SCENARIO is for '$SCN_ROBOT'"
[ -n "$DURATION" ] || DURATION=$(scenario_key duration)
[ -n "$DURATION" ] || setup_error "no --duration and no 'duration' in $SCENARIO"
for p in "${PUSHES[@]}"; do
    [ "$(echo "$p" | wc -w)" = 4 ] || setup_error "--push '$p': give 'T FX FY DT'"
done
prepare

# the scenario as run: the file plus the pushes
SCN="$OUT/scenario.scn"
{
    cat "$SCENARIO"
    echo
    echo "# added by run_closed_loop.sh --push"
    for p in "${PUSHES[@]}"; do echo "push = $p"; done
} >"$SCN"
CONFIG_OPT=(${CONFIG:+--config "$CONFIG"})
# ismpcd's bound is past simd's (its --duration counts from the first state; simd's last state
# is one period before its own); it is stopped by SIGINT. Integer seconds for ismpcd.
GEN_DURATION=$(awk -v d="$DURATION" 'BEGIN { printf "%d", d + 2.999 }')
WALL=$(awk -v d="$DURATION" 'BEGIN { printf "%d", 60 + 10 * d }') # s wall, generous (x SCALE)

start_logger
NICE=$LOCKSTEP_NICE start ismpcd "$WALL" "$ISMPCD" --lockstep "${OPEN_LOOP[@]}" --robot "$ROBOT" "${CONFIG_OPT[@]}" \
    --duration "$GEN_DURATION"
wait_status ismpcd READY 10 && wait_logging 5 || exit 1
# the player first: it only publishes on states, so it must be listening before simd starts
start cmd "$WALL" "$CMD" --scenario "$SCN"
NICE=$LOCKSTEP_NICE start simd "$WALL" "$SIMD" --lockstep --plant "$PLANT" --robot "$ROBOT" \
    --scenario "$SCN" "${CONFIG_OPT[@]}" --duration "$DURATION" \
    --lockstep-timeout-ms "$((2000 * SCALE))"
t0=$(date +%s.%N)
if [ "$EXPECT_FALL" = 1 ]; then finish simd 0 3; else finish simd 0; fi
WALK_WALL=$(awk -v a="$t0" -v b="$(date +%s.%N)" 'BEGIN { printf "%.2f", b - a }')
say "lockstep run of $DURATION s robot time ($PLANT plant) took $WALK_WALL s wall"
# after a fall simd stops publishing states: the player would wait for more, stop it
if [ "${RC_simd:-0}" = 0 ]; then finish cmd 0; else stop cmd INT 0; fi
stop ismpcd INT 0
stop_logger

# check() runs checkers beside lib.sh (tests/daemons/); this one lives in tests/sim/
check ../sim/check_closed_loop.py --plan-bin "$(dirname "$ISMPCD")/ismpc-plan" --log "$LOG" --robot "$ROBOT" --plant "$PLANT" --scenario "$SCN" \
    "${CONFIG_OPT[@]}" --duration "$DURATION" --simd-rc "${RC_simd:-}" --wall "$WALK_WALL" \
    --name "$(basename "$SCENARIO" .scn)${PUSHES[*]:+ + push ${PUSHES[*]}}" --result "$OUT/result.json"
exit "$FAILED"
