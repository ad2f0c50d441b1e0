# tests/daemons/lib.sh: sourced by the daemon test drivers (tests/daemons/test_*.sh).
#
# A driver runs inside tools/netns-run (ctest starts it so; it refuses to run elsewhere), starts
# the daemons bounded by their own --duration and a timeout(1) wrapper, waits for READY by
# reading status messages (lcmwait.py), records the bus with ismpc-record and hands the
# log to a Python checker that prints each measured value against its bound.
#
# Common options (from tests/daemons/CMakeLists.txt and tests/CMakeLists.txt): --out DIR (artefacts; emptied first) --ismpcd P
# --simd P --cmd P --replay P --record P --python P (the venv's) --types DIR (<build>/lcmgen/python)
# --src DIR (the source tree). Anything else is left in ARGS for the driver.
# Environment: ISMPC_SANITIZED=1 (sanitizer build): every timeout x20 (SCALE).
# Exit status of a driver: 0 pass, 1 fail, 2 set-up error; never 77 (reserved for netns-run's
# "no user namespaces", which ctest reports as a skip).

set -u

HERE=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
TEST_NAME=$(basename "$0" .sh)
OUT= ISMPCD= SIMD= CMD= REPLAY= RECORD= PY= TYPES= SRC=
ARGS=()
while [ $# -gt 0 ]; do
    case "$1" in
    --out) OUT=$2; shift 2 ;;
    --ismpcd) ISMPCD=$2; shift 2 ;;
    --simd) SIMD=$2; shift 2 ;;
    --cmd) CMD=$2; shift 2 ;;
    --replay) REPLAY=$2; shift 2 ;;
    --record) RECORD=$2; shift 2 ;;
    --python) PY=$2; shift 2 ;;
    --types) TYPES=$2; shift 2 ;;
    --src) SRC=$2; shift 2 ;;
    *) ARGS+=("$1"); shift ;;
    esac
done
[ -n "$SRC" ] || SRC=$(cd "$HERE/../.." && pwd)

SCALE=1
[ "${ISMPC_SANITIZED:-0}" = 1 ] && SCALE=20
FAILED=0
T_START=$(date +%s.%N)

say() { echo "$TEST_NAME: $*"; }
setup_error() {
    echo "$TEST_NAME: set-up error: $*" >&2
    exit 2
}
fail() {
    echo "$TEST_NAME: FAIL: $*"
    FAILED=1
}

# scaled SECONDS: SECONDS x SCALE (integer or decimal in, decimal out)
scaled() { awk -v s="$1" -v k="$SCALE" 'BEGIN { printf "%g", s * k }'; }

# refuse to talk LCM anywhere but in a private namespace whose only interface is lo
require_netns() {
    local links
    [ -n "${LCM_DEFAULT_URL:-}" ] || setup_error "LCM_DEFAULT_URL unset: run me through tools/netns-run"
    links=$(ip -o link 2>/dev/null | awk -F': ' '{ sub(/@.*/, "", $2); print $2 }' | sort -u | tr '\n' ' ')
    [ "$links" = "lo " ] ||
        setup_error "interfaces '$links' besides lo: not a private network namespace (use tools/netns-run)"
}

require_files() {
    local f
    for f in "$@"; do
        [ -n "$f" ] && [ -e "$f" ] || setup_error "missing '$f' (see tests/daemons/CMakeLists.txt for the arguments)"
    done
}

prepare() {
    require_netns
    [ -n "$OUT" ] || setup_error "--out DIR missing"
    require_files "$PY" "$TYPES" "$RECORD"
    rm -rf "$OUT" && mkdir -p "$OUT" || setup_error "cannot create $OUT"
    LOG="$OUT/log.lcm"
    say "artefacts in $OUT; LCM $LCM_DEFAULT_URL; timeouts x$SCALE"
    trap on_exit EXIT
}

# start NAME SECONDS CMD...: CMD in the background under timeout(1) (SECONDS x SCALE, then TERM,
# KILL 5 s later); stdout and stderr in $OUT/NAME.{out,err}; the pid (timeout's, which passes
# INT and TERM on to CMD) in PID_NAME. With NICE=N in the environment, at that niceness.
#
# Lockstep daemons run at NICE=$LOCKSTEP_NICE: the pair runs flat out, and below ismpc-cmd its
# commands land on time (in robot time) even on a loaded machine.
LOCKSTEP_NICE=10
BG_NAMES=()
start() {
    local name=$1 secs
    secs=$(scaled "$2")
    shift 2
    echo "+ ${NICE:+nice -n $NICE }$*" >"$OUT/$name.cmdline"
    nice -n "${NICE:-0}" timeout -k 5 "$secs" "$@" >"$OUT/$name.out" 2>"$OUT/$name.err" &
    eval "PID_$name=$!"
    eval "LIMIT_$name=$secs"
    BG_NAMES+=("$name")
}

# child_pid NAME: the pid of CMD itself (under timeout(1)), for signals timeout does not pass on
child_pid() {
    local p
    eval "p=\$PID_$1"
    cat "/proc/$p/task/$p/children" 2>/dev/null | awk '{ print $1 }'
}

# finish NAME EXPECTED_RC...: wait for NAME; fail unless it exited with one of EXPECTED_RC.
# The exit status stays in RC_NAME (for a checker that reports it).
finish() {
    local name=$1 pid rc e limit
    shift
    eval "pid=\${PID_$name:-}"
    eval "limit=\${LIMIT_$name:-?}"
    [ -n "$pid" ] || return 0
    wait "$pid"
    rc=$?
    eval "PID_$name="
    eval "RC_$name=$rc"
    for e in "$@"; do
        [ "$rc" = "$e" ] && return 0
    done
    if [ "$rc" = 124 ] || [ "$rc" = 137 ]; then
        fail "$name timed out (limit ${limit} s wall); expected exit $*"
    else
        fail "$name exited $rc, expected $*"
    fi
    return 1
}

# stop NAME [SIGNAL] EXPECTED_RC...: signal NAME (default INT) and finish it. The signal goes to
# the command itself, not to timeout(1): timeout passes it on and then sends it once more to its
# whole process group, and a sanitized daemon that gets the second one while LeakSanitizer stops
# its threads at exit hung there until timeout's KILL. A command still alive 2 s later has its
# threads' stacks written to $OUT/NAME.stacks (gdb, when installed).
stop() {
    local name=$1 sig=${2:-INT} pid child i
    shift 2
    eval "pid=\${PID_$name:-}"
    [ -n "$pid" ] || { finish "$name" "${@:-0}"; return; }
    child=$(child_pid "$name")
    kill -s "$sig" "${child:-$pid}" 2>/dev/null
    for i in $(seq 40); do
        [ -n "$child" ] && kill -0 "$child" 2>/dev/null || break
        sleep 0.05
    done
    if [ -n "$child" ] && kill -0 "$child" 2>/dev/null && command -v gdb >/dev/null; then
        gdb -batch -p "$child" -ex "thread apply all bt" >"$OUT/$name.stacks" 2>&1
        say "$name still running 2 s after SIG$sig (stacks in $OUT/$name.stacks)"
    fi
    finish "$name" "${@:-0}"
}

# the recorder: ismpc-record, which queues what it cannot write yet instead of dropping it
# (lcm-logger 1.3.1 drops past 30 queued messages, i.e. whenever it is starved for a few tens of
# ms during a lockstep walk, and discards its queue when signalled)
start_logger() {
    start logger 120 "$RECORD" -c 'ISMPC_.*' -f "$LOG"
}

# the recorder writes everything it has received before it exits (it drains until the bus has
# been quiet for 100 ms); the kernel's per-socket drop counts are kept for diagnosis
stop_logger() {
    cat /proc/net/udp >"$OUT/udp-sockets.txt" 2>/dev/null
    stop logger INT 0
}

# wait_status DAEMON STATES [SECONDS] [FAULT_CODE]: a status of DAEMON in one of STATES
wait_status() {
    local secs
    secs=$(scaled "${3:-10}")
    "$PY" "$HERE/lcmwait.py" --types "$TYPES" --timeout "$secs" status --daemon "$1" --state "$2" \
        --fault "${4:-0}" >>"$OUT/waits.out" 2>&1 || {
        fail "no status $2 from $1 within $secs s (see $OUT/waits.out, $OUT/$1.err)"
        return 1
    }
    tail -n 1 "$OUT/waits.out"
}

# wait_logging [SECONDS]: the log file has data, i.e. the recorder is subscribed and writing
wait_logging() {
    local secs end
    secs=$(scaled "${1:-5}")
    end=$(awk -v n="$(date +%s.%N)" -v s="$secs" 'BEGIN { printf "%.3f", n + s }')
    until [ -s "$LOG" ]; do
        if awk -v n="$(date +%s.%N)" -v e="$end" 'BEGIN { exit !(n > e) }'; then
            fail "ismpc-record wrote nothing to $LOG within $secs s"
            return 1
        fi
        sleep 0.05
    done
}

# wait_line NAME TEXT [SECONDS]: TEXT appears in $OUT/NAME.out (a driver saying it is listening)
wait_line() {
    local secs end
    secs=$(scaled "${3:-10}")
    end=$(awk -v n="$(date +%s.%N)" -v s="$secs" 'BEGIN { printf "%.3f", n + s }')
    until grep -q -- "$2" "$OUT/$1.out" 2>/dev/null; do
        if awk -v n="$(date +%s.%N)" -v e="$end" 'BEGIN { exit !(n > e) }'; then
            fail "$1 did not print '$2' within $secs s"
            return 1
        fi
        sleep 0.02
    done
}

# check SCRIPT ARGS...: a Python checker on the log; its lines go to stdout and $OUT/check.out
check() {
    local script=$1
    shift
    "$PY" "$HERE/$script" --types "$TYPES" "$@" 2>&1 | tee -a "$OUT/check.out"
    [ "${PIPESTATUS[0]}" = 0 ] || fail "$script: checks failed"
}

on_exit() {
    local rc=$? name pid f
    for name in "${BG_NAMES[@]}"; do
        eval "pid=\${PID_$name:-}"
        [ -n "$pid" ] && kill -s TERM "$pid" 2>/dev/null
    done
    [ "$rc" = 0 ] && [ "$FAILED" = 1 ] && rc=1
    if [ "$rc" != 0 ]; then
        for f in "$OUT"/*.err; do
            [ -s "$f" ] || continue
            echo "--- $f (last 15 lines)"
            tail -n 15 "$f"
        done
    fi
    say "$([ "$rc" = 0 ] && echo PASS || echo FAIL) in $(awk -v a="$T_START" -v b="$(date +%s.%N)" 'BEGIN { printf "%.1f", b - a }') s"
    [ "$rc" = 77 ] && rc=1 # 77 means "skipped" to ctest: only netns-run may say that
    exit "$rc"
}
