#!/usr/bin/env python3
"""Pushes at any gait phase: the largest push survived per direction and phase (make bench).

For each robot, push_recovery.py's short forward walk is run unpushed; from its plans come the
push times of four phases around the PUSH_SS_INDEX-th single support on the right foot (left
foot swinging):
  - ss_early: a quarter into that single support;
  - ss_late: three quarters into it;
  - ds_before: the middle of the double support before it (after the right foot landed);
  - ds_after: the middle of the double support after it (after the left foot landed).
Each push lasts PUSH_DURATION on the torso, in one of 8 world directions (0 = +x, forward; 90 =
+y, left, toward the swing foot in single support), footstep adaptation on. The largest surviving
force is searched as push_recovery.py does (doubling, then bisection to the robot's resolution),
every trial a full closed-loop run on the shipped configuration. Prints the table robot x
direction x phase -> force (N) and impulse (N s), the worst phase per direction, and writes every
trial to OUT/push_phases.json.

    push_phases.py --build B [--robots nao,hrp4] [--phases ss_early,ss_late,ds_before,ds_after]
                   [--directions 0,45,...,315] [--out DIR] [-v]
"""

import argparse
import json
import math
import os
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import push_recovery as pr  # noqa: E402

PHASES = ("ss_early", "ss_late", "ds_before", "ds_after")


def phase_times(log_path, period):
    """{phase: t} around the PUSH_SS_INDEX-th single support on the right foot."""
    import lcmtest
    P = lcmtest._ismpc.robot_state_t
    plans = lcmtest.Log(log_path).plans()
    runs = []  # (support, t0, t1) of consecutive plans with the same support
    for p in plans:
        t = p.utime * 1e-6
        if runs and runs[-1][0] == p.support:
            runs[-1][2] = t
        else:
            runs.append([p.support, t, t])
    right = [i for i, r in enumerate(runs) if r[0] == P.SUPPORT_RIGHT]
    if len(right) < pr.PUSH_SS_INDEX:
        sys.exit(f"push_phases: the unpushed walk has {len(right)} single supports on the right foot")
    i = right[pr.PUSH_SS_INDEX - 1]
    if i == 0 or i + 1 >= len(runs) or runs[i - 1][0] != P.SUPPORT_DOUBLE or runs[i + 1][0] != P.SUPPORT_DOUBLE:
        sys.exit("push_phases: the single support is not between two double supports")
    a, b = runs[i][1], runs[i][2] + period

    def tick(t):
        return round(t / period) * period

    return {"ss_early": tick(a + 0.25 * (b - a)), "ss_late": tick(a + 0.75 * (b - a)),
            "ds_before": tick(0.5 * (runs[i - 1][1] + runs[i - 1][2] + period)),
            "ds_after": tick(0.5 * (runs[i + 1][1] + runs[i + 1][2] + period))}, (a, b)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--build", required=True)
    ap.add_argument("--out", help="trial directory (default BUILD/push-phases)")
    ap.add_argument("--plant", default="ode")
    ap.add_argument("--robots", default="nao,hrp4")
    ap.add_argument("--phases", default=",".join(PHASES))
    ap.add_argument("--directions", default="0,45,90,135,180,225,270,315", help="degrees, world frame")
    ap.add_argument("-v", "--verbose", action="store_true")
    args = ap.parse_args()
    args.out = os.path.abspath(args.out or os.path.join(args.build, "push-phases"))
    args.adaptation = "on"
    for d in args.directions.split(","):
        a = math.radians(float(d))
        pr.DIRECTIONS[d] = (f"{d} deg", (round(math.cos(a), 12), round(math.sin(a), 12)))
    t0 = time.monotonic()
    base_runner = pr.Runner(args)
    rows = []
    print(f"push phases: plant {base_runner.plant}, push {pr.PUSH_DURATION:g} s, adaptation on, "
          f"trials in {args.out}", flush=True)
    trials = 0
    for robot in args.robots.split(","):
        base = pr.baseline(base_runner, robot, "on")
        if base is None:
            sys.exit(f"push_phases: the unpushed {robot} walk falls")
        scn, conf, _, _, _ = base
        times, ss = phase_times(os.path.join(base_runner.out, f"{robot}_on_unpushed", "log.lcm"),
                                0.005 if robot == "hrp4" else 0.01)
        print(f"  {robot}: single support [{ss[0]:.3f}, {ss[1]:.3f}] s; push times "
              + ", ".join(f"{k} {v:.3f}" for k, v in times.items()), flush=True)
        for phase in args.phases.split(","):
            args_p = argparse.Namespace(**vars(args))
            args_p.out = os.path.join(args.out, phase)
            r = pr.Runner(args_p)
            for d in args.directions.split(","):
                lo, hi, tr = pr.search(r, robot, d, "on", scn, conf, times[phase])
                rows.append({"robot": robot, "phase": phase, "direction": d, "t_push": times[phase],
                             "largest_survived": lo, "first_fall": hi, "impulse": lo * pr.PUSH_DURATION,
                             "trials": tr})
                if args.verbose:
                    print(f"    {robot} {phase} {d} deg: {lo:g} N", flush=True)
            trials += r.trials
    with open(os.path.join(args.out, "push_phases.json"), "w") as f:
        json.dump({"rows": rows, "wall_s": time.monotonic() - t0}, f, indent=1)
    phases = args.phases.split(",")
    print()
    print(f"{'robot':6} {'direction':>9} " + " ".join(f"{p:>14}" for p in phases) + f" {'worst phase':>22}")
    for robot in args.robots.split(","):
        for d in args.directions.split(","):
            cells = {x["phase"]: x for x in rows if x["robot"] == robot and x["direction"] == d}
            line = f"{robot:6} {d + ' deg':>9} "
            line += " ".join(f"{cells[p]['largest_survived']:6g} N {cells[p]['impulse']:4.2g} Ns"
                             if p in cells else f"{'-':>14}" for p in phases)
            worst = min(cells.values(), key=lambda x: x["largest_survived"])
            line += f" {worst['phase']:>10} {worst['impulse']:.3g} N s"
            print(line)
    print(f"\n{trials} closed-loop runs in {time.monotonic() - t0:.0f} s; push {pr.PUSH_DURATION:g} s on the "
          f"torso; resolution " + ", ".join(f"{k} {v['resolution']:g} N" for k, v in pr.SEARCH.items()))
    return 0


if __name__ == "__main__":
    sys.exit(main())
