#!/bin/bash
# make bench, simulation part: the real-time factor of the simulated robots (simulated s per wall
# s, lockstep, ismpcd in the loop) and the time of one physics step (dWorldStep), per robot, from
# simd's summary lines. The walks are tests/sim/run_closed_loop.sh runs of a forward scenario on
# the ODE plant with ismpcd --open-loop, each in tools/netns-run.
#   tests/sim/bench_sim.sh BUILD_DIR
set -u
build=$(cd "${1:?usage: bench_sim.sh BUILD_DIR}" && pwd)
src=$(cd "$(dirname "$0")/../.." && pwd)
out=$build/sim-bench
for run in nao:nao_forward hrp4:hrp4_forward_backward; do
    robot=${run%%:*} scenario=${run#*:}
    dir=$out/$scenario
    ISMPC_LCM_PORT=7790 "$src/tools/netns-run" "$src/tests/sim/run_closed_loop.sh" --out "$dir" \
        --ismpcd "$build/ismpcd" --simd "$build/simd" --cmd "$build/ismpc-cmd" \
        --replay "$build/ismpc-replay" --python "$src/.venv/bin/python" \
        --types "$build/lcmgen/python" --src "$src" --robot "$robot" \
        --scenario "$src/tools/scenarios/$scenario.scn" --plant ode \
        --config "$src/models/$robot/gait.conf" --open-loop >"$out.$scenario.log" 2>&1
    rc=$?
    [ "$rc" -eq 77 ] && { echo "$robot: SKIP (no user namespaces)"; continue; }
    rtf=$(sed -n 's/^simd: real-time factor \([0-9.]*\) (\(.*\))$/\1 (\2)/p' "$dir/simd.err")
    step=$(sed -n 's/^simd: physics step (\([a-zA-Z]*\)) \(.*\) over.*/\2 (\1)/p' "$dir/simd.err")
    echo "$robot ($scenario, ODE, $([ "$rc" -eq 0 ] && echo "run passed" || echo "run FAILED, see $out.$scenario.log")):"
    echo "  real-time factor $rtf"
    echo "  physics step $step"
done
