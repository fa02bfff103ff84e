#!/usr/bin/env python3
"""Runs `tactex explore ... --out DIR` and checks what a user reads: the exit
status, every output file, and report.json's fields.

usage: explore_report_test.py TACTEX OUT_DIR [--steps N] [--min-coverage C] [--param NAME=VALUE]... -- EXPLORE_ARGS...
"""
import argparse
import json
import os
import subprocess
import sys

FILES = ["cloud.pcd", "cloud.ply", "progress.csv", "events.csv", "attractive_remaining.csv", "joints.csv",
         "report.json"]


def main():
    argv = sys.argv[1:]
    sep = argv.index("--")
    p = argparse.ArgumentParser()
    p.add_argument("tactex")
    p.add_argument("out")
    p.add_argument("--steps", type=int, required=True, help="the step count report.json must show")
    p.add_argument("--min-coverage", type=float, default=None, help="coverage_5mm floor, 0..1")
    p.add_argument("--param", action="append", default=[], help="NAME=VALUE report.json's params must show")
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
        if report.get("contacts", 0) <= 0 or report.get("contacts") != report.get("cloud_points"):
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
