#!/usr/bin/env python3
"""Checks of a real-time run (test_timing.sh): ismpcd's tick times and deadline misses.

ismpcd counts a deadline miss when a tick ends more than one period after its release
(clock_nanosleep wake-up latency included) and publishes, every second, p50 / p99 / max of the
last 1024 ticks' execution times (status_t.tick_*_us); every plan carries its own tick_us too.
Bounds: deadline_misses == 0; the largest tick_max_us of all statuses (the windows overlap, so
together they cover the run) < period x ISMPC_TIMING_SCALE (default 1), x10 in the sanitizer
build (ISMPC_SANITIZED=1), where deadline misses are reported but not asserted: a sanitized tick
is several times slower and the period means nothing for it.
"""

import argparse
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import lcmtest  # noqa: E402

PERIOD_US = {"nao": 10000.0, "hrp4": 5000.0}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--types", required=True)
    ap.add_argument("--log", required=True)
    ap.add_argument("--robot", required=True, choices=sorted(PERIOD_US))
    ap.add_argument("--seconds", type=float, required=True)
    ap.add_argument("--guarded", action="store_true",
                    help="a tight --tick-budget: expect ticks answered by the deadline guard")
    args = ap.parse_args()
    ismpc = lcmtest.load_types(args.types)
    S = ismpc.status_t
    sanitized = os.environ.get("ISMPC_SANITIZED") == "1"
    scale = float(os.environ.get("ISMPC_TIMING_SCALE", "1")) * (10.0 if sanitized else 1.0)
    period = PERIOD_US[args.robot]
    c = lcmtest.Checks(f"check_timing ({args.robot}, {1e6 / period:.0f} Hz)")
    log = lcmtest.Log(args.log)
    gen = log.last_status("ismpcd")
    running = [s for s in log.statuses("ismpcd") if s.ticks > 0]
    plans = log.plans()
    if not c.check("ismpcd published statuses and plans", gen is not None and running and plans,
                   f"{len(running)} statuses while ticking, {len(plans)} plans", "> 0"):
        return c.done()
    c.check("ismpcd ran in real time at its rate", abs(gen.rate_hz - 1e6 / period) < 1e-6, gen.rate_hz,
            f"{1e6 / period:g} Hz")
    want_ticks = args.seconds * 1e6 / period
    c.check("ismpcd ticked for the whole run", gen.ticks >= 0.95 * want_ticks, gen.ticks,
            f">= 95 % of {want_ticks:.0f}")

    miss = gen.deadline_misses
    frac = miss / max(gen.ticks, 1)
    if sanitized:
        c.info(f"sanitizer build: deadline_misses {miss} of {gen.ticks} ticks ({100 * frac:.2f} %), "
               "reported, not asserted")
    else:
        c.check("no deadline miss (a tick ending more than a period after its release)", miss == 0,
                f"{miss} of {gen.ticks} ticks ({100 * frac:.2f} %)", "== 0")
    guarded = sum(1 for p in plans if p.qp_status == ismpc.plan_t.QP_DEADLINE)
    c.info(f"ticks answered by the deadline guard (QP_DEADLINE, the plan shifted on): {guarded}")
    if args.guarded:
        c.check("the deadline guard answered ticks", guarded > 0, guarded, "> 0")
    c.check("FAULT_DEADLINE counts the misses and the guarded ticks",
            gen.fault_count[S.FAULT_DEADLINE] == miss + guarded, gen.fault_count[S.FAULT_DEADLINE],
            f"== deadline_misses {miss} + guarded {guarded}")
    other = [i for i, n in enumerate(gen.fault_count) if n and i != S.FAULT_DEADLINE]
    c.check("ismpcd: no other fault", not other, lcmtest.faults_str(gen.fault_count), "FAULT_DEADLINE only")
    tick_max = max(s.tick_max_us for s in running)
    c.check("tick_max_us over the run (max of the status windows)", tick_max < period * scale,
            f"{tick_max:.0f} us", f"< period x {scale:g} = {period * scale:.0f} us")
    t = np.array([p.tick_us for p in plans])
    q = np.array([p.qp_iterations for p in plans])
    c.info(f"ismpcd tick_us over {len(t)} plans: p50 {np.percentile(t, 50):.0f} us, p99 "
           f"{np.percentile(t, 99):.0f} us, max {t.max():.0f} us; last status window: p50 "
           f"{gen.tick_p50_us:.0f}, p99 {gen.tick_p99_us:.0f}, max {gen.tick_max_us:.0f} us; "
           f"ticks over the period: {int((t > period).sum())}; QP iterations p50 {np.median(q):.0f}, "
           f"max {q.max()}")
    lcmtest.check_qp_solved(c, log, allow_deadline=True)
    lcmtest.check_never_fallen(c, log)
    sim = log.last_status("simd")
    if sim:
        c.info(f"simd: {sim.deadline_misses} deadline misses, {sim.fallbacks} ticks without a fresh plan, "
               f"of {sim.ticks}")
    return c.done()


if __name__ == "__main__":
    sys.exit(main())
