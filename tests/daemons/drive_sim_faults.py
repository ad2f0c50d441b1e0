#!/usr/bin/env python3
"""The fault battery's simd cases (test_sim_faults.sh --case NAME): ismpcd and simd run; this
script sends a WALK, then at robot time --at the case's input, and collects the daemons' last
statuses until simd says STOPPING (or --timeout s pass). It writes them to --result (JSON) for the
shell to check together with the exit codes.

  reset        CMD_RESET while walking (lockstep or real time: the daemons' options say which)
  reset_paths  CMD_RESET naming a FIFO, /dev/zero, a directory, a 2 MiB file and a missing file
               (each refused), then a scenario file (accepted)
  push         a push of 1e200 N on the torso for 0.1 s
  second_publisher  nothing: test_sim_faults.sh runs a second ismpcd on the bus
  stall        SIGSTOP to --pid (ismpcd) for --stall s (0.2) of wall time, then SIGCONT
"""

import argparse
import json
import os
import signal
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import lcmtest  # noqa: E402


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--types", required=True)
    ap.add_argument("--case", required=True, choices=("reset", "reset_paths", "push", "stall", "second_publisher"))
    ap.add_argument("--at", type=float, default=2.0, help="s, robot time of the case's input")
    ap.add_argument("--dir", required=True, help="a directory for the files reset_paths names")
    ap.add_argument("--scenario", help="reset_paths: the scenario file the last reset names")
    ap.add_argument("--pid", type=int, help="stall: the pid of ismpcd")
    ap.add_argument("--vx", type=float, default=0.1)
    ap.add_argument("--stall", type=float, default=0.2, help="s, stall: how long ismpcd is stopped")
    ap.add_argument("--timeout", type=float, default=30.0, help="s wall")
    ap.add_argument("--result", required=True)
    args = ap.parse_args()
    ismpc = lcmtest.load_types(args.types)
    S, C = ismpc.status_t, ismpc.sim_command_t
    bus = lcmtest.lcm.LCM(lcmtest.bus_url())
    last = {}
    seen = {"states": 0, "states_after": 0, "max_t": 0.0, "fallen": 0, "sent": []}
    done = [False]
    state = {"t": 0.0}

    def on_status(ch, data):
        st = S.decode(data)
        last[st.name] = st
        if st.name == "simd" and st.state == S.STATE_STOPPING:
            done[0] = True

    def on_state(ch, data):
        s = ismpc.robot_state_t.decode(data)
        state["t"] = s.utime * 1e-6
        seen["states"] += 1
        if seen["sent"]:
            seen["states_after"] += 1
        if s.flags & s.FLAG_FALLEN:
            seen["fallen"] += 1

    bus.subscribe("ISMPC_STATUS_.*", on_status)
    bus.subscribe("ISMPC_STATE", on_state)

    def sim_cmd(command, **kw):
        m = C()
        m.command = command
        m.force = kw.get("force", [0.0, 0.0, 0.0])
        m.duration = kw.get("duration", 0.0)
        m.body = ""
        m.path = kw.get("path", "")
        bus.publish("ISMPC_SIM_CMD", m.encode())
        seen["sent"].append(kw.get("what", str(command)))

    g = ismpc.gait_command_t()
    g.seq, g.mode, g.vx = 1, g.MODE_WALK, args.vx
    end = time.monotonic() + args.timeout
    walk_sent = False
    acted = False
    print("drive_sim_faults: listening", flush=True)
    while not done[0] and time.monotonic() < end:
        bus.handle_timeout(10)
        if not walk_sent and seen["states"] > 0:
            bus.publish("ISMPC_GAIT_CMD", g.encode())
            walk_sent = True
        if acted or state["t"] < args.at:
            continue
        acted = True
        if args.case == "reset":
            sim_cmd(C.CMD_RESET, what="reset")
        elif args.case == "reset_paths":
            fifo = os.path.join(args.dir, "fifo.scn")
            big = os.path.join(args.dir, "big.scn")
            if not os.path.exists(fifo):
                os.mkfifo(fifo)
            with open(big, "w") as f:
                f.write("# padding\n" * (2 * 1024 * 1024 // 10 + 1))
            for what, path in (("a FIFO", fifo), ("/dev/zero", "/dev/zero"), ("a directory", args.dir),
                               ("a 2 MiB file", big), ("a missing file", os.path.join(args.dir, "none.scn"))):
                sim_cmd(C.CMD_RESET, path=path, what=f"reset to {what}")
            # within one tick at most CMD_QUEUE (8) commands are held: these six fit
            sim_cmd(C.CMD_RESET, path=args.scenario, what="reset to a scenario file")
        elif args.case == "push":
            sim_cmd(C.CMD_PUSH, force=[1e200, 0.0, 0.0], duration=0.1, what="push 1e200 N")
        elif args.case == "stall":
            os.kill(args.pid, signal.SIGSTOP)
            time.sleep(args.stall)
            os.kill(args.pid, signal.SIGCONT)
            seen["sent"].append(f"SIGSTOP {args.stall} s")
        elif args.case == "second_publisher":
            seen["sent"].append("nothing (a second ismpcd runs)")
    # the statuses published at exit
    t_end = time.monotonic() + 0.5
    while time.monotonic() < t_end:
        bus.handle_timeout(20)
    out = {"acted": acted, "done": done[0], **seen}
    for name, st in last.items():
        out[name] = {"state": st.state, "fault_count": list(st.fault_count), "fault_code": st.fault_code,
                     "msgs_rx": st.msgs_rx, "msgs_dropped": st.msgs_dropped, "msgs_lost": st.msgs_lost, "ticks": st.ticks,
                     "fallbacks": st.fallbacks, "utime": st.utime}
    with open(args.result, "w") as f:
        json.dump(out, f, indent=1)
    print(f"drive_sim_faults: sent {seen['sent']} at t = {args.at} s; {seen['states']} states "
          f"({seen['states_after']} after); simd stopped: {done[0]}", flush=True)
    return 0 if acted and done[0] else 1


if __name__ == "__main__":
    sys.exit(main())
