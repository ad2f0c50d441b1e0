#!/bin/bash
# fuzz_decoders: seeded fuzzing of ismpcd's command and state decoders and simd's sim-command
# decoder (drive_fuzz_decoders.py); the checks use the daemons' own counters. Both daemons must
# then stop cleanly on SIGINT (exit 0).
# Usage: test_fuzz_decoders.sh COMMON-OPTIONS [--seed N] [--count N]
. "$(dirname "$0")/lib.sh"
SEED=15 COUNT=3000
set -- "${ARGS[@]}"
while [ $# -gt 0 ]; do
    case "$1" in
    --seed) SEED=$2; shift 2 ;;
    --count) COUNT=$2; shift 2 ;;
    *) setup_error "unknown option $1" ;;
    esac
done
require_files "$ISMPCD" "$SIMD"
prepare

start ismpcd 300 "$ISMPCD" --lockstep --robot nao --stats-interval 0.05
wait_status ismpcd READY 10 || exit 1
start simd 300 "$SIMD" --plant lip --robot nao --channel-prefix FZ_ --stats-interval 0.05
start driver 300 "$PY" "$HERE/drive_fuzz_decoders.py" --types "$TYPES" --seed "$SEED" --count "$COUNT" \
    --timeout "$(scaled 5)"
finish driver 0
cat "$OUT/driver.out"
stop simd INT 0
stop ismpcd INT 0
exit "$FAILED"
