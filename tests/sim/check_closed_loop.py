#!/usr/bin/env python3
"""Checks of a closed-loop run (run_closed_loop.sh): ismpcd + simd in lockstep on a scenario.

Every measured value is printed against its bound, and everything measured goes to a JSON file
(--result) for the HTML report. What is checked:

- protocol and health (tests/daemons/lcmtest.py): every state answered by one plan, in order; no
  decode error; no fault; every QP solved;
- no fall: no state with FLAG_FALLEN, simd exited 0, the whole --duration ran;
- CoM tracking: the plan of tick k holds its references at t_{k+1} (lcmtypes/ismpc_plan_t.lcm), so
  the state of tick k+1 is compared with the com_pos of the plan answering state k; horizontal
  (x-y distance) and vertical (z) errors, RMS and max. Ticks during which a push acted
  (FLAG_PUSHED in state k+1) are left out: the plan cannot know of the push; they are reported;
- measured ZMP in the support polygon: the sole rectangle(s) of the feet in contact, at their
  measured poses (position, yaw), the convex hull of both in double support; the fraction of the
  ticks with a foot in contact that have the ZMP inside (ticks without contact are counted apart);
- landing: every planned footstep that touched down (a new support footstep in the plans): the
  planned pose in the last plan before its touchdown time against the measured sole pose
  LAND_SETTLE after touchdown; position and yaw errors, max and RMS;
- the end: the final CoM against the CoM reference the plans give for it, and against where the
  offline generator's own run of the same schedule ends (ismpc-plan on the LIP with the robot's
  gait.conf: reference_walk()), displacement and heading; the CoM at rest and the last plan
  standing;
- pushes (`push` lines of the scenario): the push acted for its duration (FLAG_PUSHED ticks), in
  which support phase, and recovery: no fall, every QP solved, and at least RECOVERY_STEPS
  footsteps landed after the push.

The bounds are the BOUNDS table below, per plant, with ROBOT_BOUNDS overriding per (plant, robot):
edit them there.
"""

import argparse
import json
import math
import os
import subprocess
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "daemons"))
import lcmtest  # noqa: E402

# ---- robots -------------------------------------------------------------------------------------
# Sole rectangles (m, length along the foot's x, width along its y, centred on the sole centre the
# state reports) from models/<robot>/robot.conf, the file the daemons read.
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools"))
import ismpc_robot  # noqa: E402

ROBOTS = {r: {"sole": (ismpc_robot.figures(r)["sole_length"], ismpc_robot.figures(r)["sole_width"])}
          for r in ismpc_robot.ROBOTS}

# ---- bounds -------------------------------------------------------------------------------------
# Real time: the fraction of simd's ticks that may start late or get no fresh plan because the
# process was scheduled late (without SCHED_FIFO, or with the machine's vCPU descheduled; one
# such tick in 1600 was seen on an otherwise idle 2-core machine). ismpcd's own overruns stay 0.
RT_JITTER = 0.002

BOUNDS = {
    # The LIP plant is the MPC's own model, solved exactly, with kinematic feet that reach their
    # references: every error is rounding (1e-9 leaves six orders of magnitude of margin on 1e-15
    # relative rounding at metre scale and still catches any real bug).
    "lip": {
        "com_xy_rms": 1e-9, "com_xy_max": 1e-9,     # m
        "com_z_rms": 1e-9, "com_z_max": 1e-9,       # m
        "zmp_inside_min": 1.0,                      # fraction of ticks with contact
        "land_pos_rms": 1e-9, "land_pos_max": 1e-9,  # m
        "land_yaw_max": 1e-9,                       # rad
        "final_com_vs_plan": 1e-9,                  # m
        "rest_speed": 0.01,                         # m/s, "at rest" at the end (as check_walk)
    },
    # The ODE plant: a multibody robot tracking the plan with its own joint control and contacts.
    # HRP-4's walks (ismpcd open loop) measure up to 13 mm RMS / 29 mm max CoM tracking, 19 mm
    # landing error, 18 mm final CoM error (tests/README.md): these bounds leave about 1.5-2 x; NAO's
    # are tighter below.
    "ode": {
        "com_xy_rms": 0.02, "com_xy_max": 0.05,
        "com_z_rms": 0.02, "com_z_max": 0.05,
        "zmp_inside_min": 0.90,
        "land_pos_rms": 0.02, "land_pos_max": 0.03,
        "land_yaw_max": 0.10,                       # rad, ~6 degrees
        "final_com_vs_plan": 0.05,
        "rest_speed": 0.05,
    },
}
ROBOT_BOUNDS = {  # (plant, robot) -> overrides of BOUNDS[plant]
    # NAO (ismpcd open loop) measures up to 4.2 mm RMS / 7.1 mm max CoM tracking, 5.5 mm landing
    # error, 0.024 rad landing yaw, 5.1 mm final CoM error: about 2 x of margin
    ("ode", "nao"): {"com_xy_rms": 0.01, "com_xy_max": 0.02, "land_pos_rms": 0.01,
                     "land_pos_max": 0.015, "land_yaw_max": 0.05, "final_com_vs_plan": 0.015},
}
# Where the scenario's commands take the robot: the offline generator's own run of the same
# schedule (ismpc-plan on the LIP, the robot's gait.conf and ismpcd's defaults), against which the
# robot's final CoM displacement and heading are compared. The closed loop re-plans from the
# measured state and adapts its footsteps, and a command lands a tick after its time, so where the
# CoM comes to rest may differ by a step: END_TOL, plus END_TOL_PER_M per metre of the reference's
# CoM path. A lost or doubled command segment moves the end by a segment's worth (> 0.3 m) or
# turns it by > 0.5 rad.
END_TOL = {"nao": 0.10, "hrp4": 0.20}
END_TOL_PER_M = 0.15
END_YAW_TOL = 0.15  # rad, a little over a third of theta_max: one step's turn
ZMP_EDGE_EPS = 1e-9   # m, a ZMP this close to an edge counts as inside (rounding)
LAND_SETTLE = 0.05    # s after touchdown the sole is measured: half the double support T_ds
RECOVERY_STEPS = 2    # footsteps landed after a push that count as "walked on"


def yaw_of(q):
    w, x, y, z = q
    return math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))


def wrap(a):
    return (a + math.pi) % (2.0 * math.pi) - math.pi


# ---- scenario and config ----------------------------------------------------------------------

def read_key_values(path):
    with open(path) as f:
        for line in f:
            line = line.split("#", 1)[0].strip()
            if "=" in line:
                key, val = (x.strip() for x in line.split("=", 1))
                yield key, val


def read_scenario(path):
    sc = {"vel": [], "pause": [], "push": [], "params": {}, "duration": None}
    for key, val in read_key_values(path):
        if key in ("vel", "pause", "push"):
            sc[key].append([float(x) for x in val.split()])
        elif key == "duration":
            sc["duration"] = float(val)
        elif key != "robot":
            sc["params"][key] = val
    return sc


def reference_scenario(robot, sc_path, config, duration):
    """The scenario ismpc-plan runs as the reference: the robot, its gait.conf, ismpcd's defaults
    (footstep adaptation, soft fallback), the --config's parameter keys, and the scenario's
    commands (vel, pause, com) for the duration simd ran. Pushes are left out."""
    daemon_keys = set()
    conf = ismpc_robot.load(robot)
    for f in ("robot.conf", "ismpcd.conf", "stabilizer.conf"):
        daemon_keys |= set(conf[f])
    params = {}
    for line in ismpc_robot.gait_lines(robot):
        k, v = (x.strip() for x in line.split("=", 1))
        params[k] = v
    params.update({"beta": "1e4", "fallback": "soft"})
    if config:
        for k, v in read_key_values(config):
            if k not in daemon_keys:
                params[k] = v
    lines = [f"robot = {robot}", f"duration = {duration:.6g}"] + [f"{k} = {v}" for k, v in params.items()]
    for key, val in read_key_values(sc_path):
        if key in ("vel", "pause", "com"):
            lines.append(f"{key} = {val}")
    return "\n".join(lines) + "\n"


def reference_walk(plan_bin, robot, sc_path, config, duration, out_dir):
    """ismpc-plan's run of the schedule: {"displacement", "yaw", "path", "rc"} or None (with why)."""
    scn = os.path.join(out_dir, "reference.scn")
    csv, fs = os.path.join(out_dir, "reference.csv"), os.path.join(out_dir, "reference.footsteps.csv")
    with open(scn, "w") as f:
        f.write(reference_scenario(robot, sc_path, config, duration))
    p = subprocess.run([plan_bin, scn, "--csv", csv, "--footsteps", fs], capture_output=True, text=True)
    if p.returncode not in (0, 3) or not os.path.isfile(csv):
        return None, f"ismpc-plan {scn}: exit {p.returncode}: {p.stderr.strip()[-300:]}"
    tr = np.genfromtxt(csv, delimiter=",", names=True)
    steps = np.genfromtxt(fs, delimiter=",", names=True)
    cx, cy = tr["com_x"], tr["com_y"]
    theta = np.atleast_1d(steps["theta"])
    yaw = float(theta[-1] + 0.5 * wrap(theta[-2] - theta[-1])) if theta.size > 1 else float(theta[-1])
    return {"displacement": [float(cx[-1] - cx[0]), float(cy[-1] - cy[0])], "yaw": yaw,
            "path": float(np.sum(np.hypot(np.diff(cx), np.diff(cy)))), "rc": p.returncode,
            "t_end": float(tr["t"][-1])}, None


# ---- geometry -----------------------------------------------------------------------------------

def sole_corners(pos, yaw, sole):
    hl, hw = 0.5 * sole[0], 0.5 * sole[1]
    c, s = math.cos(yaw), math.sin(yaw)
    return [(pos[0] + c * dx - s * dy, pos[1] + s * dx + c * dy)
            for dx, dy in ((hl, hw), (-hl, hw), (-hl, -hw), (hl, -hw))]


def convex_hull(points):
    """Andrew's monotone chain; counter-clockwise, no repeated point."""
    pts = sorted(set(points))
    if len(pts) <= 2:
        return pts

    def cross(o, a, b):
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    lower, upper = [], []
    for q in pts:
        while len(lower) >= 2 and cross(lower[-2], lower[-1], q) <= 0:
            lower.pop()
        lower.append(q)
    for q in reversed(pts):
        while len(upper) >= 2 and cross(upper[-2], upper[-1], q) <= 0:
            upper.pop()
        upper.append(q)
    return lower[:-1] + upper[:-1]


def inside_depth(poly, pt):
    """Signed distance of pt into the convex CCW polygon: > 0 inside (exact), < 0 outside (the
    largest violation of an edge's half-plane, a lower bound of the distance)."""
    depth = math.inf
    for i, a in enumerate(poly):
        b = poly[(i + 1) % len(poly)]
        ex, ey = b[0] - a[0], b[1] - a[1]
        n = math.hypot(ex, ey)
        depth = min(depth, (ex * (pt[1] - a[1]) - ey * (pt[0] - a[0])) / n)
    return depth


def stats(values):
    a = np.asarray(values, dtype=float)
    if a.size == 0:
        return {"n": 0, "rms": float("nan"), "max": float("nan")}
    return {"n": int(a.size), "rms": float(np.sqrt(np.mean(a * a))), "max": float(np.max(np.abs(a)))}


# ---- the measurements -----------------------------------------------------------------------------

class Run:
    """The log's states and plans, paired by seq, with the state fields decoded once."""

    def __init__(self, log, robot):
        S = lcmtest._ismpc.robot_state_t
        self.states = {s.seq: s for s in log.states()}
        self.plans = {p.state_seq: p for p in log.plans()}
        self.seqs = sorted(self.states)
        self.t = {q: self.states[q].utime * 1e-6 for q in self.seqs}
        # lcm-gen's Python decodes boolean arrays as one-shot iterators: read them once here
        self.contact = {q: [bool(x) for x in self.states[q].contact] for q in self.seqs}
        self.pushed = {q: bool(self.states[q].flags & S.FLAG_PUSHED) for q in self.seqs}
        self.sole = ROBOTS[robot]["sole"]

    def state_at(self, t):
        for q in self.seqs:
            if self.t[q] >= t - 1e-9:
                return self.states[q]
        return None


def com_tracking(run, settle_ticks=0):
    """State k+1 against plan k. Ticks a push acted on, and the settle_ticks after it (the time
    ismpcd's state observer takes to take the push in, counted where the plant is exact), are
    reported apart: the plan cannot know of a push."""
    xy, z, xy_pushed = [], [], []
    since_push = None
    for q in run.seqs:
        p, s = run.plans.get(q), run.states.get(q + 1)
        if p is None or s is None:
            continue
        if run.pushed[q + 1]:
            since_push = 0
        elif since_push is not None:
            since_push += 1
        d = [s.com_pos[i] - p.com_pos[i] for i in range(3)]
        if since_push is not None and since_push <= settle_ticks:
            xy_pushed.append(math.hypot(d[0], d[1]))
        else:
            xy.append(math.hypot(d[0], d[1]))
            z.append(d[2])
    return stats(xy), stats(z), stats(xy_pushed)


def observer_settle_ticks(robot, plant):
    """Ticks after a push until ismpcd's state observer (observer_gain L of the robot's
    ismpcd.conf) has taken it in to rounding: the observed state's error shrinks by (1 - L) per
    tick and its divergent part grows by exp(omega delta) meanwhile, so n with
    ((1 - L) exp(omega delta))^n < 1e-12. On the LIP plant, whose bounds are rounding; 0 on a
    physics plant, whose bounds are mm."""
    if plant != "lip":
        return 0
    conf = ismpc_robot.load(robot)
    gain = conf["ismpcd.conf"].get("observer_gain", 1.0)
    if gain >= 1.0:
        return 0
    delta = conf["gait.conf"].get("delta", 0.01)
    rate = (1.0 - gain) * math.exp(math.sqrt(9.81 / conf["gait.conf"]["h_c"]) * delta)
    return int(math.ceil(math.log(1e-12) / math.log(rate))) if rate < 1.0 else 10 ** 9


def zmp_in_support(run):
    inside = outside = no_contact = 0
    worst, worst_t = math.inf, None
    for q in run.seqs:
        s, c = run.states[q], run.contact[q]
        corners = []
        if c[0]:
            corners += sole_corners(s.lfoot_pos, yaw_of(s.lfoot_quat), run.sole)
        if c[1]:
            corners += sole_corners(s.rfoot_pos, yaw_of(s.rfoot_quat), run.sole)
        if not corners:
            no_contact += 1
            continue
        d = inside_depth(convex_hull(corners), (s.zmp[0], s.zmp[1]))
        if d >= -ZMP_EDGE_EPS:
            inside += 1
        else:
            outside += 1
        if d < worst:
            worst, worst_t = d, run.t[q]
    n = inside + outside
    return {"ticks_with_contact": n, "inside": inside, "outside": outside, "no_contact": no_contact,
            "fraction_inside": inside / n if n else float("nan"),
            "min_depth": worst if n else float("nan"), "min_depth_t": worst_t}


def landings(run, t_last, realtime=False):
    """Touchdowns: a plan whose support footstep (step[0]) differs from the previous plan's. The
    planned pose: the plan of the tick just before, holding that footstep ahead (same foot and
    touchdown time); the measured: the sole LAND_SETTLE after touchdown. A touchdown whose plan or
    the plan before it the recording lost is not measured (counted in the second value). In real
    time plans do not answer every state: the last plan before the touchdown one is taken."""
    out, prev, ahead, unmeasured = [], None, {}, 0
    for q in run.seqs:
        p = run.plans.get(q)
        if p is None or p.num_steps < 1:
            prev = None  # a gap: the next plan cannot tell a touchdown
            continue
        t_plan = p.utime * 1e-6
        key0 = (p.step_foot[0], round(p.step_t_land[0], 4))
        if prev is not None and key0 != prev and key0 in ahead and (realtime or ahead[key0][3] == q - 1):
            foot, t_land = key0
            x, y, th, _ = ahead[key0]
            s = run.state_at(t_land + LAND_SETTLE)
            if s is not None and t_land + LAND_SETTLE <= t_last + 1e-9:
                pos, quat = (s.lfoot_pos, s.lfoot_quat) if foot == 1 else (s.rfoot_pos, s.rfoot_quat)
                out.append({"foot": "left" if foot == 1 else "right", "t_land": t_land,
                            "planned": [x, y, th], "measured": [pos[0], pos[1], yaw_of(quat)],
                            "pos_err": math.hypot(pos[0] - x, pos[1] - y),
                            "yaw_err": abs(wrap(yaw_of(quat) - th))})
        elif prev is None and key0 in ahead and ahead[key0][3] < q - 1:
            unmeasured += 1
        prev = key0
        for j in range(1, p.num_steps):
            if p.step_t_land[j] > t_plan + 1e-9:
                ahead[(p.step_foot[j], round(p.step_t_land[j], 4))] = (p.step_x[j], p.step_y[j],
                                                                       p.step_theta[j], q)
    return out, unmeasured


def push_phases(run, pushes):
    """Per push: the FLAG_PUSHED ticks in its window and the planned support when it starts."""
    P = lcmtest._ismpc.plan_t
    names = {0: "none", 1: "double", 2: "left", 3: "right"}
    out = []
    for t0, fx, fy, dt in pushes:
        ticks = sum(1 for q in run.seqs if run.pushed[q] and t0 - 1e-9 <= run.t[q] <= t0 + dt + 0.02)
        s = run.state_at(t0)
        p = run.plans.get(s.seq) if s is not None else None
        phase = names.get(p.support, p.support) if p is not None else "not reached"
        swing = {P.FOOT_LEFT: "left", P.FOOT_RIGHT: "right"}.get(p.swing_foot, "none") if p else "none"
        out.append({"t": t0, "force": [fx, fy], "duration": dt, "impulse": math.hypot(fx, fy) * dt,
                    "pushed_ticks": ticks, "support": phase, "swing_foot": swing})
    return out


# ---- main -----------------------------------------------------------------------------------------

def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--types", required=True)
    ap.add_argument("--log", required=True)
    ap.add_argument("--robot", required=True, choices=sorted(ROBOTS))
    ap.add_argument("--plant", required=True, choices=sorted(BOUNDS))
    ap.add_argument("--scenario", required=True, help="the scenario as run (with the pushes)")
    ap.add_argument("--config", help="overrides given to the daemons")
    ap.add_argument("--plan-bin", required=True, help="ismpc-plan, for the reference walk")
    ap.add_argument("--realtime", action="store_true",
                    help="a real-time run (run_realtime.sh): no lockstep pairing; deadlines and fresh plans checked")
    ap.add_argument("--duration", type=float, required=True, help="s, simd's --duration")
    ap.add_argument("--simd-rc", default="", help="simd's exit status")
    ap.add_argument("--wall", type=float, help="s wall the lockstep run took (reported)")
    ap.add_argument("--result", help="JSON file for every metric and check")
    ap.add_argument("--name", help="the run's name in the JSON file (default: the scenario's file name)")
    args = ap.parse_args()
    ismpc = lcmtest.load_types(args.types)
    P = ismpc.plan_t
    B = dict(BOUNDS[args.plant], **ROBOT_BOUNDS.get((args.plant, args.robot), {}))
    c = lcmtest.Checks(f"check_closed_loop ({args.robot}, {args.plant})")
    sc = read_scenario(args.scenario)
    name = args.name or os.path.splitext(os.path.basename(args.scenario))[0]
    result = {"name": name, "robot": args.robot, "plant": args.plant, "scenario": args.scenario,
              "config": args.config,
              "duration": args.duration, "wall_s": args.wall, "simd_rc": args.simd_rc, "bounds": B,
              "metrics": {}}
    m = result["metrics"]

    def finish():
        rc = c.done()
        result["checks"] = c.results
        result["passed"] = rc == 0
        if args.result:
            with open(args.result, "w") as f:
                json.dump(result, f, indent=1, default=float)
        return rc

    log = lcmtest.Log(args.log)
    if not c.check("the log holds states and plans", log.states() and log.plans(),
                   f"{len(log.states())} states, {len(log.plans())} plans", "> 0 each"):
        result["survived"] = False
        return finish()
    run = Run(log, args.robot)
    period = (run.t[run.seqs[1]] - run.t[run.seqs[0]]) if len(run.seqs) > 1 else float("nan")
    t_last = run.t[run.seqs[-1]]

    # protocol, health, fall
    # the protocol from the log, and from simd's own fault counters (check_final_faults below:
    # no lockstep timeout, nothing dropped) and its tick count
    if args.realtime:
        n = len(run.seqs)
    else:
        n = lcmtest.check_lockstep(c, log)
    ticks = round(args.duration / period)
    lcmtest.check_decodes(c, log)
    fallen = [run.t[q] for q in run.seqs if run.states[q].flags & ismpc.robot_state_t.FLAG_FALLEN]
    qp_bad = sum(1 for p in log.plans() if p.qp_status != P.QP_SOLVED)
    qp_fallback = sum(1 for p in log.plans() if p.fallback)
    # ismpcd's pullback (the hard QP solved from the model's prediction when the observed state's
    # DCM makes it infeasible, within pullback_max): hard-feasible plans, reported, not failed
    pulled_plans = [p for p in log.plans() if p.pullback_dcm > 0.0]
    pulled = [p.pullback_dcm for p in pulled_plans]
    # survival from simd itself (its exit status, its own tick count, its fall fault) as well as
    # from the states' flags; the log's completeness is checked by check_lockstep above
    sim = log.last_status("simd")
    sim_ticks = sim.ticks if sim is not None else n
    sim_fell = sim is not None and sim.fault_count[ismpc.status_t.FAULT_FALL] > 0
    survived = not fallen and not sim_fell and args.simd_rc == "0" and sim_ticks == ticks
    result["survived"] = survived
    m.update({"ticks": n, "simd_ticks": sim_ticks, "period": period,
              "fallen_at": fallen[0] if fallen else None, "qp_not_solved": qp_bad,
              "qp_fallback": qp_fallback, "qp_pullback": len(pulled),
              "pullback_dcm_max": max(pulled) if pulled else 0.0})
    isd = log.last_status("ismpcd")
    sim_expected = {}  # simd's fault counts that are not failures (real time: bounded jitter)
    text = (f"pullback ticks: {len(pulled)} in the log ({isd.pullbacks if isd is not None else '?'} by ismpcd's "
            f"status), DCM left out max {1e3 * max(pulled) if pulled else 0.0:.3g} mm")
    if pulled_plans:
        tick_us = np.array([p.tick_us for p in pulled_plans])
        text += (f"; their ticks p50 {np.median(tick_us):.0f}, p99 {np.percentile(tick_us, 99):.0f}, "
                 f"max {tick_us.max():.0f} us, re-solve iterations p50 "
                 f"{np.median([p.qp_iterations for p in pulled_plans]):.0f}, DCM left out p50 "
                 f"{1e3 * np.median(pulled):.3g} mm")
    c.info(text)
    lcmtest.check_never_fallen(c, log)
    c.check("simd exited 0 (no fall, no fault)", args.simd_rc == "0", args.simd_rc or "?", "0")
    c.check("simd ran its whole --duration (its status' ticks)", sim_ticks == ticks, f"{sim_ticks} ticks",
            f"== {ticks}")
    lcmtest.check_qp_solved(c, log)
    if args.realtime:
        c.check("ismpcd: no tick overran its period (its status' deadline misses)",
                isd is not None and isd.deadline_misses == 0,
                isd.deadline_misses if isd is not None else "no status", "0")
        # simd counts the ticks it stepped without a plan newer than the last in status.fallbacks;
        # a tick simd itself started late (scheduling on a machine without real-time priorities)
        # is allowed for RT_JITTER of the ticks, as are simd's own overruns of its period
        allowed = int(RT_JITTER * ticks)
        c.check("simd: every tick had a fresh plan (its status' ticks without one; scheduling jitter "
                f"allowed in {100 * RT_JITTER:g} % of the ticks)",
                sim is not None and sim.fallbacks <= allowed, sim.fallbacks if sim is not None else "no status",
                f"<= {allowed}")
        if sim is not None:
            late = sim.fault_count[ismpc.status_t.FAULT_DEADLINE]
            c.check("simd: ticks it started or ended late (FAULT_DEADLINE)", late <= allowed, late, f"<= {allowed}")
            if late <= allowed:
                sim_expected[ismpc.status_t.FAULT_DEADLINE] = late
        if isd is not None:
            c.info(f"ismpcd tick time (its status): p50 {isd.tick_p50_us:.0f}, p99 {isd.tick_p99_us:.0f}, "
                   f"max {isd.tick_max_us:.0f} us (last window)")
    if not args.realtime:
        c.check("ismpcd answered every state simd published (the daemons' tick counts)",
                isd is not None and sim is not None and 0 <= isd.ticks - sim.ticks <= (0 if survived else 1),
                f"ismpcd {isd.ticks if isd is not None else '?'}, simd {sim.ticks if sim is not None else '?'}",
                "equal; ismpcd one more after a fall (the fallen state)")
    lcmtest.check_final_faults(c, log.last_status("ismpcd"), "ismpcd")
    lcmtest.check_final_faults(c, log.last_status("simd"), "simd", expected=sim_expected)

    # CoM tracking
    xy, z, xy_pushed = com_tracking(run, observer_settle_ticks(args.robot, args.plant))
    m["com_xy"], m["com_z"], m["com_xy_pushed_ticks"] = xy, z, xy_pushed
    c.check("CoM tracking x-y, RMS (state k+1 vs plan k)", xy["rms"] <= B["com_xy_rms"],
            f"{xy['rms']:.3g} m over {xy['n']} ticks", f"<= {B['com_xy_rms']:g} m")
    c.check("CoM tracking x-y, max", xy["max"] <= B["com_xy_max"], f"{xy['max']:.3g} m",
            f"<= {B['com_xy_max']:g} m")
    c.check("CoM tracking z, RMS", z["rms"] <= B["com_z_rms"], f"{z['rms']:.3g} m", f"<= {B['com_z_rms']:g} m")
    c.check("CoM tracking z, max", z["max"] <= B["com_z_max"], f"{z['max']:.3g} m", f"<= {B['com_z_max']:g} m")
    if xy_pushed["n"]:
        c.info(f"CoM x-y error over the {xy_pushed['n']} pushed ticks and the observer's settling after "
               f"them (not bounded): RMS "
               f"{xy_pushed['rms']:.3g} m, max {xy_pushed['max']:.3g} m")

    # ZMP in the support polygon
    zs = zmp_in_support(run)
    m["zmp"] = zs
    c.check("measured ZMP inside the support polygon (fraction of ticks with contact)",
            zs["ticks_with_contact"] > 0 and zs["fraction_inside"] >= B["zmp_inside_min"],
            f"{100 * zs['fraction_inside']:.2f} % ({zs['inside']} of {zs['ticks_with_contact']}; "
            f"least depth {zs['min_depth']:+.4f} m (< 0: outside) at t = {float('nan') if zs['min_depth_t'] is None else zs['min_depth_t']:.3f} s)",
            f">= {100 * B['zmp_inside_min']:g} %")
    c.info(f"ticks with no foot in contact (not in the fraction): {zs['no_contact']}")

    # landing
    lands, lands_lost = landings(run, t_last, args.realtime)
    if lands_lost:
        c.info(f"touchdowns not measured (their plans lost by the recorder): {lands_lost}")
    pos_s, yaw_s = stats([x["pos_err"] for x in lands]), stats([x["yaw_err"] for x in lands])
    m["landing"] = {"steps": len(lands), "pos": pos_s, "yaw": yaw_s, "each": lands}
    if c.check("footsteps landed (planned footsteps that touched down)", len(lands) > 0, len(lands), "> 0"):
        c.check("landing position error, RMS", pos_s["rms"] <= B["land_pos_rms"], f"{pos_s['rms']:.3g} m",
                f"<= {B['land_pos_rms']:g} m")
        c.check("landing position error, max", pos_s["max"] <= B["land_pos_max"], f"{pos_s['max']:.3g} m",
                f"<= {B['land_pos_max']:g} m")
        c.check("landing yaw error, max", yaw_s["max"] <= B["land_yaw_max"],
                f"{yaw_s['max']:.3g} rad (RMS {yaw_s['rms']:.3g})", f"<= {B['land_yaw_max']:g} rad")

    # the end
    end, first = run.states[run.seqs[-1]], run.states[run.seqs[0]]
    plan_end = run.plans.get(run.seqs[-1] - 1)
    if plan_end is not None:
        d = math.hypot(end.com_pos[0] - plan_end.com_pos[0], end.com_pos[1] - plan_end.com_pos[1])
        m["final_com_vs_plan"] = d
        c.check("final CoM against its plan reference (x-y)", d <= B["final_com_vs_plan"], f"{d:.3g} m",
                f"<= {B['final_com_vs_plan']:g} m")
    dx, dy = end.com_pos[0] - first.com_pos[0], end.com_pos[1] - first.com_pos[1]
    yaw_end = yaw_of(end.lfoot_quat) + 0.5 * wrap(yaw_of(end.rfoot_quat) - yaw_of(end.lfoot_quat))
    ref, why = reference_walk(args.plan_bin, args.robot, args.scenario, args.config, t_last + period,
                              os.path.dirname(os.path.abspath(args.result or args.log)))
    if c.check("the offline generator ran the schedule (the reference walk)", ref is not None and ref["rc"] == 0,
               why or f"ismpc-plan exit {ref['rc']}, {ref['t_end']:.2f} s", "exit 0, the whole duration"):
        end_tol = max(END_TOL[args.robot], END_TOL_PER_M * ref["path"])
        rx, ry = ref["displacement"]
        off = math.hypot(dx - rx, dy - ry)
        off_yaw = wrap(yaw_end - ref["yaw"])
        m["end"] = {"displacement": [dx, dy], "yaw": yaw_end, "reference": ref, "off": off,
                    "off_yaw": off_yaw, "tol": end_tol}
        c.check("final CoM displacement against the offline generator's run", off <= end_tol,
                f"({dx:.4f}, {dy:.4f}) m against ({rx:.4f}, {ry:.4f}), off by {off:.4f} m",
                f"<= max({END_TOL[args.robot]:g} m, {END_TOL_PER_M:g} x {ref['path']:.2f} m of path) = {end_tol:.3f} m")
        c.check("final heading (mean sole yaw) against the offline generator's run", abs(off_yaw) <= END_YAW_TOL,
                f"{yaw_end:.4f} rad against {ref['yaw']:.4f}, off by {off_yaw:+.4f}", f"|off| <= {END_YAW_TOL:g} rad")
    speed = math.hypot(end.com_vel[0], end.com_vel[1])
    m["final_speed"] = speed
    c.check("CoM at rest at the end", speed < B["rest_speed"], f"{speed:.5f} m/s", f"< {B['rest_speed']:g} m/s")
    last = log.plans()[-1]
    c.check("the last plan stands", last.gait_mode == P.GAIT_STANDING, last.gait_mode,
            f"== GAIT_STANDING ({P.GAIT_STANDING})")

    # pushes and recovery
    pushes = push_phases(run, sc["push"])
    result["pushes"] = pushes
    for ph in pushes:
        want = round(ph["duration"] / period)
        tag = f"push at {ph['t']:g} s ({ph['force'][0]:g}, {ph['force'][1]:g}) N for {ph['duration']:g} s"
        c.info(f"{tag}: impulse {ph['impulse']:.3g} N s, planned support {ph['support']}, "
               f"swing foot {ph['swing_foot']}")
        c.check(f"{tag}: acted (FLAG_PUSHED ticks)", abs(ph["pushed_ticks"] - want) <= 1, ph["pushed_ticks"],
                f"{want} +- 1")
        after = sum(1 for x in lands if x["t_land"] > ph["t"] + ph["duration"])
        ph["steps_after"] = after
        c.check(f"{tag}: recovered (walked on, no fall, hard QPs solved)",
                survived and qp_bad + qp_fallback == 0 and after >= RECOVERY_STEPS,
                f"{after} footsteps landed after it, {'no fall' if survived else 'FELL or stopped'}, "
                f"{qp_bad} QPs not solved, {qp_fallback} on the soft fallback",
                f">= {RECOVERY_STEPS} steps, no fall, 0, 0")

    tick = np.array([p.tick_us for p in log.plans()])
    m["tick_us"] = {"p50": float(np.percentile(tick, 50)), "p99": float(np.percentile(tick, 99)),
                    "max": float(tick.max())}
    c.info(f"ismpcd tick_us: p50 {m['tick_us']['p50']:.0f}, p99 {m['tick_us']['p99']:.0f}, "
           f"max {m['tick_us']['max']:.0f} us; run took {args.wall} s wall")
    return finish()


if __name__ == "__main__":
    sys.exit(main())
