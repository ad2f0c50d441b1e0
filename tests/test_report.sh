#!/bin/sh
# Test tools/ismpc_report.py (the HTML report) on a small fake build tree:
#   sim_nao_forward   result.json passed, a tiny log, ctest Passed          -> PASS, plots
#   sim_hrp4_l        a partial log, no result.json, ctest Failed            -> FAIL, says so
#   sim_nao_l         result.json that is not JSON                           -> FAIL, a clear message
#   sim_push_nao      the unpushed walk fell, its pushed run is older        -> FAIL, stale run ignored
#   sim4_periodic     offline run, infeasible as its scenario expects        -> PASS
#   sim1_standard     offline run that diverged, expected to finish          -> FAIL
#   daemon_walk_lockstep_nao  a checker's output and the tiny log            -> PASS
#   sim_nao_rotate    registered in CTestTestfile.cmake, never run           -> NOT RUN
# and checks index.html names every one, marks it right and references existing images, on a
# first run and on a second one (the pictures kept), that ctest's LastTest.log is left as it was,
# and that an unwritable --out or a missing --build gives exit 2. The tiny logs have no joint
# states (as the LIP plant's): when the real build tree (TYPES_DIR/../..) has ismpc-render, it is
# linked into the fake one and each such run must get a --no-robot snapshot; without it, the page
# must say that ismpc-render is not built.
# Usage: tests/test_report.sh PYTHON REPORT_SCRIPT TYPES_DIR (<build>/lcmgen/python)
# Exit 0 if every check passes, 1 (a message per failed check) otherwise, 2 bad usage.

if [ $# -ne 3 ]; then
    echo "usage: $0 PYTHON REPORT_SCRIPT TYPES_DIR" >&2
    exit 2
fi
PYTHON=$1
REPORT=$2
TYPES=$3
[ -f "$TYPES/ismpc/__init__.py" ] || { echo "$0: no generated types in $TYPES (build first)" >&2; exit 2; }

WORK=$(mktemp -d "${TMPDIR:-/tmp}/test_report.XXXXXX") || exit 2
trap 'rm -rf "$WORK"' EXIT
B=$WORK/build
failures=0
fail() {
    echo "FAIL: $*" >&2
    failures=$((failures + 1))
}

# ---- the fake build tree ----------------------------------------------------------------------
mkdir -p "$B/lcmgen" && ln -s "$TYPES" "$B/lcmgen/python"
RENDER=$(cd "$TYPES/../.." && pwd)/ismpc-render
if [ -x "$RENDER" ]; then
    ln -s "$RENDER" "$B/ismpc-render"
    : "${GALLIUM_DRIVER:=llvmpipe}" "${LP_NUM_THREADS:=1}"
    export GALLIUM_DRIVER LP_NUM_THREADS
else
    RENDER=
fi
"$PYTHON" - "$B" "$TYPES" <<'PY' || { echo "$0: cannot write the fake build tree" >&2; exit 2; }
import json, os, sys, time
build, types = sys.argv[1], sys.argv[2]
sys.path.insert(0, types)
import lcm
import ismpc

def write_log(path, ticks, truncate=None):
    """A standing-then-stepping NAO: states and the plans answering them, every 0.01 s."""
    log = lcm.EventLog(path, "w", overwrite=True)
    for k in range(ticks):
        t = k * 0.01
        s = ismpc.robot_state_t()
        s.utime, s.seq = int(t * 1e6), k
        s.com_pos = [0.01 * t, 0.0, 0.26]
        s.zmp = [0.01 * t, 0.0, 0.0]
        s.lfoot_pos, s.rfoot_pos = [0.0, 0.05, 0.0], [0.0, -0.05, 0.0]
        s.lfoot_quat = s.rfoot_quat = s.torso_quat = [1.0, 0.0, 0.0, 0.0]
        log.write_event(s.utime, "ISMPC_STATE", s.encode())
        p = ismpc.plan_t()
        p.utime, p.seq, p.state_seq, p.state_utime = s.utime, k, k, s.utime
        p.com_pos = [0.01 * (t + 0.01), 0.0, 0.26]
        p.zmp = list(s.zmp)
        p.qp_us, p.tick_us = 40.0 + k % 7, 60.0 + k % 5
        p.num_steps = 2
        p.step_foot[0], p.step_foot[1] = p.FOOT_LEFT, p.FOOT_RIGHT
        p.step_y[0], p.step_y[1] = 0.05, -0.05
        p.step_t_land[1] = 1.0
        log.write_event(s.utime, "ISMPC_PLAN", p.encode())
    log.close()
    if truncate:
        with open(path, "r+b") as f:
            f.truncate(os.path.getsize(path) - truncate)

def result(name, passed, survived=True, fallen_at=None):
    checks = [{"what": "the robot never fell (state flags)", "ok": survived, "measured": "0", "bound": "0"},
              {"what": "CoM tracking x-y, RMS", "ok": passed, "measured": "0.001 m", "bound": "<= 0.02 m"}]
    return {"name": name, "robot": "nao", "plant": "ode", "scenario": name + ".scn", "passed": passed,
            "survived": survived, "checks": checks, "wall_s": 1.5, "duration": 1.0,
            "metrics": {"ticks": 100, "simd_ticks": 100, "fallen_at": fallen_at,
                        "com_xy": {"n": 99, "rms": 0.001, "max": 0.002},
                        "zmp": {"fraction_inside": 0.97}, "landing": {"steps": 0},
                        "end": {"off": 0.05}, "final_com_vs_plan": 0.004,
                        "tick_us": {"p50": 60, "p99": 64, "max": 64}}}

def mkdir(*parts):
    d = os.path.join(build, *parts)
    os.makedirs(d, exist_ok=True)
    return d

d = mkdir("sim-tests", "sim_nao_forward")
write_log(os.path.join(d, "log.lcm"), 100)
json.dump(result("nao_forward", True), open(os.path.join(d, "result.json"), "w"))
open(os.path.join(d, "check.out"), "w").write("  ok   CoM tracking x-y, RMS: measured 0.001 m; bound <= 0.02 m\n"
                                               "  info ticks with no foot in contact: 0\n")
d = mkdir("sim-tests", "sim_hrp4_l")
write_log(os.path.join(d, "log.lcm"), 60, truncate=500)
d = mkdir("sim-tests", "sim_nao_l")
open(os.path.join(d, "result.json"), "w").write('{"name": "nao_l", "passed": tr')
# the push test: the pushed run is from an earlier run (older), the unpushed walk fell
d = mkdir("sim-tests", "sim_push_nao", "nao_pushed")
json.dump(result("nao_forward + push", True), open(os.path.join(d, "result.json"), "w"))
os.utime(d, (time.time() - 3600, time.time() - 3600))
d = mkdir("sim-tests", "sim_push_nao", "nao_on_unpushed")
write_log(os.path.join(d, "log.lcm"), 50)
json.dump(result("nao_push_walk", False, survived=False, fallen_at=0.42),
          open(os.path.join(d, "result.json"), "w"))
# offline runs as ismpc_report.py --run leaves them
for name, rc, end, t_bad in (("sim4_periodic", 3, "infeasible", 1.69), ("sim1_standard", 3, "diverged", None)):
    d = mkdir("offline-runs", name)
    json.dump({"scenario": name + ".scn", "rc": rc, "wall_s": 0.3}, open(os.path.join(d, "run.json"), "w"))
    json.dump({"ticks": 169, "all_feasible": t_bad is None, "first_infeasible_t": t_bad, "fallbacks": 0,
               "end": end, "max_abs_com_minus_zmp": {"x": 0.03, "y": 0.07},
               "max_abs_dcm_minus_zmp": {"x": 0.05, "y": 0.1}, "max_zmp_violation": 1e-16,
               "qp_us": {"p50": 40, "p99": 90, "max": 120}, "tick_us": {"p50": 50, "p99": 99, "max": 130},
               "qp_iterations": {"p50": 5, "max": 30},
               "feasibility_check": {"ticks_checked": 169, "disagreements": 0}},
              open(os.path.join(d, "summary.json"), "w"))
    with open(os.path.join(d, "traj.csv"), "w") as f:
        f.write("t,qp_status,qp_us,tick_us\n")
        for k in range(169):
            f.write(f"{k * 0.01:.2f},solved,{40 + k % 9},{50 + k % 11}\n")
    open(os.path.join(d, "stderr.txt"), "w").write("")
d = mkdir("daemon-tests", "daemon_walk_lockstep_nao")
write_log(os.path.join(d, "log.lcm"), 80)
open(os.path.join(d, "check.out"), "w").write("  ok   every state answered by a plan: measured 0 unanswered []; bound 0\n")
# what ctest leaves
d = mkdir("Testing", "Temporary")
def block(i, name, ok, output=""):
    return (f"{i}/5 Testing: {name}\n{i}/5 Test: {name}\nCommand: \"x\"\nDirectory: {build}\n"
            f"\"{name}\" start time: Dec 14 10:17 UTC\nOutput:\n" + "-" * 58 + f"\n{output}<end of output>\n"
            f"Test time =   1.00 sec\n" + "-" * 58 + f"\nTest {'Passed' if ok else 'Failed'}.\n"
            f"\"{name}\" end time: Dec 14 10:17 UTC\n\"{name}\" time elapsed: 00:00:01\n" + "-" * 58 + "\n\n")
with open(os.path.join(d, "LastTest.log"), "w") as f:
    f.write("Start testing: Dec 14 10:17 UTC\n" + "-" * 58 + "\n")
    f.write(block(1, "qp", True) + block(2, "sim_nao_forward", True)
            + block(3, "sim_hrp4_l", False, "check_closed_loop: simd exited 3\n")
            + block(4, "sim_push_nao", False, "the unpushed nao walk falls\n")
            + block(5, "daemon_walk_lockstep_nao", True))
open(os.path.join(d, "LastTestsFailed.log"), "w").write("3:sim_hrp4_l\n4:sim_push_nao\n")
with open(os.path.join(build, "CTestTestfile.cmake"), "w") as f:
    for name in ("sim_nao_forward", "sim_nao_rotate"):
        f.write(f'add_test({name} "/bin/false")\n'
                f'set_tests_properties({name} PROPERTIES  LABELS "sim" RUN_SERIAL "ON" TIMEOUT "240")\n')
PY

# ---- the report, twice (the second reuses the pictures) -----------------------------------------
LAST=$B/Testing/Temporary/LastTest.log
cp "$LAST" "$WORK/LastTest.before"
for pass in 1 2; do
    "$PYTHON" "$REPORT" --build "$B" >"$WORK/out" 2>"$WORK/err"
    rc=$?
    [ $rc -eq 0 ] || fail "run $pass: exit $rc: $(cat "$WORK/err")"
    if grep -q Traceback "$WORK/err"; then fail "run $pass: a traceback: $(cat "$WORK/err")"; fi
    INDEX=$B/report/index.html
    [ -s "$INDEX" ] || { fail "run $pass: no $INDEX"; continue; }
    tail -n 1 "$WORK/out" | grep -qx "$INDEX" || fail "run $pass: the last line is not the index path: $(tail -n 1 "$WORK/out")"
    grep -q "3 passed, 4 failed, 1 not run" "$WORK/out" || fail "run $pass: pass/fail count: $(cat "$WORK/out")"
    cmp -s "$LAST" "$WORK/LastTest.before" || fail "run $pass: LastTest.log changed"

    # every scenario named, with its verdict in the summary table (one row a line)
    for want in sim_nao_forward:pass sim_hrp4_l:fail sim_nao_l:fail sim_push_nao:fail \
                sim4_periodic:pass sim1_standard:fail daemon_walk_lockstep_nao:pass sim_nao_rotate:notrun; do
        name=${want%%:*}
        verdict=${want#*:}
        row=$(grep "^<tr><td><a href=\"#s-$name\">$name</a>" "$INDEX")
        [ -n "$row" ] || { fail "run $pass: no summary row for $name"; continue; }
        echo "$row" | grep -q "class=\"$verdict\"" || fail "run $pass: $name is not marked $verdict: $row"
        grep -q "<h2 id=\"s-$name\">" "$INDEX" || fail "run $pass: no section for $name"
    done
    # the other tests of the ctest run
    grep -q "<td>qp</td><td><span class=\"pass\">" "$INDEX" || fail "run $pass: unit test qp not listed as passed"

    # what is known about the failures
    grep -q "no result: .*sim_hrp4_l/result.json: missing" "$INDEX" || fail "run $pass: sim_hrp4_l's missing result not said"
    grep -q "5[0-9] states, 5[0-9] plans" "$INDEX" || fail "run $pass: sim_hrp4_l's partial log not summarised"
    grep -q "check_closed_loop: simd exited 3" "$INDEX" || fail "run $pass: sim_hrp4_l's ctest output not shown"
    grep -q "sim_nao_l/result.json: unreadable" "$INDEX" || fail "run $pass: bad JSON not reported in the page"
    grep -q "sim_nao_l/result.json: unreadable" "$WORK/err" || fail "run $pass: bad JSON not reported on stderr"
    grep -q "no pushed run: the unpushed walk .*fell" "$INDEX" || fail "run $pass: the stale pushed run was not set aside"
    grep -q "diverged" "$INDEX" || fail "run $pass: sim1_standard's end not shown"
    if grep -q "no snapshot: the log has no joint states" "$INDEX"; then
        fail "run $pass: a log without joint states still gets no snapshot"
    fi
    if [ -n "$RENDER" ]; then
        grep -q "stroboscopic snapshot, 8 CoM markers (no joint states" "$INDEX" ||
            fail "run $pass: no --no-robot snapshot of the runs without joint states"
        if grep -q "no snapshot: ismpc-render" "$INDEX"; then
            fail "run $pass: ismpc-render failed: $(grep "no snapshot" "$INDEX" | head -3)"
        fi
    else
        grep -q "no snapshot: ismpc-render is not built" "$INDEX" ||
            fail "run $pass: no reason for the missing snapshot"
    fi

    # images: every one referenced exists, relative, and the passing run has its three plots
    RENDER=$RENDER "$PYTHON" - "$INDEX" <<'PY' || fail "run $pass: image references"
import os, re, sys
index = sys.argv[1]
page = open(index).read()
srcs = re.findall(r'<img src="([^"]+)"', page)
assert srcs, "no images at all"
for s in srcs:
    assert not os.path.isabs(s) and "://" not in s, f"not a relative path: {s}"
    assert os.path.isfile(os.path.join(os.path.dirname(index), s)), f"missing image {s}"
snapshots = ("sim_nao_forward_strobe.png",) if os.environ.get("RENDER") else ()  # --no-robot
for want in ("sim_nao_forward_top.png", "sim_nao_forward_xy.png", "sim_nao_forward_timing.png",
             "sim4_periodic_timing.png", "sim_hrp4_l_top.png") + snapshots:
    assert any(s.endswith(want) for s in srcs), f"{want} not referenced"
assert "<script" not in page and "http" not in page.replace('lang=', ''), "scripts or network references"
PY
done

# ---- a LastTestsFailed.log older than LastTest.log is from another run (ctest leaves it after a
# run without failures): its names are not failures
echo "2:sim_nao_forward" > "$B/Testing/Temporary/LastTestsFailed.log"
touch -d '1 hour ago' "$B/Testing/Temporary/LastTestsFailed.log"
"$PYTHON" "$REPORT" --build "$B" >"$WORK/out" 2>"$WORK/err" || fail "stale LastTestsFailed.log: exit $?"
grep '^<tr><td><a href="#s-sim_nao_forward">' "$B/report/index.html" | grep -q 'class="pass"' ||
    fail "a stale LastTestsFailed.log failed sim_nao_forward"

# ---- the report cannot be written: exit 2 and a message -------------------------------------------
: > "$WORK/a-file"
"$PYTHON" "$REPORT" --build "$B" --out "$WORK/a-file/report" >/dev/null 2>"$WORK/err"
rc=$?
[ $rc -eq 2 ] || fail "unwritable --out: exit $rc, expected 2"
grep -q "error: --out" "$WORK/err" || fail "unwritable --out: message: $(cat "$WORK/err")"
"$PYTHON" "$REPORT" --build "$WORK/nowhere" >/dev/null 2>"$WORK/err"
rc=$?
[ $rc -eq 2 ] || fail "missing --build: exit $rc, expected 2"
grep -q "no such directory" "$WORK/err" || fail "missing --build: message: $(cat "$WORK/err")"

if [ $failures -ne 0 ]; then
    echo "test_report: $failures check(s) failed" >&2
    exit 1
fi
echo "test_report: all checks passed"
