#!/usr/bin/env python3
"""Coverage of a cylinder's surface by region, from a contact cloud.

usage: tactex_cylinder_regions.py CLOUD.pcd --center X,Y,Z --radius R --length L [--axis y]
                                  [--samples N] [--strip S]

Splits the surface into the two end caps and strips of the side along the axis (S wide, default
2 cm) and prints for each the fraction of area-uniform surface samples within 5 mm of a contact
(the coverage of docs/RESULTS.md, per region). The cloud is a PCD written by tactex (binary,
float32 x y z first), e.g. by `build/services/exploration/tactex_explore_scene SCENE 2500 sim
out.pcd` or `tactex explore --out DIR` (DIR/cloud.pcd). Uses the ground truth: an evaluation
tool, never fed to the controller.
"""
import argparse
import sys

import numpy as np

COVER_RADIUS = 0.005


def read_pcd(path):
    """Points (N x 3) of a binary or ASCII PCD whose first three fields are x y z."""
    try:
        with open(path, "rb") as f:
            data = f.read()
    except OSError as e:
        sys.exit("%s: cannot read the cloud: %s" % (path, e.strerror))
    header, fields, sizes, types, n = {}, [], [], [], 0
    pos = 0
    while True:
        end = data.find(b"\n", pos)
        if end < 0:
            sys.exit("%s: not a PCD file (no DATA line)" % path)
        line = data[pos:end].decode("ascii", errors="replace").strip()
        pos = end + 1
        if not line or line.startswith("#"):
            continue
        key, _, rest = line.partition(" ")
        header[key] = rest.split()
        if key == "DATA":
            break
    try:
        fields, sizes, types = header["FIELDS"], [int(x) for x in header["SIZE"]], header["TYPE"]
        counts = [int(x) for x in header.get("COUNT", ["1"] * len(fields))]
        n = int(header["POINTS"][0])
        kind = header["DATA"][0]
    except (KeyError, ValueError, IndexError):
        sys.exit("%s: not a PCD file (FIELDS, SIZE, TYPE, POINTS or DATA missing or malformed)" % path)
    if fields[:3] != ["x", "y", "z"] or sizes[:3] != [4, 4, 4] or types[:3] != ["F", "F", "F"]:
        sys.exit("%s: the first three fields must be float32 x y z, got %s" % (path, fields[:3]))
    if kind == "ascii":
        try:
            rows = [r.split() for r in data[pos:].decode("ascii").splitlines() if r.strip()]
            pts = np.array([[float(v) for v in r[:3]] for r in rows if len(r) >= 3])
        except (UnicodeDecodeError, ValueError):
            sys.exit("%s: malformed ASCII point rows" % path)
        if len(pts) != n:
            sys.exit("%s: POINTS says %d, the file has %d complete rows" % (path, n, len(pts)))
        return pts.reshape(-1, 3)
    if kind != "binary":
        sys.exit("%s: DATA %s is not supported (binary or ascii)" % (path, kind))
    stride = sum(sz * c for sz, c in zip(sizes, counts))
    if n < 0 or len(data) - pos < n * stride:
        sys.exit("%s: truncated: %d points of %d bytes need %d bytes, the file has %d" %
                 (path, n, stride, n * stride, len(data) - pos))
    raw = np.frombuffer(data[pos:pos + n * stride], dtype=np.uint8).reshape(n, stride)
    return raw[:, :12].copy().view(np.float32).reshape(n, 3).astype(float)


def surface_samples(radius, length, count, rng):
    """Area-uniform samples in the cylinder's frame (axis z) and a region key per sample."""
    side, cap = 2 * np.pi * radius * length, np.pi * radius * radius
    u = rng.random(count) * (side + 2 * cap)
    th = rng.random(count) * 2 * np.pi
    on_side = u < side
    rr = np.where(on_side, radius, radius * np.sqrt(rng.random(count)))
    z = np.where(on_side, (rng.random(count) - 0.5) * length,
                 np.where(u < side + cap, 0.5 * length, -0.5 * length))
    return np.stack([rr * np.cos(th), rr * np.sin(th), z], axis=1), on_side


def nearest_distance(samples, cloud):
    out = np.empty(len(samples))
    chunk = max(1, min(2000, 2 * 10 ** 7 // max(1, len(cloud))))  # ~160 MB of distances at most
    c2 = (cloud ** 2).sum(axis=1)
    for i in range(0, len(samples), chunk):
        s = samples[i:i + chunk]
        d2 = (s ** 2).sum(axis=1)[:, None] - 2 * s @ cloud.T + c2[None, :]
        out[i:i + chunk] = np.sqrt(np.maximum(d2.min(axis=1), 0.0))
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("cloud")
    ap.add_argument("--center", required=True, help="cylinder centre in the world frame [m], x,y,z")
    ap.add_argument("--radius", type=float, required=True)
    ap.add_argument("--length", type=float, required=True)
    ap.add_argument("--axis", choices=["x", "y", "z"], default="y", help="world axis of the cylinder")
    ap.add_argument("--samples", type=int, default=20000)
    ap.add_argument("--strip", type=float, default=0.02, help="width of the side's strips [m]")
    a = ap.parse_args()
    try:
        center = np.array([float(v) for v in a.center.split(",")])
    except ValueError:
        center = np.zeros(0)
    if center.shape != (3,) or not np.all(np.isfinite(center)):
        ap.error("--center must be three finite numbers x,y,z, got %r" % a.center)
    for name in ("radius", "length", "strip"):
        v = getattr(a, name)
        if not (np.isfinite(v) and 0 < v <= 10):
            ap.error("--%s must be in (0, 10] m, got %g" % (name, v))
    if not 100 <= a.samples <= 10 ** 6:
        ap.error("--samples must be in [100, 1e6], got %d" % a.samples)
    cloud = read_pcd(a.cloud)
    if len(cloud) == 0:
        sys.exit("%s: no points" % a.cloud)
    # cloud into the cylinder's frame: axis -> z
    order = {"x": [1, 2, 0], "y": [2, 0, 1], "z": [0, 1, 2]}[a.axis]
    local = (cloud - center)[:, order]
    samples, on_side = surface_samples(a.radius, a.length, a.samples, np.random.default_rng(0))
    covered = nearest_distance(samples, local) < COVER_RADIUS
    print("total coverage %.3f (%d contacts, %d samples)" % (covered.mean(), len(cloud), a.samples))
    for sign, name in ((-1, "-"), (1, "+")):
        m = ~on_side & (np.sign(samples[:, 2]) == sign)
        if m.any():
            print("cap %s%s: %.2f" % (name, a.axis, covered[m].mean()))
    lo = -0.5 * a.length
    while lo < 0.5 * a.length - 1e-9:
        hi = min(lo + a.strip, 0.5 * a.length)
        m = on_side & (samples[:, 2] >= lo) & (samples[:, 2] < hi)
        if m.any():
            print("side %s %+.3f..%+.3f m: %.2f" % (a.axis, lo, hi, covered[m].mean()))
        lo = hi


if __name__ == "__main__":
    main()
