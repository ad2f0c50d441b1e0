#!/usr/bin/env python3
"""HTML report of the scenario suite: the offline LIP scenarios and the closed-loop tests.

  ismpc_report.py --build DIR [--run] [--out DIR] [--only REGEX]

With --run, runs the suite first, with one progress line per run: every tools/scenarios/*.scn
through ismpc-plan (artefacts in BUILD/offline-runs/<scenario>/), then `ctest -L sim` (the
closed-loop scenarios and the push tests of tests/sim/CMakeLists.txt, artefacts in
BUILD/sim-tests/<test>/).
Without --run, collects what the build tree holds (what `make test` left): the closed-loop and
daemon tests' artefacts with ctest's verdicts from Testing/Temporary/LastTest*.log, the other
tests' verdicts, and offline runs left by an earlier --run.

Writes OUT/index.html (default BUILD/report/), one static page with its images in OUT/img/: a
summary table, then one section per scenario with every measured value against its bound, the
plots of its log (tools/ismpc_plot.py, tools/ismpc_plot_plan.py) and a stroboscopic snapshot
(ismpc-render; a LIP-plant log and an offline run have no joint states, so their snapshots are
drawn with --no-robot: CoM markers, footsteps and paths, without the robot; an offline run's from
ismpc-plan's CSVs with --csv). Plots and snapshots are redrawn
only when their log is newer; a passing daemon test's log is not plotted. A run that failed,
fell, left no result.json or a partial log is a failing entry saying what is known; it never
stops the report. Without --run nothing in the build tree changes but OUT.

Pass criteria: a closed-loop or push test, ctest passed it (when the last ctest run has it) and
its result.json says passed; a daemon test, ctest's verdict, else its check.out; an offline run,
the invariants tests/test_paper_sims.c and tests/test_gait.c assert on the same scenarios, and
the end its scenario file expects: the `# expect: END` line (tools/README.md; the standard MPC
diverging, the truncated and periodic tails turning infeasible), `done` without one.

Exit: 0 the report was written (whatever the scenarios did), 2 it could not be written.
"""

import argparse
import csv
import html
import json
import math
import os
import re
import shutil
import subprocess
import sys
import time
import traceback

PROG = "ismpc_report.py"
EXIT_NOT_WRITTEN = 2
SRC = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCENARIO_DIR = os.path.join(SRC, "tools", "scenarios")
OFFLINE_DIR, SIM_DIR, DAEMON_DIR = "offline-runs", "sim-tests", "daemon-tests"

OFFLINE, CLOSED_LOOP, PUSH, DAEMON = "offline LIP", "closed loop", "push", "daemon"
PASS, FAIL, SKIPPED, NOT_RUN, UNKNOWN = "pass", "fail", "skipped", "not run", "no verdict"

# the offline invariants, as tests/test_paper_sims.c and tests/test_gait.c assert them
ZMP_VIOLATION_MAX = 1e-8  # m, predicted ZMP outside its region
COM_ZMP_BOUNDED = 0.2     # m, |CoM - ZMP| of a bounded gait stays far below this
STROBE_POSES = 8
SNAPSHOT_SIZE = "800x600"
OUTPUT_TAIL = 40          # lines of a failing test's output shown
TOOL_TIMEOUT = 300        # s, one plot or snapshot
FRESH_SLACK = 2.0         # s, LastTestsFailed.log this much older than LastTest.log is of the same run
EXPECT_LINE = re.compile(r"\s*#\s*expect\s*:\s*(\w+)")  # a scenario's expected end
CTEST_VERDICT = re.compile(r"^\s*\d+/\d+ Test\s+#\d+: (\S+) \.*\s*(\*\*\*)?(\D+?)\s+([\d.]+) sec")


class Entry:
    """One scenario or test of the report: what was measured, its verdict and its pictures."""

    def __init__(self, name, kind):
        self.name, self.kind = name, kind
        self.robot = self.plant = None
        self.status = NOT_RUN
        self.problems = []   # why it failed, or what is missing
        self.warnings = []   # what the report could not show, stale results
        self.checks = []     # {"what", "ok", "measured", "bound"}
        self.infos = []
        self.facts = []      # (label, value)
        self.key = {}        # summary-table cells
        self.note = ""
        self.images = []     # (caption, path)
        self.snapshot, self.snapshot_why = None, None
        self.snapshot_no_robot = False  # drawn with --no-robot (a log without joint states)
        self.where = None    # artefact directory
        self.wall = None     # s
        self.output = None   # tail of a failing test's output
        self.log, self.log_facts = None, None  # LCM log of a closed-loop or daemon test

    def fail(self, why):
        self.status = FAIL
        self.problems.append(why)


# ---- small helpers -------------------------------------------------------------------------------

def warn(text):
    sys.stderr.write(f"{PROG}: warning: {text}\n")


def clock(seconds):
    return f"{int(seconds // 60)}:{int(seconds % 60):02d}"


def num(x, fmt=".3g", unit=""):
    """x formatted, '–' for None or NaN (and x as it is when it is not a number)."""
    if x is None or (isinstance(x, float) and math.isnan(x)):
        return "–"
    try:
        return f"{x:{fmt}}{unit}"
    except (TypeError, ValueError):
        return f"{x}{unit}"


def stats(d, keys, fmt=".0f"):
    """'p50 / p99 / max' of a {key: value} dict."""
    d = d if isinstance(d, dict) else {}
    return " / ".join(num(d.get(k), fmt) for k in keys)


def read_json(path):
    """(object, None) or (None, message): a missing or broken file is a message, never a crash."""
    try:
        with open(path) as f:
            return json.load(f), None
    except FileNotFoundError:
        return None, f"{path}: missing"
    except (OSError, ValueError) as exc:
        warn(f"{path}: unreadable ({exc}): reported as a failure")
        return None, f"{path}: unreadable ({exc})"


def tail(path, lines=OUTPUT_TAIL):
    try:
        with open(path, errors="replace") as f:
            return "".join(f.readlines()[-lines:])
    except OSError:
        return None


def newer(out, src):
    return os.path.isfile(out) and (not os.path.exists(src) or os.path.getmtime(out) >= os.path.getmtime(src))


def scenario_robot(path):
    try:
        with open(path) as f:
            for line in f:
                m = re.match(r"\s*robot\s*=\s*(\w+)", line)
                if m:
                    return m.group(1)
    except OSError:
        pass
    return None


def expected_end(path):
    """How the scenario's run ends, from its `# expect: END` line (a comment to the scenario parser;
    tools/README.md); 'done' when it has none."""
    try:
        with open(path) as f:
            for line in f:
                m = EXPECT_LINE.match(line)
                if m:
                    return m.group(1)
    except OSError as exc:
        warn(f"{path}: {exc}: its run is expected to finish")
    return "done"


def cmake_cache(build):
    cache = {}
    try:
        with open(os.path.join(build, "CMakeCache.txt")) as f:
            for line in f:
                m = re.match(r"([A-Za-z_]+):[A-Z]+=(.*)", line)
                if m:
                    cache[m.group(1)] = m.group(2).strip()
    except OSError:
        pass
    return cache


def sole_sizes():
    """Robot -> sole (length, width) m, from models/<robot>/robot.conf."""
    try:
        sys.dont_write_bytecode = True  # no __pycache__ in the source tree
        import ismpc_robot  # noqa: E402 (tools/, beside this script)
        return {r: (ismpc_robot.figures(r)["sole_length"], ismpc_robot.figures(r)["sole_width"])
                for r in ismpc_robot.ROBOTS}
    except Exception as exc:  # the plots then use their default sole
        warn(f"sole sizes from models/<robot>/robot.conf: {exc}")
        return {}


# ---- ctest ---------------------------------------------------------------------------------------

def ctest_names(build, label):
    """Tests carrying a label, in ctest's order, read from BUILD/CTestTestfile.cmake ([] when
    there is none). Not `ctest -N`: any ctest run, even -N, rewrites LastTest.log, the verdicts
    of the last real run that this report reads."""
    try:
        with open(os.path.join(build, "CTestTestfile.cmake")) as f:
            text = f.read()
    except OSError:
        return []
    order = re.findall(r"^add_test\(\[?=*\[?([^\s\]\"]+)", text, re.M)
    props = re.finditer(r'^set_tests_properties\(\[?=*\[?([^\s\]"]+)\]*=*\]? PROPERTIES.*?\bLABELS "([^"]*)"',
                        text, re.M)
    labelled = {m.group(1) for m in props if label in m.group(2).split(";")}
    return [n for n in order if n in labelled]


def last_ctest(build):
    """What the last ctest run in BUILD left: name -> {status, seconds, output}, and its date."""
    tmp = os.path.join(build, "Testing", "Temporary")
    log = os.path.join(tmp, "LastTest.log")
    runs = {}
    try:
        with open(log, errors="replace") as f:
            text = f.read()
    except OSError:
        return runs, None
    for block in re.split(r"\n(?=\d+/\d+ Testing: )", text):
        m = re.search(r"^\d+/\d+ Test: (\S+)", block, re.M)
        if not m:
            continue
        out = re.search(r"^Output:\n-+\n(.*?)<end of output>", block, re.M | re.S)
        secs = re.search(r"^Test time =\s*([\d.]+) sec", block, re.M)
        output = out.group(1) if out else ""
        # LastTest.log says "Passed" for a skipped test; netns-run prints a SKIP: line then
        skipped = re.search(r"^SKIP:", output, re.M)
        not_run = re.search(r'^Command: ""$', block, re.M)  # no executable: "Passed" in the log
        status = FAIL if "\nTest Failed." in block or not_run else SKIPPED if skipped else PASS
        runs[m.group(1)] = {"status": status, "seconds": float(secs.group(1)) if secs else None,
                            "output": output}
    failed = os.path.join(tmp, "LastTestsFailed.log")
    try:  # ctest leaves it as it was after a run without failures: only a fresh one counts
        if os.path.getmtime(failed) >= os.path.getmtime(log) - FRESH_SLACK:
            with open(failed) as f:
                for line in f:
                    name = line.strip().split(":", 1)[-1]
                    if name in runs:
                        runs[name]["status"] = FAIL
    except OSError:
        pass
    return runs, os.path.getmtime(log)


def run_ctest_sim(build, names, only, progress, verdicts):
    """`ctest -L sim`, its result lines turned into progress lines and verdicts (name ->
    {status, seconds}). One ctest run, so that LastTest.log holds every test's output."""
    cmd = ["ctest", "-L", "^sim$", "--output-on-failure"] + (["-R", only] if only else [])
    try:
        p = subprocess.Popen(cmd, cwd=build, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                             text=True, bufsize=1)
    except OSError as exc:
        warn(f"cannot run ctest: {exc}")
        return
    for line in p.stdout:
        m = re.match(r"\s*Start\s+\d+: (\S+)", line)
        if m:
            progress.start(m.group(1))
            continue
        m = CTEST_VERDICT.match(line)
        if m:
            word = m.group(3).strip().lower()
            status = PASS if word == "passed" else SKIPPED if word == "skipped" else FAIL
            verdicts[m.group(1)] = {"status": status, "seconds": float(m.group(4))}
            progress.done(status if status != FAIL else f"FAIL ({word})", float(m.group(4)))
    p.wait()
    missing = [n for n in names if n not in verdicts]
    if missing:
        warn(f"ctest gave no verdict for {', '.join(missing)}")


class Progress:
    def __init__(self, total):
        self.total, self.k, self.t0 = total, 0, time.monotonic()

    def start(self, name):
        self.k += 1
        print(f"[{self.k}/{self.total}] {name} ...", end=" ", flush=True)

    def done(self, verdict, seconds, note=""):
        print(f"{verdict} ({seconds:.1f} s{', ' + note if note else ''}), elapsed "
              f"{clock(time.monotonic() - self.t0)}", flush=True)


# ---- offline LIP runs ----------------------------------------------------------------------------

def run_offline(build, scn):
    """One scenario through ismpc-plan into BUILD/offline-runs/<name>/; returns (rc, wall s)."""
    name = os.path.splitext(os.path.basename(scn))[0]
    d = os.path.join(build, OFFLINE_DIR, name)
    shutil.rmtree(d, ignore_errors=True)
    os.makedirs(d)
    plan = os.path.join(build, "ismpc-plan")
    cmd = [plan, scn, "--summary", "--csv", os.path.join(d, "traj.csv"),
           "--footsteps", os.path.join(d, "footsteps.csv"), "--plot", os.path.join(d, "plan.png")]
    t0 = time.monotonic()
    try:
        p = subprocess.run(cmd, capture_output=True, text=True, timeout=900)
        rc, out, err = p.returncode, p.stdout, p.stderr
    except (OSError, subprocess.SubprocessError) as exc:
        rc, out, err = None, "", f"{PROG}: cannot run {plan}: {exc}\n"
    wall = time.monotonic() - t0
    for fname, text in (("summary.json", out), ("stderr.txt", err)):
        with open(os.path.join(d, fname), "w") as f:
            f.write(text)
    with open(os.path.join(d, "run.json"), "w") as f:
        json.dump({"scenario": scn, "rc": rc, "wall_s": wall, "command": cmd}, f, indent=1)
    return rc, wall


def offline_verdict(summary, rc, expected):
    """Checks of one offline run, as tests/test_paper_sims.c and tests/test_gait.c."""
    end = summary.get("end", "?")
    checks = []

    def check(what, ok, measured, bound):
        checks.append({"what": what, "ok": bool(ok), "measured": str(measured), "bound": str(bound)})

    t_bad = summary.get("first_infeasible_t")
    at = f" at t = {t_bad:g} s" if t_bad is not None else ""
    check("the run ends as its scenario expects", end == expected, end + at, f"== {expected}")
    want_rc = 0 if end == "done" else 3
    check("ismpc-plan exit status (0 finished, 3 stopped)", rc == want_rc, rc, f"== {want_rc}")
    viol = summary.get("max_zmp_violation")
    check("predicted ZMP inside its region (largest violation)",
          viol is not None and viol < ZMP_VIOLATION_MAX, f"{num(viol)} m", f"< {ZMP_VIOLATION_MAX:g} m")
    cz = summary.get("max_abs_com_minus_zmp", {})
    if end == "done":
        worst = max(cz.get("x", math.inf), cz.get("y", math.inf))
        check("|CoM - ZMP| bounded (max x, y)", worst < COM_ZMP_BOUNDED,
              f"{num(cz.get('x'))}, {num(cz.get('y'))} m", f"< {COM_ZMP_BOUNDED:g} m")
    fc = summary.get("feasibility_check", {})
    if fc.get("ticks_checked"):
        check("feasibility analysis (26)-(27) agrees with the solver", fc.get("disagreements") == 0,
              f"{fc.get('disagreements')} of {fc.get('ticks_checked')} ticks disagree", "0")
    return checks


def read_columns(path, names):
    """Columns of ismpc-plan's CSV: name -> list of floats (cells that are not numbers skipped)."""
    cols = {n: [] for n in names}
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            for n in names:
                try:
                    cols[n].append(float(row[n]))
                except (KeyError, TypeError, ValueError):
                    pass
    return cols


def collect_offline(build, scn, expected, entry):
    d = os.path.join(build, OFFLINE_DIR, entry.name)
    entry.robot, entry.plant, entry.where = scenario_robot(scn), "LIP (ismpc-plan)", d
    run, err = read_json(os.path.join(d, "run.json"))
    if run is None:
        if os.path.isdir(d):
            entry.fail(err)
        return
    entry.wall = run.get("wall_s")
    when = os.path.getmtime(os.path.join(d, "run.json"))
    entry.facts.append(("scenario", os.path.relpath(scn, SRC)))
    entry.facts.append(("run at", time.strftime("%Y-%m-%d %H:%M:%S", time.localtime(when))))
    plan = os.path.join(build, "ismpc-plan")
    if os.path.isfile(plan) and os.path.getmtime(plan) > when:
        entry.warnings.append("stale: ismpc-plan was rebuilt after this run (make report runs it again)")
    summary, err = read_json(os.path.join(d, "summary.json"))
    if summary is None:
        entry.fail(f"ismpc-plan wrote no summary (exit {run.get('rc')}): {err}")
        entry.output = tail(os.path.join(d, "stderr.txt"))
        return
    entry.checks = offline_verdict(summary, run.get("rc"), expected)
    entry.status = PASS if all(c["ok"] for c in entry.checks) else FAIL
    failed_checks(entry)
    if entry.status == FAIL:
        entry.output = tail(os.path.join(d, "stderr.txt"))
    cz, dz = summary.get("max_abs_com_minus_zmp", {}), summary.get("max_abs_dcm_minus_zmp", {})
    q, t, it = summary.get("qp_us", {}), summary.get("tick_us", {}), summary.get("qp_iterations", {})
    entry.facts += [
        ("ticks", summary.get("ticks")), ("end", summary.get("end")),
        ("first infeasible QP", num(summary.get("first_infeasible_t"), "g", " s")),
        ("max |CoM − ZMP| x, y", f"{num(cz.get('x'))}, {num(cz.get('y'))} m"),
        ("max |DCM − ZMP| x, y", f"{num(dz.get('x'))}, {num(dz.get('y'))} m"),
        ("QP µs p50 / p99 / max", stats(q, ("p50", "p99", "max"))),
        ("tick µs p50 / p99 / max", stats(t, ("p50", "p99", "max"))),
        ("QP iterations p50 / max", stats(it, ("p50", "max"))),
        ("soft fallbacks", summary.get("fallbacks"))]
    end = summary.get("end", "?")
    entry.note = "finished" if end == "done" else f"{end}" + (
        f" at {summary['first_infeasible_t']:g} s" if summary.get("first_infeasible_t") is not None else "")
    if end != "done" and end == expected:
        entry.note += ", as expected"
    entry.key = {"zmp": f"max out {num(summary.get('max_zmp_violation'), '.1g')} m",
                 "qp": (q.get("p50"), q.get("max"))}
    if os.path.isfile(os.path.join(d, "plan.png")):
        entry.images.append(("top view (footsteps' ZMP regions, CoM, ZMP, DCM), x and y against time, "
                             "DCM and its feasibility interval", os.path.join(d, "plan.png")))
    else:
        entry.warnings.append("no plot: ismpc-plan's --plot wrote none (see its stderr.txt)")


def offline_timing_plot(traj, out, title):
    """Histograms of tick_us and qp_us from ismpc-plan's CSV (redrawn when the CSV is newer)."""
    if newer(out, traj):
        return out
    try:
        import matplotlib
        matplotlib.use("Agg")
        from matplotlib.figure import Figure
        cols = read_columns(traj, ("tick_us", "qp_us"))
        fig = Figure(figsize=(8, 3.2), dpi=100)
        for i, key in enumerate(("tick_us", "qp_us")):
            ax = fig.add_subplot(1, 2, i + 1)
            v = sorted(cols[key])
            if v:
                p50, p99 = v[len(v) // 2], v[min(len(v) - 1, int(0.99 * len(v)))]
                ax.hist(v, bins=60, color="tab:blue" if i == 0 else "tab:orange",
                        label=f"p50 {p50:.0f}, p99 {p99:.0f}, max {v[-1]:.0f}")
                ax.legend(fontsize=8)
            ax.set_xlabel(f"{key} [µs]")
            ax.set_ylabel("ticks")
        fig.suptitle(f"{title}: timing (ismpc-plan)", fontsize=10)
        fig.tight_layout()
        fig.savefig(out)
        return out
    except Exception as exc:
        warn(f"timing plot of {traj}: {exc}")
        return None


# ---- closed-loop and daemon tests ----------------------------------------------------------------

class LogFacts:
    """What a (possibly partial) LCM log says: counts, times, fall, QP timing, joints."""

    def __init__(self, path, types):
        self.error = None
        self.states = self.plans = self.not_solved = self.fallbacks = self.pullbacks = 0
        self.t_last, self.fallen_at, self.num_joints = None, None, None
        self.qp_us, self.last_status = [], {}
        if not os.path.isfile(path) or os.path.getsize(path) == 0:
            self.error = "no log (log.lcm missing or empty)"
            return
        if types is None:
            self.error = "the generated Python types are missing (<build>/lcmgen/python)"
            return
        try:
            import lcm
            for ev in lcm.EventLog(path, "r"):
                try:
                    self.add(ev.channel, ev.data, types)
                except Exception:  # a truncated or foreign message: counted by the checker
                    pass
        except Exception as exc:
            self.error = f"reading {path}: {exc}"

    def add(self, channel, data, types):
        if channel.endswith("STATE"):
            s = types.robot_state_t.decode(data)
            self.states += 1
            self.t_last = s.utime * 1e-6
            if self.num_joints is None:
                self.num_joints = s.num_joints
            if s.flags & types.robot_state_t.FLAG_FALLEN and self.fallen_at is None:
                self.fallen_at = self.t_last
        elif channel.endswith("PLAN"):
            p = types.plan_t.decode(data)
            self.plans += 1
            self.qp_us.append(p.qp_us)
            self.not_solved += p.qp_status != types.plan_t.QP_SOLVED
            self.fallbacks += bool(p.fallback)
            self.pullbacks += p.pullback_dcm > 0.0
        elif "STATUS_" in channel:
            st = types.status_t.decode(data)
            self.last_status[st.name] = st

    def summary(self):
        if self.error:
            return self.error
        text = f"{self.states} states, {self.plans} plans, up to t = {num(self.t_last, '.2f')} s"
        if self.fallen_at is not None:
            text += f"; fell at t = {self.fallen_at:.2f} s"
        if self.not_solved or self.fallbacks:
            text += f"; {self.not_solved} QPs not solved, {self.fallbacks} on the soft fallback"
        if self.pullbacks:
            text += f"; {self.pullbacks} pulled back to the model's prediction"
        for name, st in sorted(self.last_status.items()):
            faults = {k: st.fault_count[v] for k, v in vars(type(st)).items()
                      if k.startswith("FAULT_") and isinstance(v, int) and 0 < v < len(st.fault_count)
                      and st.fault_count[v]}
            if faults:
                text += f"; {name}'s last status: " + ", ".join(f"{k} {n}" for k, n in sorted(faults.items()))
        return text

    def qp(self):
        v = sorted(self.qp_us)
        return (v[len(v) // 2], v[-1]) if v else (None, None)


def load_types(build):
    d = os.path.join(build, "lcmgen", "python")
    if not os.path.isfile(os.path.join(d, "ismpc", "__init__.py")):
        return None
    sys.path.insert(0, d)
    try:
        import ismpc
        return ismpc
    except Exception as exc:
        warn(f"generated types in {d}: {exc}")
        return None


def parse_check_out(path):
    """The ok/FAIL and info lines of a checker's output (tests/daemons/lcmtest.py Checks)."""
    checks, infos = [], []
    try:
        with open(path, errors="replace") as f:
            for line in f:
                m = re.match(r"\s+(ok|FAIL)\s+(.*?): measured (.*); bound (.*)$", line.rstrip("\n"))
                if m:
                    checks.append({"what": m.group(2), "ok": m.group(1) == "ok", "measured": m.group(3),
                                   "bound": m.group(4)})
                elif re.match(r"\s+info ", line):
                    infos.append(line.strip()[5:])
    except OSError:
        pass
    return checks, infos


def push_run_dir(d):
    """The pushed run of a push test, or its unpushed walk when the push did not happen (a
    pushed directory older than the unpushed one is left from an earlier run)."""
    runs = [os.path.join(d, x) for x in sorted(os.listdir(d)) if os.path.isdir(os.path.join(d, x))] \
        if os.path.isdir(d) else []
    pushed = [x for x in runs if x.endswith("_pushed")]
    base = [x for x in runs if x.endswith("_unpushed")]
    if pushed and (not base or os.path.getmtime(pushed[0]) >= os.path.getmtime(base[0])):
        return pushed[0], base[0] if base else None
    return None, base[0] if base else None


def fill_from_result(entry, res):
    entry.robot = res.get("robot", entry.robot)
    entry.plant = res.get("plant", entry.plant)
    entry.checks = list(res.get("checks", []))
    m = res.get("metrics", {})
    xy, zmp, land, end = m.get("com_xy", {}), m.get("zmp", {}), m.get("landing", {}), m.get("end", {})
    inside = zmp.get("fraction_inside")
    entry.key.update({"com": (xy.get("rms"), xy.get("max")),
                      "zmp": num(100 * inside, ".2f", " %") if isinstance(inside, (int, float)) else "–",
                      "land": (land.get("pos", {}).get("rms"), land.get("pos", {}).get("max")),
                      "final": (end.get("off"), m.get("final_com_vs_plan"))})
    entry.facts += [("scenario as run", res.get("scenario")), ("config", res.get("config")),
                    ("duration", num(res.get("duration"), "g", " s")), ("survived", res.get("survived")),
                    ("ticks (log / simd)", f"{m.get('ticks')} / {m.get('simd_ticks')}"),
                    ("fell at", num(m.get("fallen_at"), ".3f", " s")),
                    ("lockstep walk, wall", num(res.get("wall_s"), "g", " s")),
                    ("simd exit status", res.get("simd_rc")),
                    ("footsteps landed", land.get("steps")),
                    ("ismpcd tick µs p50 / p99 / max", stats(m.get("tick_us"), ("p50", "p99", "max")))]
    for p in res.get("pushes", []):
        entry.facts.append(("push", f"at {p['t']:g} s, ({p['force'][0]:g}, {p['force'][1]:g}) N for "
                                    f"{p['duration']:g} s, support {p['support']}, "
                                    f"{p.get('steps_after', '?')} footsteps after it"))
    return res.get("passed")


def push_runs(entry, top):
    """The run directory of a push test: its pushed run, or its unpushed walk (which gives the push
    time) when the push did not happen; the unpushed walk's outcome goes to the facts."""
    d, base = push_run_dir(top)
    if base:
        bres, err = read_json(os.path.join(base, "result.json"))
        if bres is None:
            entry.problems.append(f"the unpushed walk: {err}")
        elif bres.get("survived"):
            entry.facts.append(("unpushed walk",
                                "passed" if bres.get("passed") else "no fall, some checks failed"))
        else:
            entry.facts.append(("unpushed walk", "fell at "
                                + num(bres.get("metrics", {}).get("fallen_at"), ".3f", " s")))
        if d is None and bres is not None:
            entry.problems.append("no pushed run: the unpushed walk (which gives the push time) "
                                  + ("fell" if not bres.get("survived") else "did not finish"))
    return d or base


def judge(entry, verdict, passed, ran):
    """The entry's status from ctest's verdict (None: not in the last ctest run) and the checker's
    (passed: True, False, None when there is no usable result; ran: its directory exists)."""
    status = verdict["status"] if verdict else None
    if status == SKIPPED:
        entry.status = SKIPPED
        entry.problems.append("ctest skipped it (no user namespaces for tools/netns-run?)")
    elif status == FAIL or (status is None and passed is False):
        entry.status = FAIL
        if verdict and verdict.get("output"):
            entry.output = "".join(verdict["output"].splitlines(True)[-OUTPUT_TAIL:])
        if passed is True:
            entry.problems.append("ctest failed it although its checks passed (see the output below)")
    elif status == PASS and (passed is True or (passed is None and entry.kind == DAEMON)):
        entry.status = PASS
    elif status == PASS:  # a closed-loop test must leave a result.json that passed
        entry.status = FAIL
        if passed is False:
            entry.problems.append("ctest passed it but its result says failed (artefacts from another run?)")
    elif passed is True:
        entry.status = PASS
    elif ran and entry.kind != DAEMON:
        entry.status = FAIL  # the problems already say what is missing
    elif ran:  # a daemon test whose checks are not in check.out (replay, plot)
        entry.status = UNKNOWN
        entry.problems.append("not in the last ctest run, and no checker output to judge by")
    if status is None and entry.status in (PASS, FAIL):
        entry.facts.append(("verdict", "the checker's: this test is not in the last ctest run"))
    failed_checks(entry)


def failed_checks(entry):
    """One problem line naming the failed checks (the table below has their values)."""
    bad = [c for c in entry.checks if not c["ok"]]
    if bad:
        first = f"{bad[0]['what']}: {bad[0]['measured']} (bound {bad[0]['bound']})"
        rest = "; ".join(c["what"] for c in bad[1:6]) + ("; …" if len(bad) > 6 else "")
        entry.problems.append(f"{len(bad)} of {len(entry.checks)} checks failed: {first}"
                              + (f"; {rest}" if rest else ""))


def collect_test(build, name, kind, verdict, types, entry):
    """A closed-loop, push or daemon test: its verdict, checks, log facts and artefacts."""
    top = os.path.join(build, DAEMON_DIR if kind == DAEMON else SIM_DIR, name)
    m = re.search(r"(?:^|_)(nao|hrp4)(?:_|$)", name)
    entry.robot = m.group(1) if m else None
    d = push_runs(entry, top) if kind == PUSH else top
    entry.where = d or top
    ran = bool(d) and os.path.isdir(d)
    passed = None
    if ran and kind == DAEMON:
        entry.checks, entry.infos = parse_check_out(os.path.join(d, "check.out"))
        passed = all(c["ok"] for c in entry.checks) if entry.checks else None
    elif ran:
        res, err = read_json(os.path.join(d, "result.json"))
        if res is None:
            entry.problems.append(f"no result: {err}")
        else:
            passed = fill_from_result(entry, res)
        entry.infos = parse_check_out(os.path.join(d, "check.out"))[1]
    if verdict:
        entry.wall = verdict.get("seconds")
    judge(entry, verdict, passed, ran)
    if not ran:
        entry.note = "no artefacts" + ("" if verdict else ", not in the last ctest run")
        return
    entry.log = os.path.join(d, "log.lcm")
    entry.log_facts = LogFacts(entry.log, types)
    entry.facts.append(("log", entry.log_facts.summary()))
    entry.key["qp"] = entry.log_facts.qp()
    if entry.status == FAIL and entry.log_facts.fallen_at is not None:
        entry.note = f"fell at {entry.log_facts.fallen_at:.2f} s"


# ---- pictures ------------------------------------------------------------------------------------

def plot_log(entry, img, soles, types_dir):
    """tools/ismpc_plot.py on the entry's log into img/<name>_{top,xy,timing}.png."""
    prefix = os.path.join(img, entry.name)
    outs = [prefix + s for s in ("_top.png", "_xy.png", "_timing.png")]
    captions = ["top view: footsteps (last planned pose), CoM measured and planned, ZMP measured",
                "x and y against time: CoM and ZMP, measured and planned; daemon faults",
                "ismpcd tick and QP times"]
    if not all(newer(o, entry.log) for o in outs):
        cmd = [sys.executable, os.path.join(SRC, "tools", "ismpc_plot.py"), entry.log, "-o", prefix,
               "--types", types_dir, "--title", entry.name]
        sole = soles.get(entry.robot)
        if sole:
            cmd += ["--sole", str(sole[0]), str(sole[1])]
        p = subprocess.run(cmd, capture_output=True, text=True, timeout=TOOL_TIMEOUT)
        if p.returncode != 0:
            entry.warnings.append("no plots: " + (p.stderr.strip() or f"ismpc_plot.py exit {p.returncode}"))
            return
    entry.images += list(zip(captions, outs))


def render_snapshot(entry, img, build):
    render = os.path.join(build, "ismpc-render")
    facts = entry.log_facts
    if facts.error or not facts.states:
        entry.snapshot_why = f"no snapshot: {facts.error or 'no robot state in the log'}"
        return
    if not os.access(render, os.X_OK):
        entry.snapshot_why = ("no snapshot: ismpc-render is not built (it needs OSMesa, GLU, libpng and "
                              "the robot model library; see tools/render/CMakeLists.txt)")
        return
    if entry.robot not in ("nao", "hrp4"):
        entry.snapshot_why = "no snapshot: the robot of this log is unknown"
        return
    out = os.path.join(img, entry.name + "_strobe.png")
    # no joint states (robot_state_t.num_joints = 0, the LIP plant): no robot to draw, so CoM
    # markers stand in for its poses; the model still sizes the footprints
    no_robot = ["--no-robot"] if facts.num_joints == 0 else []
    if not newer(out, entry.log):
        p = subprocess.run([render, "--log", entry.log, "--robot", entry.robot, "--out", out,
                            "--strobe", str(STROBE_POSES), "--camera", "three-quarter", "--size",
                            SNAPSHOT_SIZE] + no_robot, capture_output=True, text=True,
                           timeout=TOOL_TIMEOUT)
        if p.returncode != 0:
            entry.snapshot_why = "no snapshot: " + (p.stderr.strip() or f"ismpc-render exit {p.returncode}")
            return
    entry.snapshot = out
    entry.snapshot_no_robot = bool(no_robot)


def render_offline_snapshot(entry, img, build):
    """The stroboscopic picture of an offline LIP run from ismpc-plan's CSVs (ismpc-render
    --csv: no joints, so CoM markers stand in for the robot's poses)."""
    render = os.path.join(build, "ismpc-render")
    traj, steps = (os.path.join(entry.where, f) for f in ("traj.csv", "footsteps.csv"))
    if not (os.path.isfile(traj) and os.path.isfile(steps)):
        entry.snapshot_why = "no snapshot: ismpc-plan wrote no trajectory or footsteps CSV"
        return
    if not os.access(render, os.X_OK):
        entry.snapshot_why = ("no snapshot: ismpc-render is not built (it needs OSMesa, GLU, libpng and "
                              "the robot model library; see tools/render/CMakeLists.txt)")
        return
    out = os.path.join(img, entry.name + "_strobe.png")
    robot = ["--robot", entry.robot] if entry.robot in ("nao", "hrp4") else []
    if not newer(out, traj):
        p = subprocess.run([render, "--csv", traj, "--footsteps", steps, "--out", out, "--strobe",
                            str(STROBE_POSES), "--camera", "three-quarter", "--size", SNAPSHOT_SIZE]
                           + robot, capture_output=True, text=True, timeout=TOOL_TIMEOUT)
        if p.returncode != 0:
            entry.snapshot_why = "no snapshot: " + (p.stderr.strip() or f"ismpc-render exit {p.returncode}")
            return
    entry.snapshot = out
    entry.snapshot_no_robot = True


def pictures(entries, build, out):
    img = os.path.join(out, "img")
    os.makedirs(img, exist_ok=True)
    soles = sole_sizes()
    types_dir = os.path.join(build, "lcmgen", "python")
    todo = [e for e in entries if e.status != NOT_RUN]
    t0 = time.monotonic()
    for k, e in enumerate(todo, 1):
        t1 = time.monotonic()
        try:
            if e.kind == OFFLINE:
                copies = []
                for caption, path in e.images:
                    dst = os.path.join(img, f"{e.name}_plan.png")
                    if not newer(dst, path):
                        shutil.copyfile(path, dst)
                    copies.append((caption, dst))
                timing = offline_timing_plot(os.path.join(e.where, "traj.csv"),
                                             os.path.join(img, f"{e.name}_timing.png"), e.name)
                e.images = copies + ([("ismpc-plan tick and QP times", timing)] if timing else [])
                render_offline_snapshot(e, img, build)
            elif e.log_facts is not None and (e.kind != DAEMON or e.status != PASS):
                # a passing daemon test's log (bad input, restarts, timing) is not worth the time
                if e.log_facts.error is None and e.log_facts.states and e.log_facts.plans:
                    plot_log(e, img, soles, types_dir)
                else:
                    e.warnings.append(f"no plots: {e.log_facts.error or 'the log has no states or no plans'}")
                render_snapshot(e, img, build)
        except Exception as exc:
            e.warnings.append(f"the report could not draw this run's pictures: {exc}")
            traceback.print_exc()
        if sys.stdout.isatty():
            print(f"\rpictures [{k}/{len(todo)}] {e.name} ({time.monotonic() - t1:.1f} s)\033[K",
                  end="", flush=True)
    if todo:
        print(("\r\033[K" if sys.stdout.isatty() else "")
              + f"pictures of {len(todo)} runs: {time.monotonic() - t0:.1f} s", flush=True)
    return img


# ---- HTML ----------------------------------------------------------------------------------------

CSS = """
body { font-family: sans-serif; margin: 1.5em; color: #222; max-width: 1400px; }
h1 { margin-bottom: 0.2em; } h2 { margin-top: 2em; border-bottom: 1px solid #ccc; }
table { border-collapse: collapse; margin: 0.6em 0; font-size: 0.9em; }
th, td { border: 1px solid #ccc; padding: 0.25em 0.5em; text-align: left; vertical-align: top; }
th { background: #f0f0f0; } td.n { text-align: right; font-family: monospace; }
.pass { background: #d7f5d7; color: #125212; font-weight: bold; }
.fail { background: #fbd5d5; color: #8a1010; font-weight: bold; }
.skipped, .notrun { background: #f3ecc8; color: #6a5a00; font-weight: bold; }
.meta { color: #555; } .problems { background: #fff1f1; border-left: 4px solid #c33; padding: 0.4em 1em; }
.warnings { background: #fffbe6; border-left: 4px solid #d9b000; padding: 0.4em 1em; }
.figs { display: flex; flex-wrap: wrap; gap: 1em; }
figure { margin: 0; max-width: 48%; } figure img { max-width: 100%; border: 1px solid #ddd; }
summary { cursor: pointer; margin: 0.4em 0; } figcaption { font-size: 0.85em; color: #555; }
pre { background: #f6f6f6; padding: 0.5em; overflow-x: auto; }
"""


def esc(x):
    return html.escape("" if x is None else str(x))


def badge(status):
    cls = {PASS: "pass", FAIL: "fail", SKIPPED: "skipped", NOT_RUN: "notrun", UNKNOWN: "notrun"}[status]
    return f'<span class="{cls}">&nbsp;{esc(status.upper())}&nbsp;</span>'


def pair(p, fmt=".3g"):
    if not p or all(x is None for x in p):
        return "–"
    return " / ".join(num(x, fmt) for x in p)


def anchor(e):
    return "s-" + re.sub(r"[^A-Za-z0-9_-]", "_", e.name)


def summary_table(entries):
    rows = ["<table><tr><th>scenario</th><th>kind</th><th>robot</th><th>result</th>"
            "<th>CoM tracking RMS / max (m)</th><th>ZMP in support</th><th>landing error RMS / max (m)</th>"
            "<th>final: vs expected walk / vs plan (m)</th><th>QP p50 / max (µs)</th><th>wall (s)</th>"
            "<th>note</th></tr>"]
    for e in entries:
        k = e.key
        note = e.note or (e.problems[0] if e.status == FAIL and e.problems else "")
        rows.append(
            f'<tr><td><a href="#{anchor(e)}">{esc(e.name)}</a></td><td>{esc(e.kind)}</td>'
            f"<td>{esc(e.robot or '–')}</td><td>{badge(e.status)}</td>"
            f'<td class="n">{pair(k.get("com"))}</td><td class="n">{esc(k.get("zmp", "–"))}</td>'
            f'<td class="n">{pair(k.get("land"))}</td><td class="n">{pair(k.get("final"))}</td>'
            f'<td class="n">{pair(k.get("qp"), ".0f")}</td><td class="n">{num(e.wall, ".1f")}</td>'
            f"<td>{esc(note[:160])}</td></tr>")
    rows.append("</table>")
    return "\n".join(rows)


def section(e, out):
    rel = lambda p: esc(os.path.relpath(p, out))  # noqa: E731
    parts = [f'<h2 id="{anchor(e)}">{esc(e.name)} {badge(e.status)}</h2>',
             f'<p class="meta">{esc(e.kind)}; robot {esc(e.robot or "?")}; plant {esc(e.plant or "?")}; '
             f"artefacts in <code>{esc(e.where)}</code></p>"]
    if e.problems:
        parts.append('<div class="problems"><ul>' + "".join(f"<li>{esc(p)}</li>" for p in e.problems)
                     + "</ul></div>")
    if e.warnings:
        parts.append('<div class="warnings"><ul>' + "".join(f"<li>{esc(w)}</li>" for w in e.warnings)
                     + "</ul></div>")
    if e.checks:  # folded when all passed (<details>: no script needed)
        bad = sum(1 for c in e.checks if not c["ok"])
        parts.append(f"<details{'' if not bad else ' open'}><summary>{len(e.checks)} checks, "
                     + (f"{bad} failed" if bad else "all passed") + ": measured against bound</summary>"
                     + "<table><tr><th></th><th>check</th><th>measured</th><th>bound</th></tr>"
                     + "".join(f"<tr><td>{badge(PASS if c['ok'] else FAIL)}</td><td>{esc(c['what'])}</td>"
                               f"<td>{esc(c['measured'])}</td><td>{esc(c['bound'])}</td></tr>"
                               for c in e.checks) + "</table></details>")
    if e.facts:
        parts.append("<table>" + "".join(f"<tr><th>{esc(k)}</th><td>{esc(v)}</td></tr>"
                                         for k, v in e.facts if v is not None) + "</table>")
    if e.infos:
        parts.append("<ul>" + "".join(f"<li>{esc(i)}</li>" for i in e.infos) + "</ul>")
    figs = [(c, p) for c, p in e.images if p and os.path.isfile(p)]
    if e.snapshot:
        how = (f"{STROBE_POSES} CoM markers (no joint states to draw the robot with: "
               "ismpc-render --no-robot)" if e.snapshot_no_robot else f"{STROBE_POSES} poses (ismpc-render)")
        figs.append((f"stroboscopic snapshot, {how}", e.snapshot))
    if figs:
        parts.append('<div class="figs">' + "".join(
            f'<figure><a href="{rel(p)}"><img src="{rel(p)}" alt="{esc(c)}"></a>'
            f"<figcaption>{esc(c)}</figcaption></figure>" for c, p in figs) + "</div>")
    if e.snapshot_why and not e.snapshot:
        parts.append(f'<p class="meta">{esc(e.snapshot_why)}</p>')
    if e.output:
        parts.append(f"<p>Output (last lines):</p><pre>{esc(e.output)}</pre>")
    return "\n".join(parts)


def write_html(entries, others, meta, out, img):
    counts = {s: sum(1 for e in entries if e.status == s) for s in (PASS, FAIL, SKIPPED, UNKNOWN, NOT_RUN)}
    body = [f"<h1>IS-MPC scenario report</h1><p class='meta'>{esc(meta)}</p>",
            "<p>" + ", ".join(f"{badge(s)} {n}" for s, n in counts.items() if n or s in (PASS, FAIL))
            + "</p>",
            summary_table(entries)]
    if others:
        body.append("<h2>Other tests of the last ctest run</h2><table><tr><th>test</th><th>result</th>"
                    "<th>time (s)</th></tr>" + "".join(
                        f"<tr><td>{esc(n)}</td><td>{badge(v['status'])}</td><td class='n'>"
                        f"{num(v['seconds'], '.2f')}</td></tr>" for n, v in others) + "</table>")
    body += [section(e, out) for e in entries]
    page = ("<!DOCTYPE html>\n<html lang='en'><head><meta charset='utf-8'><title>IS-MPC scenario report"
            f"</title><style>{CSS}</style></head><body>\n" + "\n".join(body) + "\n</body></html>\n")
    index = os.path.join(out, "index.html")
    with open(index + ".tmp", "w") as f:
        f.write(page)
    os.replace(index + ".tmp", index)
    used = {os.path.abspath(p) for e in entries for p in [x for _, x in e.images] + [e.snapshot] if p}
    for f in os.listdir(img):  # pictures of runs no longer in the report
        if os.path.join(os.path.abspath(img), f) not in used:
            os.remove(os.path.join(img, f))
    return index, counts


# ---- main ----------------------------------------------------------------------------------------

def run_suite(build, scenarios, sim_tests, only):
    """--run: the offline scenarios, then the closed-loop tests; ctest's verdicts of the latter."""
    verdicts = {}
    progress = Progress(len(scenarios) + len(sim_tests))
    try:
        for scn in scenarios:
            name = os.path.splitext(os.path.basename(scn))[0]
            progress.start(name)
            _, wall = run_offline(build, scn)
            e = Entry(name, OFFLINE)
            collect_offline(build, scn, expected_end(scn), e)
            note = "" if e.note == "finished" else e.note
            progress.done(e.status if e.status == PASS else "FAIL", wall, note)
        if sim_tests:
            run_ctest_sim(build, sim_tests, only, progress, verdicts)
    except KeyboardInterrupt:
        print(f"\n{PROG}: interrupted: the report shows what ran", flush=True)
    return verdicts


def collect(build, scenarios, groups, verdicts, ran_suite, chosen):
    """Every entry of the report, in the order of the page."""
    types = load_types(build)
    plant = cmake_cache(build).get("ISMPC_SIM_PLANT")
    entries = []

    def guarded(entry, fn, *fargs):
        try:
            fn(*fargs, entry)
        except Exception as exc:  # a bug here must not cost the whole report
            entry.fail(f"the report could not read this run: {exc!r}")
            traceback.print_exc()
        entries.append(entry)

    for scn in scenarios:
        name = os.path.splitext(os.path.basename(scn))[0]
        if ran_suite or os.path.isdir(os.path.join(build, OFFLINE_DIR, name)):
            guarded(Entry(name, OFFLINE), collect_offline, build, scn, expected_end(scn))
    for sub, prefix, registered in groups:
        d = os.path.join(build, sub)
        found = set(os.listdir(d)) if os.path.isdir(d) else set()
        found |= {n for n in verdicts if n.startswith(prefix)}
        for n in registered + sorted(n for n in found if n not in registered and chosen(n)):
            kind = DAEMON if sub == DAEMON_DIR else PUSH if n.startswith(("sim_push_", "sim_ode_push_")) else CLOSED_LOOP
            e = Entry(n, kind)
            e.plant = plant if kind != DAEMON else "lip"
            guarded(e, collect_test, build, n, kind, verdicts.get(n), types)
    return entries


def header(build, ran_suite, last_when, only, entries):
    cache = cmake_cache(build)
    try:
        commit = subprocess.run(["git", "-C", SRC, "rev-parse", "--short", "HEAD"], capture_output=True,
                                text=True, timeout=10).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        commit = ""
    when = time.strftime("%Y-%m-%d %H:%M", time.localtime(last_when)) if last_when else None
    meta = (f"{time.strftime('%Y-%m-%d %H:%M:%S')}; build {build} ({cache.get('CMAKE_BUILD_TYPE', '?')}"
            f"{', sanitizers' if cache.get('ISMPC_SANITIZE') == 'ON' else ''}); closed-loop plant "
            f"{cache.get('ISMPC_SIM_PLANT', '?')}; commit {commit or '?'}; "
            + ("suite run by this report" if ran_suite else
               f"collected from the build tree, ctest verdicts of {when or 'no ctest run'}")
            + (f"; only '{only}'" if only else ""))
    if not ran_suite and not any(e.kind == OFFLINE for e in entries):
        meta += ("; offline LIP scenarios not run (make report runs them; ctest's paper_sims and gait "
                 "tests assert the same invariants)")
    return meta


def regex(text):
    try:
        return re.compile(text)
    except re.error as exc:
        raise argparse.ArgumentTypeError(f"not a regular expression: {exc}") from None


def main():
    ap = argparse.ArgumentParser(prog=PROG, description=__doc__.split("\n")[0],
                                 epilog="Exit: 0 written (even with failing scenarios), 2 not written.")
    ap.add_argument("--build", required=True, help="build directory (ismpc-plan, ctest, artefacts)")
    ap.add_argument("--run", action="store_true", help="run the suite first (scenarios, ctest -L sim)")
    ap.add_argument("--out", help="report directory (default BUILD/report)")
    ap.add_argument("--only", metavar="REGEX", type=regex, help="only the names that match")
    args = ap.parse_args()
    build = os.path.abspath(args.build)
    out = os.path.abspath(args.out or os.path.join(build, "report"))
    if not os.path.isdir(build):
        sys.stderr.write(f"{PROG}: error: --build {args.build}: no such directory\n")
        return EXIT_NOT_WRITTEN
    try:
        os.makedirs(out, exist_ok=True)
    except OSError as exc:
        sys.stderr.write(f"{PROG}: error: --out {out}: {exc}\n")
        return EXIT_NOT_WRITTEN
    only = args.only.pattern if args.only else None
    chosen = lambda n: args.only is None or args.only.search(n)  # noqa: E731
    t0 = time.monotonic()
    try:
        scenarios = sorted(os.path.join(SCENARIO_DIR, f) for f in os.listdir(SCENARIO_DIR)
                           if f.endswith(".scn"))
    except OSError as exc:
        warn(f"no offline scenarios: {exc}")
        scenarios = []
    scenarios = [x for x in scenarios if chosen(os.path.splitext(os.path.basename(x))[0])]
    sim_tests = [n for n in ctest_names(build, "sim") if chosen(n)]
    groups = [(SIM_DIR, "sim_", sim_tests)]
    if not args.run:  # the daemon tests only as the last ctest run left them
        groups.append((DAEMON_DIR, "daemon_", [n for n in ctest_names(build, "daemons") if chosen(n)]))

    verdicts = run_suite(build, scenarios, sim_tests, only) if args.run else {}
    last, last_when = last_ctest(build)
    for n, v in last.items():  # the output of the tests just run, or the last ctest run's verdicts
        if n in verdicts:
            verdicts[n]["output"] = v["output"]
        elif not args.run:
            verdicts[n] = v
    entries = collect(build, scenarios, groups, verdicts, args.run, chosen)
    listed = {e.name for e in entries}
    others = [] if args.run else [(n, v) for n, v in sorted(last.items()) if n not in listed and chosen(n)]
    try:
        img = pictures(entries, build, out)
        meta = header(build, args.run, last_when, only, entries)
        index, counts = write_html(entries, others, meta, out, img)
    except OSError as exc:
        sys.stderr.write(f"{PROG}: error: cannot write the report in {out}: {exc}\n")
        return EXIT_NOT_WRITTEN
    extra = "".join(f", {counts[s]} {s}" for s in (SKIPPED, UNKNOWN, NOT_RUN) if counts[s])
    print(f"{PROG}: {counts[PASS]} passed, {counts[FAIL]} failed{extra}; {clock(time.monotonic() - t0)}")
    print(index)
    return 0


if __name__ == "__main__":
    sys.exit(main())
