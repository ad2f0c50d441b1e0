#!/bin/bash
# render_live: ismpc-render --live on a running simulation. ismpcd --lockstep (closed loop) and simd
# --lockstep --plant ode walk HRP-4 forward for 3.5 s (ismpc-cmd playing hrp4_forward_backward),
# recorded by ismpc-record, while two renderers listen:
#   - snapshots at 1 s and 2.5 s and a composite up to 3 s (--at, --strobe, --to): it stops by
#     itself once the robot time reaches 3 s;
#   - a composite of the whole walk (--strobe without --to): it stops 1 s after the last state.
# Checks: both exit 0 with their PNGs, none blank, the robot drawn (its pixels' colours); the
# pictures of the running simulation match those drawn from its recorded log (at most
# MAX_DIFFER_FRACTION of the pixels differ: a state missing from the recording would move a
# path segment; with nothing lost they are identical); and with no simulation running, --live --wait 1 is a clear
# error naming the channel, exit 2, no file left.
# Usage: test_render_live.sh COMMON-OPTIONS --render ISMPC_RENDER --png-check PNG_CHECK
# (COMMON-OPTIONS: see tests/daemons/lib.sh). Run inside tools/netns-run.
. "$(dirname "$0")/../daemons/lib.sh"

RENDER= PNG_CHECK=
set -- "${ARGS[@]}"
while [ $# -gt 0 ]; do
    case "$1" in
    --render) RENDER=$2; shift 2 ;;
    --png-check) PNG_CHECK=$2; shift 2 ;;
    *) setup_error "unknown option $1" ;;
    esac
done
MAX_DIFFER_FRACTION=0.002
ROBOT=hrp4
SCENARIO=$SRC/tools/scenarios/hrp4_forward_backward.scn
DURATION=3.5
require_files "$ISMPCD" "$SIMD" "$CMD" "$RENDER" "$PNG_CHECK" "$SCENARIO"
: "${GALLIUM_DRIVER:=llvmpipe}" "${LP_NUM_THREADS:=1}"
export GALLIUM_DRIVER LP_NUM_THREADS
prepare
PICTURES=(--robot "$ROBOT" --at 1,2.5 --strobe 6 --to 3 --size 320x240 --camera side)
WHOLE=(--robot "$ROBOT" --strobe 4 --size 320x240)

# wait_err NAME TEXT: TEXT appears on NAME's stderr (the renderer says it is subscribed)
wait_err() {
    local i
    for i in $(seq 1 "$(awk -v s="$SCALE" 'BEGIN { printf "%d", 200 * s }')"); do
        grep -q -- "$2" "$OUT/$1.err" 2>/dev/null && return 0
        sleep 0.05
    done
    fail "$1 did not say '$2' on stderr within $((10 * SCALE)) s"
    return 1
}

# not blank, and the robot's colours drawn
looks_drawn() {
    local line colours
    line=$("$PNG_CHECK" "$1") || { fail "$1: unreadable PNG"; return; }
    colours=$(echo "$line" | awk '{ print $4 }')
    [ "$colours" -gt 50 ] || fail "$1: only $colours colours: blank?"
}

mkdir -p "$OUT/live" "$OUT/whole" "$OUT/fromlog" "$OUT/nosim"
start_logger
NICE=$LOCKSTEP_NICE start ismpcd 120 "$ISMPCD" --lockstep --robot "$ROBOT" --duration 6
wait_status ismpcd READY 10 && wait_logging 5 || exit 1
start render 120 "$RENDER" --live "${PICTURES[@]}" --out "$OUT/live" -v
start whole 120 "$RENDER" --live "${WHOLE[@]}" --idle 1 --out "$OUT/whole" -v
wait_err render "listening on" && wait_err whole "listening on" || exit 1
start cmd 120 "$CMD" --scenario "$SCENARIO"
NICE=$LOCKSTEP_NICE start simd 120 "$SIMD" --lockstep --plant ode --robot "$ROBOT" \
    --scenario "$SCENARIO" --duration "$DURATION" \
    --lockstep-timeout-ms "$((2000 * SCALE))"
finish simd 0
finish render 0
finish whole 0
stop cmd INT 0
stop ismpcd INT 0
stop_logger
say "live: $(grep -h 'states,' "$OUT/render.err" "$OUT/whole.err" | tr '\n' ' ')"

for f in live/t1.000.png live/t2.500.png live/strobe.png whole/strobe.png; do
    [ -f "$OUT/$f" ] && looks_drawn "$OUT/$f" || fail "--live wrote no $f ($(cat "$OUT/render.err"))"
done

# the same pictures from the recorded log
"$RENDER" --log "$LOG" "${PICTURES[@]}" --out "$OUT/fromlog" > /dev/null 2> "$OUT/fromlog.err" ||
    fail "from the log: $(cat "$OUT/fromlog.err")"
for f in t1.000.png t2.500.png strobe.png; do
    d=$("$PNG_CHECK" --diff "$OUT/live/$f" "$OUT/fromlog/$f") || { fail "$f: cannot compare"; continue; }
    n=$(echo "$d" | awk '{ print $2 }')
    say "$f: live against the log: $d (of $((320 * 240)) pixels)"
    awk -v n="$n" -v m="$MAX_DIFFER_FRACTION" 'BEGIN { exit !(n <= m * 320 * 240) }' ||
        fail "$f: $n pixels differ between the live picture and the log's (bound $MAX_DIFFER_FRACTION)"
done

# nothing running: a clear error, no file
"$RENDER" --live "${PICTURES[@]}" --wait 1 --out "$OUT/nosim" > /dev/null 2> "$OUT/nosim.err"
rc=$?
[ $rc -eq 2 ] || fail "--live without a simulation: exit $rc, expected 2"
grep -q "no state on ISMPC_STATE within 1 s" "$OUT/nosim.err" ||
    fail "--live without a simulation: message does not name the channel: $(cat "$OUT/nosim.err")"
[ -z "$(ls -A "$OUT/nosim")" ] || fail "--live without a simulation left files: $(ls -A "$OUT/nosim")"
exit "$FAILED"
