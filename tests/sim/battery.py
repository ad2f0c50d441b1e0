#!/usr/bin/env python3
"""Randomized walk battery: velocity schedules a user could send, walked in closed loop.

A seeded generator (schedule()) makes, per robot and walk index, a scenario of 2-5 command
segments of 1.5-4.5 s each, with change times at random phases of the gait (drawn from a
continuous distribution, so never on a step boundary): forward, backward, lateral, turning and
combined commands up to the robot's command limits (models/<robot>/robot.conf), stops and
restarts mid-walk (a zero command, then a new segment), generator pauses, and a final stop with
time to come to rest (SETTLE_S). Each walk is one run of run_closed_loop.sh (ismpcd + simd on the robot's
shipped configuration, ismpc-cmd playing the schedule), checked by check_closed_loop.py with the
bounds the scenario tests use; the end of the walk is compared with the offline generator's own
run of the same schedule.

    battery.py --build B --robot nao|hrp4 [--seed S] [--count N] [--plant ode|lip]
               [--realtime] [--test] [--out DIR] [-v]

--realtime runs both daemons in real time (run_realtime.sh) instead of lockstep. Prints one line
per walk and a table (passed, fell, soft-fallback walks, worst CoM error, worst landing error)
with the seed; writes everything to OUT/battery.json. --test: exit 1 unless every walk passed
(the make test subset); otherwise exit 0 once every walk ran (the bench).
"""

import argparse
import json
import math
import os
import random
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
SRC = os.path.abspath(os.path.join(HERE, "..", ".."))
sys.path.insert(0, os.path.join(SRC, "tools"))
import ismpc_robot  # noqa: E402
sys.path.insert(0, HERE)
from push_recovery import in_private_netns  # noqa: E402

SEGMENTS = (2, 5)          # segments per walk
SEGMENT_S = (1.5, 4.5)     # s, each segment's length
FIRST_S = (0.2, 1.0)       # s, the first command's time
# s after the final stop: the last steps and coming to rest. The last, in-place step takes the
# longest step duration of rule (1) (v = 0: Ts_bar (alpha + v_bar) / alpha, NAO 1.25 s, HRP-4
# 2 s), after a step under way; then the CoM comes to rest between the feet.
SETTLE_S = {"nao": 3.5, "hrp4": 5.0}
PAUSE_S = (0.5, 1.5)       # s, a generator pause's length
# kinds of segment and their weights
KINDS = (("forward", 3), ("backward", 1.5), ("lateral", 1.5), ("turn", 1.5), ("combined", 2),
         ("stop", 1), ("pause", 1))


def schedule(robot, seed, index):
    """(scenario text, one-line summary) of walk @p index of the battery with @p seed."""
    lim = ismpc_robot.figures(robot)
    rng = random.Random(f"{seed}/{robot}/{index}")
    vx, vy, om = lim["vx_max"], lim["vy_max"], lim["omega_max"]
    n = rng.randint(*SEGMENTS)
    t = round(rng.uniform(*FIRST_S), 3)
    lines, pauses, parts = [], [], []
    names = [k for k, _ in KINDS]
    weights = [w for _, w in KINDS]
    for i in range(n):
        kind = rng.choices(names, weights)[0] if i else rng.choice(("forward", "backward", "lateral",
                                                                     "turn", "combined"))
        dur = rng.uniform(*SEGMENT_S)
        s = rng.choice((-1.0, 1.0))
        if kind == "forward":
            v = (rng.uniform(0.3, 1.0) * vx, 0.0, 0.0)
        elif kind == "backward":
            v = (-rng.uniform(0.3, 1.0) * vx, 0.0, 0.0)
        elif kind == "lateral":
            v = (0.0, s * rng.uniform(0.3, 1.0) * vy, 0.0)
        elif kind == "turn":
            v = (rng.uniform(0.0, 0.3) * vx, 0.0, s * rng.uniform(0.3, 1.0) * om)
        elif kind == "combined":
            v = (rng.uniform(-0.5, 1.0) * vx, rng.uniform(-1.0, 1.0) * vy, rng.uniform(-1.0, 1.0) * om)
        elif kind == "stop":
            v = (0.0, 0.0, 0.0)
        else:  # a pause of the generator inside a walking segment
            v = (rng.uniform(0.3, 1.0) * vx, 0.0, 0.0)
            a = t + rng.uniform(0.5, max(0.6, dur - 1.0))
            pauses.append((round(a, 3), round(a + rng.uniform(*PAUSE_S), 3)))
        lines.append(f"vel = {t:.3f} {v[0]:.4f} {v[1]:.4f} {v[2]:.4f}")
        parts.append(f"{kind}@{t:.2f}" + ("" if kind == "stop" else f"({v[0]:+.2f},{v[1]:+.2f},{v[2]:+.2f})"))
        t = round(t + dur, 3)
    lines.append(f"vel = {t:.3f} 0 0 0")
    parts.append(f"stop@{t:.2f}")
    duration = math.ceil(10.0 * (t + SETTLE_S[robot])) / 10.0  # whole ticks at either rate
    lines += [f"pause = {a:.3f} {b:.3f}" for a, b in pauses]
    head = [f"# battery walk {index}, seed {seed}: {' '.join(parts)}", f"robot = {robot}",
            f"duration = {duration:g}"]
    return "\n".join(head + lines) + "\n", " ".join(parts)


def run_walk(args, index, out_root):
    text, summary = schedule(args.robot, args.seed, index)
    name = f"{args.robot}_{args.seed}_{index:03d}"
    out = os.path.join(out_root, name)
    os.makedirs(out, exist_ok=True)
    scn = os.path.join(out, "walk.scn")
    with open(scn, "w") as f:
        f.write(text)
    b = os.path.abspath(args.build)
    driver = "run_realtime.sh" if args.realtime else "run_closed_loop.sh"
    cmd = ([] if in_private_netns() else [os.path.join(SRC, "tools", "netns-run")]) + [
        os.path.join(HERE, driver), "--out", os.path.join(out, "run"),
        "--ismpcd", f"{b}/ismpcd", "--simd", f"{b}/simd", "--cmd", f"{b}/ismpc-cmd",
        "--replay", f"{b}/ismpc-replay", "--record", f"{b}/ismpc-record", "--python", sys.executable, "--types", f"{b}/lcmgen/python",
        "--src", SRC, "--robot", args.robot, "--scenario", scn, "--plant", args.plant]
    t0 = time.monotonic()
    p = subprocess.run(cmd, capture_output=True, text=True)
    wall = time.monotonic() - t0
    res = None
    path = os.path.join(out, "run", "result.json")
    if os.path.isfile(path):
        with open(path) as f:
            res = json.load(f)
    row = {"index": index, "name": name, "schedule": summary, "rc": p.returncode, "wall_s": wall,
           "dir": os.path.join(out, "run")}
    if res is None or p.returncode not in (0, 1):
        row.update({"ran": False, "passed": False, "why": (p.stdout + p.stderr).strip()[-500:]})
        return row
    m = res.get("metrics", {})
    failed = [c["what"] for c in res.get("checks", []) if not c["ok"]]
    row.update({"ran": True, "passed": bool(res.get("passed")), "survived": bool(res.get("survived")),
                "fallen_at": m.get("fallen_at"), "fallback_ticks": m.get("qp_fallback", 0),
                "pullback_ticks": m.get("qp_pullback", 0),
                "com_max": (m.get("com_xy") or {}).get("max"),
                "land_max": ((m.get("landing") or {}).get("pos") or {}).get("max"),
                "end_off": (m.get("end") or {}).get("off"), "failed_checks": failed,
                "deadline_misses": m.get("deadline_misses"), "stale_ticks": m.get("stale_ticks")})
    return row


def fmt(x, scale=1e3, spec=".1f"):
    return "-" if x is None or (isinstance(x, float) and math.isnan(x)) else format(x * scale, spec)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--build", required=True)
    ap.add_argument("--robot", required=True, choices=ismpc_robot.ROBOTS)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--count", type=int, default=8)
    ap.add_argument("--first", type=int, default=0, help="index of the first walk")
    ap.add_argument("--plant", default="ode", choices=("ode", "lip"))
    ap.add_argument("--realtime", action="store_true", help="both daemons in real time")
    ap.add_argument("--test", action="store_true",
                    help="exit 1 unless every walk passed but those --known-failing names")
    ap.add_argument("--known-failing", default="",
                    help="comma-separated walk indices known to fail (models/README.md says why): with "
                         "--test they must fail, so that a fix shows as well as a regression")
    ap.add_argument("--print", action="store_true", help="print the schedules and exit")
    ap.add_argument("--out", help="default BUILD/battery/<robot>-<mode>-<seed>")
    ap.add_argument("-v", "--verbose", action="store_true")
    args = ap.parse_args()
    mode = "realtime" if args.realtime else "lockstep"
    if args.print:
        for i in range(args.first, args.first + args.count):
            print(schedule(args.robot, args.seed, i)[0])
        return 0
    out = os.path.abspath(args.out or os.path.join(args.build, "battery", f"{args.robot}-{args.plant}-{mode}-{args.seed}"))
    os.makedirs(out, exist_ok=True)
    print(f"battery: {args.robot}, {args.plant} plant, {mode}, seed {args.seed}, walks "
          f"{args.first}..{args.first + args.count - 1}, in {out}", flush=True)
    rows, t0 = [], time.monotonic()
    for i in range(args.first, args.first + args.count):
        r = run_walk(args, i, out)
        rows.append(r)
        state = "pass" if r["passed"] else ("FELL" if r.get("ran") and not r.get("survived") else "FAIL")
        extra = ""
        if r.get("ran"):
            extra = (f"CoM max {fmt(r['com_max'])} mm, landing max {fmt(r['land_max'])} mm, end off "
                     f"{fmt(r['end_off'])} mm, fallback ticks {r['fallback_ticks']}")
            if args.realtime:
                extra += f", deadline misses {r['deadline_misses']}, ticks without a fresh plan {r['stale_ticks']}"
            if r["fallen_at"] is not None:
                extra += f", fell at {r['fallen_at']:.2f} s"
            if not r["passed"]:
                extra += f"; failed: {'; '.join(r['failed_checks'])}"
        else:
            extra = f"did not run (exit {r['rc']}): {r['why']}"
        print(f"  {state} {r['name']} [{r['wall_s']:.0f} s] {r['schedule']}: {extra}", flush=True)
    ran = [r for r in rows if r.get("ran")]
    summary = {
        "robot": args.robot, "plant": args.plant, "mode": mode, "seed": args.seed, "walks": len(rows),
        "passed": sum(r["passed"] for r in rows),
        "fell": sum(1 for r in ran if not r["survived"]),
        "fallback_walks": sum(1 for r in ran if r["fallback_ticks"]),
        "worst_com_max": max((r["com_max"] for r in ran if r["com_max"] is not None), default=None),
        "worst_land_max": max((r["land_max"] for r in ran if r["land_max"] is not None), default=None),
        "did_not_run": len(rows) - len(ran), "wall_s": time.monotonic() - t0}
    if args.realtime:
        summary["deadline_misses"] = sum(r.get("deadline_misses") or 0 for r in ran)
    with open(os.path.join(out, "battery.json"), "w") as f:
        json.dump({"summary": summary, "walks": rows}, f, indent=1)
    print(f"\n{'robot':6} {'mode':9} {'seed':>5} {'walks':>5} {'passed':>6} {'fell':>4} {'fallback':>8} "
          f"{'worst CoM err (mm)':>18} {'worst landing err (mm)':>22}" + (" deadline misses" if args.realtime else ""))
    print(f"{args.robot:6} {mode:9} {args.seed:5d} {summary['walks']:5d} {summary['passed']:6d} "
          f"{summary['fell']:4d} {summary['fallback_walks']:8d} {fmt(summary['worst_com_max']):>18} "
          f"{fmt(summary['worst_land_max']):>22}" + (f" {summary['deadline_misses']:15d}" if args.realtime else ""))
    print(f"({summary['passed']} of {summary['walks']} passed = "
          f"{100.0 * summary['passed'] / max(1, summary['walks']):.0f} %; {summary['wall_s']:.0f} s wall; "
          f"battery.py --robot {args.robot} --seed {args.seed} --first {args.first} --count {args.count}"
          f"{' --realtime' if args.realtime else ''})")
    if summary["did_not_run"]:
        return 2
    if not args.test:
        return 0
    known = {int(x) for x in args.known_failing.split(",") if x.strip()}
    failed = {r["index"] for r in rows if not r["passed"]}
    if failed - known:
        print(f"battery: walks {sorted(failed - known)} failed (not known to fail)")
    if known - failed:
        print(f"battery: walks {sorted(known - failed)} passed but are listed as known to fail: "
              "take them off the list")
    if failed == known and known:
        print(f"battery: only the walks known to fail failed: {sorted(known)}")
    return 0 if failed == known else 1


if __name__ == "__main__":
    sys.exit(main())
