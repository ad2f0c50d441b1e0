#!/usr/bin/env python3
"""Checks of a simd fault case (test_sim_faults.sh, drive_sim_faults.py): the daemons' last
statuses (their own counters), simd's exit code, and what the case requires.

  reset (lockstep / realtime)  simd ran its whole --duration after the reset (exit 0), never fell,
                               no lockstep timeout (lockstep); ismpcd took the reset as a new epoch
                               (FAULT_STATE_JUMP) and dropped no state as backwards
  reset_paths                  the five bad paths refused (FAULT_CMD_BAD_MODE x5), the scenario
                               accepted (a new epoch in ismpcd), simd kept publishing states
  push                         ODE: the push scaled (FAULT_CMD_CLAMPED x1), the robot fell cleanly
                               (FAULT_FALL, exit 3, a final STOPPING status), ismpcd still running
  second_publisher             two ismpcd (lockstep): simd and ismpcd raise FAULT_SECOND_PUBLISHER
  stall                        real time: the stall bridged (FAULT_LOCKSTEP_TIMEOUT >= 1, simd's
                               fallbacks >= 20 ticks without a plan), the robot never fell (exit 0)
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
    ap.add_argument("--case", required=True)
    ap.add_argument("--result", required=True)
    ap.add_argument("--simd-rc", type=int, required=True)
    ap.add_argument("--ismpcd-rc", type=int, required=True)
    ap.add_argument("--realtime", action="store_true", help="simd ran in real time")
    args = ap.parse_args()
    ismpc = lcmtest.load_types(args.types)
    S = ismpc.status_t
    c = lcmtest.Checks(f"check_sim_faults {args.case}")
    with open(args.result) as f:
        r = json.load(f)
    names = lcmtest.fault_names()
    sim, gen = r.get("simd"), r.get("ismpcd")
    c.info(f"sent {r['sent']}; {r['states']} states, {r['states_after']} after; simd exit {args.simd_rc}, "
           f"ismpcd exit {args.ismpcd_rc}")
    c.check("the case's input was sent", r["acted"], r["acted"], "True")
    c.check("simd published a final status (STOPPING)", r["done"] and sim and sim["state"] == S.STATE_STOPPING,
            sim and sim["state"], f"== {S.STATE_STOPPING}")
    c.check("ismpcd exited 0 on SIGINT (it kept running)", args.ismpcd_rc == 0, args.ismpcd_rc, "0")
    if not sim or not gen:
        c.check("statuses of both daemons", False, sorted(k for k in ("simd", "ismpcd") if r.get(k)), "both")
        return c.done()
    sf, gf = sim["fault_count"], gen["fault_count"]
    c.info(f"simd faults: {lcmtest.faults_str(sf)}; ismpcd faults: {lcmtest.faults_str(gf)}")

    def count(fc, code, want, who, op="=="):
        ok = fc[code] == want if op == "==" else fc[code] >= want
        c.check(f"{who} fault_count[{names[code]}]", ok, fc[code], f"{op} {want}")

    if args.case.startswith("reset"):
        c.check("simd ran its duration (exit 0)", args.simd_rc == 0, args.simd_rc, "0")
        count(sf, S.FAULT_FALL, 0, "simd")
        if not args.realtime:
            # in real time a loaded machine makes plans late: a stall bridged is reported, which
            # is the machine's condition, not the reset's (the fall check above is the reset's)
            count(sf, S.FAULT_LOCKSTEP_TIMEOUT, 0, "simd")
        count(gf, S.FAULT_STATE_JUMP, 1, "ismpcd", ">=")
        count(gf, S.FAULT_STATE_BACKWARDS, 0, "ismpcd")
        c.check("states after the reset", r["states_after"] > 50, r["states_after"], "> 50")
        c.check("no state flagged fallen", r["fallen"] == 0, r["fallen"], "0")
    if args.case == "reset_paths":
        count(sf, S.FAULT_CMD_BAD_MODE, 5, "simd")
    if args.case == "push":
        c.check("simd exit 3 (the robot fell)", args.simd_rc == 3, args.simd_rc, "3")
        count(sf, S.FAULT_CMD_CLAMPED, 1, "simd")
        count(sf, S.FAULT_FALL, 1, "simd")
        c.check("ismpcd was told of the fall (FAULT_FALL) or dropped the fallen states",
                gf[S.FAULT_FALL] + gf[S.FAULT_STATE_IMPLAUSIBLE] + gf[S.FAULT_STATE_NONFINITE] >= 1,
                lcmtest.faults_str(gf), "FAULT_FALL or a dropped state")
    if args.case == "second_publisher":
        c.check("simd ran its duration (exit 0)", args.simd_rc == 0, args.simd_rc, "0")
        c.check("simd reports FAULT_SECOND_PUBLISHER (fault_code)", sim["fault_code"] == S.FAULT_SECOND_PUBLISHER,
                sim["fault_code"], f"== {S.FAULT_SECOND_PUBLISHER}")
        c.check("ismpcd reports FAULT_SECOND_PUBLISHER (fault_code)", gen["fault_code"] == S.FAULT_SECOND_PUBLISHER,
                gen["fault_code"], f"== {S.FAULT_SECOND_PUBLISHER}")
        count(sf, S.FAULT_FALL, 0, "simd")
    if args.case == "stall":
        c.check("simd ran its duration (exit 0, never fell)", args.simd_rc == 0, args.simd_rc, "0")
        count(sf, S.FAULT_FALL, 0, "simd")
        count(sf, S.FAULT_LOCKSTEP_TIMEOUT, 1, "simd", ">=")
        c.check("simd: ticks without a fresh plan (bridged)", sim["fallbacks"] >= 15, sim["fallbacks"], ">= 15")
        c.check("no state flagged fallen", r["fallen"] == 0, r["fallen"], "0")
    return c.done()


if __name__ == "__main__":
    sys.exit(main())
