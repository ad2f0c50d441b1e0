#!/usr/bin/env python3
"""Checks of the restart run (test_restart.sh): ismpcd killed mid-walk, a fresh one started.

Documented behaviour (daemons/simd/simd.c, daemons/ismpcd/ismpcd.c start_gait()): simd in
lockstep waits for the answer to state k; past --lockstep-timeout-ms it raises
FAULT_LOCKSTEP_TIMEOUT and publishes the same state again, and goes on when a plan answers it; a
fresh ismpcd starts its generator standing where the measured state puts the robot, with the
measured CoM velocity and ZMP. Checked: the republished state is the same state (seq, utime,
CoM), it is answered exactly once, by the new ismpcd's first tick, every other state once and in
order; the faults are the timeouts in simd only; the robot never falls and walks on:
  expected Δx after the restart = v_eff (t_stop - t_restart - T_init_ds), the new generator's
  own start-up double support included, v_eff = 0.08 m/s (nao_restart.scn), |Δx - expected|
  < 0.1 m as in the walk test (the last step quantises where the CoM stops), and Δx > 0.1 m.
"""

import argparse
import collections
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import lcmtest  # noqa: E402
from check_walk import read_scenario, walking_speed  # noqa: E402

END_TOL = 0.1  # m
WALK_ON_MIN = 0.1  # m
T_INIT_DS = 1.0  # s
START_TOL = 0.002  # m: one tick of CoM acceleration (|CoM - ZMP| g / h_c dt^2 / 2 < 0.1 mm) and then some


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--types", required=True)
    ap.add_argument("--log", required=True)
    ap.add_argument("--scenario", required=True)
    ap.add_argument("--duration", type=float, required=True)
    args = ap.parse_args()
    ismpc = lcmtest.load_types(args.types)
    S = ismpc.status_t
    c = lcmtest.Checks("check_restart")
    log = lcmtest.Log(args.log)
    states, plans = log.states(), log.plans()

    counts = collections.Counter(s.seq for s in states)
    repeated = sorted(q for q, n in counts.items() if n > 1)
    if not c.check("simd republished exactly one state (the one left unanswered)", len(repeated) == 1,
                   f"repeated seqs {repeated} ({[counts[q] for q in repeated]} copies)", "one seq, >= 2 copies"):
        return c.done()
    k = repeated[0]
    copies = [s for s in states if s.seq == k]
    same = all(s.utime == copies[0].utime and list(s.com_pos) == list(copies[0].com_pos) for s in copies)
    t_restart = copies[0].utime * 1e-6
    c.check("the copies are the same state", same, f"{len(copies)} copies of seq {k} at {t_restart:.2f} s",
            "same utime and CoM")
    n = lcmtest.check_lockstep(c, log, allow_repeated=(k,))
    c.check("simd ran its whole --duration", n == round(args.duration / 0.01), f"{n} states",
            f"== {round(args.duration / 0.01)}")
    answer = [p for p in plans if p.state_seq == k]
    c.check("the republished state is answered by the new ismpcd's first tick",
            len(answer) == 1 and answer[0].seq == 0, f"plan seq {[p.seq for p in answer]}", "[0]")
    if answer:
        s0, p0 = copies[0], answer[0]
        # the plan's CoM holds one period later: the measured CoM moved on by its velocity
        off = math.hypot(p0.com_pos[0] - (s0.com_pos[0] + 0.01 * s0.com_vel[0]),
                         p0.com_pos[1] - (s0.com_pos[1] + 0.01 * s0.com_vel[1]))
        c.check("the new ismpcd starts from the measured state (its first plan's CoM)", off < START_TOL,
                f"{off * 1e3:.2f} mm from the state's CoM + 10 ms x its velocity", f"< {START_TOL * 1e3:g} mm")
    after = sum(1 for p in plans if p.state_seq > k)
    c.check("plans answer states again after the restart", after == n - 1 - k, after, f"== {n - 1 - k}")
    lcmtest.check_decodes(c, log)
    lcmtest.check_qp_solved(c, log)
    lcmtest.check_never_fallen(c, log)

    sim = log.last_status("simd")
    if c.check("simd published a status", sim is not None, "yes" if sim else "no", "yes"):
        to = sim.fault_count[S.FAULT_LOCKSTEP_TIMEOUT]
        c.check("simd raised FAULT_LOCKSTEP_TIMEOUT while it waited", to >= 1, to, ">= 1")
        other = [i for i, m in enumerate(sim.fault_count) if m and i != S.FAULT_LOCKSTEP_TIMEOUT]
        c.check("simd: no other fault", not other, lcmtest.faults_str(sim.fault_count), "FAULT_LOCKSTEP_TIMEOUT only")
        c.check("simd msgs_dropped", sim.msgs_dropped == 0, sim.msgs_dropped, "== 0")
        c.info(f"simd published state {k} {len(copies)} times: {to} timeouts of 500 ms")
    pids = []
    for st in log.statuses("ismpcd"):
        if st.pid not in pids:
            pids.append(st.pid)
    c.check("two ismpcd processes on the bus", len(pids) == 2, pids, "2 pids")
    last_new = [st for st in log.statuses("ismpcd") if st.pid == pids[-1]]
    if last_new:
        st = last_new[-1]
        lcmtest.check_final_faults(c, st, "new ismpcd")
        c.check("new ismpcd ticks", st.ticks == n - k, st.ticks, f"== {n - k} (states {k}..{n - 1})")

    vel, _ = read_scenario(args.scenario)
    v_eff = walking_speed(vel[0][1], "nao")
    t_stop = vel[1][0]
    x_restart = copies[0].com_pos[0]
    dx = states[-1].com_pos[0] - x_restart
    expected = v_eff * max(0.0, t_stop - t_restart - T_INIT_DS)
    c.check("it was walking before the kill", x_restart > 0.05, f"x = {x_restart:.3f} m at {t_restart:.2f} s",
            "> 0.05 m")
    c.info(f"expected after the restart: {v_eff:.3f} m/s x ({t_stop:g} - {t_restart:.2f} - {T_INIT_DS:g}) s "
           f"= {expected:.3f} m")
    c.check("walks on after the restart: CoM x gain", abs(dx - expected) < END_TOL and dx > WALK_ON_MIN,
            f"{dx:.4f} m (expected {expected:.4f}, off by {dx - expected:+.4f})",
            f"|off| < {END_TOL} m and > {WALK_ON_MIN} m")
    end = states[-1]
    speed = math.hypot(end.com_vel[0], end.com_vel[1])
    c.check("CoM at rest at the end", speed < 0.01, f"{speed:.5f} m/s", "< 0.01 m/s")
    return c.done()


if __name__ == "__main__":
    sys.exit(main())
