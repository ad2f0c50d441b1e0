#!/usr/bin/env python3
"""Seeded file fuzzing of ismpc-plan (scenario files) and ismpc-qpsolve (QP files).

Each mutant is a shipped scenario (tools/scenarios/*.scn, its duration set to 1 s so that a run is
short) or QP fixture (tests/data/qp/*.qp) changed by one to three of: a number replaced by an
extreme (0, -1, 1e18, 1e308, 1e-308, nan, inf, 2^31, an empty token, ...), a byte flipped, a range
deleted, random bytes inserted, a line duplicated or dropped, the file cut short. The durations
are left alone: a long run is not a fault.

Asserted for every mutant, run under `timeout`:
  ismpc-plan     exit 0 (ran), 2 (bad input) or 3 (the run ended early) -- never 1 ("internal
                 error"), a signal or a hang; on exit 2 stderr names the file, on exit 3 the
                 --summary JSON says how the run ended ("end": infeasible, iteration cap, diverged)
  ismpc-qpsolve  exit 0 (solved), 1 (not solved: its documented verdict, with a 'status' line) or 2
                 (bad file) -- never a signal or a hang; on exit 2 stderr names the file
A failing mutant is kept in --out with the command and its output.

usage: fuzz_files.py --plan BIN --qpsolve BIN --src DIR --out DIR [--seed N] [--count N]
Exit 0 when every mutant passed, 1 otherwise.
"""

import argparse
import glob
import os
import random
import re
import shutil
import subprocess
import sys

EXTREMES = ["0", "-0", "-1", "1", "1e18", "-1e18", "1e308", "-1e308", "1e-308", "nan", "inf", "-inf",
            "2147483648", "4294967297", "-2147483649", "1e", "0x1p3", "", "1.5.5", "9" * 400]
NUMBER = re.compile(rb"(?<![A-Za-z_])[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?")


def mutate(data, rng, protect=()):
    """One to three mutations of data (bytes); numbers on lines starting with a key in protect
    are not replaced."""
    for _ in range(rng.randint(1, 3)):
        op = rng.randrange(7)
        if op <= 1:  # a number replaced, twice as likely as the rest
            spans = []
            for m in NUMBER.finditer(data):
                line_start = data.rfind(b"\n", 0, m.start()) + 1
                line = data[line_start:m.start()].lstrip()
                if any(line.startswith(k) for k in protect):
                    continue
                spans.append(m.span())
            if spans:
                a, b = rng.choice(spans)
                data = data[:a] + rng.choice(EXTREMES).encode() + data[b:]
        elif op == 2 and data:  # a byte flipped
            i = rng.randrange(len(data))
            data = data[:i] + bytes([data[i] ^ (1 << rng.randrange(8))]) + data[i + 1:]
        elif op == 3 and data:  # a range deleted
            i = rng.randrange(len(data))
            data = data[:i] + data[i + rng.randint(1, 40):]
        elif op == 4:  # random bytes inserted
            i = rng.randrange(len(data) + 1)
            data = data[:i] + bytes(rng.randrange(256) for _ in range(rng.randint(1, 12))) + data[i:]
        elif op == 5:  # a line duplicated or dropped
            lines = data.split(b"\n")
            i = rng.randrange(len(lines))
            if rng.random() < 0.5:
                lines.insert(i, lines[i])
            else:
                del lines[i]
            data = b"\n".join(lines)
        elif op == 6 and data:  # cut short
            data = data[:rng.randrange(len(data))]
    return data


def run(cmd, timeout):
    try:
        p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, timeout=timeout)
        return p.returncode, p.stdout.decode(errors="replace"), p.stderr.decode(errors="replace")
    except subprocess.TimeoutExpired as e:
        return "timeout", (e.stdout or b"").decode(errors="replace"), (e.stderr or b"").decode(errors="replace")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--plan", required=True)
    ap.add_argument("--qpsolve", required=True)
    ap.add_argument("--src", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--seed", type=int, default=15)
    ap.add_argument("--count", type=int, default=300, help="mutants of each kind")
    ap.add_argument("--timeout", type=float, default=20.0, help="s per run (x20 if ISMPC_SANITIZED=1)")
    args = ap.parse_args()
    timeout = args.timeout * (20 if os.environ.get("ISMPC_SANITIZED") == "1" else 1)
    shutil.rmtree(args.out, ignore_errors=True)
    os.makedirs(args.out)
    rng = random.Random(args.seed)

    scenarios = []
    for path in sorted(glob.glob(os.path.join(args.src, "tools", "scenarios", "*.scn"))):
        with open(path, "rb") as f:
            text = f.read()
        scenarios.append((os.path.basename(path), re.sub(rb"(?m)^(\s*duration\s*=\s*)\S+", rb"\g<1>1", text)))
    qps = []
    for path in sorted(glob.glob(os.path.join(args.src, "tests", "data", "qp", "*.qp"))):
        with open(path, "rb") as f:
            qps.append((os.path.basename(path), f.read()))
    if not scenarios or not qps:
        print(f"fuzz_files: no scenarios in {args.src}/tools/scenarios or no QP fixtures in "
              f"{args.src}/tests/data/qp", file=sys.stderr)
        return 2

    failures = []
    codes = {"plan": {}, "qpsolve": {}}
    work = os.path.join(args.out, "work")
    os.makedirs(work)
    for kind, bases, binary, allowed, named in (
            ("plan", scenarios, args.plan, (0, 2, 3), (2,)),
            ("qpsolve", qps, args.qpsolve, (0, 1, 2), (2,))):
        for i in range(args.count):
            name, base = bases[i % len(bases)]
            data = mutate(base, rng, protect=(b"duration",))
            path = os.path.join(work, f"{kind}_{i:04d}_{name}")
            with open(path, "wb") as f:
                f.write(data)
            cmd = [binary, path] + (["--summary"] if kind == "plan" else [])
            rc, out, err = run(cmd, timeout)
            codes[kind][rc] = codes[kind].get(rc, 0) + 1
            why = None
            if rc == "timeout":
                why = f"no answer within {timeout:g} s"
            elif rc not in allowed:
                why = f"exit {rc}" + (" (a signal)" if isinstance(rc, int) and rc < 0 else "")
            elif rc in named and path not in err:
                why = f"exit {rc} without naming the file"
            elif kind == "plan" and rc == 3 and '"end"' not in out:
                why = "exit 3 without the summary's verdict (\"end\")"
            elif kind == "qpsolve" and rc == 1 and "status" not in out:
                why = "exit 1 without a status line"
            if why:
                keep = os.path.join(args.out, os.path.basename(path))
                shutil.copy(path, keep)
                with open(keep + ".txt", "w") as f:
                    f.write(f"{' '.join(cmd)}\n{why}\n--- stdout\n{out[-2000:]}\n--- stderr\n{err[-2000:]}\n")
                failures.append((keep, why, err.strip().splitlines()[-1:] if err.strip() else ""))
            else:
                os.remove(path)
        print(f"fuzz_files: {kind}: {args.count} mutants (seed {args.seed}), exit codes "
              + ", ".join(f"{k}: {v}" for k, v in sorted(codes[kind].items(), key=str)), flush=True)
    for keep, why, last in failures[:20]:
        print(f"  FAIL {keep}: {why} {last}")
    print(f"fuzz_files: {'FAIL' if failures else 'ok'}: {len(failures)} of {2 * args.count} mutants failed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
