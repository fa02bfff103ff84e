#!/usr/bin/python3
"""Mean coverage of one parameter set over every shipped scene and several start poses.

usage: tactex_sweep.py [--preset paper|tactex] [--params "dotted.name=value,..."] [--sim-options YAML]
                       [--backend sim|stub]
                       [--standoffs 0.054,0.057,...] [--jobs J] [--steps N] [--tag TAG]
                       [--scenes NAME,...] [--build DIR]
                       [--domain D [--service NAME] [--transport udp] [--discovery-server HOST:PORT]]

Runs build/services/exploration/tactex_explore_scene (the exploration core on the ODE
backend, no DDS; the same estimate and pose as `tactex explore --scene`, so each run is the
service's run bit for bit) for each scene of models/scenes and each initial TCP standoff, with the
preset's parameters (config/presets/NAME.yaml, as `tactex explore --preset`) and the
overrides given on top (the names a goal's overrides use, see param_overrides.hpp) and the
simulation options given (sim_backend/README.md), then prints the mean coverage per scene
and over all runs, the largest number of reconfigurations, the contacts' mean and largest
distance to the true surface, the mean Chamfer distance and the mean physics CPU time per
control period. One run of a 2500-step exploration is a sample of a chaotic process
(docs/RESULTS.md): compare parameter sets on these means, ideally on two different standoff sets.

--domain D runs the same goals on the service pool of NAME on DDS domain D instead
(`tactex explore --scene ... --param ...` per run through tactex_pool.py: every
instance kept busy, a goal whose instance died sent again); the backend and its
options are then the services' own (no --sim-options, --backend), and the physics
time per period is not reported.
"""
import argparse
import collections
import concurrent.futures as cf
import json
import os
import statistics
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
TOOL_IN_BUILD = os.path.join("services", "exploration", "tactex_explore_scene")
# one run's figures (None for a failed run); distances in mm, physics in us per period
Run = collections.namedtuple("Run", "scene standoff coverage reconfigurations mean_dist max_dist chamfer physics")


def parse_args():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--preset", default="", help="a shipped parameter set, config/presets/NAME.yaml")
    ap.add_argument("--params", default="", help="overrides by dotted name, comma-separated (after the preset's)")
    ap.add_argument("--sim-options", default="", help="backend options (YAML flow map)")
    ap.add_argument("--backend", default="sim", choices=["sim", "stub"],
                    help="sim (ODE) or stub (kinematic, analytic objects only; unpaced unless "
                         "--sim-options says otherwise)")
    ap.add_argument("--standoffs", default="0.054,0.057,0.060,0.063,0.066",
                    help="initial TCP standoffs [m], comma-separated")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--steps", type=int, default=2500)
    ap.add_argument("--tag", default="run")
    ap.add_argument("--scenes", default="", help="scene names, comma-separated (default: all shipped)")
    ap.add_argument("--build", default=os.path.join(ROOT, "build"),
                    help="build tree whose tactex_explore_scene (and backend plugins) to run")
    ap.add_argument("--domain", type=int, default=None, help="run on the service pool of this DDS domain")
    ap.add_argument("--service", default="tactex", help="the pool's service name (with --domain)")
    ap.add_argument("--transport", default="", choices=["", "auto", "udp", "localhost"])
    ap.add_argument("--discovery-server", default="", help="HOST:PORT[;...] (with --domain)")
    a = ap.parse_args()
    if a.domain is not None and (a.sim_options or a.backend != "sim"):
        ap.error("--sim-options and --backend configure local runs; a pool's services have their own (drop --domain "
                 "or them)")
    if a.domain is None and (a.transport or a.discovery_server or a.service != "tactex"):
        ap.error("--service, --transport and --discovery-server address a pool: give --domain")
    try:
        a.standoff_list = [float(s) for s in a.standoffs.split(",") if s]
    except ValueError:
        ap.error("--standoffs: comma-separated numbers in metres, e.g. 0.054,0.06")
    if not a.standoff_list or any(not 0.02 <= s <= 0.2 for s in a.standoff_list):
        ap.error("--standoffs: each value must lie in [0.02, 0.2] m")
    if a.jobs < 1 or a.steps < 1:
        ap.error("--jobs and --steps must be >= 1")
    known = scenes()
    a.scene_list = [s for s in a.scenes.split(",") if s] or known
    for s in a.scene_list:
        if s not in known:
            ap.error("--scenes: unknown scene '%s' (shipped: %s)" % (s, ", ".join(known)))
    a.tool = os.path.join(a.build, TOOL_IN_BUILD)
    if a.preset:
        path = os.path.join(ROOT, "config", "presets", a.preset + ".yaml")
        if not os.path.isfile(path):
            ap.error("--preset: no %s" % path)
        a.params = ",".join(preset_overrides(path) + ([a.params] if a.params else []))
    return a


def preset_overrides(path):
    """A parameter file's values as dotted overrides: maps nest, lists are arrays, bools 0/1."""
    import yaml  # only for presets
    out = []

    def walk(node, name):
        if isinstance(node, dict):
            for k, v in node.items():
                walk(v, "%s.%s" % (name, k) if name else str(k))
        elif isinstance(node, list):
            for i, v in enumerate(node):
                walk(v, "%s[%d]" % (name, i))
        else:
            out.append("%s=%s" % (name, int(node) if isinstance(node, bool) else node))

    with open(path) as f:
        walk(yaml.safe_load(f) or {}, "")
    return out


def scenes():
    d = os.path.join(ROOT, "models", "scenes")
    return sorted(f[:-5] for f in os.listdir(d) if f.endswith(".yaml"))


def run_one(args, scene, standoff):
    params = "init.standoff=%g" % standoff + ("," + args.params if args.params else "")
    cmd = [args.tool, scene, "--steps", str(args.steps), "--backend", args.backend, "--param", params]
    if args.sim_options:
        cmd += ["--backend-options", args.sim_options]
    p = subprocess.run(cmd, capture_output=True, text=True)
    try:
        rep = json.loads(p.stdout)
        quality = rep["quality"]
    except (ValueError, KeyError):
        rep, quality = None, None
    if p.returncode != 0 or quality is None:
        sys.stderr.write("%s standoff %g failed (rc %d): %s%s\n" %
                         (scene, standoff, p.returncode, p.stdout[-300:], p.stderr[-300:]))
        return Run(scene, standoff, None, None, None, None, None, None)
    physics = rep.get("advance", {}).get("cpu_mean_us", float("nan"))
    return Run(scene, standoff, quality["coverage"], rep["reconfigurations_small"] + rep["reconfigurations_large"],
               quality["mean_distance_mm"], quality["max_distance_mm"], quality["chamfer_mm"], physics)


def run_on_pool(args, runs):
    """Each (scene, standoff) as a goal on the pool; the same Run figures from report.json."""
    import tempfile
    import tactex_pool
    tactex = os.path.join(args.build, "apps", "tactex")
    try:
        pool = tactex_pool.Pool(tactex, args.domain, args.service, args.transport, args.discovery_server)
    except tactex_pool.PoolError as e:
        sys.exit("tactex_sweep: %s" % e)
    work = tempfile.mkdtemp(prefix="tactex_sweep_")
    goals = [("%s_%g" % (s, so), os.path.join(work, "%s_%g" % (s, so))) for s, so in runs]
    spec = dict(zip((g[1] for g in goals), runs))

    def command(key, outdir):
        scene, standoff = spec[outdir]
        cmd = ["--scene", scene, "--steps", str(args.steps), "--out", outdir, "--force", "--quiet",
               "--param", "init.standoff=%g" % standoff]
        for p in (x for x in args.params.split(",") if x):
            cmd += ["--param", p]
        return cmd

    def done(key, outdir, rc, wall, attempts):
        scene, standoff = spec[outdir]
        try:
            with open(os.path.join(outdir, "report.json")) as f:
                rep = json.load(f)
        except (OSError, ValueError):
            rep = {}
        if rc != 0 or rep.get("coverage_5mm") is None:
            sys.stderr.write("%s standoff %g failed on the pool (rc %d)\n" % (scene, standoff, rc))
            return Run(scene, standoff, None, None, None, None, None, None)
        rec = rep.get("reconfigurations", {})
        return Run(scene, standoff, rep["coverage_5mm"], rec.get("small", 0) + rec.get("large", 0),
                   rep.get("mean_error_mm"), rep.get("max_error_mm"), rep.get("chamfer_mm"), float("nan"))

    try:
        results = pool.run(goals, command, done)
    except tactex_pool.PoolError as e:
        sys.exit("tactex_sweep: %s" % e)
    results = [r if isinstance(r, Run) else Run(r.get("goal", "?"), 0.0, *([None] * 6)) for r in results]
    summary = pool.summary()
    print("pool: %s; %d goal(s) sent again after their instance died; outputs in %s" %
          (", ".join("%s on %s: %d" % (k, v["host"], v["goals"]) for k, v in sorted(summary["instances"].items())),
           len(summary["resent"]), work))
    return results


def mean(runs, field):
    return statistics.mean(getattr(r, field) for r in runs) if runs else float("nan")


def main():
    args = parse_args()
    if args.domain is None and not os.access(args.tool, os.X_OK):
        sys.exit("tactex_sweep: %s not found; run ./scripts/build.sh first" % args.tool)
    runs = [(s, so) for s in args.scene_list for so in args.standoff_list]
    if args.domain is not None:
        results = run_on_pool(args, runs)
    else:
        with cf.ThreadPoolExecutor(args.jobs) as ex:
            results = list(ex.map(lambda r: run_one(args, *r), runs))
    ok = [r for r in results if r.coverage is not None]
    by_scene = {}
    for r in ok:
        by_scene.setdefault(r.scene, []).append(r)
    # per scene: mean coverage, the runs' mean contact distance to the true
    # surface and the largest of any run, the mean Chamfer distance, the mean
    # physics CPU per control period (runs share the cores with --jobs - 1
    # others: compare sets run alike)
    for scene, rs in by_scene.items():
        print("%-36s %.3f  N_r %4.1f  mean dist %4.2f mm  max dist %5.2f mm  chamfer %4.2f mm  physics %4.0f us" %
              (scene, mean(rs, "coverage"), mean(rs, "reconfigurations"), mean(rs, "mean_dist"), max(r.max_dist for r in rs),
               mean(rs, "chamfer"), mean(rs, "physics")))
    print("%s: mean coverage %.3f over %d runs (%d failed), max reconfigurations %d, "
          "mean dist %.2f mm, max dist %.2f mm, chamfer %.2f mm, physics %.0f us" %
          (args.tag, mean(ok, "coverage"), len(ok), len(results) - len(ok),
           max((r.reconfigurations for r in ok), default=0), mean(ok, "mean_dist"),
           max((r.max_dist for r in ok), default=float("nan")), mean(ok, "chamfer"), mean(ok, "physics")))
    return 0 if len(ok) == len(results) else 1


if __name__ == "__main__":
    sys.exit(main())
