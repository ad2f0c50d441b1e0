#!/usr/bin/env bash
# make demo, daemon part: ismpcd + simd in lockstep walk a scenario's command sequence played by
# ismpc-cmd, ismpc-record records every channel, ismpc-plot draws the log; with the ODE plant,
# ismpc-render also draws a stroboscopic view of the robot.
# Runs itself inside tools/netns-run (a private network namespace: nothing leaves this machine).
#   tools/demo-daemons.sh BUILD_DIR OUT_DIR [--plant lip|ode] [--open-loop] SCENARIO...
# --plant ode walks the robot's model; both daemons load the robot's configuration
# (models/<robot>/*.conf) themselves, as started by hand. --open-loop runs ismpcd on its own
# model's state.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
if [ -z "${ISMPC_IN_NETNS:-}" ]; then
  export ISMPC_IN_NETNS=1
  exec "$here/netns-run" "$0" "$@"
fi
build=$1 out=$2
shift 2
plant=lip open_loop=()
while [ $# -gt 0 ]; do
  case "$1" in
  --plant) plant=$2; shift 2 ;;
  --open-loop) open_loop=(--open-loop); shift ;;
  *) break ;;
  esac
done
src=$(cd "$here/.." && pwd)
mkdir -p "$out"
for scn in "$@"; do
  name=$(basename "$scn" .scn)
  robot=$(sed -n 's/^[[:space:]]*robot[[:space:]]*=[[:space:]]*\([a-z0-9]*\).*/\1/p' "$scn" | head -n1)
  tag=$name
  [ "$plant" = lip ] || tag=${name}_$plant
  log="$out/daemons_$tag.lcm"
  echo "== daemons: $name ($robot, lockstep, $plant plant${open_loop[*]:+, ismpcd open loop})"
  rm -f "$log"
  "$build/ismpc-record" -f -q "$log" &
  logger=$!
  "$build/ismpcd" --lockstep "${open_loop[@]}" --robot "$robot" -q &
  gait=$!
  "$build/ismpc-cmd" --scenario "$scn" -q &
  cmd=$!
  rc=0
  "$build/simd" --lockstep --plant "$plant" --robot "$robot" --scenario "$scn" || rc=$?
  wait "$cmd" || true
  kill -TERM "$gait" 2>/dev/null || true
  wait "$gait" || true
  kill -INT "$logger" 2>/dev/null || true # it writes everything received, then exits
  wait "$logger" || true
  [ "$rc" -eq 0 ] || { echo "demo: simd ended with exit code $rc on $name" >&2; exit "$rc"; }
  "$build/ismpc-plot" "$log" -o "$out/daemons_$tag" --title "$name: ismpcd + simd ($plant), lockstep"
  if [ "$plant" = ode ] && [ -x "$build/ismpc-render" ]; then
    "$build/ismpc-render" --log "$log" --robot "$robot" --strobe 12 --camera three-quarter \
      --size 1024x640 --out "$out/daemons_${tag}_strobe.png"
  fi
done
