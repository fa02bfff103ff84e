"""The true surface of a run's object, from report.json's "object", for figures.

Distances, area-uniform surface samples and a triangulation for drawing, in the
world frame [m]. The primitives are exact (sphere, cylinder, box, capsule, as
hal/src/analytic_ground_truth.cpp builds them: cylinders and capsules along the
object's z, box sizes and cylinder lengths full, a capsule's length without its
caps); a mesh is read from its file if it is an OBJ (vertices times mesh_scale),
and has unsigned distances only. Evaluation only, like report.json's
coverage_5mm: nothing here feeds the controller.
"""
import math
import os

import numpy as np

PRIMITIVES = ("sphere", "cylinder", "box", "capsule")


def rotation(roll, pitch, yaw):
    """R = Rz(yaw) Ry(pitch) Rx(roll), report.json's pose convention."""
    cr, sr, cp, sp, cy, sy = (math.cos(roll), math.sin(roll), math.cos(pitch), math.sin(pitch),
                              math.cos(yaw), math.sin(yaw))
    return np.array([[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                     [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
                     [-sp, cp * sr, cp * cr]])


def read_obj(path):
    """Vertices (V x 3) and triangles (F x 3, fanned from polygons) of an OBJ file."""
    verts, faces = [], []
    with open(path) as f:
        for line in f:
            parts = line.split()
            if not parts:
                continue
            if parts[0] == "v":
                verts.append([float(v) for v in parts[1:4]])
            elif parts[0] == "f":
                # "f 1/2/3 ..." : the vertex index before the first slash, 1-based, negative from the end
                idx = [int(p.split("/")[0]) for p in parts[1:]]
                idx = [i - 1 if i > 0 else len(verts) + i for i in idx]
                faces += [[idx[0], idx[k], idx[k + 1]] for k in range(1, len(idx) - 1)]
    return np.array(verts, float).reshape(-1, 3), np.array(faces, int).reshape(-1, 3)


class Truth:
    """One object: kind, its dimensions, the pose (R, t) and, for meshes, the triangles."""

    def __init__(self, obj, report_dir="."):
        self.kind = obj.get("kind")
        x, y, z, roll, pitch, yaw = obj.get("pose", [0, 0, 0, 0, 0, 0])
        self.R, self.t = rotation(roll, pitch, yaw), np.array([x, y, z], float)
        self.radius, self.length = obj.get("radius", 0.0), obj.get("length", 0.0)
        self.size = np.array(obj.get("size", [0, 0, 0]), float)
        self.tris = None  # triangles in the object frame, T x 3 x 3
        self.note = ""
        if self.kind == "mesh":
            path = obj.get("mesh", "")
            if not os.path.isabs(path) and not os.path.exists(path):
                path = os.path.join(report_dir, path)
            if not path.lower().endswith(".obj"):
                self.note = "no ground truth drawn: %s is not an OBJ file" % os.path.basename(path)
            elif not os.path.exists(path):
                self.note = "no ground truth drawn: %s not found" % path
            else:
                v, f = read_obj(path)
                self.tris = (v * float(obj.get("mesh_scale", 1.0)))[f]
        elif self.kind not in PRIMITIVES:
            self.note = "no ground truth: unknown object kind %r" % self.kind

    @property
    def known(self):
        return self.kind in PRIMITIVES or self.tris is not None

    @property
    def signed(self):
        """True where distance() is signed (outside > 0): the primitives."""
        return self.kind in PRIMITIVES

    def to_local(self, p_W):
        return (np.asarray(p_W, float).reshape(-1, 3) - self.t) @ self.R

    def to_world(self, p_O):
        return p_O @ self.R.T + self.t

    def distance(self, p_W):
        """Distance of each point to the surface [m]: signed for primitives, unsigned for meshes."""
        p = self.to_local(p_W)
        if self.kind == "sphere":
            return np.linalg.norm(p, axis=1) - self.radius
        if self.kind == "box":
            q = np.abs(p) - self.size / 2
            return np.linalg.norm(np.maximum(q, 0), axis=1) + np.minimum(q.max(axis=1), 0)
        if self.kind == "cylinder":
            q = np.stack([np.hypot(p[:, 0], p[:, 1]) - self.radius, np.abs(p[:, 2]) - self.length / 2], 1)
            return np.linalg.norm(np.maximum(q, 0), axis=1) + np.minimum(q.max(axis=1), 0)
        if self.kind == "capsule":
            h = self.length / 2
            axis = np.stack([np.zeros(len(p)), np.zeros(len(p)), np.clip(p[:, 2], -h, h)], 1)
            return np.linalg.norm(p - axis, axis=1) - self.radius
        return triangle_distance(p, self.tris)

    def sample(self, n, seed=7):
        """n area-uniform points on the surface, world frame."""
        rng = np.random.default_rng(seed)
        if self.kind == "sphere":
            p = unit(rng, n) * self.radius
        elif self.kind == "box":
            s = self.size
            areas = np.array([s[1] * s[2], s[0] * s[2], s[0] * s[1]])
            axis = rng.choice(3, n, p=areas / areas.sum())
            p = (rng.random((n, 3)) - 0.5) * s
            p[np.arange(n), axis] = np.where(rng.random(n) < 0.5, -0.5, 0.5) * s[axis]
        elif self.kind in ("cylinder", "capsule"):
            p = self._sample_round(rng, n)
        else:
            a, b, c = self.tris[:, 0], self.tris[:, 1], self.tris[:, 2]
            area = np.linalg.norm(np.cross(b - a, c - a), axis=1)
            k = rng.choice(len(area), n, p=area / area.sum())
            u, v = rng.random(n), rng.random(n)
            flip = u + v > 1
            u, v = np.where(flip, 1 - u, u), np.where(flip, 1 - v, v)
            p = a[k] + u[:, None] * (b[k] - a[k]) + v[:, None] * (c[k] - a[k])
        return self.to_world(p)

    def _sample_round(self, rng, n):
        r, h = self.radius, self.length / 2
        side = 2 * np.pi * r * self.length
        caps = (2 if self.kind == "cylinder" else 4) * np.pi * r * r
        on_side = rng.random(n) * (side + caps) < side
        phi = rng.random(n) * 2 * np.pi
        p = np.stack([r * np.cos(phi), r * np.sin(phi), (rng.random(n) - 0.5) * self.length], 1)
        end = np.where(rng.random(n) < 0.5, -h, h)
        if self.kind == "cylinder":
            rho = r * np.sqrt(rng.random(n))
            cap = np.stack([rho * np.cos(phi), rho * np.sin(phi), end], 1)
        else:
            d = unit(rng, n)
            cap = r * d + np.stack([0 * end, 0 * end, np.where(d[:, 2] >= 0, h, -h)], 1)
        return np.where(on_side[:, None], p, cap)

    def triangles(self):
        """Triangles (T x 3 x 3) of the surface in the world frame, for drawing."""
        if self.tris is not None:
            return self.to_world(self.tris.reshape(-1, 3)).reshape(-1, 3, 3)
        u = np.linspace(0, 2 * np.pi, 37)
        if self.kind == "sphere":
            uu, vv = np.meshgrid(u, np.linspace(0, np.pi, 19))
            grid = self.radius * np.stack([np.cos(uu) * np.sin(vv), np.sin(uu) * np.sin(vv), np.cos(vv)], -1)
            quads = [grid]
        elif self.kind in ("cylinder", "capsule"):
            quads = round_grids(self.kind, self.radius, self.length / 2, u)
        else:
            quads = box_grids(self.size / 2)
        tris = np.concatenate([grid_triangles(g) for g in quads])
        return self.to_world(tris.reshape(-1, 3)).reshape(-1, 3, 3)


def unit(rng, n):
    d = rng.normal(size=(n, 3))
    return d / np.linalg.norm(d, axis=1, keepdims=True)


def grid_triangles(g):
    """Two triangles per cell of an (M x N x 3) grid of points."""
    a, b, c, d = g[:-1, :-1], g[1:, :-1], g[1:, 1:], g[:-1, 1:]
    return np.concatenate([np.stack([a, b, c], -2).reshape(-1, 3, 3), np.stack([a, c, d], -2).reshape(-1, 3, 3)])


def round_grids(kind, r, h, u):
    """Side and end grids of a cylinder or capsule along z."""
    z = np.linspace(-h, h, 10)
    uu, zz = np.meshgrid(u, z)
    side = np.stack([r * np.cos(uu), r * np.sin(uu), zz], -1)
    grids = [side]
    for sign in (-1, 1):
        if kind == "cylinder":
            rr, uu = np.meshgrid(np.linspace(0, r, 4), u)
            grids.append(np.stack([rr * np.cos(uu), rr * np.sin(uu), sign * h + 0 * rr], -1))
        else:
            vv, uu = np.meshgrid(np.linspace(0, np.pi / 2, 8), u)
            grids.append(np.stack([r * np.cos(uu) * np.sin(vv), r * np.sin(uu) * np.sin(vv),
                                   sign * (h + r * np.cos(vv))], -1))
    return grids


def box_grids(half):
    """The six faces of a box with half extents half, one 2 x 2 grid each."""
    grids = []
    for axis in range(3):
        i, j = [k for k in range(3) if k != axis]
        for sign in (-1, 1):
            g = np.zeros((2, 2, 3))
            a, b = np.meshgrid([-half[i], half[i]], [-half[j], half[j]])
            g[..., i], g[..., j], g[..., axis] = a, b, sign * half[axis]
            grids.append(g)
    return grids


def triangle_distance(p, tris, chunk=64):
    """Unsigned distance of each point (N x 3) to the nearest of the triangles (T x 3 x 3)."""
    centre = tris.mean(axis=1)
    reach = np.linalg.norm(tris - centre[:, None], axis=2).max(axis=1)
    verts = tris.reshape(-1, 3)
    out = np.empty(len(p))
    # neighbouring points together, so that each chunk needs only the triangles near it
    order = np.lexsort(np.floor(p / 0.01).T[::-1])
    for s in range(0, len(p), chunk):
        idx = order[s:s + chunk]
        q = p[idx, None, :]
        upper = np.linalg.norm(q - verts, axis=2).min(axis=1)  # the nearest vertex
        lower = np.linalg.norm(q - centre, axis=2) - reach
        near = (lower <= upper[:, None]).any(axis=0)
        out[idx] = np.linalg.norm(q - closest_on_triangles(q, tris[near]), axis=2).min(axis=1)
    return out


def closest_on_triangles(q, tris):
    """Closest points (N x T x 3) of every triangle to every point (N x 1 x 3); Ericson, 5.1.5."""
    a, b, c = tris[:, 0], tris[:, 1], tris[:, 2]
    ab, ac, ap = b - a, c - a, q - a
    d1, d2 = (ab * ap).sum(-1), (ac * ap).sum(-1)
    bp, cp = q - b, q - c
    d3, d4 = (ab * bp).sum(-1), (ac * bp).sum(-1)
    d5, d6 = (ab * cp).sum(-1), (ac * cp).sum(-1)
    va, vb, vc = d3 * d6 - d5 * d4, d5 * d2 - d1 * d6, d1 * d4 - d3 * d2
    with np.errstate(divide="ignore", invalid="ignore"):
        # inside the face, then the three edges, then the three vertices (later regions win)
        denom = va + vb + vc
        res = a + ab * (vb / denom)[..., None] + ac * (vc / denom)[..., None]
        edges = [(vc <= 0) & (d1 >= 0) & (d3 <= 0), (vb <= 0) & (d2 >= 0) & (d6 <= 0),
                 (va <= 0) & (d4 - d3 >= 0) & (d5 - d6 >= 0)]
        params = [d1 / (d1 - d3), d2 / (d2 - d6), (d4 - d3) / ((d4 - d3) + (d5 - d6))]
        starts, dirs = [a, a, b], [ab, ac, c - b]
        for m, t, s0, dv in zip(edges, params, starts, dirs):
            res = np.where(m[..., None], s0 + np.nan_to_num(t)[..., None] * dv, res)
    for m, v in (((d1 <= 0) & (d2 <= 0), a), ((d3 >= 0) & (d4 <= d3), b), ((d6 >= 0) & (d5 <= d6), c)):
        res = np.where(m[..., None], np.broadcast_to(v, res.shape), res)
    return res
