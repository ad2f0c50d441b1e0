#!/usr/bin/env python3
"""Checks of the stale-command run (test_stale_command.sh).

ismpcd documents (ismpcd.c check_stale(), status_t FAULT_CMD_STALE): when no command came for
--cmd-timeout s of robot time, it raises FAULT_CMD_STALE once and stops in place through the
normal gait. It checks the age on every tick, so the fault comes within one control period after
the timeout: cmd-timeout <= t_fault - t_last_command <= cmd-timeout + 10 ms (NAO's period; a
microsecond of slack either side for the us clock and the float comparison in ismpcd). The stop is a normal one: the gait goes back to STANDING
within STOP_WITHIN s (a last step beside the support foot, then the ZMP to the centre, as the
NAO walks show in about 1.5 s) and stays there, the CoM at rest at the end, nobody falls.
"""

import argparse
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import lcmtest  # noqa: E402

PERIOD = 0.01  # s, NAO
STOP_WITHIN = 2.5  # s of robot time from the fault to GAIT_STANDING
REST_SPEED = 0.01  # m/s
WALKED_MIN = 0.05  # m, forward while commanded (0.1 m/s for about 1 s after the start-up)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--types", required=True)
    ap.add_argument("--log", required=True)
    ap.add_argument("--cmd-timeout", type=float, required=True)
    args = ap.parse_args()
    ismpc = lcmtest.load_types(args.types)
    S, P = ismpc.status_t, ismpc.plan_t
    c = lcmtest.Checks("check_stale")
    log = lcmtest.Log(args.log)
    plans, states = log.plans(), log.states()
    lcmtest.check_decodes(c, log)
    lcmtest.check_qp_solved(c, log)
    lcmtest.check_never_fallen(c, log)
    gen, sim = log.last_status("ismpcd"), log.last_status("simd")
    lcmtest.check_final_faults(c, gen, "ismpcd", {S.FAULT_CMD_STALE: 1})
    if sim:
        # a loaded machine makes simd miss deadlines and the controller late; a plan 5 ticks late
        # is a stall simd bridges and reports (FAULT_LOCKSTEP_TIMEOUT): conditions of the machine,
        # not of the stale command
        misses = sim.fault_count[S.FAULT_DEADLINE]
        load = (S.FAULT_DEADLINE, S.FAULT_LOCKSTEP_TIMEOUT)
        other = [n for i, n in enumerate(sim.fault_count) if n and i not in load]
        c.check("simd: no fault but real-time deadline misses and bridged stalls", not other,
                lcmtest.faults_str(sim.fault_count), "FAULT_DEADLINE, FAULT_LOCKSTEP_TIMEOUT only")
        c.info(f"simd (real time): {misses} deadline misses, {sim.fallbacks} ticks without a fresh plan "
               f"of {sim.ticks}")
    if not gen or not plans:
        return c.done()

    t_rx = gen.utime * 1e-6 - gen.last_cmd_age  # robot time the last command was received
    t_fault = gen.fault_utime * 1e-6
    c.check("ismpcd's last fault is the stale command", gen.fault_code == S.FAULT_CMD_STALE,
            lcmtest.fault_names().get(gen.fault_code), "FAULT_CMD_STALE")
    delay = t_fault - t_rx
    lo, hi = args.cmd_timeout - 1e-6, args.cmd_timeout + PERIOD + 1e-6
    c.check("FAULT_CMD_STALE once the timeout passed", lo <= delay <= hi,
            f"{delay:.4f} s after the last command (received at {t_rx:.3f} s, fault at {t_fault:.3f} s)",
            f"in [{lo:.6f}, {hi:.6f}] s")
    # the same from the log: the last command and the state logged just before it
    t_state, t_last_cmd = 0.0, None
    for e in log.events:
        if e.channel == "ISMPC_STATE" and e.msg is not None:
            t_state = e.msg.utime * 1e-6
        elif e.channel == "ISMPC_GAIT_CMD":
            t_last_cmd = t_state
    c.check("the last command in the log agrees", t_last_cmd is not None and abs(t_last_cmd - t_rx) <= 2 * PERIOD,
            f"logged after the state at {t_last_cmd} s", f"within {2 * PERIOD} s of {t_rx:.3f} s")

    def plan_at(t):
        return next((p for p in plans if p.utime * 1e-6 >= t - 1e-9), plans[-1])

    c.check("walking when the command went stale", plan_at(t_fault).gait_mode == P.GAIT_WALKING,
            plan_at(t_fault).gait_mode, f"== GAIT_WALKING ({P.GAIT_WALKING})")
    t_stand = next((p.utime * 1e-6 for p in plans if p.utime * 1e-6 > t_fault and p.gait_mode == P.GAIT_STANDING), None)
    c.check("back to GAIT_STANDING through the gait", t_stand is not None and t_stand - t_fault <= STOP_WITHIN,
            f"at {t_stand} s ({(t_stand or math.nan) - t_fault:.2f} s after the fault)", f"<= {STOP_WITHIN} s after")
    if t_stand is not None:
        moving = sum(1 for p in plans if p.utime * 1e-6 >= t_stand and p.gait_mode != P.GAIT_STANDING)
        c.check("and stays standing", moving == 0, f"{moving} plans not standing after", "0")
    end = states[-1]
    speed = math.hypot(end.com_vel[0], end.com_vel[1])
    c.check("CoM at rest at the end", speed < REST_SPEED, f"{speed:.5f} m/s at {end.utime * 1e-6:.2f} s",
            f"< {REST_SPEED} m/s")
    walked = end.com_pos[0] - states[0].com_pos[0]
    c.check("it walked forward before", walked > WALKED_MIN, f"{walked:.3f} m", f"> {WALKED_MIN} m")
    return c.done()


if __name__ == "__main__":
    sys.exit(main())
