#!/usr/bin/python3
"""CI-sized end-to-end run of the experiments command: one scene, a small step
budget, the three methods (tactex preset, paper preset, naive); every output
file exists and parses, figures are PNGs, the coverage-over-steps and
distance tables agree with the runs' reports."""
import json
import os
import subprocess
import sys
import tempfile

root, tactex = sys.argv[1], sys.argv[2]
out = tempfile.mkdtemp(prefix="tactex-exp-")
cmd = ["/usr/bin/python3", os.path.join(root, "scripts", "tactex_experiments.py"), "--out", out,
       "--scenes", "sphere_r50_close", "--steps", "150", "--jobs", "2", "--tactex", tactex,
       "--presets", "tactex,paper,naive"]
subprocess.check_call(cmd)
rows = json.load(open(os.path.join(out, "results.json")))
assert [r["strategy"] for r in rows] == ["tactex", "paper", "naive"], rows
assert "sphere_r50_close" in open(os.path.join(out, "results.md")).read()
for strategy in ("tactex", "paper", "naive"):
    d = os.path.join(out, strategy, "sphere_r50_close")
    report = json.load(open(os.path.join(d, "report.json")))
    assert report["final_state"] == "SUCCEEDED", report
    assert report["steps"] == 150, report["steps"]
    assert report["contacts"] > 0 or strategy == "paper", report  # the paper's method may not touch in 150 steps
    assert 0.0 <= report["coverage_5mm"] <= 1.0
    lines = open(os.path.join(d, "progress.csv")).read().splitlines()
    assert lines[0].startswith("step,") and len(lines) == 151, len(lines)
    assert open(os.path.join(d, "events.csv")).readline().startswith("step,")
    assert open(os.path.join(d, "attractive_remaining.csv")).readline().strip() == "x,y,z"
    for f in ("cloud.pcd", "cloud.ply"):
        assert os.path.getsize(os.path.join(d, f)) > 100, f
    for f in ("progress.png", "reconfiguration.png", "cloud.png", "cloud_error.png", "cloud_pads.png", "coverage.png"):
        with open(os.path.join(d, f), "rb") as png:
            head = png.read(8)
        assert head == b"\x89PNG\r\n\x1a\n", f
        assert os.path.getsize(os.path.join(d, f)) > 5000, f
# coverage over the steps and the contacts' signed distances (scripts/tactex_quality.py)
quality = json.load(open(os.path.join(out, "quality.json")))
by = {r["strategy"]: r for r in quality["rows"]}
assert "sphere_r50_close" in open(os.path.join(out, "quality.md")).read()
for strategy in ("tactex", "naive"):
    row, report = by[strategy], json.load(open(os.path.join(out, strategy, "sphere_r50_close", "report.json")))
    at = [row["coverage_median_at"][str(s)] for s in quality["steps"]]
    assert at == sorted(at), at  # coverage never falls as steps go on
    assert abs(at[-1] - report["coverage_5mm"]) < 0.03, (at, report["coverage_5mm"])  # the run ended at 150
    assert abs(row["mean_mm"] - report["mean_error_mm"]) < 0.01, (row, report["mean_error_mm"])
    assert row["max_outside_mm"] >= 0 and row["max_inside_mm"] >= 0, row
print("experiments smoke test ok:", out)
