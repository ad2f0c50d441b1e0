#!/usr/bin/env python3
"""Checks of the bad-state run (test_bad_states.sh, drive_bad_states.py).

ismpcd documents (daemons/ismpcd/ismpcd_input.h): a state whose time is not after the last
accepted one is dropped (FAULT_STATE_BACKWARDS), one with NaN/inf is dropped
(FAULT_STATE_NONFINITE), an undecodable message is dropped (FAULT_DECODE), a time jump of more
than 1.5 periods is reported (FAULT_STATE_JUMP) and the state used. Checked: each counted once,
the dropped ones in msgs_dropped and never answered, every good state answered by exactly one
plan and in order (ismpcd kept ticking), every QP solved, the robot left standing (no command).
"""

import argparse
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import lcmtest  # noqa: E402


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--types", required=True)
    ap.add_argument("--log", required=True)
    ap.add_argument("--manifest", required=True)
    args = ap.parse_args()
    ismpc = lcmtest.load_types(args.types)
    S, P = ismpc.status_t, ismpc.plan_t
    c = lcmtest.Checks("check_bad_states")
    log = lcmtest.Log(args.log)
    with open(args.manifest) as f:
        sent = json.load(f)["sent"]

    good = [m["seq"] for m in sent if m["kind"] == "good"]
    bad = [m for m in sent if m["kind"] != "good"]
    want = {}
    for m in sent:
        if m["fault"]:
            want[m["fault"]] = want.get(m["fault"], 0) + 1
    dropped = sum(1 for m in bad if m["fault"] != S.FAULT_STATE_JUMP)
    names = lcmtest.fault_names()
    c.info(f"sent {len(good)} good states and {len(bad)} bad messages: "
           + ", ".join(f"{names[k]} x{v}" for k, v in sorted(want.items())))

    answers = [p.state_seq for p in log.plans()]
    counts = {}
    for q in answers:
        counts[q] = counts.get(q, 0) + 1
    missing = [k for k in good if counts.get(k, 0) != 1]
    c.check("every good state answered by exactly one plan", not missing,
            f"{len(missing)} not answered once {missing[:10]}", "0")
    c.check("plans in state order", answers == good, f"{len(answers)} plans", f"state_seq 0..{len(good) - 1}")
    leaked = sorted(q for q in counts if q >= 9000)
    c.check("no plan answers a dropped state", not leaked, leaked or "none", "none")
    lcmtest.check_decodes(c, log, {"ISMPC_STATE": want.get(S.FAULT_DECODE, 0)})
    lcmtest.check_qp_solved(c, log)
    standing = sum(1 for p in log.plans() if p.gait_mode == P.GAIT_STANDING)
    c.check("the robot was left standing (no command)", standing == len(answers), standing, f"== {len(answers)}")

    gen = log.last_status("ismpcd")
    lcmtest.check_final_faults(c, gen, "ismpcd", want, dropped=dropped)
    state_msgs = sum(1 for e in log.events if e.channel == "ISMPC_STATE")
    c.check("the log holds every state message sent", state_msgs == len(sent), state_msgs, f"== {len(sent)}")
    if gen:
        c.check("ismpcd received every message (msgs_rx)", gen.msgs_rx == len(sent), gen.msgs_rx, f"== {len(sent)}")
        c.check("ismpcd ticks", gen.ticks == len(good), gen.ticks, f"== {len(good)}")
        c.check("ismpcd kept running to the end (last status STOPPING)", gen.state == S.STATE_STOPPING,
                gen.state, f"== {S.STATE_STOPPING}")
    return c.done()


if __name__ == "__main__":
    sys.exit(main())
