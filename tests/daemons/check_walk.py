#!/usr/bin/env python3
"""Checks of a lockstep walk log (test_walk.sh): protocol, health, and where the robot ends.

The expected end of the CoM comes from the scenario's `vel` lines (forward walks: vy = omega = 0)
and the preset's parameters (lib/ismpc_params.c):
  - the template robot is commanded vx over each segment; its displacement is the sum of vx * dt;
  - the robot's steps follow rule (1), T_s = Ts_bar (alpha + v_bar) / (alpha + |v|), and are capped
    by the kinematic region (7) at d_ax / 2, so it walks at v_eff = min(|v|, d_ax / 2 / T_s);
  - it stands still during the initial double support (T_init_ds = 1 s) and never catches that
    second up (lib/README.md, "The gait generator"), so expected x = the integral of v_eff over
    [T_init_ds, end).
Bound |x_end - expected| < 0.1 m: the generator ends with a last step beside the support foot,
so where the CoM comes to rest is quantised by the step (NAO 0.05 m, HRP-4 0.13 m at 0.2 m/s),
and the first single support adds part of a step of lag; 0.1 m is two NAO steps and most of an
HRP-4 step, and a tenth of what a lost or doubled command segment would change.
"""

import argparse
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import lcmtest  # noqa: E402

PRESETS = {  # lib/ismpc_params.c: what the expected displacement needs
    "nao": {"d_ax": 0.1, "Ts_bar": 0.5, "ell": 0.1, "delta": 0.01},
    "hrp4": {"d_ax": 0.3, "Ts_bar": 0.8, "ell": 0.18, "delta": 0.005},  # ismpcd runs HRP-4 at 200 Hz
}
ALPHA, V_BAR, T_INIT_DS = 0.1, 0.15, 1.0
END_TOL = 0.1  # m, see the module docstring
REST_SPEED = 0.01  # m/s: "at rest" at the end
FIRST_CMD_TICKS = 10  # the first command applied within this many ticks of the start


def read_scenario(path):
    vel, duration = [], None
    with open(path) as f:
        for line in f:
            line = line.split("#", 1)[0].strip()
            if "=" not in line:
                continue
            key, val = (x.strip() for x in line.split("=", 1))
            if key == "vel":
                vel.append([float(x) for x in val.split()])
            elif key == "duration":
                duration = float(val)
    return vel, duration


def walking_speed(vx, robot):
    """m/s the robot walks at when commanded vx: rule (1) and the cap of (7)."""
    p = PRESETS[robot]
    ts = p["Ts_bar"] * (ALPHA + V_BAR) / (ALPHA + abs(vx))
    return float(np.sign(vx)) * min(abs(vx), 0.5 * p["d_ax"] / ts)


def expected_end(vel, t_end, robot):
    template = walked = 0.0
    for i, (t0, vx, vy, om) in enumerate(vel):
        if vy != 0.0 or om != 0.0:
            sys.exit(f"check_walk: the scenario turns or walks sideways (vel line {i + 1}): "
                     "the expected end is derived for forward walks only")
        t1 = vel[i + 1][0] if i + 1 < len(vel) else t_end
        v_eff = walking_speed(vx, robot)
        template += vx * (t1 - t0)
        walked += v_eff * max(0.0, t1 - max(t0, T_INIT_DS))
    return template, walked


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--types", required=True)
    ap.add_argument("--log", required=True)
    ap.add_argument("--robot", required=True, choices=sorted(PRESETS))
    ap.add_argument("--scenario", required=True)
    ap.add_argument("--duration", type=float, required=True, help="s, simd's --duration")
    args = ap.parse_args()
    ismpc = lcmtest.load_types(args.types)
    S, P = ismpc.status_t, ismpc.plan_t
    c = lcmtest.Checks(f"check_walk ({args.robot})")
    log = lcmtest.Log(args.log)
    states, plans = log.states(), log.plans()
    if not c.check("the log holds states and plans", states and plans,
                   f"{len(states)} states, {len(plans)} plans", "> 0 each"):
        return c.done()

    # the protocol from the log (which ismpc-record keeps whole) and from the daemons' own
    # counters below
    n = lcmtest.check_lockstep(c, log)
    ticks = round(args.duration / PRESETS[args.robot]["delta"])
    sim_status = log.last_status("simd")
    sim_ticks = sim_status.ticks if sim_status is not None else n
    c.check("simd ran its whole --duration (its status' ticks)", sim_ticks == ticks, f"{sim_ticks} ticks",
            f"== {ticks}")
    lcmtest.check_decodes(c, log)
    lcmtest.check_qp_solved(c, log)
    lcmtest.check_never_fallen(c, log)

    sim, gen = log.last_status("simd"), log.last_status("ismpcd")
    # no fault is expected: simd's duration is the scenario's, so ismpc-cmd keeps its heartbeat
    # up to the last state and ismpcd never sees a stale command
    lcmtest.check_final_faults(c, gen, "ismpcd")
    lcmtest.check_final_faults(c, sim, "simd")
    if gen:
        cmds = log.ch("GAIT_CMD")
        c.check("ismpcd received every state and command (msgs_rx)", gen.msgs_rx >= sim_ticks + len(cmds),
                gen.msgs_rx, f">= {sim_ticks} states (simd's ticks) + {len(cmds)} commands in the log")
        c.check("ismpcd's last status is STOPPING", gen.state == S.STATE_STOPPING, gen.state,
                f"== {S.STATE_STOPPING}")
        c.check("ismpcd ticks (one per state simd published)", gen.ticks == sim_ticks, gen.ticks,
                f"== {sim_ticks}")
        if cmds:
            c.check("the last plan carries the last command (all accepted)",
                    plans[-1].cmd_seq == cmds[-1].seq, plans[-1].cmd_seq, f"== {cmds[-1].seq}")
    if sim:
        c.check("simd stepped once per state", sim.ticks == n, sim.ticks, f"== {n}")
        c.check("simd: no tick without a fresh plan (fallbacks)", sim.fallbacks == 0, sim.fallbacks, "0")
    first = next((p.state_seq for p in plans if p.cmd_seq >= 0), None)
    c.check("the first command applied early", first is not None and first <= FIRST_CMD_TICKS,
            f"at state {first}", f"<= {FIRST_CMD_TICKS}")

    vel, _ = read_scenario(args.scenario)
    t_end = states[-1].utime * 1e-6
    template, expected = expected_end(vel, t_end, args.robot)
    end = states[-1]
    x0 = states[0].com_pos[0]
    dx = end.com_pos[0] - x0
    c.info(f"template robot's commanded displacement {template:.3f} m; expected walk (cap of (7), "
           f"{T_INIT_DS:g} s start-up) {expected:.3f} m")
    c.check("final CoM x displacement against the expected walk", abs(dx - expected) < END_TOL,
            f"{dx:.4f} m (expected {expected:.4f} m, off by {dx - expected:+.4f})", f"|off| < {END_TOL} m")
    ell = PRESETS[args.robot]["ell"]
    c.check("final CoM y between the feet", abs(end.com_pos[1]) < 0.5 * ell, f"{end.com_pos[1]:.4f} m",
            f"|y| < ell/2 = {0.5 * ell:g} m")
    speed = float(np.hypot(end.com_vel[0], end.com_vel[1]))
    c.check("CoM at rest at the end", speed < REST_SPEED, f"{speed:.5f} m/s", f"< {REST_SPEED} m/s")
    c.check("the last plan stands", plans[-1].gait_mode == P.GAIT_STANDING, plans[-1].gait_mode,
            f"== GAIT_STANDING ({P.GAIT_STANDING})")
    walking = sum(1 for p in plans if p.gait_mode == P.GAIT_WALKING)
    c.check("it walked", walking > 0, f"{walking} ticks GAIT_WALKING", "> 0")

    lcmtest.report_foot_jumps(c, log)
    tick = np.array([p.tick_us for p in plans])
    c.info(f"ismpcd tick_us over {len(tick)} plans: p50 {np.percentile(tick, 50):.0f}, "
           f"p99 {np.percentile(tick, 99):.0f}, max {tick.max():.0f} us")
    return c.done()


if __name__ == "__main__":
    sys.exit(main())
