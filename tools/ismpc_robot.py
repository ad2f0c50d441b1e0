"""The robot's configuration, models/<robot>/*.conf, as the Python tools and checkers read it.

The same files ismpcd and simd load by default (daemons/common/ismpc_robot_conf.h): gait.conf
(overrides of the library's preset), robot.conf (sole size, command limits), ismpcd.conf and
stabilizer.conf. `key = value` lines, `#` comments.
"""

import os

SRC = os.path.abspath(os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
FILES = ("gait.conf", "robot.conf", "ismpcd.conf", "stabilizer.conf")
ROBOTS = ("nao", "hrp4")


def models_dir():
    """$ISMPC_MODELS_DIR if set, else the source tree's models/."""
    return os.environ.get("ISMPC_MODELS_DIR") or os.path.join(SRC, "models")


def read_conf(path):
    """[(key, value string, line number)] of a configuration file."""
    out = []
    with open(path) as f:
        for n, line in enumerate(f, 1):
            line = line.split("#", 1)[0].strip()
            if not line:
                continue
            if "=" not in line:
                raise ValueError(f"{path}:{n}: not a 'key = value' line")
            key, val = (x.strip() for x in line.split("=", 1))
            out.append((key, val, n))
    return out


def _number(v):
    try:
        return float(v)
    except ValueError:
        return v


def load(robot, models=None):
    """{file name: {key: value}} of the robot's configuration (numbers as float)."""
    if robot not in ROBOTS:
        raise ValueError(f"unknown robot '{robot}' ({' | '.join(ROBOTS)})")
    d = os.path.join(models or models_dir(), robot)
    return {f: {k: _number(v) for k, v, _ in read_conf(os.path.join(d, f))} for f in FILES}


def figures(robot, models=None):
    """robot.conf's keys: sole_length, sole_width, vx_max, vy_max, omega_max."""
    return load(robot, models)["robot.conf"]


def gait_lines(robot, models=None):
    """gait.conf's `key = value` lines, for a scenario the offline runner runs as the robot."""
    d = os.path.join(models or models_dir(), robot)
    return [f"{k} = {v}" for k, v, _ in read_conf(os.path.join(d, "gait.conf"))]
