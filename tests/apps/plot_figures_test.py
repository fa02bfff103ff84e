#!/usr/bin/python3
"""Runs `tactex explore` on the r = 5 cm sphere, then scripts/tactex_plot.py on its
folder, and checks what a reader of the figures relies on: every file of the
script's docstring is written, each figure a PNG of a paper's size and not
blank, coverage.csv's curve non-decreasing up to the run's last step and ending
within 0.05 of report.json's coverage_5mm, and `tactex explore --force` clears
all of them again.

usage: plot_figures_test.py TACTEX SOURCE_DIR WORK_DIR BACKEND STEPS [EXPLORE_ARGS...]
"""
import ast
import csv
import json
import os
import shutil
import struct
import subprocess
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.image as mpimg  # noqa: E402

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


def documented_outputs(script):
    """The file names the plot script's docstring lists (an indented line each)."""
    doc = ast.get_docstring(ast.parse(open(script).read()))
    return [l.split()[0] for l in doc.splitlines()
            if l.startswith("  ") and l.split()[0].endswith((".png", ".csv"))]


def png_failures(path):
    """What is wrong with a figure file: signature, size in pixels and bytes, blank."""
    with open(path, "rb") as f:
        head = f.read(24)
    if head[:8] != PNG_SIGNATURE or head[12:16] != b"IHDR":
        return ["%s: not a PNG" % path]
    width, height = struct.unpack(">II", head[16:24])
    failures = []
    if width < 600 or height < 400 or os.path.getsize(path) < 20000:
        failures.append("%s: %d x %d px, %d bytes (a figure is >= 600 x 400 px, >= 20 kB)" %
                        (path, width, height, os.path.getsize(path)))
    pixels = mpimg.imread(path)
    if pixels.std() < 0.01:
        failures.append("%s: blank (pixel standard deviation %.4f)" % (path, pixels.std()))
    return failures


def coverage_failures(out, report):
    """What is wrong with coverage.csv's curve against the run."""
    rows = list(csv.DictReader(open(os.path.join(out, "coverage.csv"))))
    if len(rows) < 40:
        return ["coverage.csv has %d rows, expected about 50" % len(rows)]
    print("coverage.csv: step %s, coverage %s; report.json coverage_5mm %.4f" %
          (rows[-1]["step"], rows[-1]["coverage_5mm"], report["coverage_5mm"]))
    cov = [float(r["coverage_5mm"]) for r in rows]
    steps = [int(r["step"]) for r in rows]
    failures = []
    if any(b < a for a, b in zip(cov, cov[1:])) or any(b <= a for a, b in zip(steps, steps[1:])):
        failures.append("coverage.csv decreases: %s" % list(zip(steps, cov)))
    if steps[-1] != report["steps"] or int(rows[-1]["contacts"]) != report["contacts"]:
        failures.append("coverage.csv ends at step %d with %s contacts, the run at %d with %d" %
                        (steps[-1], rows[-1]["contacts"], report["steps"], report["contacts"]))
    if abs(cov[-1] - report["coverage_5mm"]) > 0.05:
        failures.append("coverage.csv ends at %.4f, report.json coverage_5mm %.4f" % (cov[-1], report["coverage_5mm"]))
    if cov[-1] < 0.2:
        failures.append("coverage %.4f: the run explored too little for the test to mean anything" % cov[-1])
    return failures


def main(argv):
    tactex, source, work, backend, steps = argv[1:6]
    explore = [tactex, "explore", "--local", "--backend", backend, "--scene", "sphere_r50_close", "--steps", steps,
               "--quiet", "--force", "--out", work] + argv[6:]
    shutil.rmtree(work, ignore_errors=True)
    subprocess.run(explore, check=True, stdout=subprocess.DEVNULL)
    script = os.path.join(source, "scripts", "tactex_plot.py")
    r = subprocess.run(["/usr/bin/python3", script, work], capture_output=True, text=True)
    if r.returncode != 0:
        print("tactex_plot.py exited %d: %s" % (r.returncode, r.stderr))
        return 1
    report = json.load(open(os.path.join(work, "report.json")))
    names = documented_outputs(script)
    failures = [] if len(names) >= 7 else ["the docstring lists only %s" % names]
    for name in names:
        path = os.path.join(work, name)
        if not os.path.exists(path):
            failures.append("%s was not written" % name)
        elif name.endswith(".png"):
            failures += png_failures(path)
    if os.path.exists(os.path.join(work, "coverage.csv")):
        failures += coverage_failures(work, report)
    # the figures are outputs of the run: --force replaces them with the run
    r = subprocess.run(explore, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    if r.returncode != 0:
        failures.append("tactex explore --force over the figures exited %d: %s" % (r.returncode, r.stderr.strip()))
    failures += ["tactex explore --force left %s" % n for n in names if os.path.exists(os.path.join(work, n))]
    for f in failures:
        print("FAIL:", f)
    if not failures:
        print("plot figures test ok:", " ".join(names))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
