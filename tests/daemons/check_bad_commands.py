#!/usr/bin/env python3
"""Checks of the bad-command run (test_bad_commands.sh, drive_bad_commands.py).

What ismpcd documents (lcmtypes/ismpc_status_t.lcm, daemons/ismpcd/ismpcd_input.h) and is checked:
  - a command with NaN/inf is rejected (FAULT_CMD_NONFINITE), one with an unknown mode or a bad
    preview count is rejected (FAULT_CMD_BAD_MODE), an undecodable message is dropped
    (FAULT_DECODE): each counted once, in msgs_dropped too, and the last valid command stays:
    no plan ever carries a rejected command's seq, and the robot keeps walking at vx 0.05 m/s;
  - a command beyond the limits is clamped (FAULT_CMD_CLAMPED) and applied: NAO's vx_max is
    0.2 m/s, where rule (1) makes 0.417 s steps that (7) caps at d_ax / 2 = 0.05 m: a clamped
    +-1e9 walks at +-0.12 m/s; omega +1e9 (clamped to omega_max 0.6 rad/s, while walking at
    0.05 m/s: 0.5 rad over a 0.83 s step) turns with steps capped at theta_max = pi/8;
  - through all of it every state is answered by one plan, every QP is solved, nobody falls.
Speed windows start 1 s after the plan first carries the new command (the steps under way keep
their command, and the robot needs a step to change speed) and end at the next command.
"""

import argparse
import json
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import lcmtest  # noqa: E402

VX = 0.05  # m/s, the valid command (drive_bad_commands.VX)
# m/s, NAO's walking speed at the clamped vx_max = 0.2 m/s: rule (1) gives steps of
# T_s = Ts_bar (alpha + v_bar) / (alpha + 0.2) = 0.417 s, (7) caps them at d_ax / 2 = 0.05 m
V_CAP = 0.05 / (0.5 * (0.1 + 0.15) / (0.1 + 0.2))
TOL_KEPT = 0.015  # m/s: two 0.83 s steps in a 2 s window, the CoM sways along x within a step
TOL_CAP = 0.02  # m/s
THETA_MAX = math.pi / 8  # rad, NAO's largest rotation between consecutive footsteps
YAW_MIN = 0.3  # rad: turned clearly (the template asks 0.6 rad/s; the steps do less, see above)
SETTLE = 1.0  # s, after a command before its speed is measured


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--types", required=True)
    ap.add_argument("--log", required=True)
    ap.add_argument("--manifest", required=True)
    ap.add_argument("--duration", type=float, required=True)
    args = ap.parse_args()
    ismpc = lcmtest.load_types(args.types)
    S, P = ismpc.status_t, ismpc.plan_t
    c = lcmtest.Checks("check_bad_commands")
    log = lcmtest.Log(args.log)
    with open(args.manifest) as f:
        sent = json.load(f)
    names = lcmtest.fault_names()

    n = lcmtest.check_lockstep(c, log)
    c.check("simd ran its whole --duration", n == round(args.duration / 0.01), f"{n} states",
            f"== {round(args.duration / 0.01)}")
    want = {}
    for m in sent:
        if m["fault"]:
            want[m["fault"]] = want.get(m["fault"], 0) + 1
    rejected = [m for m in sent if m["fault"] in (S.FAULT_CMD_NONFINITE, S.FAULT_CMD_BAD_MODE, S.FAULT_DECODE)]
    c.info("sent: " + ", ".join(f"{names[k]} x{v}" for k, v in sorted(want.items())) + f"; {len(sent)} messages")
    lcmtest.check_decodes(c, log, {"ISMPC_GAIT_CMD": want.get(S.FAULT_DECODE, 0)})
    lcmtest.check_qp_solved(c, log)
    lcmtest.check_never_fallen(c, log)

    gen, sim = log.last_status("ismpcd"), log.last_status("simd")
    lcmtest.check_final_faults(c, gen, "ismpcd", want, dropped=len(rejected))
    lcmtest.check_final_faults(c, sim, "simd")
    cmd_events = [e for e in log.events if e.channel == "ISMPC_GAIT_CMD"]
    c.check("the log holds every message the driver sent", len(cmd_events) == len(sent),
            len(cmd_events), f"== {len(sent)}")
    if gen:
        c.check("ismpcd received every state and command (msgs_rx)", gen.msgs_rx == n + len(sent),
                gen.msgs_rx, f"== {n} states + {len(sent)} commands")
        c.check("ismpcd kept running to the end (last status STOPPING)", gen.state == S.STATE_STOPPING,
                gen.state, f"== {S.STATE_STOPPING}")

    # which command each plan carries; the good commands by name
    plans = log.plans()
    applied, switch = [], {}
    for p in plans:
        if p.cmd_seq >= 0 and (not applied or applied[-1] != p.cmd_seq):
            applied.append(p.cmd_seq)
            switch[p.cmd_seq] = p.utime * 1e-6
    valid = [m["seq"] for m in sent if m["fault"] in (0, S.FAULT_CMD_CLAMPED)]
    seq_of = {m["name"]: m["seq"] for m in sent if m["name"]}
    c.check("plans carry the accepted commands, in order", applied == valid, applied, f"== {valid}")
    bad_seqs = {m["seq"] for m in rejected if m["seq"] >= 0}
    leaked = sorted({p.cmd_seq for p in plans} & bad_seqs)
    c.check("no plan carries a rejected command", not leaked, leaked or "none", "none")

    # robot time the rejected burst reached the bus: the state logged just before its first message
    t_bad, t_state = None, 0.0
    for e in log.events:
        if e.channel == "ISMPC_STATE" and e.msg is not None:
            t_state = e.msg.utime * 1e-6
        elif e.channel == "ISMPC_GAIT_CMD" and (e.msg is None or e.msg.seq in bad_seqs):
            t_bad = t_state
            break
    at = {name: switch.get(seq) for name, seq in seq_of.items()}
    if not c.check("the rejected burst and every good command are in the log",
                   t_bad is not None and None not in at.values(), f"burst at {t_bad} s, applied at {at}",
                   "all present"):
        return c.done()
    c.info(f"robot time: burst at {t_bad:.2f} s; applied at "
           + ", ".join(f"{k} (seq {seq_of[k]}) {v:.2f} s" for k, v in at.items()))

    v_before, _ = lcmtest.mean_vx(log, 1.5, t_bad)
    v_kept, _ = lcmtest.mean_vx(log, t_bad, at["fwd"])
    c.check("walking at the valid command before the burst", abs(v_before - VX) < TOL_KEPT,
            f"{v_before:.4f} m/s over [1.5, {t_bad:.2f}) s", f"{VX} +- {TOL_KEPT} m/s")
    c.check("rejected commands keep the last valid one: same speed after the burst",
            abs(v_kept - VX) < TOL_KEPT, f"{v_kept:.4f} m/s over [{t_bad:.2f}, {at['fwd']:.2f}) s",
            f"{VX} +- {TOL_KEPT} m/s")
    v_plus, _ = lcmtest.mean_vx(log, at["fwd"] + SETTLE, at["back"])
    c.check("vx +1e9 clamped: walks forward at the limit", abs(v_plus - V_CAP) < TOL_CAP,
            f"{v_plus:.4f} m/s", f"+{V_CAP:.3f} +- {TOL_CAP} m/s")
    v_minus, _ = lcmtest.mean_vx(log, at["back"] + SETTLE, at["slow"])
    c.check("vx -1e9 clamped: walks backward at the limit", abs(v_minus + V_CAP) < TOL_CAP,
            f"{v_minus:.4f} m/s", f"-{V_CAP:.3f} +- {TOL_CAP} m/s")

    # the turn: footsteps in touchdown order (a footstep is (foot, touchdown time); the last plan
    # holding it has its final pose), each one's rotation from its predecessor
    steps = {}
    for p in plans:
        for i in range(p.num_steps):
            steps[(p.step_foot[i], round(p.step_t_land[i], 2))] = p.step_theta[i]
    order = sorted(steps.items(), key=lambda kv: kv[0][1])
    turns = [(k[1], b - a) for (_, a), (k, b) in zip(order, order[1:]) if k[1] > at["turn"]]
    biggest = max((abs(d) for _, d in turns), default=0.0)
    c.check("omega +1e9 clamped: the turn's steps reach the yaw cap theta_max = pi/8",
            abs(biggest - THETA_MAX) < 1e-3, f"largest step rotation {biggest:.4f} rad "
            f"({', '.join(f'{d:+.3f}' for _, d in turns)})", f"{THETA_MAX:.4f} +- 0.001 rad")
    yaw_end = plans[-1].torso_yaw
    c.check("omega +1e9 clamped: turned left", math.isfinite(yaw_end) and yaw_end > YAW_MIN,
            f"torso yaw at the end {yaw_end:.3f} rad", f"> {YAW_MIN} rad")
    c.check("still walking at the end", plans[-1].gait_mode == P.GAIT_WALKING, plans[-1].gait_mode,
            f"== GAIT_WALKING ({P.GAIT_WALKING})")
    return c.done()


if __name__ == "__main__":
    sys.exit(main())
