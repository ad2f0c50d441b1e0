#!/usr/bin/env python3
"""Plot an LCM log of a walk (ismpcd with a simulator or a robot) as three PNGs.

  OUT_top.png     top view: every distinct planned footstep as its sole rectangle at its last
                  planned pose (left magenta, right cyan), the measured and the planned CoM
                  path and the measured ZMP path;
  OUT_xy.png      x and y against time: measured and planned CoM, planned and measured ZMP;
                  the daemons' faults (from <prefix>STATUS_*) as dotted vertical lines;
  OUT_timing.png  histograms of the plans' tick_us and qp_us, p50 / p99 / max in the legend.

A footstep is identified by (foot, touchdown time rounded to 1 ms): the plans repeat the same
footstep every tick while its position adapts, and the last plan that holds it has its final pose.
The planned values are drawn at t_k + one control period (where they hold, see plan_t), the period
being the median spacing of the plans.

Reads <prefix>STATE (robot_state_t) and <prefix>PLAN (plan_t), both needed, and
<prefix>STATUS_* (status_t) if present, decoded with the Python types lcm-gen wrote into the
build tree (--types; default <repo>/build/release/lcmgen/python). On bad input (missing or
unreadable log, a needed channel missing, types not built, output not writable) one message goes
to stderr, the exit status is 2 and no PNG is written: all three are rendered to temporary files
next to their final names and renamed only when all of them are complete.
"""

import argparse
import os
import struct
import sys
import tempfile

PROG = "ismpc_plot.py"
EXIT_INPUT_ERROR = 2

try:
    import numpy as np
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib.figure import Figure  # no pyplot state
    from matplotlib.patches import Polygon
except ImportError as exc:
    sys.stderr.write(f"{PROG}: error: {exc}; this tool needs numpy and matplotlib "
                     "(the project venv: .venv/bin/python)\n")
    sys.exit(EXIT_INPUT_ERROR)

try:
    import lcm
except ImportError as exc:
    sys.stderr.write(f"{PROG}: error: {exc}; this tool needs the PyPI lcm package "
                     "(the project venv: .venv/bin/python)\n")
    sys.exit(EXIT_INPUT_ERROR)

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DEFAULT_TYPES = os.path.join(REPO, "build", "release", "lcmgen", "python")

FOOT_LEFT = 1  # plan_t.FOOT_*
FOOT_RIGHT = 2
LEFT_FOOT_COLOR = "magenta"
RIGHT_FOOT_COLOR = "cyan"
COM_COLOR = "red"
PLANNED_COM_COLOR = "darkorange"
ZMP_COLOR = "blue"
PLANNED_ZMP_COLOR = "tab:green"
FAULT_COLOR = "black"
TICK_COLOR = "tab:blue"
QP_COLOR = "tab:orange"
FIGURE_DPI = 110
HIST_BINS = 60


class InputError(Exception):
    """A problem with the inputs; the message is shown to the user as is."""


def load_types(types_dir):
    """Import the generated ismpc package from types_dir."""
    if not os.path.isfile(os.path.join(types_dir, "ismpc", "__init__.py")):
        raise InputError(f"--types {types_dir}: no generated 'ismpc' Python package there; "
                         "build the project first (make build), or give --types "
                         "<build>/lcmgen/python")
    sys.path.insert(0, types_dir)
    try:
        import ismpc  # noqa: F401 (the generated types)
        from ismpc import plan_t, robot_state_t, status_t
    except ImportError as exc:
        raise InputError(f"--types {types_dir}: cannot import the generated types: {exc}") from None
    return robot_state_t, plan_t, status_t


def read_log(path, prefix, types, types_dir):
    """Decode the state, plan and status channels of the log at path, in log order."""
    robot_state_t, plan_t, status_t = types
    ch_state, ch_plan, ch_status = prefix + "STATE", prefix + "PLAN", prefix + "STATUS_"
    if not os.path.exists(path):
        raise InputError(f"{path}: no such file")
    if not os.path.isfile(path):
        raise InputError(f"{path}: not a regular file")
    if not os.access(path, os.R_OK):
        raise InputError(f"{path}: not readable")
    states, plans, statuses = [], [], []
    channels, bad = {}, {}
    try:
        log = lcm.EventLog(path, "r")
    except (OSError, ValueError) as exc:
        raise InputError(f"{path}: cannot open as an LCM log: {exc}") from None
    try:
        for event in log:
            channel = event.channel
            channels[channel] = channels.get(channel, 0) + 1
            if channel == ch_state:
                kind, store = robot_state_t, states
            elif channel == ch_plan:
                kind, store = plan_t, plans
            elif channel.startswith(ch_status):
                kind, store = status_t, statuses
            else:
                continue
            try:
                msg = kind.decode(event.data)
            except (ValueError, struct.error, UnicodeDecodeError):  # fingerprint, short data
                bad[channel] = bad.get(channel, 0) + 1
                continue
            store.append((channel, msg) if store is statuses else msg)
    except (OSError, ValueError) as exc:
        raise InputError(f"{path}: cannot read the log: {exc}") from None
    finally:
        log.close()
    for channel, count in sorted(bad.items()):
        sys.stderr.write(f"{PROG}: warning: {path}: {count} undecodable message(s) on "
                         f"{channel} skipped\n")
    present = ", ".join(sorted(channels)) if channels else "none"
    for channel, found in ((ch_state, states), (ch_plan, plans)):
        if found:
            continue
        if bad.get(channel):
            raise InputError(f"{path}: none of the {bad[channel]} messages on channel {channel} "
                             f"decodes with the types in {types_dir} (built from other .lcm "
                             "files? give --types <build>/lcmgen/python)")
        raise InputError(f"{path}: no messages on channel {channel} "
                         f"(channels in the log: {present})")
    return states, plans, statuses


def robot_time(utime):
    return np.asarray(utime, dtype=float) / 1e6


def tick_period(plan_t_k):
    """Median spacing of the plans (0 for fewer than two)."""
    if len(plan_t_k) < 2:
        return 0.0
    steps = np.diff(plan_t_k)
    steps = steps[steps > 0]
    return float(np.median(steps)) if steps.size else 0.0


def collect(states, plans, statuses):
    """Arrays for the figures."""
    data = {
        "state_t": robot_time([s.utime for s in states]),
        "com": np.array([s.com_pos[:2] for s in states], dtype=float),
        "zmp": np.array([s.zmp[:2] for s in states], dtype=float),
        "plan_t": robot_time([p.utime for p in plans]),
        "plan_com": np.array([p.com_pos[:2] for p in plans], dtype=float),
        "plan_zmp": np.array([p.zmp[:2] for p in plans], dtype=float),
        "tick_us": np.array([p.tick_us for p in plans], dtype=float),
        "qp_us": np.array([p.qp_us for p in plans], dtype=float),
    }
    data["period"] = tick_period(data["plan_t"])
    # distinct footsteps, the last plan holding one gives its pose
    steps = {}
    for p in plans:
        for j in range(max(0, min(int(p.num_steps), len(p.step_foot)))):
            foot = int(p.step_foot[j])
            if foot not in (FOOT_LEFT, FOOT_RIGHT) or not np.isfinite(p.step_t_land[j]):
                continue
            key = (foot, int(round(p.step_t_land[j] * 1000.0)))
            steps[key] = (p.step_x[j], p.step_y[j], p.step_theta[j])
    data["footsteps"] = [(key[0], key[1] / 1000.0) + pose for key, pose in sorted(
        steps.items(), key=lambda item: (item[0][1], item[0][0]))]
    # fault events: a daemon's fault_count total went up
    faults, last_total = [], {}
    for channel, s in statuses:
        total = int(sum(s.fault_count))
        if total > last_total.get(channel, 0):
            faults.append((s.utime / 1e6, s.name or channel, int(s.fault_code)))
        last_total[channel] = total
    data["faults"] = faults
    return data


def finite(values):
    return np.where(np.isfinite(values), values, np.nan)


def sole_corners(x, y, theta, length, width):
    local = np.array([[-length, -width], [length, -width], [length, width], [-length, width]]) / 2
    rotation = np.array([[np.cos(theta), -np.sin(theta)], [np.sin(theta), np.cos(theta)]])
    return local @ rotation.T + np.array([x, y])


def render_top(data, sole, title):
    fig = Figure(figsize=(10, 7), dpi=FIGURE_DPI, layout="constrained")
    ax = fig.add_subplot(1, 1, 1)
    labelled = set()
    for foot, _t_land, x, y, theta in data["footsteps"]:
        if not (np.isfinite(x) and np.isfinite(y) and np.isfinite(theta)):
            continue
        color = LEFT_FOOT_COLOR if foot == FOOT_LEFT else RIGHT_FOOT_COLOR
        label = None
        if foot not in labelled:
            labelled.add(foot)
            label = ("left" if foot == FOOT_LEFT else "right") + " footstep (last planned pose)"
        ax.add_patch(Polygon(sole_corners(x, y, theta, sole[0], sole[1]), closed=True,
                             facecolor=color, edgecolor=color, alpha=0.35, linewidth=1.0,
                             label=label))
    ax.plot(finite(data["zmp"][:, 0]), finite(data["zmp"][:, 1]), color=ZMP_COLOR,
            linewidth=1.0, label="ZMP (measured)")
    ax.plot(finite(data["com"][:, 0]), finite(data["com"][:, 1]), color=COM_COLOR,
            linewidth=1.4, label="CoM (measured)")
    ax.plot(finite(data["plan_com"][:, 0]), finite(data["plan_com"][:, 1]),
            color=PLANNED_COM_COLOR, linestyle="--", linewidth=1.2, label="CoM (planned)")
    ax.set_aspect("equal", adjustable="datalim")
    ax.autoscale_view()
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title(f"{title}: top view, {len(data['footsteps'])} footsteps")
    ax.grid(True, linewidth=0.3)
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.12), ncol=3, fontsize=8)
    return fig


def render_xy(data, title):
    fig = Figure(figsize=(10, 7), dpi=FIGURE_DPI, layout="constrained")
    ax_x = fig.add_subplot(2, 1, 1)
    ax_y = fig.add_subplot(2, 1, 2, sharex=ax_x)
    t_plan = data["plan_t"] + data["period"]
    held = f" at t_k + {data['period'] * 1e3:.3g} ms" if data["period"] > 0 else ""
    for k, (ax, axis) in enumerate(((ax_x, "x"), (ax_y, "y"))):
        ax.plot(data["state_t"], finite(data["zmp"][:, k]), color=ZMP_COLOR, linewidth=0.9,
                label=f"ZMP {axis} (measured)")
        ax.plot(t_plan, finite(data["plan_zmp"][:, k]), color=PLANNED_ZMP_COLOR,
                linestyle="--", linewidth=1.0, label=f"ZMP {axis} (planned{held})")
        ax.plot(data["state_t"], finite(data["com"][:, k]), color=COM_COLOR, linewidth=1.3,
                label=f"CoM {axis} (measured)")
        ax.plot(t_plan, finite(data["plan_com"][:, k]), color=PLANNED_COM_COLOR,
                linestyle="--", linewidth=1.1, label=f"CoM {axis} (planned{held})")
        for i, (t, name, code) in enumerate(data["faults"]):
            ax.axvline(t, color=FAULT_COLOR, linestyle=":", linewidth=0.8,
                       label="fault (status)" if i == 0 else None)
            if k == 0:
                ax.annotate(f"{name} {code}", (t, 1.0), xycoords=("data", "axes fraction"),
                            fontsize=6, rotation=90, va="top", ha="right")
        ax.set_ylabel(f"{axis} [m]")
        ax.grid(True, linewidth=0.3)
        ax.legend(loc="best", fontsize=7)
    ax_y.set_xlabel("robot time t [s]")
    ax_x.set_title(f"{title}: CoM and ZMP against time")
    return fig


def percentiles(values):
    """p50, p99 (nearest rank) and max of the finite values, or None."""
    values = values[np.isfinite(values)]
    if values.size == 0:
        return None
    p50, p99 = np.percentile(values, [50, 99], method="inverted_cdf")
    return values, float(p50), float(p99), float(values.max())


def render_timing(data, title):
    fig = Figure(figsize=(10, 5), dpi=FIGURE_DPI, layout="constrained")
    ax = fig.add_subplot(1, 1, 1)
    stats = [(name, color, percentiles(data[name])) for name, color in
             (("tick_us", TICK_COLOR), ("qp_us", QP_COLOR))]
    stats = [s for s in stats if s[2] is not None]
    top = max((s[2][3] for s in stats), default=0.0)
    bins = np.linspace(0.0, top if top > 0 else 1.0, HIST_BINS + 1)
    for name, color, (values, p50, p99, vmax) in stats:
        ax.hist(values, bins=bins, color=color, alpha=0.55,
                label=f"{name}: p50 {p50:.1f}, p99 {p99:.1f}, max {vmax:.1f} us "
                      f"({values.size} plans)")
    if not stats:
        ax.text(0.5, 0.5, "no finite tick_us / qp_us in the plans", ha="center",
                transform=ax.transAxes)
    ax.set_xlabel("time [us]")
    ax.set_ylabel("plans")
    ax.set_title(f"{title}: gait generator tick and QP times")
    ax.grid(True, linewidth=0.3)
    if stats:
        ax.legend(loc="best", fontsize=8)
    return fig


def save_all(figures):
    """Render every (figure, path) to a temporary file next to path, then rename them all."""
    temps = []
    try:
        for fig, path in figures:
            directory = os.path.dirname(os.path.abspath(path))
            try:
                fd, tmp = tempfile.mkstemp(prefix="." + os.path.basename(path) + ".",
                                           suffix=".tmp", dir=directory)
            except OSError as exc:
                raise InputError(f"{path}: cannot write: {exc.strerror or exc}") from None
            temps.append(tmp)
            try:
                with os.fdopen(fd, "wb") as stream:
                    fig.savefig(stream, format="png", dpi=FIGURE_DPI)
            except OSError as exc:
                raise InputError(f"{path}: cannot write: {exc.strerror or exc}") from None
            umask = os.umask(0)
            os.umask(umask)
            os.chmod(tmp, 0o666 & ~umask)  # mkstemp makes it 0600
        for (fig, path), tmp in zip(figures, temps):
            try:
                os.replace(tmp, path)
            except OSError as exc:
                raise InputError(f"{path}: cannot rename into place: "
                                 f"{exc.strerror or exc}") from None
    finally:
        for tmp in temps:
            if os.path.exists(tmp):
                os.unlink(tmp)


def positive_length(text):
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None
    if not value > 0 or value == float("inf"):
        raise argparse.ArgumentTypeError(f"must be a positive length in m, got {text!r}")
    return value


def parse_args(argv):
    parser = argparse.ArgumentParser(
        prog=PROG,
        description="Plot an LCM log of a walk: OUT_top.png, OUT_xy.png, OUT_timing.png.",
        epilog="Exit: 0 written, 2 bad input (nothing written).")
    parser.add_argument("log", metavar="LOG", help="LCM log (ismpc-record or lcm-logger)")
    parser.add_argument("-o", "--out", required=True, metavar="OUT_PREFIX",
                        help="output prefix: writes OUT_PREFIX_{top,xy,timing}.png")
    parser.add_argument("--types", default=DEFAULT_TYPES, metavar="DIR",
                        help="generated Python types (default: %(default)s)")
    parser.add_argument("--channel-prefix", default="ISMPC_", metavar="P",
                        help="channel prefix (default ISMPC_)")
    parser.add_argument("--sole", nargs=2, type=positive_length, default=(0.1, 0.05),
                        metavar=("LENGTH", "WIDTH"),
                        help="sole rectangle in m (default 0.1 0.05)")
    parser.add_argument("--title", help="figure titles (default: the log's file name)")
    return parser.parse_args(argv)


def main(argv=None):
    args = parse_args(argv)
    title = args.title if args.title is not None else os.path.basename(args.log)
    outputs = [args.out + suffix for suffix in ("_top.png", "_xy.png", "_timing.png")]
    try:
        out_dir = os.path.dirname(os.path.abspath(outputs[0]))
        if not os.path.isdir(out_dir):
            raise InputError(f"-o {args.out}: directory {out_dir} does not exist")
        types = load_types(args.types)
        states, plans, statuses = read_log(args.log, args.channel_prefix, types, args.types)
        data = collect(states, plans, statuses)
        save_all([(render_top(data, args.sole, title), outputs[0]),
                  (render_xy(data, title), outputs[1]),
                  (render_timing(data, title), outputs[2])])
    except InputError as exc:
        sys.stderr.write(f"{PROG}: error: {exc}\n")
        return EXIT_INPUT_ERROR
    print(f"{PROG}: {len(states)} states, {len(plans)} plans, {len(data['footsteps'])} "
          f"footsteps, {len(statuses)} status messages -> {', '.join(outputs)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
