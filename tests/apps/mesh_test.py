#!/usr/bin/env python3
"""`tactex mesh RUN_DIR`: a surface from an explored sphere's cloud, within
2 mm of the true surface on average, written as a valid PLY and recorded in
report.json.

usage: mesh_test.py TACTEX WORK_DIR
"""
import json
import os
import shutil
import subprocess
import sys


def main():
    tactex, work = sys.argv[1], sys.argv[2]
    shutil.rmtree(work, ignore_errors=True)
    run = subprocess.run([tactex, "explore", "--local", "--backend", "stub", "--backend-options", "{time_scale: 0}",
                          "--scene", "sphere_r50_close", "--quiet", "--out", work], capture_output=True, text=True,
                         timeout=300)
    if run.returncode != 0:
        print(run.stdout, run.stderr)
        return 1
    m = subprocess.run([tactex, "mesh", work], capture_output=True, text=True, timeout=300)
    failures = []
    if m.returncode != 0:
        failures.append(f"tactex mesh: exit {m.returncode}: {m.stderr}")
    ply = os.path.join(work, "mesh.ply")
    head = open(ply, "rb").read(400).split(b"end_header")[0].decode() if os.path.exists(ply) else ""
    if "element vertex" not in head or "element face" not in head:
        failures.append(f"mesh.ply header: {head!r}")
    s = json.load(open(os.path.join(work, "report.json"))).get("surface", {})
    mean = s.get("mean_distance_mm")
    if not (isinstance(mean, float) and mean < 2.0):
        failures.append(f"mean distance to the sphere {mean!r} mm, expected below 2 mm")
    if not s.get("triangles", 0) > 1000:
        failures.append(f"{s.get('triangles')} triangles")
    # a folder without a cloud: a clear refusal
    r = subprocess.run([tactex, "mesh", os.path.dirname(work)], capture_output=True, text=True, timeout=60)
    if r.returncode != 2 or "cannot read" not in r.stderr:
        failures.append(f"mesh of a folder without cloud.pcd: exit {r.returncode}, {r.stderr!r}")
    for f in failures:
        print("FAIL:", f)
    if not failures:
        print(f"ok: {s['vertices']} vertices, {s['triangles']} triangles, mean {mean:.2f} mm, "
              f"max {s['max_distance_mm']:.1f} mm from the true sphere")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
