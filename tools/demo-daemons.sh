#!/usr/bin/env bash
# make demo, daemon part: ismpcd + simd (LIP plant) in lockstep walk a scenario's command
# sequence played by ismpc-cmd, lcm-logger records every channel, ismpc-plot draws the log.
# Runs itself inside tools/netns-run (a private network namespace: nothing leaves this machine).
#   tools/demo-daemons.sh BUILD_DIR OUT_DIR SCENARIO...
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
if [ -z "${ISMPC_IN_NETNS:-}" ]; then
  export ISMPC_IN_NETNS=1
  exec "$here/netns-run" "$0" "$@"
fi
build=$1 out=$2
shift 2
mkdir -p "$out"
for scn in "$@"; do
  name=$(basename "$scn" .scn)
  robot=$(sed -n 's/^[[:space:]]*robot[[:space:]]*=[[:space:]]*\([a-z0-9]*\).*/\1/p' "$scn" | head -n1)
  log="$out/daemons_$name.lcm"
  echo "== daemons: $name ($robot, lockstep, LIP plant)"
  rm -f "$log"
  /usr/bin/lcm-logger --lcm-url="$LCM_DEFAULT_URL" -f -q "$log" &
  logger=$!
  "$build/ismpcd" --lockstep --robot "$robot" -q &
  gait=$!
  "$build/ismpc-cmd" --scenario "$scn" -q &
  cmd=$!
  rc=0
  "$build/simd" --lockstep --plant lip --robot "$robot" --scenario "$scn" || rc=$?
  wait "$cmd" || true
  kill -TERM "$gait" 2>/dev/null || true
  wait "$gait" || true
  sleep 0.4 # lcm-logger 1.3.1 drops what it has queued when signalled: let it flush first
  kill -INT "$logger" 2>/dev/null || true
  wait "$logger" || true
  [ "$rc" -eq 0 ] || { echo "demo: simd ended with exit code $rc on $name" >&2; exit "$rc"; }
  "$build/ismpc-plot" "$log" -o "$out/daemons_$name" --title "$name: ismpcd + simd (LIP), lockstep"
done
