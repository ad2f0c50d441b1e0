#!/usr/bin/env python3
"""Seeded fuzzing of the daemons' decoders (test_fuzz_decoders.sh).

Sends --count messages, a third each on ismpcd's ISMPC_GAIT_CMD and ISMPC_STATE and on simd's
FZ_SIM_CMD (simd runs in real time with the prefix FZ_, so that its own states do not reach
ismpcd). Each message is a valid encoding (commands of every mode with preview segments, standing
states, sim commands) mutated by one of: bits flipped, an 8-byte field overwritten with the bits of
NaN, inf, 1e308, -1, 2^63-1, cut short, random bytes appended, pure random bytes, an empty
message. Sim commands that still decode as a push or a shutdown are not sent (a push ends the run
in a fall, a shutdown ends it: other tests cover them); resets with an empty path are.

Messages go in batches; after each the driver waits until both daemons' statuses have received
all of them (status_t.msgs_rx), so that nothing is lost in LCM's queues and no daemon can hang
unnoticed. At the end, from the daemons' own counters: every message received, every one dropped
counted under a fault code (msgs_dropped == the sum of the dropping codes), ismpcd ticked at most
once per state, and both still running. msgs_lost is reported, not checked: the commands' seq is
random and a mutation may flip a bit of any seq, so its gaps are invented (daemon_fault_msg_lost
checks the count). Exit 0 when all checks passed, 1 otherwise.
"""

import argparse
import os
import random
import struct
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import lcmtest  # noqa: E402

EXTREME_BITS = [struct.pack(">d", v) for v in (float("nan"), float("inf"), -float("inf"), 1e308, -1e308, 1e-310)]
EXTREME_BITS += [struct.pack(">q", v) for v in (-1, 2**63 - 1, -2**63, 2**31)]


def mutate(data, rng):
    op = rng.randrange(8)
    b = bytearray(data)
    if op == 0:  # bits flipped
        for _ in range(rng.randint(1, 8)):
            i = rng.randrange(len(b))
            b[i] ^= 1 << rng.randrange(8)
    elif op in (1, 2):  # an 8-byte field overwritten (past the fingerprint: the decoder gets in)
        for _ in range(rng.randint(1, 3)):
            i = rng.randrange(8, max(9, len(b) - 8))
            b[i:i + 8] = rng.choice(EXTREME_BITS)
    elif op == 3:  # cut short
        b = b[:rng.randrange(len(b))]
    elif op == 4:  # random bytes appended
        b += bytes(rng.randrange(256) for _ in range(rng.randint(1, 64)))
    elif op == 5:  # random bytes
        b = bytearray(rng.randrange(256) for _ in range(rng.randint(1, 2 * len(data))))
    elif op == 6:  # empty
        b = bytearray()
    else:  # a single byte of the payload anywhere
        i = rng.randrange(len(b))
        b[i] = rng.randrange(256)
    return bytes(b)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--types", required=True)
    ap.add_argument("--seed", type=int, default=15)
    ap.add_argument("--count", type=int, default=3000)
    ap.add_argument("--batch", type=int, default=30)
    ap.add_argument("--timeout", type=float, default=5.0, help="s wall for the daemons to catch up")
    args = ap.parse_args()
    m = lcmtest.load_types(args.types)
    S, G, R, C = m.status_t, m.gait_command_t, m.robot_state_t, m.sim_command_t
    rng = random.Random(args.seed)
    bus = lcmtest.lcm.LCM(lcmtest.bus_url())
    status = {}

    def on_status(ch, data):
        status[ch] = S.decode(data)

    bus.subscribe("ISMPC_STATUS_ISMPCD", on_status)
    bus.subscribe("FZ_STATUS_SIMD", on_status)
    c = lcmtest.Checks("drive_fuzz_decoders")

    def command():
        g = G()
        g.seq = rng.randrange(1000)
        g.mode = rng.randint(1, 4)
        g.vx, g.vy, g.omega = rng.uniform(-0.3, 0.3), rng.uniform(-0.1, 0.1), rng.uniform(-0.5, 0.5)
        g.num_segments = rng.randint(0, 8)
        t = 0.0
        for i in range(g.num_segments):
            t += rng.uniform(0.1, 2.0)
            g.seg_start[i], g.seg_vx[i] = t, rng.uniform(-0.2, 0.2)
        return g.encode()

    k = [0]

    def state():
        s = R()
        k[0] += 1
        s.utime, s.seq = k[0] * 10000, k[0]
        s.com_pos = [0.0, 0.0, 0.23]
        s.lfoot_pos, s.rfoot_pos = [0.0, 0.05, 0.0], [0.0, -0.05, 0.0]
        s.lfoot_quat = [1.0, 0.0, 0.0, 0.0]
        s.rfoot_quat = [1.0, 0.0, 0.0, 0.0]
        s.torso_quat = [1.0, 0.0, 0.0, 0.0]
        s.torso_pos = [0.0, 0.0, 0.33]
        s.contact = [True, True]
        s.support = R.SUPPORT_DOUBLE
        s.num_joints = rng.randint(0, 40)
        return s.encode()

    def sim_command():
        x = C()
        x.command = rng.choice([C.CMD_RESET, C.CMD_PAUSE, C.CMD_RESUME, C.CMD_PUSH, 0, 9])
        x.force = [rng.uniform(-50, 50), 0.0, 0.0]
        x.duration = 0.1
        x.body = rng.choice(["", "torso", "com", "nose"])
        x.path = ""
        return x.encode()

    def sim_ok(data):
        """Not a push or a shutdown once decoded (those would end simd's run)."""
        try:
            x = C.decode(data)
        except Exception:
            return True
        return x.command not in (C.CMD_PUSH, C.CMD_SHUTDOWN)

    sent = {"ismpcd": 0, "simd": 0}
    states_sent = 0
    skipped = 0

    def caught_up():
        end = time.monotonic() + args.timeout
        while time.monotonic() < end:
            bus.handle_timeout(20)
            g, s = status.get("ISMPC_STATUS_ISMPCD"), status.get("FZ_STATUS_SIMD")
            if g and s and g.msgs_rx >= sent["ismpcd"] and s.msgs_rx >= sent["simd"]:
                return True
        return False

    n = 0
    stalled = None
    while n < args.count:
        for _ in range(args.batch):
            kind = n % 3
            if kind == 0:
                bus.publish("ISMPC_GAIT_CMD", mutate(command(), rng))
                sent["ismpcd"] += 1
            elif kind == 1:
                bus.publish("ISMPC_STATE", mutate(state(), rng))
                sent["ismpcd"] += 1
                states_sent += 1
            else:
                data = mutate(sim_command(), rng)
                while not sim_ok(data):
                    skipped += 1
                    data = mutate(sim_command(), rng)
                bus.publish("FZ_SIM_CMD", data)
                sent["simd"] += 1
                if sent["simd"] % 5 == 0:
                    time.sleep(0.012)  # simd holds 8 commands a tick
            n += 1
        if not caught_up():
            stalled = n
            break
    c.info(f"seed {args.seed}: {n} messages sent (ismpcd {sent['ismpcd']}, {states_sent} of them states; "
           f"simd {sent['simd']}; {skipped} pushes/shutdowns not sent)")
    c.check("both daemons took every batch within the timeout (no hang)", stalled is None,
            f"stalled after {stalled}" if stalled else "yes", "yes")
    caught_up()
    time.sleep(0.2)
    caught_up()
    names = lcmtest.fault_names()
    g, s = status.get("ISMPC_STATUS_ISMPCD"), status.get("FZ_STATUS_SIMD")
    if not g or not s:
        c.check("statuses of both daemons", False, [x for x in (g, s) if x], "both")
        return c.done()
    c.info(f"ismpcd: {lcmtest.faults_str(g.fault_count)}; dropped {g.msgs_dropped}, ticks {g.ticks}, "
           f"lost (invented by the random seqs) {g.msgs_lost}")
    c.info(f"simd: {lcmtest.faults_str(s.fault_count)}; dropped {s.msgs_dropped}")
    c.check("ismpcd received every message (msgs_rx)", g.msgs_rx == sent["ismpcd"], g.msgs_rx, f"== {sent['ismpcd']}")
    c.check("simd received every message (msgs_rx)", s.msgs_rx == sent["simd"], s.msgs_rx, f"== {sent['simd']}")
    drop_g = [S.FAULT_DECODE, S.FAULT_CMD_NONFINITE, S.FAULT_CMD_BAD_MODE, S.FAULT_STATE_BACKWARDS,
              S.FAULT_STATE_NONFINITE, S.FAULT_STATE_IMPLAUSIBLE]
    want = sum(g.fault_count[i] for i in drop_g)
    c.check("ismpcd: every dropped message counted under its fault code", g.msgs_dropped == want,
            g.msgs_dropped, f"== {want} (" + " + ".join(names[i] for i in drop_g) + ")")
    c.check("ismpcd: decode errors seen (the fuzzer reached the decoders)", g.fault_count[S.FAULT_DECODE] > 0,
            g.fault_count[S.FAULT_DECODE], "> 0")
    c.check("ismpcd: at most one tick per state", g.ticks <= states_sent, g.ticks, f"<= {states_sent}")
    drop_s = [S.FAULT_DECODE, S.FAULT_CMD_BAD_MODE, S.FAULT_CMD_NONFINITE]
    want = sum(s.fault_count[i] for i in drop_s)
    c.check("simd: every dropped message counted under its fault code", s.msgs_dropped == want,
            s.msgs_dropped, f"== {want} (" + " + ".join(names[i] for i in drop_s) + ")")
    c.check("simd: the robot never fell", s.fault_count[S.FAULT_FALL] == 0, s.fault_count[S.FAULT_FALL], "0")
    c.check("ismpcd still running", g.state in (S.STATE_READY, S.STATE_RUNNING), g.state, "READY or RUNNING")
    c.check("simd still running", s.state in (S.STATE_READY, S.STATE_RUNNING), s.state, "READY or RUNNING")
    return c.done()


if __name__ == "__main__":
    sys.exit(main())
