"""Exploration quality of runs against the ground truth: coverage over the steps
and the signed distance of the contacts to the true surface; the shape set.

Evaluation only (like report.json's coverage_5mm): nothing here feeds the
controller. Used by tactex_experiments.py; alone:

  tactex_quality.py RUN_DIR [RUN_DIR ...]   one line of figures per run folder
  tactex_quality.py --experiments OUT [--jobs J]
                                           quality.md / quality.json of a tactex_experiments.py
                                           output folder, from its runs (the start-pose runs if any)

Coverage at step s = fraction of 20 000 area-uniform surface samples within
5 mm of a contact whose `step` field (cloud.pcd) is <= s (a run that ended
before s: its final coverage). Signed distance of a
contact [mm]: > 0 outside the object, < 0 inside; exact for the primitives, and
for a mesh its unsigned distance to the triangles with the sign of the
generalised winding number (inside where it is > 0.5; the meshes are closed up
to sub-triangle seams).
"""
import glob
import json
import math
import os
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, HERE)
from tactex_truth import Truth, closest_on_triangles  # noqa: E402

COVER_RADIUS = 0.005      # [m], report.json's coverage_5mm
COVER_SAMPLES = 20000     # report.json's sample count
STEPS = (250, 500, 1000, 1500, 2500)   # coverage is reported at these steps
TARGET = 0.90             # steps_to_90: first step at which coverage >= this
CLEAN_MM = 2.0            # a contact farther than this from the surface is an outlier [mm]
SHAPE_DIR = os.path.join(ROOT, "models", "shapes")


def shape_scenes():
    """The shape set's scenes: name -> scene file (models/shapes/shape_*.yaml)."""
    return {os.path.basename(p)[:-5]: p for p in sorted(glob.glob(os.path.join(SHAPE_DIR, "shape_*.yaml")))}


def winding(points, v, f, chunk=256):
    """Generalised winding number of each point (N x 3) for the triangles (v, f): ~1 inside, ~0 outside
    (van Oosterom and Strackee's solid angle per triangle)."""
    a, b, c = v[f[:, 0]], v[f[:, 1]], v[f[:, 2]]
    out = np.zeros(len(points))
    for s in range(0, len(points), chunk):
        p = points[s:s + chunk, None, :]
        x, y, z = a - p, b - p, c - p
        lx, ly, lz = (np.linalg.norm(q, axis=2) for q in (x, y, z))
        det = np.einsum("ijk,ijk->ij", x, np.cross(y, z))
        den = (lx * ly * lz + np.einsum("ijk,ijk->ij", x, y) * lz + np.einsum("ijk,ijk->ij", y, z) * lx
               + np.einsum("ijk,ijk->ij", z, x) * ly)
        out[s:s + chunk] = np.arctan2(det, den).sum(axis=1) / (2 * math.pi)
    return out


def mesh_distance(truth, p_O):
    """Unsigned distance [m] of each point (N x 3, object frame) to the mesh's triangles. A point's
    distance is at most that to the nearest triangle centroid (a surface point), so only the
    triangles whose centroid lies within that plus the largest centroid-to-vertex reach are tested."""
    from scipy.spatial import cKDTree
    tris = truth.tris
    cen = tris.mean(axis=1)
    reach = np.linalg.norm(tris - cen[:, None], axis=2).max()
    tree = cKDTree(cen)
    bound, _ = tree.query(p_O)
    out = np.empty(len(p_O))
    for i, (q, b) in enumerate(zip(p_O, bound)):
        near = tree.query_ball_point(q, b + reach)
        out[i] = np.linalg.norm(closest_on_triangles(q[None, None, :], tris[near])[0] - q, axis=1).min()
    return out


def signed_distance(truth, pts):
    """Signed distance [m] of each contact (N x 3, world) to the true surface, outside > 0. For a
    mesh the sign is taken only where it can matter (more than 0.1 mm off the surface)."""
    if truth.signed or not len(pts):
        return truth.distance(pts)
    p_O = truth.to_local(pts)
    d = mesh_distance(truth, p_O)
    off = d > 1e-4
    tris = truth.tris
    v, f = tris.reshape(-1, 3), np.arange(3 * len(tris)).reshape(-1, 3)
    inside = np.zeros(len(d), bool)
    inside[off] = np.abs(winding(p_O[off], v, f)) > 0.5
    return np.where(inside, -d, d)


def first_covered(samples, pts, steps, radius=COVER_RADIUS):
    """For each surface sample, the first step at which a contact lies within radius (inf: never)."""
    from scipy.spatial import cKDTree
    out = np.full(len(samples), np.inf)
    if not len(pts):
        return out
    near = cKDTree(pts).query_ball_point(samples, radius)
    for i, idx in enumerate(near):
        if idx:
            out[i] = steps[idx].min()
    return out


def read_run(outdir):
    """report.json, the contacts (N x 3), their steps and pads of one run folder; None without ground truth."""
    from tactex_plot import read_pcd
    path = os.path.join(outdir, "report.json")
    if not os.path.exists(path):
        return None
    with open(path) as f:
        report = json.load(f)
    obj = report.get("object")
    pcd = os.path.join(outdir, "cloud.pcd")
    if not obj or not os.path.exists(pcd):
        return None
    cloud = read_pcd(pcd)
    pts = np.stack([cloud[c] for c in "xyz"], -1).reshape(-1, 3)
    if "step" not in cloud:
        raise ValueError("%s: cloud.pcd has no step field" % pcd)
    return report, Truth(obj, outdir), pts, cloud["step"], cloud.get("pad")


def quality(outdir):
    """The quality figures of one run folder (dict), or None when it has no ground truth."""
    got = read_run(outdir)
    if got is None:
        return None
    report, truth, pts, steps, pads = got
    if not truth.known:
        return None
    first = first_covered(truth.sample(COVER_SAMPLES), pts, steps)
    last = int(report.get("steps") or (steps.max() if len(steps) else 0))
    cov = {s: float((first <= s).mean()) for s in STEPS}
    reached = np.sort(first[np.isfinite(first)])
    k = int(math.ceil(TARGET * len(first))) - 1
    to90 = float(reached[k]) if k < len(reached) else None
    d = 1000 * signed_distance(truth, pts)
    names = report.get("pads") or []
    out = {"dir": outdir, "contacts": int(len(pts)), "steps": last, "coverage_at": cov,
           "coverage_end": float((first <= last).mean()), "steps_to_90": to90}
    if len(d):
        a = np.abs(d)
        far = a > CLEAN_MM
        by_pad = {}
        if pads is not None:
            for p in np.unique(pads[far]).astype(int):
                name = names[p] if 0 <= p < len(names) else str(p)
                by_pad[name] = int((pads[far] == p).sum())
        out.update({"max_outside_mm": float(max(d.max(), 0.0)), "max_inside_mm": float(max(-d.min(), 0.0)),
                    "p999_mm": float(np.percentile(a, 99.9)), "mean_mm": float(a.mean()),
                    "over_2mm": int(far.sum()), "over_2mm_by_pad": by_pad})
    return out


def _median(v):
    v = sorted(x for x in v if x is not None)
    return v[len(v) // 2] if len(v) % 2 else (0.5 * (v[len(v) // 2 - 1] + v[len(v) // 2]) if v else None)


def _median_steps(v):
    """Median of step counts where None is never (counts as infinitely late); None if that is the median."""
    v = sorted(math.inf if x is None else x for x in v)
    if not v:
        return None
    m = v[(len(v) - 1) // 2] if len(v) % 2 else 0.5 * (v[len(v) // 2 - 1] + v[len(v) // 2])
    return None if math.isinf(m) else m


ORDER = {"tactex": 0, "paper": 1, "naive": 2}  # the methods' order in the tables


def summarise(runs):
    """Per (scene, strategy): medians of coverage at STEPS, mean / min of the final coverage,
    median steps to 90 %, and the distance figures over all contacts of all its runs."""
    rows = []
    for (scene, strategy), qs in sorted(runs.items(), key=lambda kv: (ORDER.get(kv[0][1], 9), kv[0][1], kv[0][0])):
        qs = [q for q in qs if q]
        if not qs:
            continue
        end = [q["coverage_end"] for q in qs]
        t90 = [q["steps_to_90"] for q in qs]
        row = {"scene": scene, "strategy": strategy, "runs": len(qs),
               "coverage_median_at": {s: _median([q["coverage_at"][s] for q in qs]) for s in STEPS},
               "coverage_mean": sum(end) / len(end), "coverage_min": min(end),
               "steps_to_90_median": _median_steps(t90),
               "reached_90": sum(t is not None for t in t90)}
        with_d = [q for q in qs if "mean_mm" in q]
        if with_d:
            n = sum(q["contacts"] for q in with_d)
            row.update({"max_outside_mm": max(q["max_outside_mm"] for q in with_d),
                        "max_inside_mm": max(q["max_inside_mm"] for q in with_d),
                        "p999_mm_worst": max(q["p999_mm"] for q in with_d),
                        "mean_mm": sum(q["mean_mm"] * q["contacts"] for q in with_d) / max(1, n),
                        "over_2mm": sum(q["over_2mm"] for q in with_d), "contacts": n})
            pads = {}
            for q in with_d:
                for k, v in q["over_2mm_by_pad"].items():
                    pads[k] = pads.get(k, 0) + v
            row["over_2mm_by_pad"] = pads
        rows.append(row)
    return rows


def _pct(v):
    return "–" if v is None else "%.1f" % (100 * v)


def _mm(v, digits=1):
    return "–" if v is None else ("%." + str(digits) + "f") % v


def table(rows):
    """Markdown: one line per scene and strategy."""
    head = ("| scene | strategy | runs | cov. median at 250 / 500 / 1000 / 1500 / 2500 steps [%] | "
            "steps to 90 % (median; runs reaching) | final mean / min [%] | outside max mm | inside max mm | "
            "p99.9 \\|d\\| mm (worst run) | mean \\|d\\| mm | contacts > 2 mm |")
    lines = [head, "|" + "---|" * 11]
    for r in rows:
        cov = " / ".join(_pct(r["coverage_median_at"][s]) for s in STEPS)
        t90 = r["steps_to_90_median"]
        lines.append("| %s | %s | %d | %s | %s (%d/%d) | %s / %s | %s | %s | %s | %s | %s |" % (
            r["scene"], r["strategy"], r["runs"], cov, "–" if t90 is None else "%d" % t90, r["reached_90"], r["runs"],
            _pct(r["coverage_mean"]), _pct(r["coverage_min"]), _mm(r.get("max_outside_mm")),
            _mm(r.get("max_inside_mm")), _mm(r.get("p999_mm_worst"), 2), _mm(r.get("mean_mm"), 2),
            "%d of %d" % (r["over_2mm"], r["contacts"]) if "over_2mm" in r else "–"))
    return "\n".join(lines)


def write_quality(out, results, shapes=(), jobs=1):
    """quality.md / quality.json for the runs (tactex_experiments' result dicts with "scene",
    "strategy", "rc" and "dir"), the shipped scenes and the shape set in separate tables, with
    `jobs` processes; returns the markdown."""
    import concurrent.futures as cf
    ok = [r for r in results if r["rc"] == 0]
    with cf.ProcessPoolExecutor(max_workers=jobs) as pool:
        found = dict(zip([r["dir"] for r in ok], pool.map(quality, [r["dir"] for r in ok])))
    runs = {}
    for r in results:
        runs.setdefault((r["scene"], r["strategy"]), []).append(found.get(r["dir"]))
    rows = summarise(runs)
    with open(os.path.join(out, "quality.json"), "w") as f:
        json.dump({"steps": STEPS, "clean_mm": CLEAN_MM, "rows": rows,
                   "runs": {"%s/%s" % k: v for k, v in runs.items()}}, f, indent=2)
    main = [r for r in rows if r["scene"] not in shapes]
    own = [r for r in rows if r["scene"] in shapes]
    text = "### Shipped scenes\n\n" + table(main) + "\n"
    if own:
        text += "\n### Shape set (models/shapes)\n\n" + table(own) + "\n"
    with open(os.path.join(out, "quality.md"), "w") as f:
        f.write(text)
    return text


def experiment_runs(out):
    """The start-pose runs of a tactex_experiments.py output folder (OUT/poses/STRATEGY/SCENE_STANDOFF),
    or its default-pose runs (OUT/STRATEGY/SCENE) when it has none; a run that did not succeed is
    left out of the figures, as tactex_experiments.py leaves it out."""
    def run(rep, scene):
        d = os.path.dirname(rep)
        with open(rep) as f:
            ok = json.load(f).get("final_state") == "SUCCEEDED"  # as tactex explore's exit status
        return {"scene": scene(d), "strategy": os.path.basename(os.path.dirname(d)), "rc": 0 if ok else 1, "dir": d}

    runs = [run(rep, lambda d: os.path.basename(d).rsplit("_", 1)[0])
            for rep in sorted(glob.glob(os.path.join(out, "poses", "*", "*", "report.json")))]
    return runs or [run(rep, os.path.basename) for rep in sorted(glob.glob(os.path.join(out, "*", "*", "report.json")))]


def main(argv):
    if len(argv) < 2:
        sys.stderr.write(__doc__)
        return 2
    if argv[1] == "--experiments":
        if len(argv) not in (3, 5) or (len(argv) == 5 and argv[3] != "--jobs"):
            sys.stderr.write(__doc__)
            return 2
        jobs = int(argv[4]) if len(argv) == 5 else 1
        if not 1 <= jobs <= 64:
            sys.stderr.write("tactex_quality: --jobs must be in [1, 64]\n")
            return 2
        runs = experiment_runs(argv[2])
        if not runs:
            sys.stderr.write("tactex_quality: %s holds no runs (report.json)\n" % argv[2])
            return 1
        print(write_quality(argv[2], runs, {r["scene"] for r in runs if r["scene"].startswith("shape_")}, jobs))
        return 0
    for d in argv[1:]:
        q = quality(d)
        if q is None:
            print("%s: no ground truth or no cloud" % d)
            continue
        print("%s: coverage %s at steps %s; 90 %% at %s; outside max %.2f mm, inside max %.2f mm, p99.9 %.2f mm, "
              "mean %.3f mm, %d of %d > 2 mm %s" % (
                  d, " / ".join(_pct(q["coverage_at"][s]) for s in STEPS), "/".join(map(str, STEPS)),
                  q["steps_to_90"], q.get("max_outside_mm", 0), q.get("max_inside_mm", 0), q.get("p999_mm", 0),
                  q.get("mean_mm", 0), q.get("over_2mm", 0), q["contacts"], q.get("over_2mm_by_pad", {})))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
