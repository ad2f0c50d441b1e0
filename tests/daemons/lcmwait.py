#!/usr/bin/env python3
"""Wait on the test bus for a condition, so that the drivers never sleep blindly.

  lcmwait.py --types DIR status --daemon ismpcd [--state READY,RUNNING] [--fault FAULT_X]
      a status_t on ISMPC_STATUS_<DAEMON> in one of the states (and, with --fault, whose
      fault_count[FAULT_X] is at least 1; a FAULT_* name or its code)
  lcmwait.py --types DIR state --at T [--kill PID] [--signal KILL]
      a robot_state_t on ISMPC_STATE at robot time >= T s; then send the signal to PID at once
      (from here, not from the shell: a lockstep walk runs thousands of ticks a second)

Prints what it saw. Exit 0 when the condition held, 1 after --timeout s (wall) without it.
Runs inside tools/netns-run only (lcmtest.bus_url() refuses a missing LCM_DEFAULT_URL).
"""

import argparse
import os
import signal
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import lcmtest  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--types", required=True)
    ap.add_argument("--prefix", default="ISMPC_")
    ap.add_argument("--timeout", type=float, default=10.0, help="s, wall clock")
    sub = ap.add_subparsers(dest="what", required=True)
    a = sub.add_parser("status")
    a.add_argument("--daemon", required=True)
    a.add_argument("--state", default="READY,RUNNING")
    a.add_argument("--fault", default="0", help="FAULT_* name or code")
    b = sub.add_parser("state")
    b.add_argument("--at", type=float, required=True, help="s, robot time")
    b.add_argument("--kill", type=int, default=0, help="PID to signal when the state arrives")
    b.add_argument("--signal", default="KILL")
    args = ap.parse_args()

    ismpc = lcmtest.load_types(args.types)
    bus = lcmtest.lcm.LCM(lcmtest.bus_url())
    found = []

    if args.what == "status":
        names = [x.strip() for x in args.state.split(",")]
        wanted = {getattr(ismpc.status_t, "STATE_" + n) for n in names}
        channel = args.prefix + "STATUS_" + args.daemon.upper()
        fault = int(args.fault) if args.fault.isdigit() else getattr(ismpc.status_t, args.fault)

        def on_status(ch, data):
            try:
                s = ismpc.status_t.decode(data)
            except Exception:
                return
            if s.state in wanted and (fault == 0 or s.fault_count[fault] >= 1):
                found.append(f"{ch}: state {s.state} pid {s.pid} utime {s.utime * 1e-6:.3f} s "
                             f"faults {lcmtest.faults_str(s.fault_count)}")

        bus.subscribe(channel, on_status)
    else:
        channel = args.prefix + "STATE"
        sig = getattr(signal, "SIG" + args.signal)

        def on_state(ch, data):
            if found:
                return
            try:
                s = ismpc.robot_state_t.decode(data)
            except Exception:
                return
            if s.utime * 1e-6 >= args.at - 1e-9:
                if args.kill:
                    os.kill(args.kill, sig)
                found.append(f"{ch}: seq {s.seq} at {s.utime * 1e-6:.3f} s"
                             + (f"; sent SIG{args.signal} to {args.kill}" if args.kill else ""))

        bus.subscribe(channel, on_state)

    print(f"lcmwait: listening on {channel}", flush=True)
    end = time.monotonic() + args.timeout
    while not found:
        left = end - time.monotonic()
        if left <= 0:
            print(f"lcmwait: nothing on {channel} matched within {args.timeout:g} s", flush=True)
            return 1
        bus.handle_timeout(int(min(left, 0.1) * 1000) + 1)
    print("lcmwait: " + found[0], flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
