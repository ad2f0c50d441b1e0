#!/usr/bin/env python3
"""Gait commands, good and bad, on ISMPC_GAIT_CMD while simd walks in lockstep (test_bad_commands.sh).

Schedule, in the robot time of the states seen on ISMPC_STATE (each step fires once, on the first
state at or after its time; the lockstep pair runs at its own pace, so the time a message reaches
ismpcd is read back from the log, not assumed). seq is a per-sender counter, as gait_command_t
says (ismpc-replay relies on it):

  t >= 0    "walk"  WALK vx 0.05 (seq 1): the speed the robot must keep through what follows
  t >= 2    the rejected ones, seq 2..15:
              NaN, +inf, -inf in each of vx, vy, omega          9 x FAULT_CMD_NONFINITE
              mode 0, 9, -1; num_segments 9, -1                 5 x FAULT_CMD_BAD_MODE
            and, without a seq: garbage (40 random bytes, 0 bytes, a command cut short by 10
            bytes), a status_t and a robot_state_t on the command channel   5 x FAULT_DECODE
  t >= 4    "fwd"   WALK vx +1e9 (clamped, seq 16)
  t >= 6    "back"  WALK vx -1e9 (clamped, seq 17)
  t >= 8    "slow"  WALK vx 0.05 (seq 18)
  t >= 9.5  "turn"  WALK vx 0.05, omega +1e9 (clamped, seq 19), walking on to the end
No command brings the robot to a stop: a stop that arrives mid-step can make the QP infeasible
and the robot fall, depending on the phase of the step (see the report of this suite); the stop
through the gait is test_stale_command.sh's subject.

Writes what it sent (name, seq, kind, expected fault, robot time seen) as JSON to --manifest,
read by check_bad_commands.py. Exit 0 when every step went out, 1 otherwise (no state for
--timeout s).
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

VX = 0.05  # m/s, below NAO's cap of 0.10 m/s (d_ax / 2 per step)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--types", required=True)
    ap.add_argument("--manifest", required=True)
    ap.add_argument("--timeout", type=float, default=10.0, help="s wall without a state: give up")
    args = ap.parse_args()
    ismpc = lcmtest.load_types(args.types)
    G, S = ismpc.gait_command_t, ismpc.status_t
    bus = lcmtest.lcm.LCM(lcmtest.bus_url())
    channel = "ISMPC_GAIT_CMD"
    sent = []

    def command(seq, mode=G.MODE_WALK, vx=VX, vy=0.0, omega=0.0, num_segments=0):
        m = G()
        m.utime = int(time.time() * 1e6)
        m.seq = seq
        m.mode = mode
        m.vx, m.vy, m.omega = vx, vy, omega
        m.num_segments = num_segments
        if num_segments > 0:  # a well-formed preview, so that only the count is wrong
            m.seg_start = [0.5 * (i + 1) for i in range(8)]
            m.seg_vx = [VX] * 8
        return m.encode()

    def send(t, seq, kind, fault, data, name=""):
        bus.publish(channel, data)
        sent.append({"name": name, "seq": seq, "kind": kind, "fault": fault, "t_seen": t, "bytes": len(data)})

    def rejected(t):
        seq = 1
        for field in ("vx", "vy", "omega"):
            for val in (math.nan, math.inf, -math.inf):
                seq += 1
                kw = {"vx": VX, "vy": 0.0, "omega": 0.0}
                kw[field] = val
                send(t, seq, f"{field} = {val}", S.FAULT_CMD_NONFINITE, command(seq, **kw))
        for mode in (0, 9, -1):
            seq += 1
            send(t, seq, f"mode {mode}", S.FAULT_CMD_BAD_MODE, command(seq, mode=mode))
        for n in (9, -1):
            seq += 1
            send(t, seq, f"num_segments {n}", S.FAULT_CMD_BAD_MODE, command(seq, num_segments=n))
        rng = random.Random(20240601)
        send(t, -1, "40 random bytes", S.FAULT_DECODE, bytes(rng.randrange(256) for _ in range(40)))
        send(t, -1, "empty message", S.FAULT_DECODE, b"")
        send(t, -1, "a command cut short by 10 bytes", S.FAULT_DECODE, command(99)[:-10])
        st = S()
        st.name = "impostor"
        send(t, -1, "a status_t", S.FAULT_DECODE, st.encode())
        rs = ismpc.robot_state_t()
        rs.seq = 424242
        send(t, -1, "a robot_state_t", S.FAULT_DECODE, rs.encode())

    def good(name, seq, kind, fault, **kw):
        return lambda t: send(t, seq, kind, fault, command(seq, **kw), name)

    schedule = [
        (0.0, good("walk", 1, "walk vx 0.05", 0)),
        (2.0, rejected),
        (4.0, good("fwd", 16, "vx +1e9", S.FAULT_CMD_CLAMPED, vx=1e9)),
        (6.0, good("back", 17, "vx -1e9", S.FAULT_CMD_CLAMPED, vx=-1e9)),
        (8.0, good("slow", 18, "walk vx 0.05", 0)),
        (9.5, good("turn", 19, "vx 0.05, omega +1e9", S.FAULT_CMD_CLAMPED, omega=1e9)),
    ]
    step = [0]
    last_rx = [time.monotonic()]

    def on_state(ch, data):
        last_rx[0] = time.monotonic()
        if step[0] >= len(schedule):
            return
        t = int.from_bytes(data[8:16], "big", signed=True) * 1e-6  # utime, after the fingerprint
        while step[0] < len(schedule) and t >= schedule[step[0]][0] - 1e-9:
            schedule[step[0]][1](t)
            step[0] += 1

    bus.subscribe("ISMPC_STATE", on_state)
    print("drive_bad_commands: listening", flush=True)  # test_bad_commands.sh starts simd now
    while step[0] < len(schedule) and time.monotonic() - last_rx[0] < args.timeout:
        bus.handle_timeout(100)
    # stay until the walk is over: exiting (interpreter teardown) while the lockstep pair runs
    # competes with the recorder for the CPU
    while time.monotonic() - last_rx[0] < 0.5:
        bus.handle_timeout(100)
    with open(args.manifest, "w") as f:
        json.dump(sent, f, indent=1)
    print(f"drive_bad_commands: {len(sent)} messages sent, {step[0]} of {len(schedule)} steps", flush=True)
    return 0 if step[0] == len(schedule) else 1


if __name__ == "__main__":
    sys.exit(main())
