#!/usr/bin/env python3
"""Generate models/tactex_hand.urdf: a 6-DoF arm (Mitsubishi RM-501 plus a
sixth wrist axis) carrying a 9-DoF five-finger hand (after the FRH-4).

Usage:  python3 scripts/generate_hand_urdf.py [output.urdf]
        (default output: <repo>/models/tactex_hand.urdf)

Standard library only. Besides writing the URDF the script runs a simple
forward kinematics at the home pose, prints the world position of every RCP
and the palm normals, and checks that no two non-adjacent links' collision
shapes overlap (sphere / capsule exact distances, boxes approximated by
surface sampling), printing a warning list.

Frames and conventions
----------------------
* World: base_link at the origin, z up, +x is "forward" (where objects are
  placed), y to the left.
* Arm at q = 0 stands straight up along +z. arm_j1 waist yaw (z), arm_j2
  shoulder pitch (y), arm_j3 elbow pitch (y), arm_j4 wrist pitch (y),
  arm_j5 wrist roll (z), arm_j6 wrist yaw (x, i.e. about the palm normal:
  radial/ulnar deviation). Positive pitch tilts the arm toward +x.
* Hand (link `palm`, frame origin on the wrist axis arm_j6):
    +z  proximal -> distal: the fingers extend along +z at zero flexion;
    +x  the palm normal: the inner (grasping) palm face is the plane
        x = +0.0125 and looks along +x; fingers curl toward +x;
    +y  toward the thumb side (thumb at y = +0.04, little finger at -y).
  Index/middle/ring/little flexion axes are all +y (positive = curl toward
  the palm face). Every finger link frame has the same convention (z along
  the phalanx, x toward the pad side, y the flexion axis).
* palm_bend (Theta1) is a z axis on the inner palm face at y = 0 between
  middle and ring finger; positive folds palm_outer (ring, little) toward
  the inner face (cupping). The palm_outer frame origin lies on that axis.
* Thumb: thumb_j1 (Theta2, opposition) about -z of the palm at the radial
  palm edge; 0 = thumb in the palm plane, splayed 40 deg from the fingers;
  positive swings it in front of the palm face. thumb_j2 (Theta3) flexion,
  axis +y of thumb_distal, positive curls it across the palm.
* TCP: centre of the inner palm face, palm frame (0.0125, 0, 0.0475), on
  the bend axis, so it lies on both palm halves' faces for any palm_bend.
* RCPs at the fingertips: centre of each distal tip sphere.
* Home pose: arm raised and reaching forward, palm facing down/forward at
  the workspace x ~ 0.4 m, z ~ 0.3 m; fingers flexed 0.3 rad, thumb opposed.
* Capsules: a <cylinder> inside a <collision name="capsule_..."> element:
  cylinder of that length along the geometry's local z plus hemispherical
  caps of the same radius.
"""

import math
import os
import sys

from hand_urdf_math import vadd, vsub, vscale, dot, norm, mmul, mvec, mT, I3, rot_axis, rpy_to_mat, Tf

# ----------------------------------------------------------------------------
# Model parameters
# ----------------------------------------------------------------------------

HALF_PI = math.pi / 2.0

# Palm
PALM_T = 0.025          # thickness (x)
PALM_LEN = 0.085        # length of the palm boxes (z), from z = 0.005 to 0.09
PALM_Z0 = 0.005
PALM_W_IN = 0.040       # inner half width (y), y in [0.0005, 0.0405]
PALM_W_OUT = 0.040      # outer half width
PALM_GAP = 0.0005       # half gap between the two boxes at the bend axis
FACE_X = PALM_T / 2.0   # inner face x
THUMB_ALPHA = 0.70      # thumb splay from the finger direction at thumb_j1 = 0

# Home pose (non-zero joints only)
HOME = {
    "arm_j2": 0.20,
    "arm_j3": 1.80,
    "arm_j4": -0.70,
    "palm_bend": 0.10,
    "thumb_j1": 1.20,
    "thumb_j2": 0.30,
    "index_j1": 0.30, "index_j2": 0.30,
    "middle_j1": 0.30, "middle_j2": 0.30,
    "ring_j1": 0.30,
    "little_j1": 0.30,
}

# Shape records: dict(kind, name, xyz, rpy, radius/length/size)


def capsule_z(name, z0, z1, r, x=0.0, y=0.0):
    """Capsule whose total extent (caps included) is z0..z1 along link z."""
    length = max(0.0, (z1 - z0) - 2.0 * r)
    return dict(kind="capsule", name=name, xyz=(x, y, 0.5 * (z0 + z1)), rpy=(0.0, 0.0, 0.0),
                radius=r, length=length)


def capsule_seg(name, zc0, zc1, r, x=0.0, y=0.0):
    """Capsule whose segment (cap centres) runs from zc0 to zc1 along link z."""
    return dict(kind="capsule", name=name, xyz=(x, y, 0.5 * (zc0 + zc1)), rpy=(0.0, 0.0, 0.0),
                radius=r, length=zc1 - zc0)


def box(name, xyz, size, rpy=(0.0, 0.0, 0.0)):
    return dict(kind="box", name=name, xyz=xyz, rpy=rpy, size=size)


def sphere(name, xyz, r):
    return dict(kind="sphere", name=name, xyz=xyz, rpy=(0.0, 0.0, 0.0), radius=r)


# Links: name -> dict(mass, shapes)
LINKS = {}
# Joints in topological order
JOINTS = []


def link(name, mass, shapes):
    LINKS[name] = dict(mass=mass, shapes=shapes)


def joint(name, parent, child, xyz, rpy, axis, lower, upper, vel, effort, damping, friction):
    JOINTS.append(dict(name=name, parent=parent, child=child, xyz=xyz, rpy=rpy, axis=axis,
                       lower=lower, upper=upper, vel=vel, effort=effort, damping=damping,
                       friction=friction))


# ---- arm -------------------------------------------------------------------
BASE_H = 0.06
L1 = 0.19      # waist column: shoulder at z = 0.25
L2 = 0.22      # upper arm
L3 = 0.17      # forearm
L4 = 0.07      # wrist pitch body
L5 = 0.05      # wrist roll / yaw flange

link("base_link", 3.0, [box("base_box", (0.0, 0.0, BASE_H / 2.0), (0.24, 0.24, BASE_H))])
link("arm_link1", 2.5, [capsule_z("capsule_waist", 0.0, L1, 0.05)])
link("arm_link2", 2.0, [capsule_z("capsule_upper_arm", 0.0, L2, 0.04)])
link("arm_link3", 1.2, [capsule_z("capsule_forearm", 0.0, L3, 0.033)])
link("arm_link4", 0.6, [capsule_z("capsule_wrist", 0.0, L4, 0.03)])
link("arm_link5", 0.5, [box("flange_box", (0.0, 0.0, 0.025), (0.05, 0.05, 0.04))])

AD, AF = 0.8, 0.3    # arm damping / friction
joint("arm_j1", "base_link", "arm_link1", (0, 0, BASE_H), (0, 0, 0), (0, 0, 1), -2.5, 2.5, 1.5, 40.0, 1.0, 0.5)
joint("arm_j2", "arm_link1", "arm_link2", (0, 0, L1), (0, 0, 0), (0, 1, 0), -2.0, 2.0, 1.5, 60.0, 1.0, 0.5)
joint("arm_j3", "arm_link2", "arm_link3", (0, 0, L2), (0, 0, 0), (0, 1, 0), -2.0, 2.0, 1.5, 40.0, AD, AF)
joint("arm_j4", "arm_link3", "arm_link4", (0, 0, L3), (0, 0, 0), (0, 1, 0), -2.0, 2.0, 2.0, 20.0, 0.5, 0.2)
joint("arm_j5", "arm_link4", "arm_link5", (0, 0, L4), (0, 0, 0), (0, 0, 1), -2.8, 2.8, 2.0, 20.0, 0.5, 0.2)
joint("arm_j6", "arm_link5", "palm", (0, 0, L5), (0, 0, 0), (1, 0, 0), -1.6, 1.6, 2.0, 20.0, 0.5, 0.2)

# ---- palm ------------------------------------------------------------------
zc_palm = PALM_Z0 + PALM_LEN / 2.0
y_in = PALM_GAP + PALM_W_IN / 2.0
link("palm", 0.22, [box("palm_inner_box", (0.0, y_in, zc_palm), (PALM_T, PALM_W_IN, PALM_LEN))])
# palm_outer frame origin: bend axis at palm (FACE_X, 0, 0)
y_out = -(PALM_GAP + PALM_W_OUT / 2.0)
link("palm_outer", 0.12, [box("palm_outer_box", (-FACE_X, y_out, zc_palm), (PALM_T, PALM_W_OUT, PALM_LEN))])
joint("palm_bend", "palm", "palm_outer", (FACE_X, 0, 0), (0, 0, 0), (0, 0, 1), 0.0, 0.6, 3.0, 3.0, 0.02, 0.02)

FD, FF = 0.015, 0.01   # finger damping / friction

# ---- fingers ---------------------------------------------------------------
# Each finger: (name, parent link, base xyz in parent, proximal length, distal length,
#              proximal radius, distal radius, tip radius, masses)
TIP_PAD_EXTRA = 0.0005
RCPS = []   # (name, link, xyz, finger, plane_joint, pad)
PADS = []


def distal_shapes(prefix, length, rd, rt):
    tip_z = length - rt
    return [capsule_seg("capsule_" + prefix, rd, tip_z - 0.004, rd),
            sphere("tip", (0.0, 0.0, tip_z), rt)], (0.0, 0.0, tip_z)


def two_link_finger(f, parent, base, lp, ld, rp, rd, rt, mp, md, base_rpy=(0, 0, 0)):
    link(f + "_proximal", mp, [capsule_z("capsule_" + f + "_proximal", 0.0, lp, rp)])
    shapes, tip = distal_shapes(f + "_distal", ld, rd, rt)
    link(f + "_distal", md, shapes)
    joint(f + "_j1", parent, f + "_proximal", base, base_rpy, (0, 1, 0), -0.1, 1.6, 3.0, 3.0, FD, FF)
    joint(f + "_j2", f + "_proximal", f + "_distal", (0, 0, lp), (0, 0, 0), (0, 1, 0), -0.1, 1.6, 3.0, 2.0, FD, FF)
    RCPS.append((f + "_tip", f + "_distal", tip, f, f + "_j1", f + "_pad"))
    PADS.append((f + "_pad", f + "_distal", tip, rt + TIP_PAD_EXTRA))


def one_link_finger(f, parent, base, length, r, rt, m):
    lname = f + "_finger"
    tip_z = length - rt
    link(lname, m, [capsule_seg("capsule_" + lname, r, tip_z - 0.004, r),
                    sphere("tip", (0.0, 0.0, tip_z), rt)])
    joint(f + "_j1", parent, lname, base, (0, 0, 0), (0, 1, 0), -0.1, 1.6, 3.0, 2.5, FD, FF)
    RCPS.append((f + "_tip", lname, (0.0, 0.0, tip_z), f, f + "_j1", f + "_pad"))
    PADS.append((f + "_pad", lname, (0.0, 0.0, tip_z), rt + TIP_PAD_EXTRA))


# thumb
TB_LEN = 0.025
link("thumb_base", 0.015, [dict(kind="capsule", name="capsule_thumb_base", xyz=(0.0, TB_LEN / 2.0, 0.0),
                                rpy=(-HALF_PI, 0.0, 0.0), radius=0.009,
                                length=max(0.0, TB_LEN - 2 * 0.009))])
joint("thumb_j1", "palm", "thumb_base", (0.0, PALM_GAP + PALM_W_IN, 0.025), (0, 0, 0), (0, 0, -1),
      -0.2, 1.6, 3.0, 3.0, FD, FF)
shapes, tip = distal_shapes("thumb_distal", 0.055, 0.0085, 0.0078)
link("thumb_distal", 0.035, shapes)
joint("thumb_j2", "thumb_base", "thumb_distal", (0.0, TB_LEN, 0.0), (-THUMB_ALPHA, 0, 0), (0, 1, 0),
      -0.1, 1.4, 3.0, 3.0, FD, FF)
RCPS.append(("thumb_tip", "thumb_distal", tip, "thumb", "thumb_j2", "thumb_pad"))
PADS.append(("thumb_pad", "thumb_distal", tip, 0.0078 + TIP_PAD_EXTRA))

FZ = PALM_Z0 + PALM_LEN + 0.002   # finger joints 2 mm beyond the palm boxes
two_link_finger("index", "palm", (0.0, 0.030, FZ), 0.045, 0.040, 0.0085, 0.0075, 0.0075, 0.030, 0.020)
two_link_finger("middle", "palm", (0.0, 0.010, FZ + 0.002), 0.050, 0.042, 0.0085, 0.0075, 0.0075, 0.035, 0.022)
one_link_finger("ring", "palm_outer", (-FACE_X, -0.010, FZ), 0.085, 0.0085, 0.0075, 0.040)
one_link_finger("little", "palm_outer", (-FACE_X, -0.030, FZ - 0.004), 0.070, 0.008, 0.007, 0.030)

# order: arm, palm_bend, thumb, index, middle, ring, little (already topological)
FINGER_ORDER = ["thumb", "index", "middle", "ring", "little"]
RCPS.sort(key=lambda r: FINGER_ORDER.index(r[3]))
PADS.sort(key=lambda p: FINGER_ORDER.index(p[0].split("_")[0]))

TCP_XYZ = (FACE_X, 0.0, zc_palm)
PAD_T = 0.002
PALM_PAD_SIZE = (PAD_T, PALM_W_IN - 0.004, PALM_LEN - 0.01)
PALM_PADS = [
    ("palm_inner_pad", "palm", (FACE_X + 0.0005, y_in, zc_palm), PALM_PAD_SIZE),
    ("palm_outer_pad", "palm_outer", (0.0005, y_out, zc_palm), PALM_PAD_SIZE),
]

# ----------------------------------------------------------------------------
# Inertia from collision primitives (uniform density over the link's shapes)
# ----------------------------------------------------------------------------


def shape_volume(s):
    if s["kind"] == "box":
        a, b, c = s["size"]
        return a * b * c
    if s["kind"] == "sphere":
        return 4.0 / 3.0 * math.pi * s["radius"] ** 3
    r, h = s["radius"], s["length"]
    return math.pi * r * r * h + 4.0 / 3.0 * math.pi * r ** 3


def shape_inertia_local(s, m):
    """Inertia about the shape centroid in the shape frame (diagonal)."""
    if s["kind"] == "box":
        a, b, c = s["size"]
        return (m / 12.0 * (b * b + c * c), m / 12.0 * (a * a + c * c), m / 12.0 * (a * a + b * b))
    if s["kind"] == "sphere":
        i = 0.4 * m * s["radius"] ** 2
        return (i, i, i)
    r, h = s["radius"], s["length"]
    vc, vs = math.pi * r * r * h, 4.0 / 3.0 * math.pi * r ** 3
    mc, ms = m * vc / (vc + vs), m * vs / (vc + vs)
    izz = mc * r * r / 2.0 + ms * 2.0 * r * r / 5.0
    ixx = mc * (h * h / 12.0 + r * r / 4.0) + ms * (2.0 * r * r / 5.0 + h * h / 4.0 + 3.0 * h * r / 8.0)
    return (ixx, ixx, izz)


def link_inertial(ld):
    shapes, mass = ld["shapes"], ld["mass"]
    vols = [shape_volume(s) for s in shapes]
    vt = sum(vols)
    masses = [mass * v / vt for v in vols]
    com = (0.0, 0.0, 0.0)
    for s, m in zip(shapes, masses):
        com = vadd(com, vscale(s["xyz"], m / mass))
    I = [[0.0] * 3 for _ in range(3)]
    for s, m in zip(shapes, masses):
        d = shape_inertia_local(s, m)
        R = rpy_to_mat(s["rpy"])
        Il = mmul(mmul(R, ((d[0], 0, 0), (0, d[1], 0), (0, 0, d[2]))), mT(R))
        r = vsub(s["xyz"], com)
        rr = dot(r, r)
        for i in range(3):
            for j in range(3):
                I[i][j] += Il[i][j] + m * ((rr if i == j else 0.0) - r[i] * r[j])
    for i in range(3):
        for j in range(3):
            if abs(I[i][j]) < 1e-15:
                I[i][j] = 0.0
    return com, I


def check_inertia(name, I):
    # symmetric 3x3 positive definite: leading minors > 0
    m1 = I[0][0]
    m2 = I[0][0] * I[1][1] - I[0][1] * I[1][0]
    m3 = (I[0][0] * (I[1][1] * I[2][2] - I[1][2] * I[2][1])
          - I[0][1] * (I[1][0] * I[2][2] - I[1][2] * I[2][0])
          + I[0][2] * (I[1][0] * I[2][1] - I[1][1] * I[2][0]))
    ok = m1 > 0 and m2 > 0 and m3 > 0
    a, b, c = I[0][0], I[1][1], I[2][2]
    ok = ok and a + b >= c and a + c >= b and b + c >= a
    if not ok:
        raise SystemExit("invalid inertia for link %s: %r" % (name, I))


# ----------------------------------------------------------------------------
# URDF writer
# ----------------------------------------------------------------------------


def f(x):
    s = "%.6g" % x
    return "0" if s in ("-0", "0") else s


def v3(v):
    return " ".join(f(x) for x in v)


def geometry_xml(s, cylinder_ok=True):
    if s["kind"] == "box":
        return '<box size="%s"/>' % v3(s["size"])
    if s["kind"] == "sphere":
        return '<sphere radius="%s"/>' % f(s["radius"])
    return '<cylinder radius="%s" length="%s"/>' % (f(s["radius"]), f(s["length"]))


HEADER = """
  tactex_hand.urdf: GENERATED by scripts/generate_hand_urdf.py; edit the script, not this file.

  6-DoF arm (Mitsubishi RM-501 + wrist yaw) with a 9-DoF five-finger hand (FRH-4 style).
  Frames:
   * World = base_link: origin on the floor under the waist axis, z up, +x forward (workspace).
     Arm at q = 0 points straight up (+z). arm_j1 waist yaw (z), arm_j2 shoulder pitch (y),
     arm_j3 elbow pitch (y), arm_j4 wrist pitch (y), arm_j5 wrist roll (z), arm_j6 wrist yaw (x,
     about the palm normal). Positive pitch tilts toward +x. Shoulder at z = 0.25 m.
   * palm (child of arm_j6, origin on the wrist axis): fingers extend along +z; the inner
     (grasping) palm face is the plane x = +0.0125 and its outward normal is +x; +y points to the
     thumb side (thumb at +y, little finger at -y). Palm: 0.085 long (z), 0.081 wide (y),
     0.025 thick (x); boxes span z = 0.005 .. 0.09.
   * Every finger link: z along the phalanx (proximal to distal), x toward the pad side, flexion
     axis +y; positive flexion curls toward the palm face (+x). Index/middle/ring/little flexion
     axes are parallel (for palm_bend = 0).
   * palm_bend (Theta1): axis z on the inner face at y = 0 (between middle and ring); positive
     folds palm_outer (ring, little) toward the palm face. palm_outer origin lies on this axis.
   * thumb_j1 (Theta2, opposition) about -z at the radial palm edge: 0 = thumb in the palm plane
     splayed 40 deg, positive swings it in front of the palm. thumb_j2 (Theta3) flexion (+y of
     thumb_distal) curls it across the palm.
   * TCP: centre of the inner palm face, palm (0.0125, 0, 0.0475), on the bend axis.
     Fingertip RCPs: centres of the tip spheres (collision name "tip").
   * Home pose (tactex/home): arm raised, reaching forward, palm facing down/forward toward the
     workspace around x = 0.4 m, z = 0.3 m; fingers flexed 0.3 rad, thumb opposed, palm_bend 0.1.
  Capsules: a cylinder inside a collision named "capsule_*" means a capsule (cylinder of that
  length along the local z plus hemispherical caps of the same radius).
  The tactex element (ignored by urdfdom) declares arm/palm joints, home pose, RCPs and tactile pads.
"""


def write_urdf(path):
    out = ['<?xml version="1.0"?>', "<!--" + HEADER + "-->", '<robot name="tactex_hand">']
    out.append('  <material name="arm_grey"><color rgba="0.6 0.6 0.65 1"/></material>')
    out.append('  <material name="hand_dark"><color rgba="0.25 0.25 0.3 1"/></material>')
    out.append('  <material name="pad_blue"><color rgba="0.3 0.5 0.9 1"/></material>')
    hand_links = set()
    stack = ["palm"]
    while stack:
        l = stack.pop()
        hand_links.add(l)
        stack += [j["child"] for j in JOINTS if j["parent"] == l]
    for name, ld in LINKS.items():
        com, I = link_inertial(ld)
        check_inertia(name, I)
        mat = "hand_dark" if name in hand_links else "arm_grey"
        out.append('  <link name="%s">' % name)
        out.append("    <inertial>")
        out.append('      <origin xyz="%s" rpy="0 0 0"/>' % v3(com))
        out.append('      <mass value="%s"/>' % f(ld["mass"]))
        out.append('      <inertia ixx="%s" ixy="%s" ixz="%s" iyy="%s" iyz="%s" izz="%s"/>'
                   % (f(I[0][0]), f(I[0][1]), f(I[0][2]), f(I[1][1]), f(I[1][2]), f(I[2][2])))
        out.append("    </inertial>")
        for s in ld["shapes"]:
            m = "pad_blue" if s["name"] == "tip" else mat
            origin = '<origin xyz="%s" rpy="%s"/>' % (v3(s["xyz"]), v3(s["rpy"]))
            out.append('    <visual name="%s">' % s["name"])
            out.append("      " + origin)
            out.append("      <geometry>%s</geometry>" % geometry_xml(s))
            out.append('      <material name="%s"/>' % m)
            out.append("    </visual>")
            if s["kind"] == "capsule":
                # visual caps
                R = rpy_to_mat(s["rpy"])
                ax = mvec(R, (0.0, 0.0, 1.0))
                for k, sign in (("a", -1.0), ("b", 1.0)):
                    c = vadd(s["xyz"], vscale(ax, sign * s["length"] / 2.0))
                    out.append('    <visual name="%s_cap_%s">' % (s["name"], k))
                    out.append('      <origin xyz="%s" rpy="0 0 0"/>' % v3(c))
                    out.append('      <geometry><sphere radius="%s"/></geometry>' % f(s["radius"]))
                    out.append('      <material name="%s"/>' % m)
                    out.append("    </visual>")
            out.append('    <collision name="%s">' % s["name"])
            out.append("      " + origin)
            out.append("      <geometry>%s</geometry>" % geometry_xml(s))
            out.append("    </collision>")
        out.append("  </link>")
    for j in JOINTS:
        out.append('  <joint name="%s" type="revolute">' % j["name"])
        out.append('    <parent link="%s"/>' % j["parent"])
        out.append('    <child link="%s"/>' % j["child"])
        out.append('    <origin xyz="%s" rpy="%s"/>' % (v3(j["xyz"]), v3(j["rpy"])))
        out.append('    <axis xyz="%s"/>' % v3(j["axis"]))
        out.append('    <limit lower="%s" upper="%s" velocity="%s" effort="%s"/>'
                   % (f(j["lower"]), f(j["upper"]), f(j["vel"]), f(j["effort"])))
        out.append('    <dynamics damping="%s" friction="%s"/>' % (f(j["damping"]), f(j["friction"])))
        out.append("  </joint>")
    # tactex extension
    out.append("  <tactex>")
    out.append('    <arm joints="%s"/>' % " ".join("arm_j%d" % i for i in range(1, 7)))
    out.append('    <palm joint="palm_bend"/>')
    for j in JOINTS:
        if j["name"] in HOME:
            out.append('    <home joint="%s" position="%s"/>' % (j["name"], f(HOME[j["name"]])))
    out.append('    <rcp name="tcp" link="palm" xyz="%s"/>' % v3(TCP_XYZ))
    for (n, l, xyz, fi, pj, pad) in RCPS:
        out.append('    <rcp name="%s" link="%s" xyz="%s" finger="%s" plane_joint="%s" pad="%s"/>'
                   % (n, l, v3(xyz), fi, pj, pad))
    for (n, l, xyz, r) in PADS:
        out.append('    <pad name="%s" link="%s">' % (n, l))
        out.append('      <origin xyz="%s" rpy="0 0 0"/>' % v3(xyz))
        out.append('      <geometry><sphere radius="%s"/></geometry>' % f(r))
        out.append("    </pad>")
    for (n, l, xyz, size) in PALM_PADS:
        out.append('    <pad name="%s" link="%s" palm="true">' % (n, l))
        out.append('      <origin xyz="%s" rpy="0 0 0"/>' % v3(xyz))
        out.append('      <geometry><box size="%s"/></geometry>' % v3(size))
        out.append('      <normal xyz="1 0 0"/>')
        out.append("    </pad>")
    out.append("  </tactex>")
    out.append("</robot>")
    text = "\n".join(out) + "\n"
    assert "--" not in HEADER
    d = os.path.dirname(os.path.abspath(path))
    os.makedirs(d, exist_ok=True)
    with open(path, "w") as fh:
        fh.write(text)


# ----------------------------------------------------------------------------
# FK and self-collision check
# ----------------------------------------------------------------------------


def fk(q):
    """World transforms of all links for joint positions q (dict)."""
    T = {"base_link": Tf()}
    for j in JOINTS:
        Tj = Tf(rpy_to_mat(j["rpy"]), j["xyz"])
        Tq = Tf(rot_axis(j["axis"], q.get(j["name"], 0.0)))
        T[j["child"]] = T[j["parent"]] * Tj * Tq
    return T


def world_shapes(T):
    res = []
    for name, ld in LINKS.items():
        for s in ld["shapes"]:
            Ts = T[name] * Tf(rpy_to_mat(s["rpy"]), s["xyz"])
            res.append((name, s, Ts))
    return res


def seg_seg(p1, q1, p2, q2):
    d1, d2, r = vsub(q1, p1), vsub(q2, p2), vsub(p1, p2)
    a, e, f_ = dot(d1, d1), dot(d2, d2), dot(d2, r)
    eps = 1e-12
    if a <= eps and e <= eps:
        return norm(r)
    if a <= eps:
        s, t = 0.0, min(1.0, max(0.0, f_ / e))
    else:
        c = dot(d1, r)
        if e <= eps:
            t, s = 0.0, min(1.0, max(0.0, -c / a))
        else:
            b = dot(d1, d2)
            den = a * e - b * b
            s = min(1.0, max(0.0, (b * f_ - c * e) / den)) if den > eps else 0.0
            t = (b * s + f_) / e
            if t < 0.0:
                t, s = 0.0, min(1.0, max(0.0, -c / a))
            elif t > 1.0:
                t, s = 1.0, min(1.0, max(0.0, (b - c) / a))
    c1 = vadd(p1, vscale(d1, s))
    c2 = vadd(p2, vscale(d2, t))
    return norm(vsub(c1, c2))


def point_box(p, Ts, size):
    """Signed distance from world point p to box (negative inside)."""
    lp = mvec(mT(Ts.R), vsub(p, Ts.p))
    h = [x / 2.0 for x in size]
    qd = [abs(lp[i]) - h[i] for i in range(3)]
    outside = math.sqrt(sum(max(x, 0.0) ** 2 for x in qd))
    inside = min(max(qd[0], max(qd[1], qd[2])), 0.0)
    return outside + inside


def as_core(s, Ts):
    """Return ('seg', p0, p1, r) for sphere/capsule, or ('box', Ts, size)."""
    if s["kind"] == "box":
        return ("box", Ts, s["size"])
    if s["kind"] == "sphere":
        return ("seg", Ts.p, Ts.p, s["radius"])
    h = s["length"] / 2.0
    return ("seg", Ts.apply((0, 0, -h)), Ts.apply((0, 0, h)), s["radius"])


def box_samples(Ts, size, n=7):
    h = [x / 2.0 for x in size]
    pts = []
    for i in range(n):
        for j in range(n):
            for k in range(n):
                u = (-h[0] + 2 * h[0] * i / (n - 1), -h[1] + 2 * h[1] * j / (n - 1),
                     -h[2] + 2 * h[2] * k / (n - 1))
                if i in (0, n - 1) or j in (0, n - 1) or k in (0, n - 1):
                    pts.append(Ts.apply(u))
    return pts


def shape_distance(a, b):
    if a[0] == "seg" and b[0] == "seg":
        return seg_seg(a[1], a[2], b[1], b[2]) - a[3] - b[3]
    if a[0] == "box" and b[0] == "box":
        d1 = min(point_box(p, b[1], b[2]) for p in box_samples(a[1], a[2]))
        d2 = min(point_box(p, a[1], a[2]) for p in box_samples(b[1], b[2]))
        return min(d1, d2)
    if a[0] == "box":
        a, b = b, a
    n = 41
    best = float("inf")
    for i in range(n):
        p = vadd(a[1], vscale(vsub(a[2], a[1]), i / (n - 1.0)))
        best = min(best, point_box(p, b[1], b[2]) - a[3])
    return best


def self_collisions(q, near=0.001):
    T = fk(q)
    adjacent = set()
    for j in JOINTS:
        adjacent.add(frozenset((j["parent"], j["child"])))
    ws = world_shapes(T)
    hits = []
    for i in range(len(ws)):
        for k in range(i + 1, len(ws)):
            la, sa, Ta = ws[i]
            lb, sb, Tb = ws[k]
            if la == lb or frozenset((la, lb)) in adjacent:
                continue
            d = shape_distance(as_core(sa, Ta), as_core(sb, Tb))
            if d < near:
                hits.append((la, sa["name"], lb, sb["name"], d))
    return hits


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    path = sys.argv[1] if len(sys.argv) > 1 else os.path.join(here, "..", "models", "tactex_hand.urdf")
    write_urdf(path)
    print("wrote %s" % os.path.normpath(path))

    T = fk(HOME)
    print("\nHome pose: %s" % ", ".join("%s=%g" % (k, v) for k, v in HOME.items()))
    print("RCP world positions at home [m]:")
    print("  %-11s %-13s % .4f % .4f % .4f" % (("tcp", "palm") + T["palm"].apply(TCP_XYZ)))
    for (n, l, xyz, _, _, _) in RCPS:
        print("  %-11s %-13s % .4f % .4f % .4f" % ((n, l) + T[l].apply(xyz)))
    for (n, l, xyz, _) in PALM_PADS:
        nrm = mvec(T[l].R, (1.0, 0.0, 0.0))
        c = T[l].apply(xyz)
        print("  %-15s normal (% .3f % .3f % .3f) centre (% .4f % .4f % .4f)" % ((n,) + nrm + c))
    fingers_dir = mvec(T["palm"].R, (0.0, 0.0, 1.0))
    print("  palm +z (finger direction) (% .3f % .3f % .3f)" % fingers_dir)
    nrm = mvec(T["palm"].R, (1.0, 0.0, 0.0))
    tcp = T["palm"].apply(TCP_XYZ)
    if abs(nrm[2]) > 1e-9 and nrm[2] < 0:
        for z in (0.35, 0.30, 0.25):
            t = (z - tcp[2]) / nrm[2]
            p = vadd(tcp, vscale(nrm, t))
            print("  palm normal ray hits z=%.2f at x=%.3f y=%.3f (distance %.3f)" % (z, p[0], p[1], t))

    warnings = 0
    for label, q in (("home", HOME), ("zero", {})):
        hits = self_collisions(q)
        print("\nSelf-collision check (%s pose, non-adjacent links, distance < 1 mm):" % label)
        if not hits:
            print("  none")
        for h in hits:
            kind = "OVERLAP" if h[4] < 0 else "near"
            print("  WARNING %s: %s/%s <-> %s/%s  distance %.4f m" % ((kind,) + h))
            warnings += h[4] < 0
    return 1 if warnings else 0


if __name__ == "__main__":
    sys.exit(main())
