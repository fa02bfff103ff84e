#!/usr/bin/python3
"""Generates the shape set: seven meshes unlike the paper's sphere, cylinder and
receiver, and one scene each that places it in the hand's reach.

  models/objects/shapes/NAME.obj   the mesh (metres, object frame, origin at the
                                   centre of its bounding box, outward normals)
  models/shapes/shape_NAME.yaml    the scene (models/scenes/*.yaml format; not in
                                   the `tactex scenes` catalogue: pass the path,
                                   `tactex explore --local --scene models/shapes/shape_NAME.yaml`)

Shapes: torus, mug with a handle, L-bracket, cone, box with a through-hole,
ellipsoid, and a composite (a box with a cylinder and a sphere on it). Each is
a closed surface of a few thousand triangles; the mug and the composite are
unions whose triangles inside another part are dropped (as the receiver's), so
their seams keep sub-triangle gaps only. The sizes are the paper's objects'
(6-16 cm). Deterministic: the same files every run.

usage: make_shape_set.py [--check]   (--check: print triangle counts and bounds only)
"""
import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from tactex_quality import winding  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
MESH_DIR = os.path.join(ROOT, "models", "objects", "shapes")
SCENE_DIR = os.path.join(ROOT, "models", "shapes")


class Mesh:
    """Vertices with a lookup that merges equal points, so shared edges stay shared."""

    def __init__(self):
        self.v, self.f, self._index = [], [], {}

    def vert(self, p):
        key = tuple(int(round(c * 1e7)) for c in p)
        if key not in self._index:
            self._index[key] = len(self.v)
            self.v.append([float(c) for c in p])
        return self._index[key]

    def tri(self, a, b, c):
        ia, ib, ic = self.vert(a), self.vert(b), self.vert(c)
        if len({ia, ib, ic}) == 3:
            self.f.append((ia, ib, ic))

    def quad(self, a, b, c, d):
        """Counter-clockwise a, b, c, d seen from outside."""
        self.tri(a, b, c)
        self.tri(a, c, d)

    def grid(self, pts):
        """An (M x N x 3) grid of points as quads, its normal along d/du x d/dv."""
        for i in range(len(pts) - 1):
            for j in range(len(pts[0]) - 1):
                self.quad(pts[i][j], pts[i + 1][j], pts[i + 1][j + 1], pts[i][j + 1])

    def arrays(self):
        return np.array(self.v, float), np.array(self.f, int)


def revolve(profile, n):
    """Surface of revolution about z of a polyline of (r, z) points, from the
    bottom of the axis (r = 0) to its top (r = 0); outward when the profile runs
    counter-clockwise in the (r, z) half plane."""
    m = Mesh()
    th = [2 * math.pi * k / n for k in range(n + 1)]
    ring = [[(r * math.cos(t), r * math.sin(t), z) for t in th[::-1]] for r, z in profile]
    m.grid(ring)
    return m


def refine(profile, step):
    """The polyline with points added so that no segment exceeds step [m]."""
    out = [profile[0]]
    for (r0, z0), (r1, z1) in zip(profile, profile[1:]):
        k = max(1, int(math.ceil(math.hypot(r1 - r0, z1 - z0) / step)))
        out += [(r0 + (r1 - r0) * i / k, z0 + (z1 - z0) * i / k) for i in range(1, k + 1)]
    return out


def torus_points(R, r, nu, nv, centre=(0, 0, 0), axis="z"):
    """Grid of a torus with major radius R and tube radius r about the given axis."""
    pts = []
    for i in range(nu + 1):
        u = 2 * math.pi * i / nu
        row = []
        for j in range(nv + 1):
            w = 2 * math.pi * j / nv
            x, y, z = (R + r * math.cos(w)) * math.cos(u), (R + r * math.cos(w)) * math.sin(u), r * math.sin(w)
            if axis == "y":  # ring in the x-z plane
                x, y, z = x, -z, y  # a rotation about x by 90 degrees
            row.append((x + centre[0], y + centre[1], z + centre[2]))
        pts.append(row)
    return pts


def torus():
    m = Mesh()
    m.grid(torus_points(0.040, 0.014, 72, 28))
    return m


def ellipsoid():
    a, b, c, nu, nv = 0.060, 0.035, 0.030, 36, 64
    m = Mesh()
    rows = []
    for i in range(nu + 1):
        t = -math.pi / 2 + math.pi * i / nu
        rows.append([(a * math.cos(t) * math.cos(2 * math.pi * j / nv), b * math.cos(t) * math.sin(2 * math.pi * j / nv),
                      c * math.sin(t)) for j in range(nv + 1)])
    m.grid(rows[::-1])  # latitude downward: outward normals
    return m


def cone():
    R, H = 0.045, 0.090
    prof = refine([(0.0, -H / 2), (R, -H / 2), (0.0, H / 2)], 0.004)
    return revolve(prof, 64)


def cylinder_profile(r, h, step):
    return refine([(0.0, -h / 2), (r, -h / 2), (r, h / 2), (0.0, h / 2)], step)


def voxels(cells, size):
    """Closed surface of a union of grid cells (set of (i, j, k), edge size [m]),
    one quad per exposed cell face."""
    m = Mesh()
    dirs = [(1, 0, 0), (-1, 0, 0), (0, 1, 0), (0, -1, 0), (0, 0, 1), (0, 0, -1)]
    for c in cells:
        for d in dirs:
            if (c[0] + d[0], c[1] + d[1], c[2] + d[2]) in cells:
                continue
            axis = [k for k in range(3) if d[k]][0]
            u, v = (axis + 1) % 3, (axis + 2) % 3  # u x v along +axis
            if d[axis] < 0:
                u, v = v, u  # keep the face counter-clockwise from outside
            base = [c[k] + (1 if (k == axis and d[axis] > 0) else 0) for k in range(3)]
            pts = []
            for a in (0, 1):
                row = []
                for b in (0, 1):
                    p = list(base)
                    p[u] += a
                    p[v] += b
                    row.append(tuple(size * q for q in p))
                pts.append(row)
            m.grid(pts)
    return m


def l_bracket():
    s = 0.005  # cell [m]: legs 9 and 7 cm long, 1.5 cm thick, 5 cm wide
    cells = {(i, j, k) for i in range(18) for j in range(10) for k in range(3)}
    cells |= {(i, j, k) for i in range(3) for j in range(10) for k in range(3, 14)}
    return voxels(cells, s)


def holed_box():
    """A 7 x 7 x 3 cm block with a 3 cm through-hole along z."""
    hw, hz, rh, n, nr, nz = 0.035, 0.015, 0.015, 64, 6, 8
    m = Mesh()
    th = [2 * math.pi * k / n for k in range(n + 1)]
    hole = [(rh * math.cos(t), rh * math.sin(t)) for t in th]
    # the square's point on the ray at t (n divisible by 8: the corners are on rays)
    sq = [(hw * math.cos(t) / max(abs(math.cos(t)), abs(math.sin(t))),
           hw * math.sin(t) / max(abs(math.cos(t)), abs(math.sin(t)))) for t in th]

    def lerp(p, q, a):
        return (p[0] + (q[0] - p[0]) * a, p[1] + (q[1] - p[1]) * a)

    for z, up in ((hz, True), (-hz, False)):
        rows = [[lerp(hole[k], sq[k], i / nr) + (z,) for i in range(nr + 1)] for k in range(n + 1)]
        m.grid(rows[::-1] if up else rows)
    walls_out = [[sq[k] + (-hz + 2 * hz * i / nz,) for i in range(nz + 1)] for k in range(n + 1)]
    walls_in = [[hole[k] + (-hz + 2 * hz * i / nz,) for i in range(nz + 1)] for k in range(n + 1)]
    m.grid(walls_out)
    m.grid(walls_in[::-1])
    return m


def union(parts):
    """Triangles of each part that lie outside every other part (by their centroids)."""
    arrays = [p.arrays() for p in parts]
    m = Mesh()
    for i, (v, f) in enumerate(arrays):
        cen = v[f].mean(axis=1)
        keep = np.ones(len(f), bool)
        for j, (v2, f2) in enumerate(arrays):
            if j != i:
                keep &= winding(cen, v2, f2) < 0.5
        for t in f[keep]:
            m.tri(*v[t])
    return m


def mug():
    """Outer radius 4 cm, 9 cm tall, 4 mm wall, open top, a C-shaped handle on +x."""
    R, H, w, b = 0.040, 0.090, 0.004, 0.006
    prof = refine([(0.0, -H / 2), (R, -H / 2), (R, H / 2), (R - w, H / 2), (R - w, -H / 2 + b), (0.0, -H / 2 + b)],
                  0.008)
    body = revolve(prof, 48)
    # the handle: the outer half of a ring in the x-z plane centred on the wall; its
    # cut ends lie inside the wall (the tube's 6 mm radius against the wall's 4 mm)
    ring = Mesh()
    ring.grid(torus_points(0.025, 0.006, 36, 12, centre=(R, 0.0, 0.0), axis="y"))
    bv, bf = body.arrays()
    rv, rf = ring.arrays()
    m = Mesh()
    cen = bv[bf].mean(axis=1)
    for t in bf[winding(cen, rv, rf) < 0.5]:
        m.tri(*bv[t])
    cen = rv[rf].mean(axis=1)
    for t in rf[(cen[:, 0] > R - w / 2) & (winding(cen, bv, bf) < 0.5)]:
        m.tri(*rv[t])
    return m


def composite():
    """A 10 x 6 x 3 cm box, a cylinder (r 2 cm, 5 cm tall) on one end and a sphere (r 2.5 cm) on the other."""
    base = voxels({(i, j, k) for i in range(20) for j in range(12) for k in range(6)}, 0.005)
    base = shifted(base, (-0.05, -0.03, -0.04))
    cyl = shifted(revolve(cylinder_profile(0.020, 0.050, 0.005), 48), (-0.025, 0.0, 0.0))
    sph = Mesh()
    sph.grid([[(0.025 + 0.025 * math.cos(t) * math.cos(p), 0.025 * math.cos(t) * math.sin(p), -0.005 + 0.025 * math.sin(t))
               for p in np.linspace(0, 2 * math.pi, 49)] for t in np.linspace(math.pi / 2, -math.pi / 2, 25)])
    return union([base, cyl, sph])


def shifted(m, d):
    out = Mesh()
    v, f = m.arrays()
    for t in f:
        out.tri(*(v[t] + np.array(d)))
    return out


# name: (builder, position [m], rpy_deg, description); positions as the paper's close scenes
SHAPES = {
    "torus": (torus, [0.38, 0.0, 0.27], [90, 0, 0], "torus R 4 cm, tube r 1.4 cm, ring upright across the hand"),
    "mug": (mug, [0.38, 0.0, 0.27], [0, 0, 90], "mug r 4 cm, 9 cm tall, open top, C handle toward +y"),
    "l_bracket": (l_bracket, [0.38, 0.0, 0.27], [0, 0, 0], "L-bracket, legs 9 and 7 cm, 1.5 cm thick, 5 cm wide"),
    "cone": (cone, [0.38, 0.0, 0.28], [0, 0, 0], "cone r 4.5 cm at the base, 9 cm tall, apex up"),
    "holed_box": (holed_box, [0.38, 0.0, 0.27], [0, 90, 0], "7 x 7 x 3 cm block, 3 cm through-hole along the approach"),
    "ellipsoid": (ellipsoid, [0.38, 0.0, 0.27], [0, 0, 90], "ellipsoid with semi-axes 6, 3.5, 3 cm, long axis across the hand"),
    "composite": (composite, [0.38, 0.0, 0.27], [0, 0, 90], "a 10 x 6 x 3 cm box with a cylinder and a sphere on top"),
}


def centred(m):
    """The mesh moved so that its bounding box is centred at the origin."""
    v, f = m.arrays()
    v = v - (v.min(axis=0) + v.max(axis=0)) / 2
    return v, f


def misoriented(v, f, count=400):
    """Fraction of sampled triangles whose normal points into the solid (judged 1 mm off the face)."""
    rng = np.random.default_rng(1)
    pick = f[rng.choice(len(f), min(count, len(f)), replace=False)]
    a, b, c = v[pick[:, 0]], v[pick[:, 1]], v[pick[:, 2]]
    n = np.cross(b - a, c - a)
    n /= np.linalg.norm(n, axis=1, keepdims=True)
    cen = (a + b + c) / 3
    return float(((winding(cen + 0.001 * n, v, f) > 0.5) | (winding(cen - 0.001 * n, v, f) < 0.5)).mean())


def write_obj(path, name, desc, v, f):
    with open(path, "w") as out:
        out.write("# %s: %s; generated by scripts/make_shape_set.py\n" % (name, desc))
        out.write("# units: m; origin at the centre of the bounding box; %d triangles\n" % len(f))
        for p in v:
            out.write("v %.6f %.6f %.6f\n" % tuple(p))
        for t in f:
            out.write("f %d %d %d\n" % tuple(t + 1))


def write_scene(path, name, desc, pos, rpy):
    with open(path, "w") as out:
        out.write("# Shape set (scripts/make_shape_set.py): %s\n" % desc)
        out.write("name: shape_%s\n" % name)
        out.write('description: "%s"\n' % desc)
        out.write("object:\n  kind: mesh\n  mesh: ../objects/shapes/%s.obj\n" % name)
        out.write("  position: [%s]\n  rpy_deg: [%s]\n" % (", ".join("%g" % x for x in pos), ", ".join("%g" % x for x in rpy)))


def main(argv):
    check = "--check" in argv[1:]
    if any(a != "--check" for a in argv[1:]):
        sys.stderr.write(__doc__)
        return 2
    os.makedirs(MESH_DIR, exist_ok=True)
    os.makedirs(SCENE_DIR, exist_ok=True)
    for name, (build, pos, rpy, desc) in SHAPES.items():
        v, f = centred(build())
        # closed and outward: the winding number at points just outside is ~0, volume > 0
        a, b, c = v[f[:, 0]], v[f[:, 1]], v[f[:, 2]]
        volume = np.einsum("ij,ij->i", a, np.cross(b, c)).sum() / 6
        print("%-10s %5d triangles, extents %s mm, volume %.1f cm^3" % (
            name, len(f), " x ".join("%.0f" % (1000 * e) for e in v.max(0) - v.min(0)), volume * 1e6))
        bad = misoriented(v, f)
        if volume <= 0 or bad > 0.01:
            raise SystemExit("%s: %.1f %% of the triangles face inward" % (name, 100 * bad))
        if not check:
            write_obj(os.path.join(MESH_DIR, name + ".obj"), name, desc, v, f)
            write_scene(os.path.join(SCENE_DIR, "shape_" + name + ".yaml"), name, desc, pos, rpy)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
