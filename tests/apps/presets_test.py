#!/usr/bin/env python3
"""The shipped presets (config/presets/*.yaml): both parse, `tactex params
--preset tactex` is the defaults, and `paper` differs from `tactex` in exactly
the keys the two files list (the departures, docs/PAPER.md), each one changed.

usage: presets_test.py SOURCE_DIR TACTEX
"""
import json
import os
import subprocess
import sys

import yaml


def flat(node, name, out):
    """A preset's values by dotted name, as `tactex params` names them."""
    if isinstance(node, dict):
        for k, v in node.items():
            flat(v, "%s.%s" % (name, k) if name else k, out)
    elif isinstance(node, list):
        for i, v in enumerate(node):
            flat(v, "%s[%d]" % (name, i), out)
    else:
        out[name] = node
    return out


def listing(tactex, *args):
    run = subprocess.run([tactex, "params", "--json", *args], capture_output=True, text=True, timeout=60)
    if run.returncode != 0:
        sys.exit("tactex params %s: exit %d: %s" % (" ".join(args), run.returncode, run.stderr))
    return {r["name"]: r["default"] for r in json.loads(run.stdout)}


def main():
    src, tactex = sys.argv[1], sys.argv[2]
    files = {n: flat(yaml.safe_load(open(os.path.join(src, "config", "presets", n + ".yaml"))), "", {})
             for n in ("paper", "tactex")}
    defaults, paper, ours = listing(tactex), listing(tactex, "--preset", "paper"), listing(tactex, "--preset", "tactex")
    failures = []
    if set(files["paper"]) != set(files["tactex"]):
        failures.append("the presets list different keys: %s" % sorted(set(files["paper"]) ^ set(files["tactex"])))
    if ours != defaults:
        failures.append("preset tactex is not the defaults: %s" %
                        sorted(k for k in defaults if ours.get(k) != defaults[k]))
    for k, v in files["tactex"].items():
        if k not in defaults:
            failures.append("unknown parameter %s" % k)
        elif defaults[k] != v:
            failures.append("tactex.yaml %s = %r, default %r" % (k, v, defaults[k]))
    changed = sorted(k for k in defaults if paper.get(k) != defaults[k])
    if changed != sorted(files["paper"]):
        failures.append("paper differs from the defaults in %s, its file lists %s" % (changed, sorted(files["paper"])))
    for k, v in files["paper"].items():
        if paper.get(k) != v:
            failures.append("tactex params --preset paper: %s = %r, file %r" % (k, paper.get(k), v))
    bad = subprocess.run([tactex, "params", "--preset", "no_such_preset"], capture_output=True, text=True, timeout=60)
    if bad.returncode == 0 or "presets/no_such_preset.yaml" not in bad.stderr:
        failures.append("an unknown preset: exit %d, %s" % (bad.returncode, bad.stderr.strip()))
    for f in failures:
        print("FAIL:", f)
    print("presets: %d departures, %d failures" % (len(files["paper"]), len(failures)))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
