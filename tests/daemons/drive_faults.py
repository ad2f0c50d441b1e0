#!/usr/bin/env python3
"""The fault battery's robot side for ismpcd --lockstep (test_faults.sh --case NAME).

Plays the robot as simd does: publishes standing NAO states k = 0, 1, ... (seq k, utime k * 10 ms)
on ISMPC_STATE and waits for the plan answering each. Between them it sends the bad input of one
case (below), and at the end it waits for an ismpcd status that has received every message sent
(status_t.msgs_rx), then checks ismpcd's own counters against what was sent: the fault counts per
code, msgs_dropped, the ticks, that every good state was answered by one plan and no bad one, that
every plan is finite, and that ismpcd is still RUNNING. No recorder: nothing is counted from a
recording that may lose messages.

Cases (the defects a fuzzing campaign found):
  absurd_state     the first state's ZMP at 1e300 m, then CoM / CoM velocity at +-1e308 and a CoM
                   10 km away: FAULT_STATE_IMPLAUSIBLE each, dropped; every plan finite and SOLVED
  future_state     states 1e6 s, 2^62 us and INT64_MAX us ahead, and one at utime -1: dropped as
                   FAULT_STATE_IMPLAUSIBLE, the clock unmoved: every later state answered
  nonfinite_state  NaN / inf in the torso pose, the contact forces, joint positions and velocities:
                   FAULT_STATE_NONFINITE each, dropped
  refused_command  (--open-loop, walking) a WALK whose preview segment starts 1e-17 s after receipt:
                   the generator cannot take it, so it is rejected (FAULT_CMD_BAD_MODE, dropped) and
                   the plans keep the last applied cmd_seq
  epoch            states numbered from 0 again at utime 0 (a simd reset), later a clock that
                   restarts without seq 0 (three states in order): each a new epoch (FAULT_STATE_JUMP),
                   the generator restarted there, every state answered but the two before the
                   second epoch (FAULT_STATE_BACKWARDS)
  time_jump        (--open-loop) the same walk twice (--phase ref, --phase jump --compare): robot
                   time jumps +1 s in the second (used, FAULT_STATE_JUMP) just before a new WALK;
                   every plan must be the same as without the jump
  far_jump         (--open-loop) robot time jumps +5 s (beyond the bound: two states dropped, the
                   third a new epoch); a WALK sent then starts the walk at the next tick
  second_publisher two ismpcd on the bus: each raises FAULT_SECOND_PUBLISHER (fault_code; the code
                   has no counter) on the other's plans
  no_states        (real time) states stop coming while a WALK is repeated: no FAULT_CMD_STALE
  msg_lost         commands numbered 1, 2, garbage, 4, 7, 8 and states with seq 30..32 missing:
                   msgs_lost 2 + 3 (the garbage may be the 3rd: not counted lost), FAULT_MSG_LOST
                   the last fault; then 4000 commands in a burst while ismpcd is SIGSTOPped for 0.3 s
                   (its command queue holds 100, the socket buffer a few hundred): msgs_lost > 0 and
                   msgs_rx + msgs_lost == sent (msgs_dropped is part of msgs_rx)
  counts_contacts  num_joints -1 and 2^31-1, double support with no contact flag, left support with
                   both: FAULT_STATE_IMPLAUSIBLE each; then states flagged FLAG_FALLEN: FAULT_FALL
                   once, answered, the gait stopped (standing), commands held until the flag clears
Exit 0 when every check passed, 1 otherwise.
"""

import argparse
import json
import math
import os
import signal
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import lcmtest  # noqa: E402

PERIOD_US = 10000


class Unanswered(Exception):
    pass


class Robot:
    def __init__(self, ismpc, timeout):
        self.m = ismpc
        self.timeout = timeout
        self.bus = lcmtest.lcm.LCM(lcmtest.bus_url())
        self.plans = {}   # state_seq -> [plan, ...]
        self.plan_list = []
        self.status = None
        self.by_pid = {}  # pid -> last status (second_publisher: two ismpcd)
        self.sent = 0
        self.good = []
        self.unanswered = 0
        self.realtime = False  # no_states: ismpcd in real time, the lockstep checks do not apply
        self.bad = []     # (what, expected fault code)
        self.cmd_seq = 100
        self.lost = 0     # messages ismpcd must count as lost (None: only > 0)
        self.skipped = 0  # seqs never sent on purpose: counted lost, not in self.sent
        self.bus.subscribe("ISMPC_PLAN", self._on_plan)
        self.bus.subscribe("ISMPC_STATUS_ISMPCD", self._on_status)

    def _on_plan(self, ch, data):
        p = self.m.plan_t.decode(data)
        self.plans.setdefault(p.state_seq, []).append(p)
        self.plan_list.append(p)

    def _on_status(self, ch, data):
        self.status = self.m.status_t.decode(data)
        self.by_pid[self.status.pid] = self.status

    def standing(self, seq, utime):
        R = self.m.robot_state_t
        s = R()
        s.utime, s.seq = utime, seq
        s.com_pos = [0.0, 0.0, 0.23]  # NAO's h_c, CoM between the feet
        s.lfoot_pos, s.rfoot_pos = [0.0, 0.05, 0.0], [0.0, -0.05, 0.0]
        s.lfoot_quat = [1.0, 0.0, 0.0, 0.0]
        s.rfoot_quat = [1.0, 0.0, 0.0, 0.0]
        s.torso_quat = [1.0, 0.0, 0.0, 0.0]
        s.torso_pos = [0.0, 0.0, 0.33]
        s.contact = [True, True]
        s.support = R.SUPPORT_DOUBLE
        s.foot_force = [[0.0, 0.0, 26.0], [0.0, 0.0, 26.0]]
        return s

    def publish(self, channel, data):
        self.bus.publish(channel, data)
        self.sent += 1

    def good_state(self, s):
        """Publish a state that must be answered; wait for its plan."""
        self.publish("ISMPC_STATE", s.encode())
        self.good.append(s.seq)
        end = time.monotonic() + self.timeout
        n0 = len(self.plans.get(s.seq, []))
        while len(self.plans.get(s.seq, [])) == n0 and time.monotonic() < end:
            self.bus.handle_timeout(20)
        if len(self.plans.get(s.seq, [])) == n0:
            self.unanswered += 1
            if self.unanswered >= 3:
                raise Unanswered(f"state seq {s.seq} (utime {s.utime}) and {self.unanswered - 1} more not answered")
            return None
        p = self.plans[s.seq][-1]
        if os.environ.get("DRIVE_FAULTS_DEBUG"):
            print("plan", s.seq, p.gait_mode, p.stopping, p.num_steps, [round(x, 3) for x in p.step_x[:p.num_steps]],
                  [round(x, 3) for x in p.step_t_land[:p.num_steps]], round(p.com_vel[0], 4))
        return p

    def bad_state(self, what, fault, s):
        """Publish a state that must be dropped (never answered)."""
        self.publish("ISMPC_STATE", s.encode())
        self.bad.append((what, fault, s.seq))

    def command(self, vx, **kw):
        G = self.m.gait_command_t
        c = G()
        self.cmd_seq += 1
        c.seq = self.cmd_seq
        c.mode = kw.get("mode", G.MODE_WALK)
        c.vx = vx
        segs = kw.get("segments", [])
        c.num_segments = len(segs)
        for i, (t, v) in enumerate(segs):
            c.seg_start[i], c.seg_vx[i] = t, v
        self.publish("ISMPC_GAIT_CMD", c.encode())
        return c.seq

    def final_status(self):
        """The first status that has received (or counted lost) every message sent."""
        end = time.monotonic() + self.timeout * 5
        while time.monotonic() < end:
            self.bus.handle_timeout(50)
            if self.status is not None and self.status.msgs_rx + self.status.msgs_lost >= self.sent + self.skipped:
                return self.status
        return self.status


def finite_plan(p):
    vals = [p.qp_us, p.tick_us, p.pullback_dcm, p.lfoot_yaw, p.rfoot_yaw, p.torso_yaw]
    for a in (p.com_pos, p.com_vel, p.com_acc, p.zmp, p.zmp_vel, p.lfoot_pos, p.rfoot_pos):
        vals += list(a)
    n = p.num_steps
    for a in (p.step_x, p.step_y, p.step_theta, p.step_t_land, p.step_t_ss):
        vals += list(a[:n])
    return all(math.isfinite(v) for v in vals)


def case_absurd_state(r, S, c, args):
    s = r.standing(0, 0)
    s.zmp = [1e300, 0.0, 0.0]
    r.bad_state("first state with ZMP 1e300 m", S.FAULT_STATE_IMPLAUSIBLE, s)
    t = 0
    for k in range(120):
        t = k * PERIOD_US
        r.good_state(r.standing(k, t))
        if k in (20, 40, 60, 80):
            s = r.standing(9000 + k, t + PERIOD_US // 2)
            field, v = {20: ("com_pos", 1e308), 40: ("com_pos", -1e308), 60: ("com_vel", 1e308),
                        80: ("com_pos", 1e4 + 1.0)}[k]
            getattr(s, field)[0] = v
            r.bad_state(f"{field}[0] = {v:g}", S.FAULT_STATE_IMPLAUSIBLE, s)
    plans = r.plan_list
    c.check("every plan finite", all(finite_plan(p) for p in plans),
            sum(1 for p in plans if not finite_plan(p)), "0 not finite")
    c.check("every plan SOLVED", all(p.qp_status == r.m.plan_t.QP_SOLVED for p in plans),
            sum(1 for p in plans if p.qp_status != r.m.plan_t.QP_SOLVED), "0 not solved")


def case_future_state(r, S, c, args):
    t = 0
    for k in range(100):
        t = k * PERIOD_US
        r.good_state(r.standing(k, t))
        if k == 30:
            r.bad_state("1e6 s ahead", S.FAULT_STATE_IMPLAUSIBLE, r.standing(9001, t + 10**12))
        elif k == 50:
            r.bad_state("2^62 us ahead", S.FAULT_STATE_IMPLAUSIBLE, r.standing(9002, t + 2**62))
        elif k == 70:
            r.bad_state("utime INT64_MAX", S.FAULT_STATE_IMPLAUSIBLE, r.standing(9003, 2**63 - 1))
        elif k == 80:
            r.bad_state("utime -1", S.FAULT_STATE_IMPLAUSIBLE, r.standing(9004, -1))


def case_nonfinite_state(r, S, c, args):
    bad = [("torso_quat", 0, math.nan), ("torso_quat", 3, math.inf), ("torso_pos", 2, math.nan),
           ("foot_force", (0, 2), math.nan), ("foot_force", (1, 0), -math.inf), ("q", 1, math.nan),
           ("qd", 0, math.inf)]
    t = 0
    for k in range(100):
        t = k * PERIOD_US
        r.good_state(r.standing(k, t))
        if k % 10 == 5 and bad:
            field, i, v = bad.pop(0)
            s = r.standing(9000 + k, t + PERIOD_US // 2)
            s.num_joints = 2
            a = getattr(s, field)
            if isinstance(i, tuple):
                a[i[0]][i[1]] = v
            else:
                a[i] = v
            r.bad_state(f"{field}[{i}] = {v}", S.FAULT_STATE_NONFINITE, s)


def case_refused_command(r, S, c, args):
    first = None
    t = 0
    for k in range(150):
        t = k * PERIOD_US
        if k == 5:
            first = r.command(0.1)
        if k == 100:
            r.command(0.1, segments=[(1e-17, -0.1)])
            r.bad.append(("WALK with a preview segment 1e-17 s after receipt", S.FAULT_CMD_BAD_MODE, None))
        r.good_state(r.standing(k, t))
    after = [p.cmd_seq for q, ps in r.plans.items() if q >= 100 for p in ps]
    c.check("plans after the refused command keep the last applied cmd_seq",
            after and all(x == first for x in after), sorted(set(after)), f"all {first}")


def plan_key(p):
    """What a plan plans (not the state times it answers): equal plans, equal keys."""
    n = p.num_steps
    return [p.gait_mode, bool(p.stopping), p.cmd_seq, list(p.com_pos), list(p.com_vel), list(p.zmp),
            list(p.lfoot_pos), list(p.rfoot_pos), n, list(p.step_x[:n]), list(p.step_y[:n]),
            list(p.step_t_land[:n]), list(p.step_t_ss[:n])]


def case_time_jump(r, S, c, args):
    """--phase ref: 400 states 10 ms apart; --phase jump: the same with robot time +1 s from state
    200 on (used, FAULT_STATE_JUMP). Commands: WALK 0.1 at state 5, WALK 0.2 right after state
    200. Open loop, so the plans depend on the commands and ticks only: the jump must change
    none of them (a command timed on robot time took effect a whole jump late)."""
    jump = 1000000 if args.phase == "jump" else 0
    keys = {}
    for k in range(400):
        if k == 5:
            r.command(0.1)
        if k == 201:
            r.command(0.2)
        p = r.good_state(r.standing(k, k * PERIOD_US + (jump if k >= 200 else 0)))
        if p is not None:
            keys[k] = plan_key(p)
    if jump:
        r.bad.append(("a state 1 s after the last one (used)", S.FAULT_STATE_JUMP, None))
    if args.save:
        with open(args.save, "w") as f:
            json.dump(keys, f)
    if args.compare:
        with open(args.compare) as f:
            ref = {int(k): v for k, v in json.load(f).items()}
        diff = [k for k in sorted(ref) if json.loads(json.dumps(keys.get(k))) != ref[k]]
        c.check("plans identical to the run without the jump (commands on the generator's clock)",
                not diff and len(ref) == len(keys), f"{len(diff)} differ, first {diff[:3]}", "0 differ")


def case_far_jump(r, S, c, args):
    """Robot time jumps +5 s (beyond NAO's 1.53 s bound): two states dropped, the third starts a
    new epoch; a WALK sent then starts the walk at once."""
    t = 0
    for k in range(50):
        t = k * PERIOD_US
        r.good_state(r.standing(k, t))
    t += 5000000
    for j in range(3):
        s = r.standing(50 + j, t)
        if j < 2:
            r.bad_state("a state 5 s ahead", S.FAULT_STATE_IMPLAUSIBLE, s)
        else:
            r.good_state(s)
            r.bad.append(("the third state 5 s ahead: a new epoch", S.FAULT_STATE_JUMP, None))
        t += PERIOD_US
    r.command(0.1)
    seen = None
    for k in range(53, 113):
        p = r.good_state(r.standing(k, t))
        t += PERIOD_US
        if seen is None and p is not None and p.gait_mode != r.m.plan_t.GAIT_STANDING:
            seen = k - 52
    c.check("a WALK after the new epoch starts the walk at once", seen == 1, seen, "1 tick")


def case_epoch(r, S, c, args):
    for k in range(100):
        r.good_state(r.standing(k, k * PERIOD_US))
    r.bad.append(("seq 0 at utime 0 after 1 s: a new epoch", S.FAULT_STATE_JUMP, None))
    for k in range(100):
        r.good_state(r.standing(k, k * PERIOD_US))
    # a clock restarted at 0.2 s, numbering on: two dropped, the third a new epoch
    for j in range(3):
        s = r.standing(100 + j, 200000 + j * PERIOD_US)
        if j < 2:
            r.bad_state("utime back to 0.2 s (restarted clock)", S.FAULT_STATE_BACKWARDS, s)
        else:
            r.good_state(s)
            r.bad.append(("the third such state: a new epoch", S.FAULT_STATE_JUMP, None))
    for k in range(103, 150):
        r.good_state(r.standing(k, 200000 + (k - 100) * PERIOD_US))


def case_counts_contacts(r, S, c, args):
    R = r.m.robot_state_t
    k = 0
    for k in range(60):
        t = k * PERIOD_US
        r.good_state(r.standing(k, t))
        if k == 10:
            s = r.standing(9001, t + 1)
            s.num_joints = -1
            r.bad_state("num_joints -1", S.FAULT_STATE_IMPLAUSIBLE, s)
            s = r.standing(9002, t + 2)
            s.num_joints = 2**31 - 1
            r.bad_state("num_joints 2^31-1", S.FAULT_STATE_IMPLAUSIBLE, s)
            s = r.standing(9003, t + 3)
            s.contact = [False, False]
            r.bad_state("double support, no contact", S.FAULT_STATE_IMPLAUSIBLE, s)
            s = r.standing(9004, t + 4)
            s.support = R.SUPPORT_LEFT
            r.bad_state("left support, both in contact", S.FAULT_STATE_IMPLAUSIBLE, s)
            s = r.standing(9005, t + 5)
            s.support = 7
            r.bad_state("support code 7", S.FAULT_STATE_IMPLAUSIBLE, s)
    r.command(0.1)
    for k in range(60, 100):
        r.good_state(r.standing(k, k * PERIOD_US))
    r.bad.append(("states flagged FLAG_FALLEN", S.FAULT_FALL, None))
    for k in range(100, 130):
        s = r.standing(k, k * PERIOD_US)
        s.flags = R.FLAG_FALLEN
        r.good_state(s)
    fallen = [p for q, ps in r.plans.items() if 110 <= q < 130 for p in ps]
    c.check("the gait stopped while fallen (standing 10 ticks after the flag)",
            fallen and all(p.gait_mode == r.m.plan_t.GAIT_STANDING or p.stopping for p in fallen),
            sorted(set((p.gait_mode, p.stopping) for p in fallen)), "standing or stopping")


def case_second_publisher(r, S, c, args):
    """Two ismpcd on one bus (test_faults.sh starts the second): both answer every state, and each
    raises FAULT_SECOND_PUBLISHER on seeing the other's plans."""
    end = time.monotonic() + r.timeout * 5
    while len(r.by_pid) < 2 and time.monotonic() < end:  # both up (READY) before the first state
        r.bus.handle_timeout(50)
    for k in range(60):
        r.good_state(r.standing(k, k * PERIOD_US))
    end = time.monotonic() + r.timeout * 5
    while time.monotonic() < end:
        r.bus.handle_timeout(50)
        seen = [st for st in r.by_pid.values() if st.fault_code == S.FAULT_SECOND_PUBLISHER]
        if len(seen) >= 2:
            break
    c.check("two ismpcd publishing statuses", len(r.by_pid) == 2, sorted(r.by_pid), "2 pids")
    c.check("each reports FAULT_SECOND_PUBLISHER",
            sum(1 for st in r.by_pid.values() if st.fault_code == S.FAULT_SECOND_PUBLISHER) == 2,
            {pid: st.fault_code for pid, st in r.by_pid.items()}, f"fault_code {S.FAULT_SECOND_PUBLISHER} x2")
    end = time.monotonic() + r.timeout * 5  # the slower of the two may lag on a loaded machine
    while sum(1 for k in range(60) if len(r.plans.get(k, [])) >= 2) < 60 and time.monotonic() < end:
        r.bus.handle_timeout(50)
    twice = sum(1 for k in range(60) if len(r.plans.get(k, [])) == 2)
    c.check("every state answered by both", twice == 60, twice, "== 60")


def case_no_states(r, S, c, args):
    """(ismpcd in real time, no --lockstep) 30 states 10 ms apart, then none for 3 s while a WALK is
    repeated every 0.2 s: ismpcd ticks on its own clock, and the commands, timed on it too, never
    go stale (with the states' frozen robot time they went stale at once, every tick)."""
    r.realtime = True
    for k in range(30):
        r.publish("ISMPC_STATE", r.standing(k, k * PERIOD_US).encode())
        r.good.append(k)
        time.sleep(0.01)
    end = time.monotonic() + 3.0
    while time.monotonic() < end:
        r.command(0.1)
        t = time.monotonic() + 0.2
        while time.monotonic() < t:
            r.bus.handle_timeout(20)
    st = r.final_status()
    # 3 s at 100 Hz are 300 ticks; a loaded machine skips some (the timer skips missed releases)
    c.check("ismpcd ticked on its own clock without states", st is not None and st.ticks > 100,
            st.ticks if st else None, "> 100")


def case_msg_lost(r, S, c, args):
    """Gaps in the commands' and the states' seq are messages lost on the way (msgs_lost,
    FAULT_MSG_LOST); then a flood that overflows ismpcd's command queue while it is stopped."""
    G = r.m.gait_command_t
    k = 0
    for k in range(60):
        if 30 <= k <= 32:
            continue  # lost on the way: the next state is 4 periods on, a jump (used)
        r.good_state(r.standing(k, k * PERIOD_US))
    r.bad.append(("state seq 29 -> 33, 4 periods on", S.FAULT_STATE_JUMP, None))
    r.lost += 3
    r.cmd_seq = 0
    for seq in (1, 2, None, 4, 7, 8):
        if seq is None:
            r.publish("ISMPC_GAIT_CMD", b"garbage")  # perhaps the 3rd: received, not lost
            r.bad.append(("undecodable command", S.FAULT_DECODE, None))
            continue
        r.cmd_seq = seq - 1
        r.command(0.0, mode=G.MODE_STOP)
    r.lost += 2
    r.skipped = r.lost
    for k in range(60, 70):
        r.good_state(r.standing(k, k * PERIOD_US))
    st = r.final_status()
    c.check("gaps: msgs_lost", st is not None and st.msgs_lost == r.lost, st.msgs_lost if st else None,
            f"== {r.lost}")
    c.check("gaps: fault_code FAULT_MSG_LOST", st is not None and st.fault_code == S.FAULT_MSG_LOST,
            st.fault_code if st else None, f"== {S.FAULT_MSG_LOST}")
    if st is None:
        return
    # the flood: ismpcd stopped, 4000 commands at once, 0.3 s, then continued
    burst = 4000
    os.kill(st.pid, signal.SIGSTOP)
    t0 = time.monotonic()
    try:
        for _ in range(burst):
            r.command(0.0, mode=G.MODE_STOP)
        time.sleep(max(0.0, 0.3 - (time.monotonic() - t0)))
    finally:
        os.kill(st.pid, signal.SIGCONT)
    time.sleep(0.3)
    r.command(0.0, mode=G.MODE_STOP)  # after the queue drained: it closes the last gap
    for k in range(70, 80):
        r.good_state(r.standing(k, k * PERIOD_US))
    r.lost = None
    st2 = r.final_status()
    if st2 is not None:
        c.info(f"flood of {burst + 1} commands: received {st2.msgs_rx - st.msgs_rx}, lost "
               f"{st2.msgs_lost - st.msgs_lost}")
        c.check("flood: msgs_lost grew", st2.msgs_lost > st.msgs_lost, st2.msgs_lost - st.msgs_lost, "> 0")


CASES = {
    "no_states": case_no_states,
    "second_publisher": case_second_publisher,
    "absurd_state": case_absurd_state,
    "future_state": case_future_state,
    "nonfinite_state": case_nonfinite_state,
    "refused_command": case_refused_command,
    "epoch": case_epoch,
    "time_jump": case_time_jump,
    "far_jump": case_far_jump,
    "counts_contacts": case_counts_contacts,
    "msg_lost": case_msg_lost,
}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--types", required=True)
    ap.add_argument("--case", required=True, choices=sorted(CASES))
    ap.add_argument("--timeout", type=float, default=2.0, help="s wall for each answer")
    ap.add_argument("--phase", choices=("ref", "jump"), default="jump", help="time_jump: the run")
    ap.add_argument("--save", help="time_jump: write the plans (JSON) here")
    ap.add_argument("--compare", help="time_jump: compare the plans with this file's")
    args = ap.parse_args()
    ismpc = lcmtest.load_types(args.types)
    S = ismpc.status_t
    c = lcmtest.Checks(f"drive_faults {args.case}")
    r = Robot(ismpc, args.timeout)
    # ismpcd is READY (the shell waited); one status first, so that final_status() is fresh
    try:
        CASES[args.case](r, S, c, args)
    except Unanswered as e:
        c.check("ismpcd answers every good state", False, str(e), "all answered")
        return c.done()

    names = lcmtest.fault_names()
    want = {}
    for _, f, _ in r.bad:
        want[f] = want.get(f, 0) + 1
    c.info(f"sent {r.sent} messages: {len(r.good)} good states, bad: "
           + "; ".join(f"{w} ({names[f]})" for w, f, _ in r.bad))
    st = r.final_status()
    c.check("a status that received every message or counted it lost (msgs_rx + msgs_lost)",
            st is not None and st.msgs_rx + st.msgs_lost == r.sent + r.skipped,
            f"{st.msgs_rx} + {st.msgs_lost}" if st else None,
            f"== {r.sent}" + (f" + {r.skipped} never sent" if r.skipped else ""))
    if st is None:
        return c.done()
    if r.lost is not None:
        c.check("ismpcd msgs_lost", st.msgs_lost == r.lost, st.msgs_lost, f"== {r.lost}")
    if r.realtime:
        for code in (S.FAULT_CMD_STALE, S.FAULT_STATE_BACKWARDS, S.FAULT_STATE_IMPLAUSIBLE, S.FAULT_GAIT):
            c.check(f"ismpcd fault_count[{names[code]}]", st.fault_count[code] == 0, st.fault_count[code], "== 0")
        c.check("ismpcd still running (status RUNNING)", st.state == S.STATE_RUNNING, st.state,
                f"== {S.STATE_RUNNING}")
        return c.done()
    for code in sorted(set(list(want) + [i for i, n in enumerate(st.fault_count) if n])):
        c.check(f"ismpcd fault_count[{names.get(code, code)}]", st.fault_count[code] == want.get(code, 0),
                st.fault_count[code], f"== {want.get(code, 0)}")
    dropped = sum(1 for _, f, _ in r.bad if f not in (S.FAULT_STATE_JUMP, S.FAULT_FALL))
    c.check("ismpcd msgs_dropped", st.msgs_dropped == dropped, st.msgs_dropped, f"== {dropped}")
    c.check("ismpcd ticks: one per good state", st.ticks == len(r.good), st.ticks, f"== {len(r.good)}")
    once = [k for k in range(len(r.good)) if False]
    unanswered = sum(1 for seq in r.good if not r.plans.get(seq))
    c.check("every good state answered", unanswered == 0, unanswered, "0 unanswered")
    leaked = sorted(q for _, _, q in r.bad if q is not None and q >= 9000 and q in r.plans)
    c.check("no plan answers a dropped state", not leaked and not once, leaked, "none")
    c.check("every plan finite", all(finite_plan(p) for p in r.plan_list),
            sum(1 for p in r.plan_list if not finite_plan(p)), "0 not finite")
    c.check("ismpcd still running (status RUNNING)", st.state == S.STATE_RUNNING, st.state,
            f"== {S.STATE_RUNNING}")
    return c.done()


if __name__ == "__main__":
    sys.exit(main())
