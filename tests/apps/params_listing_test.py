#!/usr/bin/env python3
"""Runs `tactex params` (text and --json, exploration and sim) and checks the
listing: valid JSON, one object per parameter with every column, unique names,
the text one line per parameter.

usage: params_listing_test.py TACTEX
"""
import json
import subprocess
import sys

KEYS = {"name", "kind", "default", "unit", "range", "meaning"}


def run(tactex, *args):
    r = subprocess.run([tactex, "params", *args], capture_output=True, text=True, timeout=60)
    if r.returncode != 0:
        raise SystemExit(f"tactex params {' '.join(args)}: exit {r.returncode}\n{r.stderr}")
    return r.stdout


def check(tactex, extra, must_have):
    failures = []
    rows = json.loads(run(tactex, "--json", *extra))
    names = [r.get("name") for r in rows]
    if len(set(names)) != len(names):
        failures.append(f"{extra}: names listed twice")
    for r in rows:
        if set(r) != KEYS:
            failures.append(f"{extra}: {r.get('name')} has keys {sorted(r)}")
        elif not r["meaning"] or not r["range"]:
            failures.append(f"{extra}: {r['name']} without meaning or range")
    for n in must_have:
        if n not in names:
            failures.append(f"{extra}: {n} not listed")
    text = run(tactex, *extra).splitlines()
    if len(text) != len(rows) + 1 or not text[0].startswith("NAME"):
        failures.append(f"{extra}: text listing has {len(text)} lines for {len(rows)} parameters")
    return failures


def main():
    tactex = sys.argv[1]
    failures = check(tactex, [], ["control_period", "strategy", "field.d_min", "coupling.k[4]"])
    failures += check(tactex, ["--backend-params", "sim"], ["substeps", "solver", "pads.dropout", "seed"])
    for f in failures:
        print("FAIL:", f)
    if not failures:
        print("ok")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
