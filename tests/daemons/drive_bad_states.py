#!/usr/bin/env python3
"""Plays the robot for ismpcd --lockstep with bad states mixed in (test_bad_states.sh).

Publishes standing states k = 0, 1, ... (seq k, utime k * 10 ms) on ISMPC_STATE and waits for the
plan answering each, as simd does. Between them (seq 9000 + i, never to be answered):
  after state 49   a state whose utime goes back (that of state 40)   FAULT_STATE_BACKWARDS
  after state 59   state 59's utime repeated                          FAULT_STATE_BACKWARDS
  after state 69   NaN in com_pos[0] (utime between 69 and 70)         FAULT_STATE_NONFINITE
  after state 79   40 random bytes; a gait_command_t                   FAULT_DECODE x 2
  state 90         utime 1 s after state 89 (answered: used)           FAULT_STATE_JUMP
  states 91..119   10 ms apart again
A separate run from the walking one because simd's own states would interleave with these.
Writes the messages as JSON to --manifest. Exit 0 when every good state was answered within
--timeout s (wall), 1 otherwise.
"""

import argparse
import json
import math
import os
import random
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import lcmtest  # noqa: E402

N_GOOD = 120
PERIOD_US = 10000


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--types", required=True)
    ap.add_argument("--manifest", required=True)
    ap.add_argument("--timeout", type=float, default=2.0, help="s wall for each answer")
    args = ap.parse_args()
    ismpc = lcmtest.load_types(args.types)
    S, R = ismpc.status_t, ismpc.robot_state_t
    bus = lcmtest.lcm.LCM(lcmtest.bus_url())
    answered = {}

    def on_plan(ch, data):
        try:
            p = ismpc.plan_t.decode(data)
        except Exception:
            return
        answered[p.state_seq] = answered.get(p.state_seq, 0) + 1

    bus.subscribe("ISMPC_PLAN", on_plan)

    def standing(seq, utime):
        s = R()
        s.utime, s.seq = utime, seq
        s.com_pos = [0.0, 0.0, 0.23]  # NAO's h_c, CoM between the feet (ell = 0.1)
        s.lfoot_pos, s.rfoot_pos = [0.0, 0.05, 0.0], [0.0, -0.05, 0.0]
        s.lfoot_quat = s.rfoot_quat = s.torso_quat = [1.0, 0.0, 0.0, 0.0]
        s.torso_pos = [0.0, 0.0, 0.33]
        s.contact = [True, True]
        s.support = R.SUPPORT_DOUBLE
        return s

    sent = []

    def send(kind, fault, seq, data):
        bus.publish("ISMPC_STATE", data)
        sent.append({"kind": kind, "fault": fault, "seq": seq})

    def good(k, utime):
        send("good", S.FAULT_STATE_JUMP if k == 90 else 0, k, standing(k, utime).encode())
        end = time.monotonic() + args.timeout
        while answered.get(k, 0) == 0 and time.monotonic() < end:
            bus.handle_timeout(20)
        return answered.get(k, 0) > 0

    ok = True
    utime = 0
    for k in range(N_GOOD):
        utime = k * PERIOD_US + (1000000 if k >= 90 else 0)
        ok = good(k, utime) and ok
        if k == 49:
            send("utime back to state 40's", S.FAULT_STATE_BACKWARDS, 9001, standing(9001, 40 * PERIOD_US).encode())
        elif k == 59:
            send("utime of state 59 repeated", S.FAULT_STATE_BACKWARDS, 9002, standing(9002, utime).encode())
        elif k == 69:
            s = standing(9003, utime + PERIOD_US // 2)
            s.com_pos = [math.nan, 0.0, 0.23]
            send("NaN in com_pos", S.FAULT_STATE_NONFINITE, 9003, s.encode())
        elif k == 79:
            rng = random.Random(7)
            send("40 random bytes", S.FAULT_DECODE, -1, bytes(rng.randrange(256) for _ in range(40)))
            send("a gait_command_t", S.FAULT_DECODE, -1, ismpc.gait_command_t().encode())
    # a last look for answers to the bad ones
    end = time.monotonic() + 0.2
    while time.monotonic() < end:
        bus.handle_timeout(20)
    with open(args.manifest, "w") as f:
        json.dump({"sent": sent, "answered": {str(k): v for k, v in answered.items()}}, f, indent=1)
    missing = [k for k in range(N_GOOD) if answered.get(k, 0) == 0]
    print(f"drive_bad_states: {len(sent)} messages, {N_GOOD - len(missing)} of {N_GOOD} good states "
          f"answered" + (f"; unanswered {missing[:10]}" if missing else ""), flush=True)
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
