#!/bin/bash
# scenario_values: values that parse as numbers but that the footstep generator cannot take end
# as exit 2 with a message naming the file and the key, never as exit 1 ("internal error").
# Usage: test_scenario_values.sh ISMPC_PLAN OUT_DIR
set -u
PLAN=$1 OUT=$2
rm -rf "$OUT" && mkdir -p "$OUT" || exit 2
FAILED=0
# try NAME EXPECTED_RC TEXT VEL_LINE
try() {
    local f="$OUT/$1.scn" rc
    printf 'robot = nao\nduration = 1\nvel = %s\n' "$4" >"$f"
    "$PLAN" "$f" --summary >"$OUT/$1.out" 2>"$OUT/$1.err"
    rc=$?
    if [ "$rc" != "$2" ]; then
        echo "FAIL $1 (vel = $4): exit $rc, expected $2: $(head -c 300 "$OUT/$1.err")"
        FAILED=1
    elif [ -n "$3" ] && ! grep -q -- "$f:3: key 'vel'.*$3" "$OUT/$1.err"; then
        echo "FAIL $1 (vel = $4): the message does not name $f, line 3, key 'vel' and '$3': $(cat "$OUT/$1.err")"
        FAILED=1
    else
        echo "ok   $1 (vel = $4): exit $rc $(head -c 200 "$OUT/$1.err")"
    fi
}
try vy_1e18 2 "speed" "0 0 1e18 0"
try vx_1e18 2 "speed" "0 1e18 0 0"
try vx_10 2 "speed" "0 10 0 0"
try omega_1e308 2 "yaw rate" "0 0.1 0 1e308"
try fast_ok 0 "" "0 0.9 0.3 0"
exit "$FAILED"
