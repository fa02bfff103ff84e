#!/usr/bin/env python3
"""Runs `tactex explore ... --out DIR` and checks what a user reads: the exit
status, every output file, report.json's fields, and the two cloud files'
layout (what PCL, Open3D and CloudCompare read by name).

usage: explore_report_test.py TACTEX OUT_DIR [--steps N] [--min-coverage C] [--param NAME=VALUE]... [--no-contacts]
       -- EXPLORE_ARGS...
"""
import argparse
import json
import math
import os
import struct
import subprocess
import sys

FILES = ["cloud.pcd", "cloud.ply", "progress.csv", "events.csv", "attractive_remaining.csv", "joints.csv",
         "report.json"]

PCD_FIELDS = ["FIELDS x y z normal_x normal_y normal_z pad step", "SIZE 4 4 4 4 4 4 4 4",
              "TYPE F F F F F F I I", "COUNT 1 1 1 1 1 1 1 1"]
PLY_PROPERTIES = ["property float x", "property float y", "property float z", "property float nx",
                  "property float ny", "property float nz", "property int pad", "property int step"]
POINT = struct.Struct("<ffffffii")


def split_header(data, last_line):
    """(header lines, body) of a file whose header ends with last_line."""
    end = data.find(last_line)
    if end < 0:
        return None, b""
    end += len(last_line)
    return data[:end].decode("ascii", errors="replace").splitlines(), data[end:]


def cloud_failures(out, report):
    """What is wrong with cloud.pcd and cloud.ply: layouts, the same points in
    both, as many as report.json's cloud_points, normals unit or all NaN."""
    failures = []
    with open(os.path.join(out, "cloud.pcd"), "rb") as f:
        pcd, pcd_body = split_header(f.read(), b"DATA binary\n")
    with open(os.path.join(out, "cloud.ply"), "rb") as f:
        ply, ply_body = split_header(f.read(), b"end_header\n")
    if pcd is None or [l for l in pcd if l.split(" ")[0] in ("FIELDS", "SIZE", "TYPE", "COUNT")] != PCD_FIELDS \
            or "VERSION 0.7" not in pcd:
        return [f"cloud.pcd header is not binary v0.7 with {PCD_FIELDS}: {pcd}"]
    n = int([l for l in pcd if l.startswith("POINTS ")][0].split()[1])
    want_ply = ["ply", "format binary_little_endian 1.0", f"element vertex {n}", *PLY_PROPERTIES, "end_header"]
    if ply != want_ply:
        failures.append(f"cloud.ply header {ply}, expected {want_ply}")
    if n != report.get("cloud_points") or len(pcd_body) != n * POINT.size:
        failures.append(f"cloud.pcd: POINTS {n}, {len(pcd_body)} body bytes, cloud_points {report.get('cloud_points')}")
    if ply_body != pcd_body:
        failures.append("cloud.ply and cloud.pcd hold different points")
    for i, (x, y, z, nx, ny, nz, pad, step) in enumerate(POINT.iter_unpack(pcd_body[:n * POINT.size])):
        finite = [math.isfinite(c) for c in (nx, ny, nz)]
        unit = all(finite) and abs(math.sqrt(nx * nx + ny * ny + nz * nz) - 1.0) < 1e-3
        if not (unit or not any(finite)) or pad < -1 or not 0 <= step <= report.get("steps", 0):
            failures.append(f"cloud.pcd point {i}: normal ({nx}, {ny}, {nz}) pad {pad} step {step}")
            break
    return failures


def main():
    argv = sys.argv[1:]
    sep = argv.index("--")
    p = argparse.ArgumentParser()
    p.add_argument("tactex")
    p.add_argument("out")
    p.add_argument("--steps", type=int, required=True, help="the step count report.json must show")
    p.add_argument("--min-coverage", type=float, default=None, help="coverage_5mm floor, 0..1")
    p.add_argument("--param", action="append", default=[], help="NAME=VALUE report.json's params must show")
    p.add_argument("--no-contacts", action="store_true", help="the run must end without a contact")
    a = p.parse_args(argv[:sep])
    cmd = [a.tactex, "explore", *argv[sep + 1:], "--quiet", "--force", "--out", a.out]
    run = subprocess.run(cmd, capture_output=True, text=True, timeout=600)
    failures = []
    if run.returncode != 0:
        failures.append(f"exit status {run.returncode}, expected 0")
    for f in FILES:
        if not os.path.isfile(os.path.join(a.out, f)):
            failures.append(f"missing output {f}")
    report = {}
    try:
        with open(os.path.join(a.out, "report.json")) as fh:
            report = json.load(fh)
    except (OSError, ValueError) as e:
        failures.append(f"report.json unreadable: {e}")
    if report:
        if report.get("final_state") != "SUCCEEDED":
            failures.append(f"final_state {report.get('final_state')!r}, expected 'SUCCEEDED'")
        if report.get("steps") != a.steps:
            failures.append(f"steps {report.get('steps')}, expected {a.steps}")
        if report.get("partial") is not False:
            failures.append(f"partial {report.get('partial')!r}, expected false")
        if (report.get("contacts", 0) == 0) != a.no_contacts or report.get("contacts") != report.get("cloud_points"):
            failures.append(f"contacts {report.get('contacts')} / cloud_points {report.get('cloud_points')}")
        listed = subprocess.run([a.tactex, "params", "--json"], capture_output=True, text=True, timeout=60)
        names = {r["name"] for r in json.loads(listed.stdout)} if listed.returncode == 0 else set()
        if set(report.get("params", {})) != names:
            failures.append(f"report.json params and `tactex params --json` differ: "
                            f"{sorted(set(report.get('params', {})) ^ names)}")
        if report.get("params", {}).get("termination.max_steps") != a.steps:
            failures.append(f"params termination.max_steps {report.get('params', {}).get('termination.max_steps')}")
        for nv in a.param:
            name, value = nv.split("=", 1)
            if str(report.get("params", {}).get(name)) != value:
                failures.append(f"params {name} = {report.get('params', {}).get(name)!r}, expected {value}")
        # joints.csv: one row per control period, its time and every joint
        try:
            rows = open(os.path.join(a.out, "joints.csv")).read().splitlines()
            head = rows[0].split(",")
            if head[0] != "time_s" or len(head) != 16 or "arm_j1" not in head:
                failures.append(f"joints.csv header {rows[0]!r}")
            if len(rows) - 1 != report.get("steps"):
                failures.append(f"joints.csv has {len(rows) - 1} rows for {report.get('steps')} steps")
            times = [float(r.split(",")[0]) for r in rows[1:]]
            if any(b <= t for t, b in zip(times, times[1:])):
                failures.append("joints.csv times do not increase")
        except (OSError, IndexError, ValueError) as e:
            failures.append(f"joints.csv unreadable: {e}")
        if all(os.path.isfile(os.path.join(a.out, f)) for f in ("cloud.pcd", "cloud.ply")):
            failures += cloud_failures(a.out, report)
        if a.min_coverage is not None and not report.get("coverage_5mm", 0.0) >= a.min_coverage:
            failures.append(f"coverage_5mm {report.get('coverage_5mm')} below {a.min_coverage}")
    if failures:
        print("command:", " ".join(cmd))
        print(run.stdout, run.stderr, sep="\n")
        for f in failures:
            print("FAIL:", f)
        return 1
    print(f"ok: {report['steps']} steps, {report['contacts']} contacts, coverage {report.get('coverage_5mm')}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
