#!/usr/bin/env python3
"""DAQP (PyPI `daqp`, a dual active-set QP solver in C) on the IS-MPC QPs that
`ismpc-bench --dump-qp DIR` wrote, as an outside anchor for the project's own solvers.

Each QP (ismpc-qp 1, dense) is solved cold by DAQP, several times; its time is DAQP's own setup
and solve time (info["setup_time"] + info["solve_time"], the C solver without the Python call)
when it reports them, else the wall time of the call. Printed per run and kind of tick (feasible, pulled back, softened):
DAQP's median / p99 / max and verdicts, the structured solver's QP time of the same tick in the
closed loop (warm started, from DIR/index.csv) and the ratio DAQP / structured at the median and
at the worst. The structured time of a pulled-back or softened tick covers every solve of that
tick (the decision, the pullback, the soft problem); DAQP solves the dumped problem only (the
softened one on a softened tick). The dumping run's own times are disturbed by the writing, so
they are indicative; `make bench` prints undisturbed ones in section 4.

Usage: ismpc_daqp_bench.py DIR [--repeat N]
"""
import argparse
import csv
import os
import sys
import time

import numpy as np

try:
    import daqp
except ImportError:  # the anchor is optional: say so, do not fail the bench
    print("ismpc_daqp_bench: the Python package daqp is not installed (make deps): skipped")
    sys.exit(0)


def read_qp(path):
    """The dense problem of an ismpc-qp 1 file: H, f, Aeq, beq, A, lb, ub."""
    with open(path) as fh:
        tok = fh.read().split()
    if tok[:2] != ["ismpc-qp", "1"] or tok[2] != "dims":
        raise ValueError(f"{path}: not an ismpc-qp 1 file")
    n, meq, mi = int(tok[3]), int(tok[4]), int(tok[5])
    pos = 6
    out = {}
    for name, count in (("H", n * n), ("f", n), ("Aeq", meq * n), ("beq", meq), ("A", mi * n),
                        ("lb", mi), ("ub", mi)):
        if tok[pos] != name:
            raise ValueError(f"{path}: section {name} expected, found {tok[pos]}")
        out[name] = np.array([float(v) for v in tok[pos + 1:pos + 1 + count]])
        pos += 1 + count
    out["H"] = out["H"].reshape(n, n)
    out["Aeq"] = out["Aeq"].reshape(meq, n)
    out["A"] = out["A"].reshape(mi, n)
    return out


def solve_daqp(q, repeat):
    """Equalities as sense 5 rows; @return (best time us, exit flag)."""
    A = np.vstack([q["Aeq"], q["A"]])
    bu = np.concatenate([q["beq"], q["ub"]])
    bl = np.concatenate([q["beq"], q["lb"]])
    bu = np.where(np.isinf(bu), 1e30, bu)
    bl = np.where(np.isinf(bl), -1e30, bl)
    sense = np.concatenate([np.full(len(q["beq"]), 5), np.zeros(len(q["lb"]))]).astype(np.int32)
    H = np.ascontiguousarray(q["H"])
    f = np.ascontiguousarray(q["f"])
    A = np.ascontiguousarray(A)
    best, flag = None, None
    for _ in range(repeat):
        t0 = time.perf_counter()
        x, fval, flag, info = daqp.solve(H, f, A, bu, bl, sense)
        wall = (time.perf_counter() - t0) * 1e6
        t = None
        if isinstance(info, dict) and info.get("solve_time") is not None:
            t = (info["solve_time"] + info.get("setup_time", 0.0)) * 1e6  # a new QP: both
        t = t if t is not None and t > 0 else wall
        best = t if best is None else min(best, t)
    return best, flag


def pct(v, q):
    return float(np.percentile(np.array(v), q)) if v else 0.0


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("dir")
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()
    index = os.path.join(args.dir, "index.csv")
    if not os.path.exists(index):
        print(f"ismpc_daqp_bench: no {index} (ismpc-bench --dump-qp DIR first)")
        return 1
    groups = {}
    with open(index) as fh:
        for row in csv.DictReader(fh):
            q = read_qp(os.path.join(args.dir, row["file"]))
            t, flag = solve_daqp(q, args.repeat)
            g = groups.setdefault((row["run"], row["kind"]), {"daqp": [], "ours": [], "flags": {}})
            g["daqp"].append(t)
            g["ours"].append(float(row["qp_us"]))
            g["flags"][flag] = g["flags"].get(flag, 0) + 1
    print(f"DAQP on the dumped QPs (cold: setup + solve, best of {args.repeat}), against the structured solver's time of the same tick "
          "(warm, in the loop); us")
    print(f"{'run: ticks':40s} {'QPs':>4s} {'daqp p50':>9s} {'p99':>8s} {'max':>8s}  "
          f"{'ours p50':>9s} {'p99':>8s} {'max':>8s}  {'x p50':>6s} {'x max':>6s}  daqp exit flags")
    for (run, kind), g in groups.items():
        d, o = g["daqp"], g["ours"]
        print(f"{run + ': ' + kind:40s} {len(d):4d} {pct(d, 50):9.1f} {pct(d, 99):8.1f} {max(d):8.1f}  "
              f"{pct(o, 50):9.1f} {pct(o, 99):8.1f} {max(o):8.1f}  {pct(d, 50) / max(pct(o, 50), 1e-9):6.1f} "
              f"{max(d) / max(max(o), 1e-9):6.1f}  {g['flags']}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
