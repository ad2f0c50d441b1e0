#!/usr/bin/env python3
"""Push recovery: the largest push the closed loop (ismpcd + simd, lockstep) survives.

For each robot, a short forward walk (PUSH_WALKS) is first run unpushed; its plans give the push
time: the middle of the PUSH_SS_INDEX-th single support on the right foot, i.e. with the LEFT foot
swinging, after a few steps (the tick nearest the middle of that phase). The push then starts there
and lasts PUSH_DURATION, on the torso (the CoM for the LIP plant), in one of two directions:
  - sagittal: +x (forward, the walking direction);
  - lateral: +y, which at that time is toward the swing (left) foot: the side a step can catch.
with footstep adaptation on (beta = 1e4, the default of lib/ismpc_params.c) and off (beta = inf in
a --config file: the footsteps stay where the template robot put them). For each of these the
largest surviving force is searched: increasing forces (x COARSE_FACTOR from the robot's first
force) until the first fall, then bisection down to the robot's resolution. Every trial is a full
run of tests/sim/run_closed_loop.sh in tools/netns-run (a private network namespace); survived
means no fall (no FLAG_FALLEN, simd exit 0, the whole duration ran), read from the trial's
result.json. Prints a table robot x direction x adaptation -> largest force survived (N) and its
impulse (N s), and writes every trial to OUT/push_recovery.json.

One pushed run, checked like the scenario tests (the ctest sim_push_<robot>):
    push_recovery.py --test ROBOT --direction x|y --force N [--adaptation on|off]
runs the unpushed walk (for the push time), then the pushed one; exit status: the driver's.

Usage (make bench): .venv/bin/python tests/sim/push_recovery.py --build build/release
"""

import argparse
import json
import math
import os
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
SRC = os.path.abspath(os.path.join(HERE, "..", ".."))
sys.path.insert(0, os.path.join(SRC, "tests", "daemons"))

# Short forward walks, commanded well below the step-length cap of the kinematic region (7)
# (d_ax / 2 per step: NAO 0.05 m, HRP-4 0.15 m) so that a step can lengthen: NAO 0.05 m/s gives
# 0.042 m steps of 0.83 s by rule (1), HRP-4 0.1 m/s 0.1 m steps of 1 s. The walk goes on for a
# few steps after the push and stops; the duration leaves time to come to rest.
PUSH_WALKS = {
    "nao": "robot = nao\nduration = 9\nvel = 0 0.05 0 0\nvel = 6 0 0 0\n",
    "hrp4": "robot = hrp4\nduration = 10\nvel = 0 0.1 0 0\nvel = 6.5 0 0 0\n",
}
PUSH_SS_INDEX = 2       # the 2nd single support on the right foot: after three steps
PUSH_DURATION = 0.1     # s
DIRECTIONS = {"x": ("sagittal (+x)", (1.0, 0.0)), "y": ("lateral (+y, toward the swing foot)", (0.0, 1.0))}
ADAPTATION = {"on": ("on (beta 1e4)", None), "off": ("off (beta inf)", "beta = inf\n")}
# search: first force, resolution, ceiling (N)
SEARCH = {"nao": {"first": 2.0, "resolution": 1.0, "max": 200.0},
          "hrp4": {"first": 10.0, "resolution": 5.0, "max": 1000.0}}
COARSE_FACTOR = 2.0


def plant_available(simd, plant):
    out = subprocess.run([simd, "--help"], capture_output=True, text=True).stdout
    line = next((x for x in out.splitlines() if "--plant" in x), "")
    return plant in line.replace("|", " ").replace(":", " ").split()


def in_private_netns():
    """As lib.sh's require_netns: LCM_DEFAULT_URL set and lo the only interface."""
    if not os.environ.get("LCM_DEFAULT_URL"):
        return False
    out = subprocess.run(["ip", "-o", "link"], capture_output=True, text=True).stdout
    links = {x.split(": ")[1].split("@")[0] for x in out.splitlines() if ": " in x}
    return links == {"lo"}


class Runner:
    """Runs trials of run_closed_loop.sh with the build's binaries."""

    def __init__(self, args):
        b = os.path.abspath(args.build)
        self.common = ["--ismpcd", f"{b}/ismpcd", "--simd", f"{b}/simd", "--cmd", f"{b}/ismpc-cmd",
                       "--replay", f"{b}/ismpc-replay", "--record", f"{b}/ismpc-record", "--python", sys.executable,
                       "--types", f"{b}/lcmgen/python", "--src", SRC]
        self.simd = f"{b}/simd"
        self.out = os.path.abspath(args.out)
        self.verbose = args.verbose
        self.wrap = [] if in_private_netns() else [os.path.join(SRC, "tools", "netns-run")]
        os.makedirs(self.out, exist_ok=True)
        if args.plant == "auto":
            args.plant = "ode" if plant_available(self.simd, "ode") else "lip"
        elif not plant_available(self.simd, args.plant):
            sys.exit(f"push_recovery: {self.simd} has no plant '{args.plant}' (see simd --help)")
        self.plant = args.plant
        self.trials = 0

    def files(self, robot, adaptation):
        """The walk's scenario and the --config over the robot's configuration (which both
        daemons load themselves): none with adaptation, beta = inf without."""
        scn = os.path.join(self.out, f"{robot}_push_walk.scn")
        with open(scn, "w") as f:
            f.write(PUSH_WALKS[robot])
        extra = ADAPTATION[adaptation][1]
        if not extra:
            return scn, None
        conf = os.path.join(self.out, f"{robot}_adaptation_{adaptation}.conf")
        with open(conf, "w") as f:
            f.write(extra)
        return scn, conf

    def run(self, name, robot, scn, conf, push=None, expect_fall=True, echo=False):
        """One trial; returns (exit status, result.json as a dict or None, wall s)."""
        out = os.path.join(self.out, name)
        cmd = self.wrap + [os.path.join(HERE, "run_closed_loop.sh"), "--out", out] + self.common + [
            "--robot", robot, "--scenario", scn, "--plant", self.plant]
        if conf:
            cmd += ["--config", conf]
        if push:
            cmd += ["--push", " ".join(f"{v:g}" for v in push)]
        if expect_fall:
            cmd.append("--expect-fall")
        t0 = time.monotonic()
        p = subprocess.run(cmd, capture_output=not echo, text=True)
        wall = time.monotonic() - t0
        self.trials += 1
        res = None
        path = os.path.join(out, "result.json")
        if os.path.isfile(path):
            with open(path) as f:
                res = json.load(f)
        if p.returncode not in (0, 1) or res is None:
            if not echo:
                sys.stderr.write((p.stdout or "")[-3000:] + (p.stderr or "")[-2000:])
            sys.exit(f"push_recovery: trial {name} did not run (exit {p.returncode}; see {out})")
        return p.returncode, res, wall


def push_time(log_path, period):
    """Middle of the PUSH_SS_INDEX-th single support on the right foot (left foot swinging)."""
    import lcmtest
    right = lcmtest._ismpc.robot_state_t.SUPPORT_RIGHT
    phases, start = [], None
    plans = lcmtest.Log(log_path).plans()
    for p in plans:
        t = p.utime * 1e-6
        if p.support == right and start is None:
            start = t
        elif p.support != right and start is not None:
            phases.append((start, t))
            start = None
    if len(phases) < PUSH_SS_INDEX:
        sys.exit(f"push_recovery: the unpushed walk has {len(phases)} single supports on the right "
                 f"foot, fewer than {PUSH_SS_INDEX}")
    a, b = phases[PUSH_SS_INDEX - 1]
    return round(0.5 * (a + b) / period) * period, (a, b)


def baseline(r, robot, adaptation):
    """The unpushed walk: the push time and its single support; None if it falls (a warning if
    it fails other checks)."""
    import lcmtest
    scn, conf = r.files(robot, adaptation)
    rc, res, wall = r.run(f"{robot}_{adaptation}_unpushed", robot, scn, conf, expect_fall=True)
    where = f"{r.out}/{robot}_{adaptation}_unpushed/check.out"
    if not res.get("survived"):
        print(f"push_recovery: the unpushed {robot} walk (adaptation {adaptation}) falls at "
              f"t = {res['metrics'].get('fallen_at')} s: nothing to search (see {where})", flush=True)
        return None
    if rc != 0:
        print(f"push_recovery: warning: the unpushed {robot} walk (adaptation {adaptation}) fails some "
              f"checks (not a fall): see {where}", flush=True)
    lcmtest.load_types(r.common[r.common.index("--types") + 1])
    t, ss = push_time(os.path.join(r.out, f"{robot}_{adaptation}_unpushed", "log.lcm"),
                      res["metrics"]["period"])
    return scn, conf, t, ss, wall


def search(r, robot, direction, adaptation, scn, conf, t_push):
    """Largest surviving force (N) by increasing steps then bisection; the trials."""
    s, (ux, uy) = SEARCH[robot], DIRECTIONS[direction][1]
    trials = []

    def survives(f):
        name = f"{robot}_{direction}_{adaptation}/F{f:g}"
        rc, res, wall = r.run(name, robot, scn, conf, push=(t_push, ux * f, uy * f, PUSH_DURATION))
        ok = bool(res.get("survived"))
        trials.append({"force": f, "survived": ok, "passed_checks": rc == 0, "wall_s": wall,
                       "fallen_at": res["metrics"].get("fallen_at"),
                       "qp_not_solved": res["metrics"].get("qp_not_solved")})
        if r.verbose:
            print(f"    {robot} {direction} {adaptation}: {f:g} N -> {'survived' if ok else 'fell'} "
                  f"({wall:.1f} s)", flush=True)
        return ok

    lo, hi, f = 0.0, None, s["first"]
    while f <= s["max"]:
        if survives(f):
            lo, f = f, f * COARSE_FACTOR
        else:
            hi = f
            break
    if hi is None:
        return lo, None, trials  # survived up to the ceiling
    while hi - lo > s["resolution"]:
        mid = 0.5 * (lo + hi)
        mid = round(mid / s["resolution"] * 2) / 2 * s["resolution"]  # half-resolution grid
        if mid <= lo or mid >= hi:
            break
        if survives(mid):
            lo = mid
        else:
            hi = mid
    return lo, hi, trials


def bench(r, args):
    t0 = time.monotonic()
    rows, record = [], {"plant": r.plant, "push_duration": PUSH_DURATION, "walks": PUSH_WALKS, "rows": []}
    print(f"push recovery: plant {r.plant}, push {PUSH_DURATION:g} s at mid single support "
          f"(left foot swinging), trials in {r.out}", flush=True)
    for robot in args.robots.split(","):
        for adaptation in args.adaptation.split(","):
            base = baseline(r, robot, adaptation)
            if base is None:
                for direction in args.directions.split(","):
                    row = {"robot": robot, "direction": direction, "adaptation": adaptation,
                           "t_push": None, "largest_survived": None, "first_fall": None,
                           "impulse": None, "trials": []}
                    rows.append(row)
                    record["rows"].append(row)
                continue
            scn, conf, t_push, ss, _ = base
            print(f"  {robot}, adaptation {adaptation}: push at t = {t_push:.3f} s, single support "
                  f"[{ss[0]:.3f}, {ss[1]:.3f}] s", flush=True)
            for direction in args.directions.split(","):
                lo, hi, trials = search(r, robot, direction, adaptation, scn, conf, t_push)
                row = {"robot": robot, "direction": direction, "adaptation": adaptation, "t_push": t_push,
                       "largest_survived": lo, "first_fall": hi, "impulse": lo * PUSH_DURATION,
                       "trials": trials}
                rows.append(row)
                record["rows"].append(row)
    total = time.monotonic() - t0
    record["wall_s"] = total
    with open(os.path.join(r.out, "push_recovery.json"), "w") as f:
        json.dump(record, f, indent=1)
    print()
    print(f"{'robot':6} {'direction':38} {'adaptation':15} {'survived (N)':>12} {'impulse (N s)':>13} "
          f"{'fell at (N)':>11} {'trials':>6}")
    for x in rows:
        head = f"{x['robot']:6} {DIRECTIONS[x['direction']][0]:38} {ADAPTATION[x['adaptation']][0]:15} "
        if x["largest_survived"] is None:
            print(head + f"{'-':>12} {'-':>13} {'unpushed':>11} {0:6d}   (the unpushed walk falls)")
            continue
        fell = f"{x['first_fall']:g}" if x["first_fall"] is not None else f"> {SEARCH[x['robot']]['max']:g}"
        print(head + f"{x['largest_survived']:12g} {x['impulse']:13.3g} {fell:>11} {len(x['trials']):6d}")
    print(f"\n{r.trials} lockstep runs ({r.plant} plant) in {total:.0f} s; resolution "
          + ", ".join(f"{k} {v['resolution']:g} N" for k, v in SEARCH.items())
          + f"; every trial in {r.out}/push_recovery.json")
    return 1 if any(x["largest_survived"] is None for x in rows) else 0


def test(r, args):
    base = baseline(r, args.test, args.adaptation)
    if base is None:
        return 1
    scn, conf, t_push, ss, _ = base
    ux, uy = DIRECTIONS[args.direction][1]
    print(f"push_recovery: {args.test}: push {args.force:g} N {DIRECTIONS[args.direction][0]} for "
          f"{PUSH_DURATION:g} s at t = {t_push:.3f} s (single support [{ss[0]:.3f}, {ss[1]:.3f}] s), "
          f"adaptation {args.adaptation}", flush=True)
    rc, _, _ = r.run(f"{args.test}_pushed", args.test, scn, conf, expect_fall=False, echo=True,
                     push=(t_push, ux * args.force, uy * args.force, PUSH_DURATION))
    return rc


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--build", required=True, help="build directory (ismpcd, simd, ismpc-cmd, lcmgen/)")
    ap.add_argument("--out", help="trial directory (default BUILD/push-recovery)")
    ap.add_argument("--plant", default="auto", help="lip | ode | auto (ode when simd has it)")
    ap.add_argument("--robots", default="nao,hrp4")
    ap.add_argument("--directions", default="x,y")
    ap.add_argument("--adaptation", default=None, help="on,off (the search); on|off (--test)")
    ap.add_argument("--test", metavar="ROBOT", choices=sorted(PUSH_WALKS), help="one pushed run, checked")
    ap.add_argument("--direction", choices=sorted(DIRECTIONS), default="x")
    ap.add_argument("--force", type=float, help="N, with --test")
    ap.add_argument("-v", "--verbose", action="store_true", help="one line per trial")
    args = ap.parse_args()
    if not args.out:
        args.out = os.path.join(args.build, "push-recovery" if not args.test else f"push-test-{args.test}")
    if args.test:
        args.adaptation = args.adaptation or "on"
        if args.force is None:
            ap.error("--test needs --force")
        return test(Runner(args), args)
    args.adaptation = args.adaptation or "on,off"
    return bench(Runner(args), args)


if __name__ == "__main__":
    sys.exit(main())
