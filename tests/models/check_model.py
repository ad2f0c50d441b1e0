#!/usr/bin/env python3
"""Independent check of a robot model (models/<robot>/) against the published figures.

    check_model.py --urdf F --posture P --gait G --robot nao|hrp4 [--ismpc-plan EXE]

Reads the URDF with xml.etree (not urdfdom), runs its own forward kinematics with numpy and
prints every measured value next to its bound (PASS/FAIL lines); exit status 0 when every check
passes, 1 when one fails, 2 on a usage or input error. The figures are the published ones
(models/README.md, Sources), held in FIGURES below: total mass, straight-leg length, sole
size and placement, leg joint names/order/axes/origins/limits; the posture's CoM height is
compared both with gait.conf's h_c and with the value computed from the published parameters.

With --ismpc-plan, gait.conf is also fed to the project's own parameter parser: a short
scenario (robot preset + gait.conf's lines + a forward walk) must be accepted and walked by
ismpc-plan, and the same scenario with a misspelt key must be refused.
"""
import argparse
import json
import math
import os
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET

import numpy as np

# --------------------------------------------------------------------------------------------
# Published figures (models/README.md, Sources). Limits: lower, upper [rad], effort [N m], velocity [rad/s].
# --------------------------------------------------------------------------------------------
S2 = 0.7071
FIGURES = {
    "nao": dict(
        root="torso",
        mass=5.305, mass_tol=0.01,
        leg_length=0.24809,            # hip (HipYawPitch origin) -> sole, legs straight
        hip_joint=("LHipYawPitch", "RHipYawPitch"),
        ankle_link=("l_ankle", "r_ankle"),
        sole_box=(0.160, 0.088, 0.010),
        # sole frame in the ankle-roll link frame (left; right mirrors y)
        sole_in_ankle=(0.030, 0.0056, -0.04519),
        joints=[
            # name, parent, child, origin, axis, lower, upper, effort, velocity
            ("LHipYawPitch", "torso", "LPelvis", (0, 0.05, -0.085), (0, S2, -S2), -1.14529, 0.74072, 3.348, 4.1617),
            ("LHipRoll", "LPelvis", "LHip", (0, 0, 0), (1, 0, 0), -0.37944, 0.79046, 3.348, 4.1617),
            ("LHipPitch", "LHip", "LThigh", (0, 0, 0), (0, 1, 0), -1.53589, 0.48398, 3.023, 6.4024),
            ("LKneePitch", "LThigh", "LTibia", (0, 0, -0.1), (0, 1, 0), -0.09233, 2.11255, 3.023, 6.4024),
            ("LAnklePitch", "LTibia", "LAnklePitch", (0, 0, -0.1029), (0, 1, 0), -1.18944, 0.92258, 3.023, 6.4024),
            ("LAnkleRoll", "LAnklePitch", "l_ankle", (0, 0, 0), (1, 0, 0), -0.39776, 0.76899, 3.348, 4.1617),
            ("RHipYawPitch", "torso", "RPelvis", (0, -0.05, -0.085), (0, S2, S2), -1.14529, 0.74072, 3.348, 4.1617),
            ("RHipRoll", "RPelvis", "RHip", (0, 0, 0), (1, 0, 0), -0.79046, 0.37944, 3.348, 4.1617),
            ("RHipPitch", "RHip", "RThigh", (0, 0, 0), (0, 1, 0), -1.53589, 0.48398, 3.0226, 6.4024),
            ("RKneePitch", "RThigh", "RTibia", (0, 0, -0.1), (0, 1, 0), -0.09233, 2.11255, 3.0226, 6.4024),
            ("RAnklePitch", "RTibia", "RAnklePitch", (0, 0, -0.1029), (0, 1, 0), -1.18630, 0.93201, 3.0226, 6.4024),
            ("RAnkleRoll", "RAnklePitch", "r_ankle", (0, 0, 0), (1, 0, 0), -0.76899, 0.39776, 3.348, 4.1617),
        ],
        mimic=("RHipYawPitch", "LHipYawPitch", 1.0, 0.0),
        # computed from [NAO-URDF]: CoM above the soles for the family hip -a, knee 2a, ankle -a (arms hanging)
        com_table=[(0, 0.2768), (10, 0.2744), (20, 0.2673), (25, 0.2622), (30, 0.2559), (40, 0.2404),
                   (45.5, 0.2303)],
        com_table_tol=0.003,
        posture_family=("HipPitch", "KneePitch", "AnklePitch"),
        torso_frame="torso",
    ),
    "hrp4": dict(
        root="body",
        mass=38.055, mass_tol=0.01,
        leg_length=0.79215,
        hip_joint=("L_HIP_Y", "R_HIP_Y"),
        ankle_link=("L_ANKLE_R_LINK", "R_ANKLE_R_LINK"),
        sole_box=(0.224, 0.130, 0.020),
        sole_in_ankle=(0.0, 0.0, -0.093),
        joints=[
            ("L_HIP_Y", "body", "L_HIP_Y_LINK", (0, 0.0875, 0), (0, 0, 1), -0.78540, 0.78540, 41.65, 5.0789),
            ("L_HIP_R", "L_HIP_Y_LINK", "L_HIP_R_LINK", (0, 0, 0), (1, 0, 0), -0.43633, 0.43633, 224.91, 2.8274),
            ("L_HIP_P", "L_HIP_R_LINK", "L_HIP_P_LINK", (0, 0, 0), (0, 1, 0), -1.34390, 0.41888, 114.95, 5.5187),
            ("L_KNEE_P", "L_HIP_P_LINK", "L_KNEE_P_LINK", (0, -0.01905, -0.358), (0, 1, 0), 0.01222, 2.17643, 242.76, 2.6180),
            ("L_ANKLE_P", "L_KNEE_P_LINK", "L_ANKLE_P_LINK", (0, 0, -0.34115), (0, 1, 0), -0.98960, 0.26704, 163.41, 4.7124),
            ("L_ANKLE_R", "L_ANKLE_P_LINK", "L_ANKLE_R_LINK", (0, 0, 0), (1, 0, 0), -0.59341, 0.59341, 42.07, 5.0265),
            ("R_HIP_Y", "body", "R_HIP_Y_LINK", (0, -0.0875, 0), (0, 0, 1), -0.78540, 0.78540, 41.65, 5.0789),
            ("R_HIP_R", "R_HIP_Y_LINK", "R_HIP_R_LINK", (0, 0, 0), (1, 0, 0), -0.43633, 0.43633, 224.91, 2.8274),
            ("R_HIP_P", "R_HIP_R_LINK", "R_HIP_P_LINK", (0, 0, 0), (0, 1, 0), -1.34390, 0.41888, 114.95, 5.5187),
            ("R_KNEE_P", "R_HIP_P_LINK", "R_KNEE_P_LINK", (0, 0.01905, -0.358), (0, 1, 0), 0.01222, 2.17643, 242.76, 2.6180),
            ("R_ANKLE_P", "R_KNEE_P_LINK", "R_ANKLE_P_LINK", (0, 0, -0.34115), (0, 1, 0), -0.98960, 0.26704, 163.41, 4.7124),
            ("R_ANKLE_R", "R_ANKLE_P_LINK", "R_ANKLE_R_LINK", (0, 0, 0), (1, 0, 0), -0.59341, 0.59341, 42.07, 5.0265),
        ],
        mimic=None,
        # computed from [HRP4-URDF]: half-sitting legs with +-1.9 deg hip/ankle roll -> 0.7805 m
        # (chest 8 deg); the chest is upright here, which moves it by about 1 mm
        com_range=(0.7765, 0.7845),
        torso_frame="torso",
    ),
}
KIN_MAX_JOINTS, KIN_MAX_GEOMS, KIN_MAX_FRAMES = 40, 16, 96  # daemons/robotctl/kin_model.h

# --------------------------------------------------------------------------------------------
# Reporting
# --------------------------------------------------------------------------------------------
results = []


def check(name, ok, measured, bound):
    results.append(bool(ok))
    print("%s  %-44s %-30s %s" % ("PASS" if ok else "FAIL", name, measured, bound))


def fail_input(msg):
    print("check_model: " + msg, file=sys.stderr)
    sys.exit(2)


# --------------------------------------------------------------------------------------------
# URDF reading and kinematics
# --------------------------------------------------------------------------------------------
def floats(s, n, what):
    try:
        v = [float(x) for x in (s or "").split()]
    except ValueError:
        fail_input("%s: '%s' is not a list of numbers" % (what, s))
    if len(v) != n:
        fail_input("%s: expected %d numbers, got '%s'" % (what, n, s))
    return v


def rpy_to_R(r, p, y):
    cr, sr, cp, sp, cy, sy = math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(y), math.sin(y)
    Rx = np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]])
    Ry = np.array([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]])
    Rz = np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]])
    return Rz @ Ry @ Rx


def axis_angle(axis, q):
    a = np.asarray(axis, float)
    a = a / np.linalg.norm(a)
    K = np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])
    return np.eye(3) + math.sin(q) * K + (1 - math.cos(q)) * (K @ K)


def pose(elem, what):
    """4x4 transform of an <origin> element (identity when absent)."""
    T = np.eye(4)
    if elem is not None:
        xyz = floats(elem.get("xyz", "0 0 0"), 3, what + " origin xyz")
        rpy = floats(elem.get("rpy", "0 0 0"), 3, what + " origin rpy")
        T[:3, :3] = rpy_to_R(*rpy)
        T[:3, 3] = xyz
    return T


class Model:
    def __init__(self, path):
        try:
            root = ET.parse(path).getroot()
        except (OSError, ET.ParseError) as e:
            fail_input("%s: %s" % (path, e))
        if root.tag != "robot":
            fail_input("%s: the root element is <%s>, not <robot>" % (path, root.tag))
        self.name = root.get("name")
        self.links = {}
        self.link_order = []
        for le in root.findall("link"):
            name = le.get("name")
            if name in self.links:
                fail_input("link %s defined twice" % name)
            link = dict(name=name, inertial=None, geoms=[])
            ie = le.find("inertial")
            if ie is not None:
                m = float(ie.find("mass").get("value"))
                T = pose(ie.find("origin"), "link %s inertial" % name)
                ia = ie.find("inertia")
                g = {k: float(ia.get(k)) for k in ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")}
                I = np.array([[g["ixx"], g["ixy"], g["ixz"]], [g["ixy"], g["iyy"], g["iyz"]],
                              [g["ixz"], g["iyz"], g["izz"]]])
                link["inertial"] = dict(mass=m, T=T, I=I)
            for kind in ("visual", "collision"):
                for ge in le.findall(kind):
                    T = pose(ge.find("origin"), "link %s %s" % (name, kind))
                    g = ge.find("geometry")
                    shape = list(g)[0]
                    if shape.tag == "box":
                        size = floats(shape.get("size"), 3, "box size")
                    elif shape.tag == "cylinder":
                        size = [float(shape.get("radius")), float(shape.get("length"))]
                    elif shape.tag == "sphere":
                        size = [float(shape.get("radius"))]
                    else:
                        size = None
                    link["geoms"].append(dict(kind=kind, shape=shape.tag, size=size, T=T))
            self.links[name] = link
            self.link_order.append(name)
        self.joints = {}
        self.joint_order = []
        for je in root.findall("joint"):
            name = je.get("name")
            j = dict(name=name, type=je.get("type"), parent=je.find("parent").get("link"),
                     child=je.find("child").get("link"), T=pose(je.find("origin"), "joint " + name),
                     axis=None, limit=None, mimic=None)
            ae = je.find("axis")
            if j["type"] in ("revolute", "continuous", "prismatic"):
                j["axis"] = floats(ae.get("xyz"), 3, "joint %s axis" % name) if ae is not None else [1.0, 0, 0]
            lim = je.find("limit")
            if lim is not None:
                j["limit"] = {k: float(lim.get(k, "0")) for k in ("lower", "upper", "effort", "velocity")}
            mm = je.find("mimic")
            if mm is not None:
                j["mimic"] = (mm.get("joint"), float(mm.get("multiplier", "1")), float(mm.get("offset", "0")))
            for ln in (j["parent"], j["child"]):
                if ln not in self.links:
                    fail_input("joint %s names an unknown link %s" % (name, ln))
            self.joints[name] = j
            self.joint_order.append(name)
        children = {j["child"] for j in self.joints.values()}
        roots = [n for n in self.link_order if n not in children]
        if len(roots) != 1:
            fail_input("expected one root link, found %s" % roots)
        self.root = roots[0]
        self.child_joints = {n: [] for n in self.links}
        for jn in self.joint_order:  # file order
            self.child_joints[self.joints[jn]["parent"]].append(jn)
        self.parent_joint = {self.joints[jn]["child"]: jn for jn in self.joint_order}
        # depth-first order of the joints, children in file order (the loader's contract)
        self.dfs_joints = []

        def walk(ln):
            for jn in self.child_joints[ln]:
                self.dfs_joints.append(jn)
                walk(self.joints[jn]["child"])
        walk(self.root)
        self.movable = [jn for jn in self.dfs_joints
                        if self.joints[jn]["type"] in ("revolute", "continuous", "prismatic")]

    def fk(self, q):
        """World transforms of every link, root at the identity; q: joint name -> value."""
        T = {self.root: np.eye(4)}
        for jn in self.dfs_joints:
            j = self.joints[jn]
            Tj = T[j["parent"]] @ j["T"]
            if j["type"] in ("revolute", "continuous"):
                R = np.eye(4)
                R[:3, :3] = axis_angle(j["axis"], q.get(jn, 0.0))
                Tj = Tj @ R
            elif j["type"] == "prismatic":
                P = np.eye(4)
                P[:3, 3] = np.asarray(j["axis"]) / np.linalg.norm(j["axis"]) * q.get(jn, 0.0)
                Tj = Tj @ P
            T[j["child"]] = Tj
        return T

    def com(self, T):
        m_tot, c = 0.0, np.zeros(3)
        for n, link in self.links.items():
            ine = link["inertial"]
            if ine is None:
                continue
            p = (T[n] @ ine["T"])[:3, 3]
            m_tot += ine["mass"]
            c += ine["mass"] * p
        return m_tot, c / m_tot

    def total_mass(self):
        return sum(l["inertial"]["mass"] for l in self.links.values() if l["inertial"])

    def bodies(self):
        """Merge links across fixed joints (as the loader does): link -> body (surviving link)."""
        body = {}
        for ln in [self.root] + [self.joints[jn]["child"] for jn in self.dfs_joints]:
            pj = self.parent_joint.get(ln)
            if pj is not None and self.joints[pj]["type"] == "fixed":
                body[ln] = body[self.joints[pj]["parent"]]
            else:
                body[ln] = ln
        return body


# --------------------------------------------------------------------------------------------
# Config files
# --------------------------------------------------------------------------------------------
def read_kv(path):
    """'key = value' lines, '#' comments. Returns [(line_no, key, value)]."""
    out = []
    try:
        with open(path) as f:
            for i, line in enumerate(f, 1):
                line = line.split("#", 1)[0].strip()
                if not line:
                    continue
                if "=" not in line:
                    fail_input("%s:%d: expected 'key = value'" % (path, i))
                k, v = (s.strip() for s in line.split("=", 1))
                if not k or not v:
                    fail_input("%s:%d: missing key or value" % (path, i))
                out.append((i, k, v))
    except OSError as e:
        fail_input(str(e))
    return out


def load_posture(model, path):
    q, seen = {}, {}
    for line, k, v in read_kv(path):
        if k not in model.joints:
            fail_input("%s:%d: unknown joint %s" % (path, line, k))
        j = model.joints[k]
        if j["type"] not in ("revolute", "continuous", "prismatic"):
            fail_input("%s:%d: %s is a %s joint, not a movable one" % (path, line, k, j["type"]))
        if k in seen:
            fail_input("%s:%d: %s listed twice (first at line %d)" % (path, line, k, seen[k]))
        seen[k] = line
        try:
            val = float(v)
        except ValueError:
            fail_input("%s:%d: '%s' is not a number" % (path, line, v))
        q[k] = math.radians(val) if j["type"] != "prismatic" else val
    return q


def apply_mimic(model, q):
    for jn in model.movable:
        mm = model.joints[jn]["mimic"]
        if mm:
            q[jn] = mm[1] * q.get(mm[0], 0.0) + mm[2]
    return q


# --------------------------------------------------------------------------------------------
# Collision geometry sampling (conservative overlap test between two primitive shapes)
# --------------------------------------------------------------------------------------------
def sample_points(g, step=0.004):
    """Points on the surface and inside primitive g, in g's own frame."""
    if g["shape"] == "box":
        ax = [np.linspace(-s / 2, s / 2, max(2, int(math.ceil(s / step)) + 1)) for s in g["size"]]
        X, Y, Z = np.meshgrid(*ax, indexing="ij")
        return np.stack([X.ravel(), Y.ravel(), Z.ravel()], 1)
    if g["shape"] == "cylinder":
        r, L = g["size"]
        zs = np.linspace(-L / 2, L / 2, max(2, int(math.ceil(L / step)) + 1))
        pts = []
        for rr in np.linspace(0, r, max(2, int(math.ceil(r / step)) + 1)):
            n = max(1, int(math.ceil(2 * math.pi * rr / step)))
            for a in np.linspace(0, 2 * math.pi, n, endpoint=False):
                for z in zs:
                    pts.append((rr * math.cos(a), rr * math.sin(a), z))
        return np.array(pts)
    if g["shape"] == "sphere":
        r = g["size"][0]
        ax = np.linspace(-r, r, max(2, int(math.ceil(2 * r / step)) + 1))
        X, Y, Z = np.meshgrid(ax, ax, ax, indexing="ij")
        P = np.stack([X.ravel(), Y.ravel(), Z.ravel()], 1)
        P = P[np.linalg.norm(P, axis=1) <= r]
        # plus the surface
        n = 400
        i = np.arange(n) + 0.5
        phi = np.arccos(1 - 2 * i / n)
        th = math.pi * (1 + 5 ** 0.5) * i
        S = np.stack([np.cos(th) * np.sin(phi), np.sin(th) * np.sin(phi), np.cos(phi)], 1) * r
        return np.vstack([P, S])
    return np.zeros((0, 3))


def inside(g, P, margin):
    """Which points P (in g's frame) lie inside g shrunk by margin."""
    if g["shape"] == "box":
        h = np.asarray(g["size"]) / 2 - margin
        return np.all(np.abs(P) <= h, axis=1)
    if g["shape"] == "cylinder":
        r, L = g["size"]
        return (np.hypot(P[:, 0], P[:, 1]) <= r - margin) & (np.abs(P[:, 2]) <= L / 2 - margin)
    if g["shape"] == "sphere":
        return np.linalg.norm(P, axis=1) <= g["size"][0] - margin
    return np.zeros(len(P), bool)


def collision_overlaps(model, T, margin=0.001):
    """Pairs of collision shapes on different, non-adjacent bodies that overlap (deeper than
    margin) in the configuration T."""
    body = model.bodies()
    parent_body = {}
    for jn in model.movable:
        j = model.joints[jn]
        parent_body[body[j["child"]]] = body[j["parent"]]
    shapes = []
    for ln, link in model.links.items():
        for g in link["geoms"]:
            if g["kind"] == "collision" and g["size"]:
                Tw = T[ln] @ g["T"]
                shapes.append((ln, body[ln], g, Tw, (Tw[:3, :3] @ sample_points(g).T).T + Tw[:3, 3]))
    bad = []
    for a in range(len(shapes)):
        for b in range(a + 1, len(shapes)):
            la, ba, ga, Ta, Pa = shapes[a]
            lb, bb, gb, Tb, Pb = shapes[b]
            if ba == bb or parent_body.get(ba) == bb or parent_body.get(bb) == ba:
                continue
            hit = False
            for (g, Tg, P) in ((gb, Tb, Pa), (ga, Ta, Pb)):
                local = (Tg[:3, :3].T @ (P - Tg[:3, 3]).T).T
                if inside(g, local, margin).any():
                    hit = True
            if hit:
                bad.append("%s/%s" % (la, lb))
    return bad


def lowest_point(g, Tw):
    P = (Tw[:3, :3] @ sample_points(g, 0.002).T).T + Tw[:3, 3]
    return P[:, 2].min()


# --------------------------------------------------------------------------------------------
# The checks
# --------------------------------------------------------------------------------------------
def rot_err_deg(R):
    roll = math.degrees(math.atan2(R[2, 1], R[2, 2]))
    pitch = math.degrees(math.asin(max(-1.0, min(1.0, -R[2, 0]))))
    return roll, pitch


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--urdf", required=True)
    ap.add_argument("--posture", required=True)
    ap.add_argument("--gait", required=True)
    ap.add_argument("--robot", required=True, choices=sorted(FIGURES))
    ap.add_argument("--ismpc-plan", help="ismpc-plan executable: also check gait.conf with the real parser")
    a = ap.parse_args()
    fig = FIGURES[a.robot]
    m = Model(a.urdf)
    print("model %s (%s), robot %s" % (m.name, a.urdf, a.robot))

    # --- structure -----------------------------------------------------------------------------
    check("root link", m.root == fig["root"], m.root, "= " + fig["root"])
    for fr in ("torso", "l_sole", "r_sole"):
        check("frame %s exists" % fr, fr in m.links, fr in m.links, "= True")
    for sole in ("l_sole", "r_sole"):
        pj = m.parent_joint.get(sole)
        ok = pj is not None and m.joints[pj]["type"] == "fixed" and m.links[sole]["inertial"] is None \
            and not m.links[sole]["geoms"] and not m.child_joints[sole]
        check("%s is a massless leaf on a fixed joint" % sole, ok, pj and m.joints[pj]["type"], "fixed")
    expected_names = [j[0] for j in fig["joints"]]
    check("movable joints (DFS, file order)", m.movable == expected_names,
          " ".join(m.movable) if m.movable != expected_names else "%d leg joints" % len(m.movable),
          "= L leg then R leg, hip to ankle")
    # urdfdom orders a link's children by joint name; the legs must come out the same way
    alpha = []

    def walk_alpha(ln):
        for jn in sorted(m.child_joints[ln]):
            alpha.append(jn)
            walk_alpha(m.joints[jn]["child"])
    walk_alpha(m.root)
    alpha_mov = [jn for jn in alpha if jn in m.movable]
    check("same order with children sorted by name", alpha_mov == m.movable, alpha_mov == m.movable, "= True")
    body = m.bodies()
    n_bodies = len(set(body.values()))
    check("bodies after merging fixed joints", n_bodies == len(m.movable) + 1, n_bodies,
          "= movable joints + 1 = %d" % (len(m.movable) + 1))
    check("movable joints <= KIN_MAX_JOINTS", len(m.movable) <= KIN_MAX_JOINTS, len(m.movable), "<= %d" % KIN_MAX_JOINTS)
    check("link frames <= KIN_MAX_FRAMES", len(m.links) <= KIN_MAX_FRAMES, len(m.links), "<= %d" % KIN_MAX_FRAMES)
    counts = {}
    for ln, link in m.links.items():
        counts[body[ln]] = counts.get(body[ln], 0) + len(link["geoms"])
    worst = max(counts, key=counts.get)
    check("geoms per merged body <= KIN_MAX_GEOMS", counts[worst] <= KIN_MAX_GEOMS,
          "%d (%s)" % (counts[worst], worst), "<= %d" % KIN_MAX_GEOMS)
    bad_geo = [ln for ln, l in m.links.items() for g in l["geoms"] if g["shape"] not in ("box", "cylinder", "sphere")]
    check("geometry is box/cylinder/sphere only", not bad_geo, ",".join(bad_geo) or "yes", "no meshes")
    missing_vis = [ln for ln, l in m.links.items()
                   if sum(g["kind"] == "visual" for g in l["geoms"]) != sum(g["kind"] == "collision" for g in l["geoms"])]
    check("every collision shape has a visual", not missing_vis, ",".join(missing_vis) or "yes", "")

    # --- joint table ---------------------------------------------------------------------------
    for (name, parent, child, origin, axis, lo, up, eff, vel) in fig["joints"]:
        j = m.joints.get(name)
        if j is None:
            check("joint %s" % name, False, "missing", "")
            continue
        ok = (j["type"] == "revolute" and j["parent"] == parent and j["child"] == child)
        check("joint %s type/parent/child" % name, ok, "%s %s->%s" % (j["type"], j["parent"], j["child"]),
              "revolute %s->%s" % (parent, child))
        ok = np.allclose(j["T"][:3, 3], origin, atol=1e-9, rtol=0) and np.allclose(j["T"][:3, :3], np.eye(3), atol=1e-12)
        check("joint %s origin" % name, ok, vec3(j["T"][:3, 3]), "= %s, rpy 0" % vec3(origin))
        check("joint %s axis" % name, np.allclose(j["axis"], axis, atol=1e-12, rtol=0), vec3(j["axis"]), "= " + vec3(axis))
        lim = j["limit"] or {}
        got = tuple(lim.get(k) for k in ("lower", "upper", "effort", "velocity"))
        check("joint %s limits (exact)" % name, got == (lo, up, eff, vel), "%s" % (got,), "= %s" % ((lo, up, eff, vel),))
    if fig["mimic"]:
        jn, master, mult, off = fig["mimic"]
        got = m.joints[jn]["mimic"] if jn in m.joints else None
        check("mimic on %s" % jn, got == (master, mult, off), got, "= %s" % ((master, mult, off),))
    others = [jn for jn in m.movable if m.joints[jn]["mimic"] and (not fig["mimic"] or jn != fig["mimic"][0])]
    check("no other mimic joints", not others, ",".join(others) or "none", "")

    # --- masses and inertias ---------------------------------------------------------------------
    M = m.total_mass()
    check("total mass [kg]", abs(M - fig["mass"]) <= fig["mass_tol"] * fig["mass"], "%.4f" % M,
          "%.3f +- %.0f %%" % (fig["mass"], 100 * fig["mass_tol"]))
    no_inertial = [ln for ln, l in m.links.items() if l["inertial"] is None and ln not in ("l_sole", "r_sole")]
    check("every link but the sole frames has mass", not no_inertial, ",".join(no_inertial) or "yes", "")
    worst_eig, worst_tri, worst_link = 1.0, 1.0, ""
    for ln, l in m.links.items():
        ine = l["inertial"]
        if ine is None:
            continue
        I = ine["I"]
        ev = np.linalg.eigvalsh(I)
        rel = ev.min() / ev.max()
        tri = min(ev[0] + ev[1] - ev[2], ev[1] + ev[2] - ev[0], ev[0] + ev[2] - ev[1]) / ev.max()
        if ine["mass"] <= 0:
            check("mass of %s" % ln, False, ine["mass"], "> 0")
        if rel < worst_eig:
            worst_eig, worst_link = rel, ln
        worst_tri = min(worst_tri, tri)
    check("inertias positive definite", worst_eig > 0, "min eig/max eig %.3g (%s)" % (worst_eig, worst_link), "> 0")
    check("inertias satisfy the triangle inequality", worst_tri >= -1e-3, "%.3g" % worst_tri, ">= -1e-3")
    # merged bodies (what the loader gives ODE)
    T0 = m.fk({})
    worst_b = (1.0, "")
    for b in set(body.values()):
        mb, cb, Ib = 0.0, np.zeros(3), np.zeros((3, 3))
        parts = []
        for ln, l in m.links.items():
            if body[ln] != b or l["inertial"] is None:
                continue
            Tb = np.linalg.inv(T0[b]) @ T0[ln] @ l["inertial"]["T"]
            parts.append((l["inertial"]["mass"], Tb[:3, 3], Tb[:3, :3] @ l["inertial"]["I"] @ Tb[:3, :3].T))
            mb += l["inertial"]["mass"]
        if mb <= 0:
            check("mass of body %s" % b, False, mb, "> 0")
            continue
        cb = sum(p[0] * p[1] for p in parts) / mb
        for mi, ci, Ii in parts:
            d = ci - cb
            Ib += Ii + mi * (np.dot(d, d) * np.eye(3) - np.outer(d, d))
        ev = np.linalg.eigvalsh(Ib)
        if ev.min() / ev.max() < worst_b[0]:
            worst_b = (ev.min() / ev.max(), b)
        if b == m.root:
            print("      root body after merging: %.4f kg, CoM (%.4f, %.4f, %.4f), I diag (%.4g, %.4g, %.4g)"
                  % (mb, cb[0], cb[1], cb[2], Ib[0, 0], Ib[1, 1], Ib[2, 2]))
    check("merged bodies: inertias positive definite", worst_b[0] > 0, "%.3g (%s)" % worst_b, "> 0")

    # --- straight legs, soles ------------------------------------------------------------------
    for i, side in enumerate(("l", "r")):
        hip = T0[m.joints[fig["hip_joint"][i]]["child"]][:3, 3]
        sole = T0[side + "_sole"][:3, 3]
        L = hip[2] - sole[2]
        check("%s straight-leg hip->sole [m]" % side.upper(), abs(L - fig["leg_length"]) <= 0.002, "%.5f" % L,
              "%.4f +- 0.002" % fig["leg_length"])
        ank = fig["ankle_link"][i]
        rel = np.linalg.inv(T0[ank]) @ T0[side + "_sole"]
        exp = np.array(fig["sole_in_ankle"]) * (1, 1 if side == "l" else -1, 1)
        ok = np.allclose(rel[:3, 3], exp, atol=1e-6) and np.allclose(rel[:3, :3], np.eye(3), atol=1e-9)
        check("%s_sole in the ankle frame" % side, ok, vec3(rel[:3, 3]), "= %s, axes parallel" % vec3(exp))
        # the sole box: a collision box whose bottom face centre is the sole frame
        found = None
        for ln, l in m.links.items():
            if body[ln] != body[ank]:
                continue
            for g in l["geoms"]:
                if g["kind"] != "collision" or g["shape"] != "box":
                    continue
                Tg = np.linalg.inv(T0[side + "_sole"]) @ T0[ln] @ g["T"]
                bottom = Tg[:3, 3] - Tg[:3, :3] @ np.array([0, 0, g["size"][2] / 2])
                if np.allclose(bottom, 0, atol=1e-6) and np.allclose(Tg[:3, :3], np.eye(3), atol=1e-9):
                    found = g
        check("%s sole box bottom centred on %s_sole" % (side.upper(), side), found is not None,
              "found" if found else "none", "a collision box")
        if found:
            check("%s sole box size [m]" % side.upper(), np.allclose(found["size"], fig["sole_box"], atol=1e-9),
                  vec3(found["size"]), "= " + vec3(fig["sole_box"]))

    # --- posture -------------------------------------------------------------------------------
    q = apply_mimic(m, load_posture(m, a.posture))
    outside = [jn for jn, v in q.items() if m.joints[jn]["limit"] and
               not (m.joints[jn]["limit"]["lower"] <= v <= m.joints[jn]["limit"]["upper"])]
    check("posture within the joint limits", not outside, ",".join(outside) or "yes", "")
    T = m.fk(q)
    _, com = m.com(T)
    ls, rs = T["l_sole"], T["r_sole"]
    dz = ls[2, 3] - rs[2, 3]
    check("posture: soles at equal height [mm]", abs(dz) <= 1e-4, "%.4f" % (1000 * dz), "|dz| <= 0.1")
    for side, Ts in (("l", ls), ("r", rs)):
        roll, pitch = rot_err_deg(Ts[:3, :3])
        yaw = math.degrees(math.atan2(Ts[1, 0], Ts[0, 0]))
        check("posture: %s_sole flat (roll, pitch) [deg]" % side, abs(roll) < 0.1 and abs(pitch) < 0.1,
              "%.4f, %.4f" % (roll, pitch), "|.| < 0.1")
        check("posture: %s_sole yaw [deg]" % side, abs(yaw) < 0.1, "%.4f" % yaw, "|.| < 0.1")
    sole_z = 0.5 * (ls[2, 3] + rs[2, 3])
    h = com[2] - sole_z
    ell = ls[1, 3] - rs[1, 3]
    mid = 0.5 * (ls[:3, 3] + rs[:3, 3])
    check("posture: soles side by side (dx) [mm]", abs(ls[0, 3] - rs[0, 3]) <= 1e-3,
          "%.4f" % (1000 * (ls[0, 3] - rs[0, 3])), "|dx| <= 1")
    half = fig["sole_box"][0] / 2
    check("posture: CoM x - sole x [m]", abs(com[0] - mid[0]) < half, "%+.4f" % (com[0] - mid[0]),
          "within the sole, |.| < %.3f" % half)
    check("posture: CoM y - mid-sole y [m]", abs(com[1] - mid[1]) < 0.25 * ell, "%+.4f" % (com[1] - mid[1]),
          "|.| < ell/4")
    Tt = T[fig["torso_frame"]]
    roll, pitch = rot_err_deg(Tt[:3, :3])
    check("posture: torso upright (roll, pitch) [deg]", abs(roll) < 0.1 and abs(pitch) < 0.1,
          "%.4f, %.4f" % (roll, pitch), "|.| < 0.1")
    if "com_table" in fig:
        hp = -math.degrees(q.get("L" + fig["posture_family"][0], 0.0))
        kn = math.degrees(q.get("L" + fig["posture_family"][1], 0.0))
        an = -math.degrees(q.get("L" + fig["posture_family"][2], 0.0))
        in_family = abs(kn - 2 * hp) < 0.05 and abs(an - hp) < 0.05
        check("posture: in the family hip -a, knee 2a, ankle -a", in_family, "a = %.2f deg" % hp, "")
        xs, ys = zip(*fig["com_table"])
        ref = float(np.interp(hp, xs, ys))
        check("posture: CoM height vs robots.md 1.6 [m]", abs(h - ref) <= fig["com_table_tol"], "%.4f" % h,
              "%.4f +- %.3f (a = %.1f)" % (ref, fig["com_table_tol"], hp))
    else:
        lo, hi = fig["com_range"]
        check("posture: CoM height vs robots.md 2.6 [m]", lo <= h <= hi, "%.4f" % h, "in [%.4f, %.4f]" % (lo, hi))
    # only the soles touch the ground; no shapes of non-adjacent bodies interpenetrate
    low = []
    for ln, l in m.links.items():
        for g in l["geoms"]:
            if g["kind"] == "collision" and body[ln] not in (body["l_sole"], body["r_sole"]):
                z = lowest_point(g, T[ln] @ g["T"]) - sole_z
                low.append((z, ln))
    z, ln = min(low)
    check("posture: lowest non-foot shape above the soles [m]", z > 0.01, "%.4f (%s)" % (z, ln), "> 0.01")
    for label, TT in (("zero posture", T0), ("posture", T)):
        bad = collision_overlaps(m, TT)
        check("%s: no overlapping collision shapes" % label, not bad, ",".join(bad) or "none",
              "(non-adjacent bodies)")

    # --- gait.conf -----------------------------------------------------------------------------
    gait_lines = read_kv(a.gait)
    gait = {k: (line, v) for line, k, v in gait_lines}
    scen = [k for _, k, _ in gait_lines if k in ("robot", "vel", "footstep", "push", "pause", "com", "duration")]
    check("gait.conf holds parameters only", not scen, ",".join(scen) or "yes", "no scenario keys")
    dup = sorted({k for _, k, _ in gait_lines if sum(k == kk for _, kk, _ in gait_lines) > 1})
    check("gait.conf sets each key once", not dup, ",".join(dup) or "yes", "")
    for key in ("h_c", "ell"):
        if key not in gait:
            check("gait.conf sets %s" % key, False, "missing", "")
    if "h_c" in gait:
        hc = float(gait["h_c"][1])
        check("posture CoM height = gait.conf h_c [m]", abs(h - hc) <= 0.003, "%.4f" % h, "h_c %.4f +- 0.003" % hc)
    if "ell" in gait:
        g_ell = float(gait["ell"][1])
        check("posture sole distance = gait.conf ell [m]", abs(ell - g_ell) <= 0.002, "%.4f" % ell,
              "ell %.4f +- 0.002" % g_ell)
    if "mass" in gait:
        gm = float(gait["mass"][1])
        check("gait.conf mass = model mass [kg]", abs(gm - M) <= 0.005 * M, "%.4f" % M, "mass %.4f +- 0.5 %%" % gm)
    if a.ismpc_plan:
        plan_check(a.ismpc_plan, a.robot, a.gait)

    n_fail = results.count(False)
    print("%d checks, %d failed" % (len(results), n_fail))
    return 1 if n_fail else 0


def vec3(v):
    return "(" + ", ".join("%.5g" % x for x in v) + ")"


def plan_check(exe, robot, gait_path):
    with open(gait_path) as f:
        gait_text = f.read()
    with tempfile.TemporaryDirectory() as d:
        def run(extra):
            scn = os.path.join(d, "gait_%s.scn" % robot)
            with open(scn, "w") as f:
                f.write("robot = %s\n%s\n%sduration = 4\nvel = 0 0.1 0 0\nvel = 2.5 0 0 0\n"
                        % (robot, gait_text, extra))
            p = subprocess.run([exe, scn, "--summary"], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                               universal_newlines=True, timeout=300)
            return p
        p = run("")
        msg = (p.stderr.strip().splitlines() or ["exit 0"])[-1]
        check("ismpc-plan accepts gait.conf", p.returncode == 0, "exit %d" % p.returncode, msg[:60])
        try:
            summary = json.loads(p.stdout)
        except ValueError:
            summary = {}
        ok = summary.get("all_feasible") is True and summary.get("end") == "done"
        check("ismpc-plan walks with it (LIP plan)", ok, "feasible %s, end %s" % (summary.get("all_feasible"),
              summary.get("end")), "feasible true, end done")
        p = run("h_cc = 0.2\n")
        check("ismpc-plan refuses a misspelt key", p.returncode == 2, "exit %d" % p.returncode, "= 2")


if __name__ == "__main__":
    sys.exit(main())
