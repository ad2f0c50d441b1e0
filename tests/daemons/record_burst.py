"""The burst of tests/daemons/test_record.sh.

publish: first, messages on ISMPC_RECORD_SYNC every 20 ms until the recorder's file --log has
data (it is subscribed and writing); then COUNT messages on ISMPC_RECORD_TEST, each SIZE bytes: an 8-byte index then a pattern
derived from it, published back to back; after message PAUSE_AT the process PAUSE_PID is stopped
(SIGSTOP) for PAUSE_S seconds while publishing goes on, then continued (SIGCONT).
check: the log holds exactly COUNT such messages, indices 0..COUNT-1 in order, each intact.
"""
import argparse
import os
import signal
import struct
import sys
import time

import lcm

CHANNEL = "ISMPC_RECORD_TEST"
SYNC_CHANNEL = "ISMPC_RECORD_SYNC"


def payload(i, size):
    head = struct.pack("<q", i)
    body = bytes((i + k) & 0xFF for k in range(size - len(head)))
    return head + body


def wait_recording(lc, log, timeout=10.0):
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        lc.publish(SYNC_CHANNEL, b"sync")
        time.sleep(0.02)
        if os.path.exists(log) and os.path.getsize(log) > 0:
            return True
    return False


def publish(args):
    lc = lcm.LCM()
    stopped_at = None
    if not wait_recording(lc, args.log):
        print(f"record_burst: {args.log} still empty after 10 s of sync messages")
        return 1
    for i in range(args.count):
        if i == args.pause_at and args.pause_pid:
            os.kill(args.pause_pid, signal.SIGSTOP)
            stopped_at = time.monotonic()
        if stopped_at is not None and time.monotonic() - stopped_at >= args.pause_s:
            os.kill(args.pause_pid, signal.SIGCONT)
            stopped_at = None
        lc.publish(CHANNEL, payload(i, args.size))
    if stopped_at is not None:
        time.sleep(max(0.0, args.pause_s - (time.monotonic() - stopped_at)))
        os.kill(args.pause_pid, signal.SIGCONT)
    print(f"record_burst: published {args.count} messages of {args.size} bytes")
    return 0


def check(args):
    log = lcm.EventLog(args.log, "r")
    seen = []
    bad = []
    for ev in log:
        if ev.channel != CHANNEL:
            continue
        i = struct.unpack("<q", ev.data[:8])[0] if len(ev.data) >= 8 else -1
        if len(ev.data) != args.size or ev.data != payload(i, args.size):
            bad.append(i)
        seen.append(i)
    missing = sorted(set(range(args.count)) - set(seen))
    in_order = seen == sorted(seen)
    ok = len(seen) == args.count and not missing and not bad and in_order
    print(f"  {'ok  ' if not missing else 'FAIL'} every message recorded: measured {len(seen)} of "
          f"{args.count}, {len(missing)} missing {missing[:10]}; bound 0 missing")
    print(f"  {'ok  ' if not bad else 'FAIL'} every message intact: measured {len(bad)} corrupt "
          f"{bad[:10]}; bound 0")
    print(f"  {'ok  ' if in_order else 'FAIL'} in publishing order: measured "
          f"{'yes' if in_order else 'no'}; bound yes")
    return 0 if ok else 1


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("what", choices=["publish", "check"])
    p.add_argument("--count", type=int, required=True)
    p.add_argument("--size", type=int, required=True)
    p.add_argument("--pause-pid", type=int, default=0)
    p.add_argument("--pause-at", type=int, default=-1)
    p.add_argument("--pause-s", type=float, default=0.0)
    p.add_argument("--log")
    p.add_argument("--types", help="unused (common option)")
    args = p.parse_args()
    return publish(args) if args.what == "publish" else check(args)


if __name__ == "__main__":
    sys.exit(main())
