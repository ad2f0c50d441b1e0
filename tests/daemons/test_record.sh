#!/bin/bash
# record: ismpc-record keeps every message. A publisher (record_burst.py) sends 4000 numbered
# messages of 1.5 kB (two UDP fragments each) as fast as it can; halfway through, the recorder is
# stopped (SIGSTOP) for 0.5 s, then continued; it is signalled (SIGINT) right after the last
# message, without waiting. The log must hold all 4000, in order, each intact; lcm-logger 1.3.1
# loses most of such a burst. Then the usage errors: an existing FILE without --force, a bad
# --duration, no FILE.
# Usage: test_record.sh COMMON-OPTIONS
. "$(dirname "$0")/lib.sh"
[ ${#ARGS[@]} -eq 0 ] || setup_error "unknown option ${ARGS[0]}"
prepare
N=4000

start_logger
rec=
for _ in $(seq 100); do rec=$(child_pid logger); [ -n "$rec" ] && break; sleep 0.05; done
[ -n "$rec" ] || { fail "no ismpc-record process under timeout(1)"; exit 1; }
# record_burst.py waits until the recorder writes (sync messages), then sends the burst
"$PY" "$HERE/record_burst.py" publish --count "$N" --size 1500 --pause-pid "$rec" \
    --pause-at $((N / 2)) --pause-s 0.5 --log "$LOG" >"$OUT/burst.out" 2>&1 ||
    fail "record_burst.py publish failed"
stop logger INT 0
"$PY" "$HERE/record_burst.py" check --count "$N" --size 1500 --log "$LOG" 2>&1 | tee -a "$OUT/check.out"
[ "${PIPESTATUS[0]}" = 0 ] || fail "the log does not hold the burst"
cat "$OUT/logger.err"

# usage errors: each exits with its code and names what is wrong
expect() { # EXPECTED_RC PATTERN CMD...
    local want=$1 pat=$2 rc out
    shift 2
    out=$("$@" 2>&1)
    rc=$?
    if [ "$rc" = "$want" ] && grep -q -- "$pat" <<<"$out"; then
        echo "  ok   $* -> exit $rc: $out" | head -n 1
    else
        fail "$*: exit $rc (expected $want), output '$out' (expected '$pat')"
    fi
}
expect 2 "exists (use --force" "$RECORD" --duration 0.2 "$LOG"
expect 1 "duration 'x'" "$RECORD" --duration x "$OUT/other.lcm"
expect 1 "no FILE given" "$RECORD"
expect 0 "0 messages" "$RECORD" -c 'NOTHING_HERE' --duration 0.3 "$OUT/empty.lcm"
exit "$FAILED"
