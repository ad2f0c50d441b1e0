#!/bin/bash
# bench_latency.sh BUILD_DIR: lockstep answer latency (simd: wall time from publishing state k to
# receiving the plan that answers it), for a 10 s NAO walk (100 Hz, tools/scenarios/nao_forward.scn)
# and a 5 s HRP-4 walk (200 Hz, tests/daemons/hrp4_short.scn), each run of ismpcd --lockstep,
# simd --lockstep (LIP plant) and ismpc-cmd in a private network namespace (tools/netns-run).
# Prints simd's latency line of each run (p50 / p99 / max over the last <= 1024 ticks; the NAO
# run's ismpc-cmd ends with its scenario at 8 s, so its last 2 s stand still). A benchmark, not a
# test: no bounds. Exit 0, 2 on a set-up error, 77 without user namespaces (netns-run's SKIP).
set -u
here=$(cd "$(dirname "$0")" && pwd)
src=$(cd "$here/../.." && pwd)
if [ "${1:-}" != --inner ]; then
    [ $# -eq 1 ] || { echo "usage: $0 BUILD_DIR" >&2; exit 2; }
    build=$(cd "$1" 2>/dev/null && pwd) || { echo "bench_latency: no build directory '$1'" >&2; exit 2; }
    for b in ismpcd simd ismpc-cmd; do
        [ -x "$build/$b" ] || { echo "bench_latency: $build/$b missing (build first)" >&2; exit 2; }
    done
    ISMPC_LCM_PORT=${ISMPC_LCM_PORT:-7749} exec "$src/tools/netns-run" "$0" --inner "$build"
fi
build=$2
out=$(mktemp -d "${TMPDIR:-/tmp}/bench_latency.XXXXXX") || exit 2
trap 'rm -rf "$out"' EXIT

run() { # ROBOT SCENARIO SECONDS
    local robot=$1 scenario=$2 secs=$3 ipid cpid rc
    timeout -k 5 60 "$build/ismpcd" --lockstep --robot "$robot" -q 2>"$out/ismpcd.err" &
    ipid=$!
    timeout -k 5 60 "$build/ismpc-cmd" --scenario "$scenario" -q >/dev/null 2>"$out/cmd.err" &
    cpid=$!
    # simd waits for ismpcd's READY itself (the lockstep handshake)
    timeout -k 5 60 "$build/simd" --lockstep --plant lip --robot "$robot" --duration "$secs" 2>"$out/simd.err"
    rc=$?
    kill -INT "$cpid" "$ipid" 2>/dev/null
    wait "$cpid" "$ipid" 2>/dev/null
    if [ "$rc" != 0 ]; then
        echo "bench_latency: $robot: simd exited $rc:" >&2
        cat "$out/simd.err" "$out/ismpcd.err" >&2
        return 1
    fi
    echo "bench_latency: $robot, $secs s lockstep walk: $(grep 'lockstep answer latency' "$out/simd.err")"
}

run nao "$src/tools/scenarios/nao_forward.scn" 10 && run hrp4 "$here/hrp4_short.scn" 5
