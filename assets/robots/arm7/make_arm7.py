#!/usr/bin/env python3
"""Writes arm7.urdf: a 7-DoF arm with a two-finger parallel-jaw hand, built from primitives.

Joint origins come from the published modified-DH table (Craig convention) of a common 7-DoF
research arm: T(i-1 -> i) = RotX(alpha_{i-1}) TransX(a_{i-1}) RotZ(theta_i) TransZ(d_i), which as a
URDF joint origin is xyz = (a, -d sin(alpha), d cos(alpha)), rpy = (alpha, 0, 0), axis = z.

Each link's inertia is that of its collision primitives treated as solids of one uniform density
whose total is the link's mass (overlapping primitives are counted twice, which keeps the
computation exact for what is written and reproducible by tests/sim/robot_model_test.cpp).
Visual shapes are the collision shapes, coloured.

Run:  python3 assets/robots/arm7/make_arm7.py > assets/robots/arm7/arm7.urdf
"""
import math

PI = math.pi

# (a_{i-1}, d_i, alpha_{i-1}, lower, upper, velocity, effort) per joint, metres / radians / rad/s / N·m.
DH = [
    (0.0, 0.333, 0.0, -2.8973, 2.8973, 2.175, 87.0),
    (0.0, 0.0, -PI / 2, -1.7628, 1.7628, 2.175, 87.0),
    (0.0, 0.316, PI / 2, -2.8973, 2.8973, 2.175, 87.0),
    (0.0825, 0.0, PI / 2, -3.0718, -0.0698, 2.175, 87.0),
    (-0.0825, 0.384, -PI / 2, -2.8973, 2.8973, 2.61, 12.0),
    (0.0, 0.0, PI / 2, -0.0175, 3.7525, 2.61, 12.0),
    (0.088, 0.0, PI / 2, -2.8973, 2.8973, 2.61, 12.0),
]
FLANGE_D = 0.107          # flange beyond the link-7 frame along its z, m
TCP_Z = 0.1034            # tool centre point beyond the flange along the hand z, m
FINGER_STROKE = 0.04      # per finger, m
FINGER_EFFORT = 70.0      # N per finger (continuous grip force)
FINGER_VELOCITY = 0.2     # m/s
PAD = (0.020, 0.008, 0.020)   # finger pad box: x (width), y (thickness), z (height), m
HAND_BOX = (0.060, 0.200, 0.050)  # palm box, hand frame, z from 0 to its height, m

MASS = {
    "base": 2.5, "link1": 3.0, "link2": 3.0, "link3": 2.5, "link4": 2.5, "link5": 2.0,
    "link6": 1.5, "link7": 0.8, "hand": 0.7, "finger_left": 0.05, "finger_right": 0.05,
}

WHITE = (0.92, 0.92, 0.92, 1.0)
DARK = (0.22, 0.22, 0.24, 1.0)
PAD_RGBA = (0.08, 0.08, 0.08, 1.0)
MATERIALS = {"arm_white": WHITE, "joint_dark": DARK, "pad_black": PAD_RGBA}


# ---- small 3x3 helpers (no third-party packages) ----
def matmul(A, B):
    return [[sum(A[i][k] * B[k][j] for k in range(3)) for j in range(3)] for i in range(3)]


def transpose(A):
    return [[A[j][i] for j in range(3)] for i in range(3)]


def rot_rpy(r, p, y):
    cr, sr, cp, sp, cy, sy = math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(y), math.sin(y)
    Rx = [[1, 0, 0], [0, cr, -sr], [0, sr, cr]]
    Ry = [[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]]
    Rz = [[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]]
    return matmul(Rz, matmul(Ry, Rx))


def rpy_for_z_along(u):
    """rpy whose rotation maps the local z axis onto the unit vector u: R = Rz(yaw) Ry(pitch)."""
    n = math.sqrt(sum(c * c for c in u))
    ux, uy, uz = (c / n for c in u)
    pitch = math.acos(max(-1.0, min(1.0, uz)))
    yaw = math.atan2(uy, ux) if abs(pitch) > 1e-12 else 0.0
    return (0.0, pitch, yaw)


class Shape:
    def __init__(self, kind, dims, xyz, rpy=(0.0, 0.0, 0.0), rgba=WHITE):
        self.kind, self.dims, self.xyz, self.rpy, self.rgba = kind, dims, xyz, rpy, rgba

    def volume(self):
        if self.kind == "box":
            return self.dims[0] * self.dims[1] * self.dims[2]
        if self.kind == "cylinder":
            r, h = self.dims
            return PI * r * r * h
        return 4.0 / 3.0 * PI * self.dims[0] ** 3

    def local_inertia(self, m):
        if self.kind == "box":
            x, y, z = self.dims
            d = (m * (y * y + z * z) / 12, m * (x * x + z * z) / 12, m * (x * x + y * y) / 12)
        elif self.kind == "cylinder":
            r, h = self.dims
            t = m * (3 * r * r + h * h) / 12
            d = (t, t, m * r * r / 2)
        else:
            t = 0.4 * m * self.dims[0] ** 2
            d = (t, t, t)
        return [[d[0], 0, 0], [0, d[1], 0], [0, 0, d[2]]]

    def xml_geometry(self):
        if self.kind == "box":
            return '<box size="%s"/>' % fmt(self.dims)
        if self.kind == "cylinder":
            return '<cylinder radius="%s" length="%s"/>' % (num(self.dims[0]), num(self.dims[1]))
        return '<sphere radius="%s"/>' % num(self.dims[0])


def cylinder_between(p0, p1, r, rgba=WHITE):
    """A cylinder of radius r whose axis runs from point p0 to point p1 (link frame)."""
    u = [b - a for a, b in zip(p0, p1)]
    h = math.sqrt(sum(c * c for c in u))
    mid = tuple((a + b) / 2 for a, b in zip(p0, p1))
    return Shape("cylinder", (r, h), mid, rpy_for_z_along(u), rgba)


def housing(center, axis, r, length, rgba=DARK):
    """A joint housing: cylinder of radius r and the given length centred on a joint axis."""
    return Shape("cylinder", (r, length), center, rpy_for_z_along(axis), rgba)


def num(x):
    """Shortest faithful text for x (12 significant digits); round-off below 1e-12 is written as 0."""
    if abs(x) < 1e-12:
        return "0"
    return "%.12g" % x


def fmt(v):
    return " ".join(num(c) for c in v)


def composite_inertial(shapes, mass):
    vols = [s.volume() for s in shapes]
    total = sum(vols)
    ms = [mass * v / total for v in vols]
    com = [sum(m * s.xyz[i] for m, s in zip(ms, shapes)) / mass for i in range(3)]
    inertia = [[0.0] * 3 for _ in range(3)]
    for m, s in zip(ms, shapes):
        R = rot_rpy(*s.rpy)
        Il = matmul(R, matmul(s.local_inertia(m), transpose(R)))
        d = [s.xyz[i] - com[i] for i in range(3)]
        dd = sum(c * c for c in d)
        for i in range(3):
            for j in range(3):
                inertia[i][j] += Il[i][j] + m * ((dd if i == j else 0.0) - d[i] * d[j])
    return com, inertia


# ---- link geometry, each in its own link frame (modified-DH frame i sits on joint i) ----
def z_of_next(alpha):
    """Direction of joint i+1's axis in frame i (the z of RotX(alpha_i))."""
    return (0.0, -math.sin(alpha), math.cos(alpha))


SHAPES = {
    # Pedestal up to 0.14 m; joint 1 sits at 0.333 m.
    "base": [Shape("cylinder", (0.075, 0.14), (0, 0, 0.07)),
             Shape("box", (0.22, 0.22, 0.02), (0, 0, 0.01), rgba=DARK)],
    # Column from the pedestal top up to the joint-2 housing (which belongs to link 2).
    "link1": [cylinder_between((0, 0, -0.193), (0, 0, -0.06), 0.06)],
    # Joint-2 housing at the origin, then the first 0.14 m of the upper arm along joint 3's axis.
    "link2": [housing((0, 0, 0), (0, 0, 1), 0.06, 0.12),
              cylinder_between((0, -0.06, 0), (0, -0.14, 0), 0.06)],
    # Rest of the upper arm (joint-3 axis), ending at the elbow offset; elbow housing on link 4.
    "link3": [cylinder_between((0, 0, -0.176), (0, 0, 0), 0.06)],
    # Elbow housing on joint 4, then the first 0.12 m of the forearm along joint 5's axis.
    "link4": [housing((0, 0, 0), (0, 0, 1), 0.055, 0.11),
              cylinder_between((-0.0825, 0.0, 0), (-0.0825, 0.12, 0), 0.05)],
    # Forearm up to the wrist centre (joint-6 axis).
    "link5": [cylinder_between((0, 0, -0.264), (0, 0, -0.045), 0.045)],
    # Wrist housing on joint 6 and the joint-7 stator (on the side away from the flange).
    "link6": [housing((0, 0, 0), (0, 0, 1), 0.045, 0.10),
              cylinder_between((0.088, 0.06, 0), (0.088, 0.0, 0), 0.04, DARK)],
    # Flange body from joint 7 out to the flange.
    "link7": [cylinder_between((0, 0, 0), (0, 0, FLANGE_D), 0.04)],
    # Palm: a box from the flange out to where the fingers start.
    "hand": [Shape("box", HAND_BOX, (0, 0, HAND_BOX[2] / 2))],
}


def finger_shapes(sign):
    """Finger on the +y (sign=+1) or -y (sign=-1) side of the hand, in its own frame (= hand frame at q=0).

    The pad's inner face lies on y = 0 of the finger frame, so at q = 0 both pads touch and at
    q = 0.04 m each they are 80 mm apart. The finger body sits 4 mm behind the pad face, so only
    the pad makes contact with a grasped object.
    """
    pad_bottom = TCP_Z - PAD[2] / 2
    body_h = pad_bottom - HAND_BOX[2]
    body = Shape("box", (0.020, 0.012, body_h), (0, sign * (0.004 + 0.006), HAND_BOX[2] + body_h / 2), rgba=WHITE)
    pad = Shape("box", PAD, (0, sign * PAD[1] / 2, TCP_Z), rgba=PAD_RGBA)
    return [body, pad]


SHAPES["finger_left"] = finger_shapes(+1)
SHAPES["finger_right"] = finger_shapes(-1)


def link_xml(name):
    out = ['  <link name="%s">' % name]
    if name in MASS:
        com, I = composite_inertial(SHAPES[name], MASS[name])
        out.append("    <inertial>")
        out.append('      <origin xyz="%s" rpy="0 0 0"/>' % fmt(com))
        out.append('      <mass value="%s"/>' % num(MASS[name]))
        out.append('      <inertia ixx="%s" ixy="%s" ixz="%s" iyy="%s" iyz="%s" izz="%s"/>'
                   % tuple(num(v) for v in (I[0][0], I[0][1], I[0][2], I[1][1], I[1][2], I[2][2])))
        out.append("    </inertial>")
    for s in SHAPES.get(name, []):
        out.append("    <visual>")
        out.append('      <origin xyz="%s" rpy="%s"/>' % (fmt(s.xyz), fmt(s.rpy)))
        out.append("      <geometry>%s</geometry>" % s.xml_geometry())
        material = next(k for k, v in MATERIALS.items() if v == s.rgba)
        out.append('      <material name="%s"/>' % material)
        out.append("    </visual>")
    for s in SHAPES.get(name, []):
        out.append("    <collision>")
        out.append('      <origin xyz="%s" rpy="%s"/>' % (fmt(s.xyz), fmt(s.rpy)))
        out.append("      <geometry>%s</geometry>" % s.xml_geometry())
        out.append("    </collision>")
    out.append("  </link>")
    return "\n".join(out)


def joint_xml(name, kind, parent, child, xyz, rpy, axis=None, limit=None):
    out = ['  <joint name="%s" type="%s">' % (name, kind),
           '    <parent link="%s"/>' % parent, '    <child link="%s"/>' % child,
           '    <origin xyz="%s" rpy="%s"/>' % (fmt(xyz), fmt(rpy))]
    if axis is not None:
        out.append('    <axis xyz="%s"/>' % fmt(axis))
    if limit is not None:
        out.append('    <limit lower="%s" upper="%s" effort="%s" velocity="%s"/>' % tuple(num(v) for v in limit))
    out.append("  </joint>")
    return "\n".join(out)


def main():
    parts = ['<?xml version="1.0"?>',
             "<!-- Generated by make_arm7.py; edit that script, not this file. -->",
             "<!-- arm7: the published kinematics of a common 7-DoF research arm with a parallel-jaw hand,",
             "     geometry from primitives. Units: m, kg, rad, N, N*m. -->",
             '<robot name="arm7">']
    for k, v in MATERIALS.items():
        parts.append('  <material name="%s"><color rgba="%s"/></material>' % (k, fmt(v)))
    names = ["base"] + ["link%d" % i for i in range(1, 8)] + ["hand", "finger_left", "finger_right", "tcp"]
    for n in names:
        parts.append(link_xml(n))
    parent = "base"
    for i, (a, d, alpha, lo, hi, vel, eff) in enumerate(DH, start=1):
        xyz = (a, -d * math.sin(alpha), d * math.cos(alpha))
        parts.append(joint_xml("joint%d" % i, "revolute", parent, "link%d" % i, xyz, (alpha, 0, 0),
                               (0, 0, 1), (lo, hi, eff, vel)))
        parent = "link%d" % i
    parts.append(joint_xml("hand_joint", "fixed", "link7", "hand", (0, 0, FLANGE_D), (0, 0, -PI / 4)))
    finger_limit = (0.0, FINGER_STROKE, FINGER_EFFORT, FINGER_VELOCITY)
    parts.append(joint_xml("finger_joint_left", "prismatic", "hand", "finger_left", (0, 0, 0), (0, 0, 0),
                           (0, 1, 0), finger_limit))
    parts.append(joint_xml("finger_joint_right", "prismatic", "hand", "finger_right", (0, 0, 0), (0, 0, 0),
                           (0, -1, 0), finger_limit))
    parts.append(joint_xml("tcp_joint", "fixed", "hand", "tcp", (0, 0, TCP_Z), (0, 0, 0)))
    parts.append("</robot>")
    print("\n".join(parts))


if __name__ == "__main__":
    main()
