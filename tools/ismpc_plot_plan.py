#!/usr/bin/env python3
"""Plot one ismpc-plan run as a PNG, in the style of Figs. 8-14 of Scianca et al. (T-RO 2020).

Panels, top to bottom:
  1. top view: footsteps as their ZMP admissible regions (left magenta, right cyan),
     ZMP path, CoM path, DCM path; a red X where the run ended if the last QP failed;
  2. x against t: CoM, ZMP and the ZMP bounds;
  3. y against t: likewise;
  4. DCM x and y against t with their feasibility intervals, where available: the exact
     interval of the sampled QP (shaded) and the continuous-time bounds (26) (dashed, Fig. 12).

Inputs are the two CSV files written by ismpc-plan (columns are looked up by name, so
extra columns are fine). On any input error the script prints one message on stderr,
exits with status 2 and writes no output file: the PNG is rendered into a temporary
file next to OUT and renamed over it only on success.
"""

import argparse
import csv
import os
import sys
import tempfile

try:
    import numpy as np
    from matplotlib.figure import Figure  # Agg canvas, no display, no pyplot state
    from matplotlib.patches import Polygon
except ImportError as exc:
    sys.stderr.write(f"ismpc_plot_plan.py: error: {exc}; this tool needs numpy and matplotlib\n")
    sys.exit(2)

EXIT_INPUT_ERROR = 2

TRAJ_NUMERIC_COLUMNS = (
    "t", "com_x", "com_y", "zmp_x", "zmp_y", "dcm_x", "dcm_y",
    "zmp_lo_x", "zmp_hi_x", "zmp_lo_y", "zmp_hi_y",
    "xu_lo_x", "xu_hi_x", "xu_lo_y", "xu_hi_y",
)
TRAJ_TEXT_COLUMNS = ("qp_status",)
# velocity-command runs: the template robot (2) and the CoM velocity (Figs. 16 and 18)
TRAJ_OPTIONAL_COLUMNS = ("template_x", "template_y", "template_theta", "com_vx", "com_vy",
                         # the bounds (26) of the run's tail (Fig. 12), where they apply
                         "b26_lo_x", "b26_hi_x", "b26_lo_y", "b26_hi_y")
FOOT_NUMERIC_COLUMNS = ("index", "x", "y", "theta", "t_land")
FOOT_TEXT_COLUMNS = ("foot",)
FOOT_NAMES = ("L", "R")

# qp_status words after which the run is considered to have ended normally
QP_STATUS_OK = ("solved", "fallback")

LEFT_FOOT_COLOR = "magenta"
RIGHT_FOOT_COLOR = "cyan"
ZMP_COLOR = "blue"
COM_COLOR = "red"
DCM_COLOR = "grey"
DCM_X_COLOR = "tab:green"
DCM_Y_COLOR = "tab:purple"

FIGURE_SIZE_IN = (10, 11)
FIGURE_DPI = 110


class InputError(Exception):
    """A problem with the command-line inputs; the message is shown to the user as is."""


def read_table(path, numeric_columns, text_columns, choices=None, optional_numeric=()):
    """Read the named columns of a CSV file with a header line.

    Returns a dict: column name -> numpy array (numeric columns, float; 'nan' and 'inf'
    accepted) or list of str (text columns), plus "_line" -> the file line of each row.
    choices maps a text column to the tuple of values it may take. optional_numeric columns
    are read when the header has them (older files and explicit-footstep runs may not).
    """
    choices = choices or {}
    wanted = tuple(numeric_columns) + tuple(text_columns)
    values = {name: [] for name in wanted}
    lines = []
    try:
        with open(path, newline="", encoding="utf-8") as stream:
            reader = csv.reader(stream)
            header = next(reader, None)
            if header is None:
                raise InputError(f"{path}: empty file, expected a header line")
            header = [name.strip() for name in header]
            missing = [name for name in wanted if name not in header]
            if missing:
                raise InputError(f"{path}: missing column(s): {', '.join(missing)}")
            present = tuple(name for name in optional_numeric if name in header)
            numeric_columns = tuple(numeric_columns) + present
            wanted = wanted + present
            values.update({name: [] for name in present})
            position = {name: header.index(name) for name in wanted}
            for row in reader:
                if not any(cell.strip() for cell in row):
                    continue  # blank line, e.g. a trailing newline
                line = reader.line_num
                if len(row) != len(header):
                    raise InputError(f"{path}: line {line}: {len(row)} fields, "
                                     f"but the header has {len(header)}")
                for name in numeric_columns:
                    cell = row[position[name]].strip()
                    try:
                        values[name].append(float(cell))
                    except ValueError:
                        raise InputError(f"{path}: line {line}, column {name}: "
                                         f"not a number: {cell!r}") from None
                for name in text_columns:
                    cell = row[position[name]].strip()
                    if name in choices and cell not in choices[name]:
                        raise InputError(f"{path}: line {line}, column {name}: {cell!r} "
                                         f"is not one of {', '.join(choices[name])}")
                    values[name].append(cell)
                lines.append(line)
    except OSError as exc:
        raise InputError(f"{path}: cannot read: {exc.strerror or exc}") from None
    except UnicodeDecodeError:
        raise InputError(f"{path}: not a UTF-8 text file") from None
    except csv.Error as exc:
        raise InputError(f"{path}: malformed CSV: {exc}") from None

    table = {name: np.array(values[name], dtype=float) for name in numeric_columns}
    table.update({name: values[name] for name in text_columns})
    table["_line"] = lines
    return table


def require_finite(path, table, columns):
    """Raise InputError naming the first row where one of columns is nan or inf."""
    for name in columns:
        bad = np.flatnonzero(~np.isfinite(table[name]))
        if bad.size:
            raise InputError(f"{path}: line {table['_line'][bad[0]]}, column {name}: "
                             f"must be finite, got {table[name][bad[0]]}")


def read_inputs(traj_path, foot_path):
    traj = read_table(traj_path, TRAJ_NUMERIC_COLUMNS, TRAJ_TEXT_COLUMNS,
                      optional_numeric=TRAJ_OPTIONAL_COLUMNS)
    if len(traj["t"]) == 0:
        raise InputError(f"{traj_path}: empty trajectory (a header but no rows)")
    require_finite(traj_path, traj, ("t",))
    steps = read_table(foot_path, FOOT_NUMERIC_COLUMNS, FOOT_TEXT_COLUMNS,
                       choices={"foot": FOOT_NAMES})
    require_finite(foot_path, steps, ("x", "y", "theta"))
    return traj, steps


def finite_or_nan(values):
    """inf would wreck the axis limits; drawn as a gap like nan."""
    return np.where(np.isfinite(values), values, np.nan)


def footstep_corners(x, y, theta, dzx, dzy):
    """Corners of a dzx x dzy rectangle centred at (x, y), rotated by theta."""
    local = np.array([[-dzx, -dzy], [dzx, -dzy], [dzx, dzy], [-dzx, dzy]]) / 2.0
    rotation = np.array([[np.cos(theta), -np.sin(theta)], [np.sin(theta), np.cos(theta)]])
    return local @ rotation.T + np.array([x, y])


def run_failed(traj):
    return traj["qp_status"][-1] not in QP_STATUS_OK


def draw_top_view(ax, traj, steps, dzx, dzy):
    labelled = set()
    for i, foot in enumerate(steps["foot"]):
        color = LEFT_FOOT_COLOR if foot == "L" else RIGHT_FOOT_COLOR
        label = None
        if foot not in labelled:
            labelled.add(foot)
            label = ("left" if foot == "L" else "right") + " footstep (ZMP region)"
        corners = footstep_corners(steps["x"][i], steps["y"][i], steps["theta"][i], dzx, dzy)
        ax.add_patch(Polygon(corners, closed=True, facecolor=color, edgecolor=color,
                             alpha=0.35, linewidth=1.2, label=label))
        ax.annotate(f"{steps['index'][i]:g}", (steps["x"][i], steps["y"][i]),
                    fontsize=7, ha="center", va="center", color="0.3")

    if has_template(traj):
        ax.plot(finite_or_nan(traj["template_x"]), finite_or_nan(traj["template_y"]),
                color="black", linewidth=0.8, label="template path (2)")
    ax.plot(finite_or_nan(traj["dcm_x"]), finite_or_nan(traj["dcm_y"]), color=DCM_COLOR,
            linestyle="--", linewidth=0.8, label="DCM")
    ax.plot(finite_or_nan(traj["zmp_x"]), finite_or_nan(traj["zmp_y"]), color=ZMP_COLOR,
            linewidth=1.4, label="ZMP")
    ax.plot(finite_or_nan(traj["com_x"]), finite_or_nan(traj["com_y"]), color=COM_COLOR,
            linewidth=1.4, label="CoM")
    if run_failed(traj):
        ax.plot(traj["com_x"][-1], traj["com_y"][-1], "x", color="red", markersize=14,
                markeredgewidth=3,
                label=f"run ended: {traj['qp_status'][-1]} at t = {traj['t'][-1]:.3f} s")

    ax.set_aspect("equal", adjustable="datalim")
    ax.autoscale_view()
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title("top view")
    ax.grid(True, linewidth=0.3)
    # below the axes: inside, it would hide footsteps
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.15), ncol=4, fontsize=8)


def draw_band(ax, t, lo, hi, color, label):
    """Shade [lo, hi] where both ends are finite; returns False if nowhere."""
    available = np.isfinite(lo) & np.isfinite(hi)
    if not available.any():
        return False
    ax.fill_between(t, np.where(available, lo, 0.0), np.where(available, hi, 0.0),
                    where=available, color=color, alpha=0.15, linewidth=0, label=label)
    ax.plot(t, finite_or_nan(lo), color=color, linewidth=0.5, alpha=0.7)
    ax.plot(t, finite_or_nan(hi), color=color, linewidth=0.5, alpha=0.7)
    return True


def mark_end(ax, traj):
    if run_failed(traj):
        ax.axvline(traj["t"][-1], color="red", linestyle=":", linewidth=1.2)


def draw_axis_against_time(ax, traj, axis):
    t = traj["t"]
    draw_band(ax, t, traj[f"zmp_lo_{axis}"], traj[f"zmp_hi_{axis}"], ZMP_COLOR,
              f"ZMP bounds {axis}")
    ax.plot(t, finite_or_nan(traj[f"zmp_{axis}"]), color=ZMP_COLOR, linewidth=1.2,
            label=f"ZMP {axis}")
    ax.plot(t, finite_or_nan(traj[f"com_{axis}"]), color=COM_COLOR, linewidth=1.2,
            label=f"CoM {axis}")
    mark_end(ax, traj)
    ax.set_ylabel(f"{axis} [m]")
    ax.grid(True, linewidth=0.3)
    ax.legend(loc="best", fontsize=8)


def draw_dcm(ax, traj):
    t = traj["t"]
    for axis, color in (("x", DCM_X_COLOR), ("y", DCM_Y_COLOR)):
        draw_band(ax, t, traj[f"xu_lo_{axis}"], traj[f"xu_hi_{axis}"], color,
                  f"DCM feasibility interval {axis}")
        lo26, hi26 = traj.get(f"b26_lo_{axis}"), traj.get(f"b26_hi_{axis}")
        if lo26 is not None and hi26 is not None and np.isfinite(lo26).any():
            ax.plot(t, finite_or_nan(lo26), color=color, linewidth=0.9, linestyle="--",
                    label=f"bounds (26) {axis}")
            ax.plot(t, finite_or_nan(hi26), color=color, linewidth=0.9, linestyle="--")
        ax.plot(t, finite_or_nan(traj[f"dcm_{axis}"]), color=color, linewidth=1.2,
                label=f"DCM {axis}")
    mark_end(ax, traj)
    ax.set_ylabel("DCM [m]")
    ax.set_xlabel("t [s]")
    ax.grid(True, linewidth=0.3)
    ax.legend(loc="best", fontsize=8)


def has_template(traj):
    return "template_x" in traj and np.isfinite(traj["template_x"]).any()


def draw_sagittal_velocity(ax, traj):
    """CoM velocity along the template robot's heading (the sagittal velocity of Figs. 16, 18)."""
    t = traj["t"]
    theta = traj["template_theta"]
    v = np.cos(theta) * traj["com_vx"] + np.sin(theta) * traj["com_vy"]
    ax.plot(t, finite_or_nan(v), color=COM_COLOR, linewidth=1.2, label="CoM sagittal velocity")
    mark_end(ax, traj)
    ax.set_ylabel("v [m/s]")
    ax.set_xlabel("t [s]")
    ax.grid(True, linewidth=0.3)
    ax.legend(loc="best", fontsize=8)


def render(traj, steps, dzx, dzy, title):
    # constrained layout makes room for the suptitle and the legend below the top view
    sagittal = has_template(traj) and "com_vx" in traj and "com_vy" in traj
    fig = Figure(figsize=(FIGURE_SIZE_IN[0], FIGURE_SIZE_IN[1] + (2 if sagittal else 0)),
                 dpi=FIGURE_DPI, layout="constrained")
    grid = fig.add_gridspec(5 if sagittal else 4, 1,
                            height_ratios=(1.6, 1, 1, 1, 1) if sagittal else (1.6, 1, 1, 1))
    top = fig.add_subplot(grid[0])
    ax_x = fig.add_subplot(grid[1])
    ax_y = fig.add_subplot(grid[2], sharex=ax_x)
    ax_dcm = fig.add_subplot(grid[3], sharex=ax_x)
    draw_top_view(top, traj, steps, dzx, dzy)
    draw_axis_against_time(ax_x, traj, "x")
    draw_axis_against_time(ax_y, traj, "y")
    draw_dcm(ax_dcm, traj)
    if sagittal:
        ax_dcm.set_xlabel("")
        draw_sagittal_velocity(fig.add_subplot(grid[4], sharex=ax_x), traj)
    fig.suptitle(title)
    return fig


def save_atomically(fig, out_path):
    """Write the PNG next to out_path under a hidden name, then rename it into place."""
    directory = os.path.dirname(os.path.abspath(out_path))
    try:
        fd, tmp_path = tempfile.mkstemp(prefix="." + os.path.basename(out_path) + ".",
                                        suffix=".tmp", dir=directory)
    except OSError as exc:
        raise InputError(f"{out_path}: cannot write: {exc.strerror or exc}") from None
    try:
        with os.fdopen(fd, "wb") as stream:
            fig.savefig(stream, format="png", dpi=FIGURE_DPI)
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp_path, 0o666 & ~umask)  # mkstemp makes it 0600
        os.replace(tmp_path, out_path)
    except BaseException as exc:
        os.unlink(tmp_path)
        if isinstance(exc, OSError):
            raise InputError(f"{out_path}: cannot write: {exc.strerror or exc}") from None
        raise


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
        description="Plot an ismpc-plan run (trajectory and footsteps CSV) as a PNG.")
    parser.add_argument("--traj", required=True, metavar="TRAJ.csv",
                        help="trajectory CSV written by ismpc-plan")
    parser.add_argument("--footsteps", required=True, metavar="FOOT.csv",
                        help="footsteps CSV written by ismpc-plan")
    parser.add_argument("--out", required=True, metavar="OUT.png", help="PNG to write")
    parser.add_argument("--dzx", type=positive_length, default=0.04,
                        help="ZMP region size along the foot x axis [m] (default 0.04)")
    parser.add_argument("--dzy", type=positive_length, default=0.04,
                        help="ZMP region size along the foot y axis [m] (default 0.04)")
    parser.add_argument("--title", help="figure title (default: the trajectory file name)")
    return parser.parse_args(argv)


def main(argv=None):
    args = parse_args(argv)
    title = args.title if args.title is not None else os.path.basename(args.traj)
    try:
        traj, steps = read_inputs(args.traj, args.footsteps)
        fig = render(traj, steps, args.dzx, args.dzy, title)
        save_atomically(fig, args.out)
    except InputError as exc:
        sys.stderr.write(f"ismpc_plot_plan.py: error: {exc}\n")
        return EXIT_INPUT_ERROR
    return 0


if __name__ == "__main__":
    sys.exit(main())
