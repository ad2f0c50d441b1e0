#!/bin/sh
# Command-line tests of ismpc-plan (outputs, exit codes, error messages), including a QP dumped by
# ismpc-plan and replayed by ismpc-qpsolve (ismpc-qpsolve's own tests: test_qpsolve.sh, ctest
# qpsolve_cli).
# usage: tests/test_tools.sh ISMPC_PLAN ISMPC_QPSOLVE SCENARIO_DIR
set -u
[ $# -eq 3 ] || { echo "usage: $0 ISMPC_PLAN ISMPC_QPSOLVE SCENARIO_DIR" >&2; exit 2; }
PLAN=$1
QPSOLVE=$2
SCENARIOS=$3
TMP=$(mktemp -d "${TMPDIR:-/tmp}/test_tools.XXXXXX") || exit 2
trap 'rm -rf "$TMP"' EXIT
failures=0
fail() { echo "FAIL: $*" >&2; failures=$((failures + 1)); }

# a short scenario: 3 s of sim3 with the anticipative tail
sed 's/^duration .*/duration = 3/' "$SCENARIOS/sim3_anticipative.scn" > "$TMP/short.scn"

"$PLAN" "$TMP/short.scn" --csv "$TMP/t.csv" --footsteps "$TMP/f.csv" --summary > "$TMP/s.json" 2> "$TMP/err"
rc=$?
[ $rc -eq 0 ] || fail "short run: exit $rc ($(cat "$TMP/err"))"
head -1 "$TMP/t.csv" | grep -q '^t,com_x,com_y,com_vx,com_vy,zmp_x,zmp_y,dcm_x,dcm_y,support,qp_status,qp_iterations,qp_us' \
  || fail "trajectory CSV header: $(head -1 "$TMP/t.csv")"
rows=$(($(wc -l < "$TMP/t.csv") - 1))
[ "$rows" -eq 300 ] || fail "trajectory CSV has $rows rows, expected 300"
head -1 "$TMP/f.csv" | grep -qx 'index,foot,x,y,theta,t_land' || fail "footsteps CSV header"
python3 - "$TMP/s.json" <<'PY' || fail "summary JSON"
import json, sys
s = json.load(open(sys.argv[1]))
assert s["ticks"] == 300 and s["all_feasible"] is True and s["first_infeasible_t"] is None, s
assert s["max_zmp_violation"] < 1e-8, s
assert s["feasibility_check"]["disagreements"] == 0, s
for k in ("qp_us", "tick_us"):
    assert set(s[k]) == {"p50", "p99", "max"}, s
PY

# a run that loses feasibility ends early with exit 3 and says when
"$PLAN" "$SCENARIOS/sim4_periodic.scn" --summary > "$TMP/s4.json" 2>/dev/null
rc=$?
[ $rc -eq 3 ] || fail "sim4 periodic: exit $rc, expected 3"
python3 -c "import json,sys; s=json.load(open(sys.argv[1])); assert s['all_feasible'] is False and s['first_infeasible_t'] > 1.0, s" "$TMP/s4.json" \
  || fail "sim4 periodic summary"

# bad input: each a clear error naming what is wrong, exit 2, no partial output
"$PLAN" "$TMP/missing.scn" 2> "$TMP/err"; rc=$?
[ $rc -eq 2 ] && grep -q "missing.scn: cannot open" "$TMP/err" || fail "missing file: exit $rc: $(cat "$TMP/err")"
printf 'robot = hrp4\nduration = 1\nspeed = 2\n' > "$TMP/bad.scn"
"$PLAN" "$TMP/bad.scn" 2> "$TMP/err"; rc=$?
[ $rc -eq 2 ] && grep -q "bad.scn:3: unknown key 'speed'" "$TMP/err" || fail "unknown key: exit $rc: $(cat "$TMP/err")"
printf 'robot = hrp4\nduration = 1\nTc = 1.555\nfootstep = 0 -0.09 0 0\nfootstep = 0 0.09 0 0\n' > "$TMP/bad2.scn"
"$PLAN" "$TMP/bad2.scn" 2> "$TMP/err"; rc=$?
[ $rc -eq 2 ] && grep -q "Tc = 1.555 is not a multiple of delta" "$TMP/err" || fail "bad Tc: exit $rc: $(cat "$TMP/err")"
printf 'robot = nao\nduration = 2\nvel = 0 0.1 0 0\n' > "$TMP/vel.scn"
"$PLAN" "$TMP/vel.scn" --footsteps "$TMP/vf.csv" 2> "$TMP/err"; rc=$?
[ $rc -eq 0 ] || fail "velocity scenario: exit $rc: $(cat "$TMP/err")"
[ "$(wc -l < "$TMP/vf.csv")" -ge 4 ] || fail "velocity scenario: footsteps CSV too short"
printf 'robot = nao\nduration = 2\nvel = 0 0.1 0 0\nfootstep = 0 -0.05 0 0\nfootstep = 0 0.05 0 0\n' > "$TMP/both.scn"
"$PLAN" "$TMP/both.scn" 2> "$TMP/err"; rc=$?
[ $rc -eq 2 ] && grep -q "not both" "$TMP/err" || fail "footsteps and velocities: exit $rc: $(cat "$TMP/err")"
"$PLAN" "$TMP/short.scn" --csv "$TMP/nodir/t.csv" 2> "$TMP/err"; rc=$?
[ $rc -eq 2 ] && grep -q "nodir/t.csv" "$TMP/err" || fail "unwritable CSV: exit $rc: $(cat "$TMP/err")"
[ ! -e "$TMP/nodir" ] || fail "unwritable CSV left files behind"
"$PLAN" 2>/dev/null; [ $? -eq 2 ] || fail "no arguments: expected exit 2"
"$PLAN" --help > /dev/null || fail "--help"

# QP dumps replay with ismpc-qpsolve to the same verdict
sed 's/^duration .*/duration = 0.05/' "$SCENARIOS/sim3_anticipative.scn" > "$TMP/tiny.scn"
"$PLAN" "$TMP/tiny.scn" --dump-qp "$TMP/qp" > /dev/null 2> "$TMP/err" || fail "dump run: $(cat "$TMP/err")"
n=$(ls "$TMP/qp" | wc -l)
[ "$n" -eq 5 ] || fail "expected 5 dumped QPs, found $n"
"$QPSOLVE" "$TMP/qp/qp_000004.qp" > "$TMP/out" || fail "qpsolve on a dump: $(cat "$TMP/out")"
grep -qx "status solved" "$TMP/out" || fail "dumped QP not solved: $(head -2 "$TMP/out")"

if [ $failures -ne 0 ]; then
  echo "test_tools: $failures failure(s)" >&2
  exit 1
fi
echo "test_tools: all checks passed"
