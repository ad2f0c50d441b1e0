"""Shared helpers of the daemon tests (tests/daemons/*.py).

- Types: the `ismpc` package lcm-gen wrote into the build tree (--types DIR), imported by
  load_types().
- The bus: bus_url() is LCM_DEFAULT_URL (set by tools/netns-run; refused when missing, so that
  nothing here ever talks on the host's network) with a larger receive buffer, because the
  lockstep runs publish thousands of messages a second.
- Logs: Log reads an LCM log file (ismpc-record, lcm-logger), decodes every ISMPC_* channel with its type and counts
  what does not decode.
- Checks: Checks.check() prints one line per assertion, with the measured value and the bound,
  and Checks.done() gives the exit status (0 all passed, 1 some failed).
"""

import collections
import os
import sys

import lcm

RECV_BUF = 4194304  # bytes, net.core.rmem_max on the test machine; the kernel caps larger asks

_ismpc = None


def load_types(types_dir):
    """Import the generated ismpc package from types_dir and return it."""
    global _ismpc
    if not os.path.isfile(os.path.join(types_dir, "ismpc", "__init__.py")):
        sys.exit(f"lcmtest: --types {types_dir}: no generated 'ismpc' package (build first)")
    sys.path.insert(0, types_dir)
    import ismpc  # noqa: E402 (the path is only known now)

    _ismpc = ismpc
    return ismpc


def bus_url():
    """LCM_DEFAULT_URL with a receive buffer large enough for a lockstep run."""
    url = os.environ.get("LCM_DEFAULT_URL", "")
    if not url.startswith("udpm://"):
        sys.exit("lcmtest: LCM_DEFAULT_URL is not a udpm URL: run inside tools/netns-run")
    return url + ("&" if "?" in url else "?") + f"recv_buf_size={RECV_BUF}"


def channel_types(prefix="ISMPC_"):
    """Channel name -> type class, for the channels of the project."""
    m = _ismpc
    return {
        prefix + "STATE": m.robot_state_t,
        prefix + "PLAN": m.plan_t,
        prefix + "GAIT_CMD": m.gait_command_t,
        prefix + "SIM_CMD": m.sim_command_t,
        prefix + "STATUS_ISMPCD": m.status_t,
        prefix + "STATUS_SIMD": m.status_t,
    }


class Event:
    """One logged message: log order, receive time (us, wall), channel, decoded message or None."""

    __slots__ = ("num", "wall_us", "channel", "msg", "size")

    def __init__(self, num, wall_us, channel, msg, size):
        self.num, self.wall_us, self.channel, self.msg, self.size = num, wall_us, channel, msg, size


class Log:
    """An LCM log file, decoded.

    events: every event of an ISMPC_* channel in log order; by_channel[ch]: the decoded ones;
    undecodable[ch]: how many did not decode (msg None in events); unknown: other channels.
    """

    def __init__(self, path, prefix="ISMPC_"):
        self.path = path
        self.prefix = prefix
        types = channel_types(prefix)
        self.events = []
        self.by_channel = {ch: [] for ch in types}
        self.undecodable = {ch: 0 for ch in types}
        self.unknown = {}
        if not os.path.isfile(path) or os.path.getsize(path) == 0:
            raise SystemExit(f"lcmtest: {path}: no log (was the recorder running?)")
        for ev in lcm.EventLog(path, "r"):
            t = types.get(ev.channel)
            if t is None:
                self.unknown[ev.channel] = self.unknown.get(ev.channel, 0) + 1
                continue
            try:
                msg = t.decode(ev.data)
            except Exception:  # ValueError on a bad fingerprint, struct.error when truncated
                msg = None
                self.undecodable[ev.channel] += 1
            self.events.append(Event(len(self.events), ev.timestamp, ev.channel, msg, len(ev.data)))
            if msg is not None:
                self.by_channel[ev.channel].append(msg)

    def ch(self, suffix):
        return self.by_channel[self.prefix + suffix]

    def states(self):
        return self.ch("STATE")

    def plans(self):
        return self.ch("PLAN")

    def statuses(self, daemon):
        return self.ch("STATUS_" + daemon.upper())

    def last_status(self, daemon):
        st = self.statuses(daemon)
        return st[-1] if st else None


class Checks:
    """Assertions that say what they measured against which bound."""

    def __init__(self, name):
        self.name = name
        self.failed = []
        self.count = 0
        self.results = []  # every check as a dict (what, ok, measured, bound), for JSON reports

    def check(self, what, ok, measured, bound):
        self.count += 1
        self.results.append({"what": what, "ok": bool(ok), "measured": str(measured), "bound": str(bound)})
        print(f"  {'ok  ' if ok else 'FAIL'} {what}: measured {measured}; bound {bound}", flush=True)
        if not ok:
            self.failed.append(what)
        return ok

    def info(self, text):
        print(f"  info {text}", flush=True)

    def done(self):
        if self.failed:
            print(f"{self.name}: {len(self.failed)} of {self.count} checks FAILED: "
                  + "; ".join(self.failed), flush=True)
            return 1
        print(f"{self.name}: all {self.count} checks passed", flush=True)
        return 0


FAULT_NAMES = {}


def fault_names():
    """FAULT_* code -> name, from the generated status_t."""
    if not FAULT_NAMES:
        for k, v in vars(_ismpc.status_t).items():
            if k.startswith("FAULT_") and isinstance(v, int):
                FAULT_NAMES[v] = k
    return FAULT_NAMES


def faults_str(counts):
    """'FAULT_X 3, FAULT_Y 1' for the non-zero entries of a fault_count array."""
    names = fault_names()
    parts = [f"{names.get(i, i)} {n}" for i, n in enumerate(counts) if n]
    return ", ".join(parts) if parts else "none"


# ---- checks shared by the tests ---------------------------------------------------------------

def check_lockstep(c, log, allow_repeated=()):
    """Every state seq 0..N-1 answered by exactly one plan with that state_seq, plans in order.

    allow_repeated: state seqs that may be published more than once (simd's republication while
    it waits for a restarted ismpcd); every other seq must appear once. Nothing may be missing
    from the log: ismpc-record keeps every message (tests/daemons/test_record.sh).
    """
    seqs = [s.seq for s in log.states()]
    distinct = sorted(set(seqs))
    answers = [p.state_seq for p in log.plans()]
    n = distinct[-1] + 1 if distinct else 0
    lost_states = n - len(distinct)
    counts = collections.Counter(answers)
    c.check("states are seq 0..N-1 without gaps", distinct[:1] == [0] and lost_states == 0,
            f"N = {n}, first {distinct[:1]}, last {distinct[-1:]}, {lost_states} missing",
            "contiguous from 0, <= 0 missing")
    repeated = sorted(q for q, k in collections.Counter(seqs).items() if k > 1)
    unexpected = [q for q in repeated if q not in allow_repeated]
    c.check("no state published twice (except as expected)", not unexpected,
            f"repeated {repeated[:10]}", f"only {list(allow_repeated)}")
    missing = [q for q in range(n) if counts.get(q, 0) == 0]
    double = [q for q in distinct if counts.get(q, 0) > 1]
    stray = sorted(q for q in counts if q not in set(distinct))
    c.check("every state answered by a plan", not missing,
            f"{len(missing)} unanswered {missing[:10]}", "<= 0")
    c.check("no state answered twice", not double, f"{len(double)} answered twice {double[:10]}", "0")
    c.check("no plan answers a state that was not published", not stray,
            f"{len(stray)} stray {stray[:10]}", "0")
    in_order = all(b == a + 1 for a, b in zip(answers, answers[1:])) and answers[:1] == [0]
    c.check("plans in state order", in_order, f"{len(answers)} plans", "state_seq 0, 1, 2, ...")
    return n


def check_decodes(c, log, expected=None):
    """Nothing undecodable in the log except `expected` (channel -> count) and no foreign channel."""
    expected = expected or {}
    for ch, n in sorted(log.undecodable.items()):
        want = expected.get(ch, 0)
        c.check(f"undecodable messages on {ch}", n == want, n, f"== {want}")
    c.check("no other channel in the log", not log.unknown, log.unknown or "none", "none")


def check_never_fallen(c, log):
    fallen = [s.utime for s in log.states() if s.flags & _ismpc.robot_state_t.FLAG_FALLEN]
    c.check("the robot never fell (state flags)", not fallen,
            f"{len(fallen)} states FLAG_FALLEN" + (f", first at {fallen[0] * 1e-6:.3f} s" if fallen else ""),
            "0")


def check_qp_solved(c, log, allow_not_run_first=False, allow_deadline=False):
    """Every plan SOLVED; with allow_deadline, QP_DEADLINE too (the tick's budget ran out and it
    answered with the previous plan shifted on: the deadline guard of a real-time run)."""
    P = _ismpc.plan_t
    ok = (P.QP_SOLVED, P.QP_DEADLINE) if allow_deadline else (P.QP_SOLVED,)
    bad = [(p.state_seq, p.qp_status) for p in log.plans() if p.qp_status not in ok]
    fb = sum(1 for p in log.plans() if p.fallback)
    c.check("every plan's qp_status SOLVED", not bad, f"{len(bad)} not solved {bad[:5]}", "0")
    c.check("no plan used the soft fallback", fb == 0, fb, "0")


def check_final_faults(c, st, daemon, expected=None, dropped=0, exact=True, lost=0):
    """The daemon's last status: fault counts as expected (code -> count), msgs_dropped, msgs_lost
    (messages missing from their senders' seq; None: not checked)."""
    expected = expected or {}
    if not c.check(f"{daemon} published a status", st is not None, "yes" if st else "no status", "yes"):
        return
    names = fault_names()
    want = [expected.get(i, 0) for i in range(16)]
    got = list(st.fault_count)
    for code in sorted(set(expected) | {i for i, n in enumerate(got) if n}):
        if code == 0:
            continue
        ok = got[code] == want[code] if exact or code not in expected else got[code] >= want[code]
        c.check(f"{daemon} fault_count[{names.get(code, code)}]", ok, got[code],
                f"{'==' if exact else '>='} {want[code]}")
    if not any(got):
        c.check(f"{daemon} faults", True, "none", "none")
    c.check(f"{daemon} msgs_dropped", st.msgs_dropped == dropped, st.msgs_dropped, f"== {dropped}")
    if lost is not None:
        c.check(f"{daemon} msgs_lost", st.msgs_lost == lost, st.msgs_lost, f"== {lost}")


def state_at(log, t):
    """The first state at robot time >= t (s); the last one if none."""
    for s in log.states():
        if s.utime * 1e-6 >= t - 1e-9:
            return s
    return log.states()[-1]


def mean_vx(log, t0, t1):
    """Mean CoM velocity (x, y) over [t0, t1) robot time, from the displacement."""
    a, b = state_at(log, t0), state_at(log, t1)
    dt = (b.utime - a.utime) * 1e-6
    if dt <= 0:
        return float("nan"), float("nan")
    return (b.com_pos[0] - a.com_pos[0]) / dt, (b.com_pos[1] - a.com_pos[1]) / dt


def report_foot_jumps(c, log, limit=0.02):
    """KNOWN ISSUE, reported and not asserted: at each touchdown tick ismpcd's plan puts the
    landing foot back on its previous footstep for one tick (daemons/ismpcd/ismpcd_plan.c, the
    double-support branch of ismpcd_fill_plan() takes fp->step[0..1] of tick k for references
    that hold at k + 1). Counts foot reference moves > limit (m) between consecutive plans."""
    prev, jumps, worst = None, 0, 0.0
    for p in log.plans():
        if prev is not None:
            for a, b in ((prev.lfoot_pos, p.lfoot_pos), (prev.rfoot_pos, p.rfoot_pos)):
                d = ((a[0] - b[0]) ** 2 + (a[1] - b[1]) ** 2) ** 0.5
                if d > limit:
                    jumps += 1
                    worst = max(worst, d)
        prev = p
    c.info(f"KNOWN ISSUE (reported, not asserted): {jumps} foot reference jumps > {limit} m between "
           f"consecutive plans, largest {worst:.3f} m (one-tick glitch at each touchdown)")
