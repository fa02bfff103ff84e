#!/usr/bin/env python3
"""What a user meets at the edges of the command line: --out checked before the
run (a non-empty folder refused, --force replacing an earlier run's outputs),
"did you mean" for a scene name, a clear error for a bad --param value,
--version on every program, the exit statuses in --help, and report.json's
reproducibility keys.

usage: cli_edges_test.py BUILD_DIR WORK_DIR
"""
import json
import os
import re
import shutil
import subprocess
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from test_domain import test_domain  # noqa: E402

failures = []


def check(ok, what):
    if not ok:
        failures.append(what)


def run(cmd, timeout=300):
    return subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)


def main():
    build, work = sys.argv[1], sys.argv[2]
    tactex = os.path.join(build, "apps", "tactex")
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    stub = ["explore", "--local", "--backend", "stub", "--backend-options", "{time_scale: 0}",
            "--scene", "sphere_r50_close", "--steps", "200", "--quiet"]

    # a folder that holds someone's file: refused before any run, untouched
    busy = os.path.join(work, "busy")
    os.makedirs(busy)
    open(os.path.join(busy, "notes.txt"), "w").write("mine\n")
    t0 = time.monotonic()
    r = run([tactex, *stub, "--out", busy])
    check(r.returncode == 2, f"non-empty --out: exit {r.returncode}, expected 2")
    check("is not empty (notes.txt)" in r.stderr and "--force" in r.stderr, f"non-empty --out message: {r.stderr!r}")
    check(sorted(os.listdir(busy)) == ["notes.txt"], f"non-empty --out was written to: {os.listdir(busy)}")
    check(time.monotonic() - t0 < 10, "the refusal came after a run")
    r = run([tactex, *stub, "--force", "--out", busy])
    check(r.returncode == 2 and "clears only the outputs of a run" in r.stderr,
          f"--force with a foreign file: exit {r.returncode}, {r.stderr!r}")
    # a path under a file cannot be created
    r = run([tactex, *stub, "--out", os.path.join(busy, "notes.txt", "x")])
    check(r.returncode == 2 and "--out" in r.stderr, f"uncreatable --out: exit {r.returncode}, {r.stderr!r}")

    # a first run, then --force replaces its outputs and removes stale figures
    out = os.path.join(work, "run")
    r = run([tactex, *stub, "--out", out])
    check(r.returncode == 0, f"first run: exit {r.returncode}: {r.stderr}")
    open(os.path.join(out, "cloud.png"), "w").write("stale figure")
    r = run([tactex, *stub, "--out", out])
    check(r.returncode == 2 and "is not empty" in r.stderr, f"second run without --force: exit {r.returncode}")
    first = json.load(open(os.path.join(out, "report.json")))
    r = run([tactex, *stub, "--param", "field.d_min=0.015", "--force", "--out", out])
    check(r.returncode == 0, f"--force run: exit {r.returncode}: {r.stderr}")
    check(not os.path.exists(os.path.join(out, "cloud.png")), "--force left a stale figure")
    rep = json.load(open(os.path.join(out, "report.json")))
    check(rep.get("goal_id") != first.get("goal_id"), "--force did not replace report.json")

    # report.json: what reproduces the run
    check(rep.get("schema_version") == 1, f"schema_version {rep.get('schema_version')!r}")
    check(re.fullmatch(r"\d+\.\d+\.\d+", rep.get("tactex", {}).get("version", "")) is not None,
          f"tactex.version {rep.get('tactex')!r}")
    check(re.fullmatch(r"([0-9a-f]{12}(\+dirty)?|unknown)", rep.get("tactex", {}).get("commit", "")) is not None,
          f"tactex.commit {rep.get('tactex')!r}")
    check(re.fullmatch(r"\d{4}-\d\d-\d\dT\d\d:\d\d:\d\dZ", rep.get("created_utc", "")) is not None,
          f"created_utc {rep.get('created_utc')!r}")
    check(bool(rep.get("host")), "no host")
    check(rep.get("overrides") == {"field.d_min": 0.015}, f"overrides {rep.get('overrides')!r}")
    check(rep.get("params", {}).get("field.d_min") == 0.015, "params in force lack the override")
    check(rep.get("backend_options") == "{time_scale: 0}", f"backend_options {rep.get('backend_options')!r}")
    pads = rep.get("pads")
    check(isinstance(pads, list) and len(pads) > 5 and all(isinstance(p, str) for p in pads), f"pads {pads!r}")
    check("pose_convention" in rep.get("object", {}), "object without its pose convention")
    for k in ("coverage_5mm", "mean_error_mm", "max_error_mm", "chamfer_mm"):
        check(k in rep, f"report.json lacks {k}")

    # --replay: the same goal again from its report.json gives the same cloud,
    # bit for bit (an STL in mm, a pose in degrees, the simulation, an override)
    if os.path.exists(os.path.join(build, "plugins", "libtactex_backend_sim.so")):
        src = os.path.join(work, "orig")
        cube = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "hal", "meshes", "cube_mm.stl")
        r = run([tactex, "explore", "--local", "--backend", "sim", "--object", "mesh", "--mesh", cube,
                 "--mesh-units", "mm", "--pose", "0.40,0.01,0.27,0,0,30", "--rpy-deg", "--steps", "400",
                 "--param", "field.d_min=0.018", "--quiet", "--out", src])
        check(r.returncode == 0, f"sim STL run: exit {r.returncode}: {r.stderr}")
        again = os.path.join(work, "replayed")
        r = run([tactex, "explore", "--replay", os.path.join(src, "report.json"), "--quiet", "--out", again])
        check(r.returncode == 0, f"--replay: exit {r.returncode}: {r.stderr}")
        if r.returncode == 0:
            a = open(os.path.join(src, "cloud.pcd"), "rb").read()
            b = open(os.path.join(again, "cloud.pcd"), "rb").read()
            check(a == b and len(a) > 300, f"--replay gave another cloud ({len(a)} / {len(b)} bytes)")
            ra = json.load(open(os.path.join(src, "report.json")))
            rb = json.load(open(os.path.join(again, "report.json")))
            for k in ("object", "overrides", "params", "backend", "backend_options", "steps", "contacts"):
                check(ra.get(k) == rb.get(k), f"--replay: {k} differs: {ra.get(k)!r} / {rb.get(k)!r}")
        r = run([tactex, "explore", "--replay", os.path.join(src, "report.json"), "--steps", "5", "--out",
                 os.path.join(work, "replay_steps")])
        check(r.returncode == 2 and "--replay takes the run's" in r.stderr, f"--replay with --steps: {r.stderr!r}")

    # an object out of reach: ABORTED no_contact after termination.no_contact_steps, exit 3, and the
    # quality keys null (not absent)
    none = os.path.join(work, "none")
    r = run([tactex, "explore", "--local", "--backend", "stub", "--backend-options", "{time_scale: 0}",
             "--object", "sphere", "--radius", "0.03", "--pose", "1.6,0,0.3,0,0,0", "--steps", "600",
             "--param", "termination.no_contact_steps=200", "--quiet", "--out", none])
    check(r.returncode == 3, f"out of reach: exit {r.returncode}, expected 3 (ABORTED): {r.stdout} {r.stderr}")
    check("ABORTED (no_contact)" in r.stdout, f"out of reach: {r.stdout!r}")
    if os.path.exists(os.path.join(none, "report.json")):
        rn = json.load(open(os.path.join(none, "report.json")))
        check(rn.get("reason") == "no_contact" and rn.get("steps") == 200 and rn.get("contacts") == 0,
              f"out of reach: reason {rn.get('reason')!r}, steps {rn.get('steps')}, contacts {rn.get('contacts')}")
        for k in ("coverage_5mm", "mean_error_mm", "max_error_mm", "chamfer_mm"):
            check(k in rn and rn[k] is None, f"no contacts: {k} = {rn.get(k, 'absent')!r}, expected null")
    else:
        failures.append("out of reach: no report.json")

    # a scene name with a typo: the nearest names
    r = run([tactex, "explore", "--local", "--scene", "sphere_r50_clse", "--out", os.path.join(work, "typo")])
    check(r.returncode == 2 and "Did you mean sphere_r50_close" in r.stderr, f"scene typo: {r.stderr!r}")
    # a bad parameter value: the parameter and what it allows, not "stod"
    r = run([tactex, *stub, "--param", "field.d_min=maybe", "--out", os.path.join(work, "badparam")])
    check(r.returncode == 2 and "field.d_min" in r.stderr and "maybe" in r.stderr and "stod" not in r.stderr,
          f"bad --param value: {r.stderr!r}")
    # a discovery server that is not HOST:PORT, and transport options on a private --local service
    r = run([tactex, "explore", "--discovery-server", "10.0.0.5", "--scene", "sphere_r50_close",
             "--out", os.path.join(work, "badds")])
    check(r.returncode == 2 and "--discovery-server entry '10.0.0.5'" in r.stderr and "[1, 65535]" in r.stderr,
          f"bad --discovery-server: exit {r.returncode}, {r.stderr!r}")
    r = run([tactex, *stub, "--transport", "udp", "--out", os.path.join(work, "localudp")])
    check(r.returncode == 2 and "--local one is private" in r.stderr, f"--local --transport: {r.stderr!r}")
    r = run([os.path.join(build, "apps", "tactex-server"), "--discovery-server", "h:99999", "--state-dir", "none"])
    check(r.returncode != 0 and "--discovery-server entry 'h:99999'" in (r.stdout + r.stderr),
          f"tactex-server bad --discovery-server: exit {r.returncode}, {r.stdout + r.stderr!r}")

    # the live progress line in a 50-column terminal: every redraw fits, with a rate
    if shutil.which("script"):
        inner = (f"stty cols 50; {tactex} explore --local --backend stub --backend-options '{{time_scale: 1}}' "
                 f"--scene sphere_r50_close --steps 40 --out {os.path.join(work, 'tty')}")
        r = run(["script", "-qc", inner, "/dev/null"], timeout=120)
        draws = [re.sub(r"\x1b\[K", "", d) for d in r.stdout.replace("\n", "\r").split("\r") if d.startswith("[")]
        check(draws and all(len(d) <= 50 for d in draws), f"progress lines wider than 50 columns: {draws[-3:]!r}")
        check(any("steps/s" in d for d in draws), f"no rate on the progress line: {draws[-3:]!r}")
    # a mistyped option is named (not "--out is required")
    r = run([tactex, "explore", "--local", "--scene", "sphere_r50_close", "--outt", os.path.join(work, "t")])
    check(r.returncode != 0 and "--outt" in r.stderr + r.stdout, f"--outt: {r.stderr!r}")

    # tactex-server --log-level warn: only what to act on, each line with its level
    server = os.path.join(build, "apps", "tactex-server")
    env = dict(os.environ, TACTEX_DDS_LOCALHOST="1")
    p = subprocess.Popen([server, "--backend", "stub", "--domain", str(test_domain()), "--name",
                          f"edge-{os.getpid()}", "--state-dir", "none", "--log-level", "warn"],
                         stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=env)
    time.sleep(3)
    p.send_signal(2)
    out = p.communicate(timeout=30)[0]
    lines = [l for l in out.splitlines() if l.strip()]
    check(lines and all(" warning " in l or " error " in l for l in lines), f"--log-level warn printed: {lines!r}")
    check(any("ROS 2 face off" in l for l in lines), f"--log-level warn: no warning about the ROS 2 face: {lines!r}")
    r = run([server, "--log-level", "loud"], timeout=30)
    check(r.returncode != 0 and "loud" in r.stderr + r.stdout, "--log-level loud was taken")

    # --version on every program
    for prog in [os.path.join(build, "apps", "tactex"), os.path.join(build, "apps", "tactex-server"),
                 os.path.join(build, "apps", "tactex-hal-demo"),
                 os.path.join(build, "services", "exploration", "tactex_explore_scene"),
                 os.path.join(build, "services", "dds", "tactex-goal-worker")]:
        if not os.path.exists(prog):
            failures.append(f"missing program {prog}")
            continue
        r = run([prog, "--version"], timeout=30)
        name = os.path.basename(prog)
        check(r.returncode == 0 and re.match(re.escape(name) + r" \d+\.\d+\.\d+ \(commit ", r.stdout),
              f"{name} --version: exit {r.returncode}, {r.stdout!r} {r.stderr!r}")
    # the exit statuses in explore's help
    r = run([tactex, "explore", "--help"], timeout=30)
    check("exit status: 0 SUCCEEDED" in r.stdout, "explore --help does not list the exit statuses")

    for f in failures:
        print("FAIL:", f)
    if not failures:
        print("ok: --out checks, --force, report.json keys, scene suggestions, --param errors, --version")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
