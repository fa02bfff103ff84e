#!/usr/bin/python3
"""Reproduces the paper's section V: runs every shipped scene (Fig. 5) through
the exploration service, with the potential field strategy and with the naive
baseline, plots each run and writes results.md and results.json.

usage: tactex_experiments.py [--out DIR] [--steps N] [--jobs J] [--scenes a,b]
                             [--shapes] [--no-baseline] [--presets tactex,paper,naive] [--poses K]
                             [--tactex PATH] [--domain D [--service NAME] [--transport udp]
                             [--discovery-server HOST:PORT]]

--shapes also runs the shape set (models/shapes, scripts/make_shape_set.py).
Every run's coverage over the steps and the signed distance of its contacts to the
true surface go to quality.md / quality.json (scripts/tactex_quality.py), over the
start poses when --poses is given.

--presets: the methods to run, in order: tactex (the defaults, config/presets/tactex.yaml),
paper (section IV as written, config/presets/paper.yaml) and naive (the baseline on the
defaults); default tactex,naive (tactex only with --no-baseline).

--poses K (K >= 2) also runs every scene and strategy from K start poses (the
initial TCP standoff spread over 5.4-6.6 cm) and writes poses.md / poses.json:
coverage mean, standard deviation, min and max per scene. One run is a sample of
a chaotic process; the mean over poses is the figure to compare.

--domain D sends the goals to the pool of service NAME on DDS domain D (every
tactex-server --name NAME there, on any host) instead of running local
services: every instance is kept busy, a goal whose instance dies is sent again
to another (tactex_pool.py), and pool.json records where each run ran, the
goals sent again, and the goals per minute. The results are the same files.
"""
import argparse
import concurrent.futures as cf
import json
import os
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import tactex_pool  # noqa: E402
import tactex_quality  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)


def run(cmd, log_path):
    with open(log_path, "w") as log:
        t0 = time.time()
        rc = subprocess.call(cmd, stdout=log, stderr=subprocess.STDOUT)
        return rc, time.time() - t0


# what each method adds to `tactex explore`
METHODS = {"tactex": [], "paper": ["--preset", "paper"], "naive": ["--strategy", "naive"]}
SCENE_FILES = {}  # scene name -> file, for the scenes outside the catalogue (the shape set)


def explore_args(scene, outdir, steps, strategy, standoff=None):
    """`tactex explore` arguments of one run (after the service's: --local or the pool's)."""
    cmd = ["--scene", SCENE_FILES.get(scene, scene), "--out", outdir, "--force", "--quiet"] + METHODS[strategy]
    if steps:
        cmd += ["--steps", str(steps)]
    if standoff is not None:
        cmd += ["--param", "init.standoff=%.4f" % standoff]
    return cmd


def finish(scene, strategy, outdir, rc, wall, standoff=None, attempts=None):
    """One run's record once its outputs are written (plots the default pose's)."""
    if rc == 0 and standoff is None:
        subprocess.call([sys.executable, os.path.join(HERE, "tactex_plot.py"), outdir],
                        stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    report = {}
    path = os.path.join(outdir, "report.json")
    if os.path.exists(path):
        with open(path) as f:
            report = json.load(f)
    r = {"scene": scene, "strategy": strategy, "rc": rc, "wall_s": wall, "report": report, "dir": outdir}
    if attempts is not None:
        r["attempts"] = attempts
    return r


def explore(tactex, scene, outdir, steps, strategy, standoff=None):
    os.makedirs(outdir, exist_ok=True)
    cmd = [tactex, "explore", "--local"] + explore_args(scene, outdir, steps, strategy, standoff)
    # the run's log goes in once tactex has written its outputs (it refuses a
    # folder holding other files; --force replaces only its own outputs)
    log = os.path.join(outdir, "explore.log")
    if os.path.exists(log):
        os.remove(log)
    rc, wall = run(cmd, outdir + ".explore.log")
    os.replace(outdir + ".explore.log", log)
    return finish(scene, strategy, outdir, rc, wall, standoff)


def run_batch(a, specs, pool=None):
    """specs: [(scene, outdir, steps, strategy, standoff)]; locally with --jobs
    processes, or on the pool. Records in spec order."""
    if pool is None:
        with cf.ThreadPoolExecutor(max_workers=a.jobs) as ex:
            futs = [ex.submit(explore, a.tactex, *sp) for sp in specs]
            for f in cf.as_completed(futs):
                r = f.result()
                print("%-28s %-6s rc=%d %.1f s" % (r["scene"], r["strategy"], r["rc"], r["wall_s"]), flush=True)
            return [f.result() for f in futs]
    by_dir = {sp[1]: sp for sp in specs}

    def command(key, outdir):
        sp = by_dir[outdir]
        return explore_args(sp[0], outdir, sp[2], sp[3], sp[4])

    def done(key, outdir, rc, wall, attempts):
        sp = by_dir[outdir]
        r = finish(sp[0], sp[3], outdir, rc, wall, sp[4], attempts)
        print("%-28s %-6s rc=%d %.1f s on %s" % (sp[0], sp[3], rc, wall, attempts[-1]["host"]), flush=True)
        return r

    return pool.run([("%s/%s" % (sp[3], os.path.basename(sp[1])), sp[1]) for sp in specs], command, done)


def row(r, paper):
    rep = r["report"]
    p = paper.get(r["scene"], {})
    sim = rep.get("sim_time_s") or 0.0
    wall = rep.get("wall_time_s") or r["wall_s"]
    rec = rep.get("reconfigurations", {})
    n_r = (rec.get("small", 0) + rec.get("large", 0)) if isinstance(rec, dict) else rec
    return {
        "scene": r["scene"], "strategy": r["strategy"], "state": rep.get("final_state", "FAILED rc=%d" % r["rc"]),
        "attractive_initial": rep.get("attractive_initial"), "paper_attractive": p.get("paper_attractive"),
        "reconfigurations": n_r, "paper_reconfigurations": p.get("paper_reconfigurations"),
        "contacts": rep.get("contacts"), "coverage_5mm": rep.get("coverage_5mm"),
        "mean_error_mm": rep.get("mean_error_mm"), "chamfer_mm": rep.get("chamfer_mm"),
        "steps": rep.get("steps"), "wall_time_s": round(wall, 2),
        "real_time_factor": round(sim / wall, 1) if wall > 0 and sim else None,
    }


def fmt(v, digits=1):
    if v is None:
        return "–"
    if isinstance(v, float):
        return ("%." + str(digits) + "f") % v
    return str(v)


def write_tables(out, rows):
    with open(os.path.join(out, "results.json"), "w") as f:
        json.dump(rows, f, indent=2)
    lines = ["| scene | strategy | state | \\|P_a\\| (paper) | N_r (paper) | contacts | coverage 5 mm | "
             "mean err mm | Chamfer mm | wall s | RTF |", "|" + "---|" * 11]
    for r in rows:
        cov = r["coverage_5mm"]
        lines.append("| %s | %s | %s | %s (%s) | %s (%s) | %s | %s | %s | %s | %s | %s |" % (
            r["scene"], r["strategy"], r["state"], fmt(r["attractive_initial"]), fmt(r["paper_attractive"]),
            fmt(r["reconfigurations"]), fmt(r["paper_reconfigurations"]), fmt(r["contacts"]),
            fmt(100 * cov if cov is not None else None) + (" %" if cov is not None else ""),
            fmt(r["mean_error_mm"], 2), fmt(r["chamfer_mm"], 2), fmt(r["wall_time_s"]), fmt(r["real_time_factor"])))
    with open(os.path.join(out, "results.md"), "w") as f:
        f.write("\n".join(lines) + "\n")
    return "\n".join(lines)


def standoffs(k):
    return [0.054 + 0.012 * i / (k - 1) for i in range(k)]


def write_poses(out, results, jobs, k):
    by = {}
    for r in results:
        cov = r["report"].get("coverage_5mm")
        by.setdefault((r["scene"], r["strategy"]), []).append(cov if r["rc"] == 0 else None)
    rows, lines = [], ["| scene | strategy | runs | coverage mean | sd | min | max |", "|" + "---|" * 7]
    for key in jobs:
        v = [c for c in by.get(key, []) if c is not None]
        if not v:
            continue
        m = sum(v) / len(v)
        sd = (sum((c - m) ** 2 for c in v) / max(1, len(v) - 1)) ** 0.5
        rows.append({"scene": key[0], "strategy": key[1], "runs": len(v), "failed": len(by[key]) - len(v),
                     "coverage_mean": m, "coverage_sd": sd, "coverage_min": min(v), "coverage_max": max(v)})
        lines.append("| %s | %s | %d | %.1f %% | %.1f | %.1f %% | %.1f %% |" % (
            key[0], key[1], len(v), 100 * m, 100 * sd, 100 * min(v), 100 * max(v)))
    with open(os.path.join(out, "poses.json"), "w") as f:
        json.dump({"standoffs_m": standoffs(k), "rows": rows}, f, indent=2)
    with open(os.path.join(out, "poses.md"), "w") as f:
        f.write("\n".join(lines) + "\n")
    return "\n".join(lines)


def write_pool(out, pool, results, wall_s):
    """pool.json: where each run ran, the goals sent again after their instance died."""
    summary = pool.summary()
    summary["wall_s"] = round(wall_s, 1)
    summary["goals"] = len(results)
    summary["goals_per_minute"] = round(60.0 * len(results) / wall_s, 2) if wall_s > 0 else None
    summary["runs"] = [{"dir": os.path.relpath(r["dir"], out), "rc": r["rc"], "attempts": r.get("attempts", [])}
                       for r in results]
    with open(os.path.join(out, "pool.json"), "w") as f:
        json.dump(summary, f, indent=2)
    per = ", ".join("%s on %s: %d" % (k, v["host"], v["goals"]) + (" (died)" if v["died"] else "")
                    for k, v in sorted(summary["instances"].items()))
    print("pool: %d goals in %.1f s (%s goals/min); %s; %d sent again after their instance died "
          "(pool.json)" % (len(results), wall_s, summary["goals_per_minute"], per, len(summary["resent"])))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", default="experiments")
    ap.add_argument("--steps", type=int, default=0, help="step budget (0: the paper's 2500)")
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    ap.add_argument("--scenes", default="", help="comma-separated subset of scene names")
    ap.add_argument("--shapes", action="store_true", help="also run the shape set (models/shapes)")
    ap.add_argument("--no-baseline", action="store_true")
    ap.add_argument("--presets", default="", help="methods, comma-separated: tactex, paper, naive")
    ap.add_argument("--poses", type=int, default=0, help="also run K start poses per scene (K >= 2)")
    ap.add_argument("--tactex", default=os.path.join(ROOT, "build", "apps", "tactex"))
    ap.add_argument("--domain", type=int, default=None,
                    help="send the goals to the service pool on this DDS domain instead of local services")
    ap.add_argument("--service", default="tactex", help="the pool's service name (with --domain)")
    ap.add_argument("--transport", default="", choices=["", "auto", "udp", "localhost"],
                    help="the clients' transport (with --domain; tactex explore --transport)")
    ap.add_argument("--discovery-server", default="", help="HOST:PORT[;...] (with --domain)")
    a = ap.parse_args()
    if a.domain is None and (a.transport or a.discovery_server or a.service != "tactex"):
        ap.error("--service, --transport and --discovery-server address a pool: give --domain")
    if a.poses != 0 and not 2 <= a.poses <= 20:
        ap.error("--poses must be 0 (off) or in [2, 20]")
    if a.steps < 0 or a.steps > 100000:
        ap.error("--steps must be in [0, 100000]")
    if a.jobs < 1 or a.jobs > 64:
        ap.error("--jobs must be in [1, 64]")
    if not os.access(a.tactex, os.X_OK):
        ap.error("--tactex %s is not an executable (build first: scripts/build.sh)" % a.tactex)
    listing = subprocess.check_output([a.tactex, "scenes", "--json"]).decode()
    catalogue = {s["name"]: s for s in json.loads(listing)}
    if a.shapes:
        SCENE_FILES.update(tactex_quality.shape_scenes())
        catalogue.update({n: {"name": n} for n in SCENE_FILES})
    scenes = [s for s in a.scenes.split(",") if s] or list(catalogue)
    unknown = [s for s in scenes if s not in catalogue]
    if unknown:
        ap.error("unknown scenes: %s (see 'tactex scenes')" % ", ".join(unknown))
    strategies = [m for m in a.presets.split(",") if m] or (["tactex"] + ([] if a.no_baseline else ["naive"]))
    bad = [m for m in strategies if m not in METHODS]
    if bad:
        ap.error("--presets: unknown method(s) %s (tactex, paper, naive)" % ", ".join(bad))
    os.makedirs(a.out, exist_ok=True)
    jobs = [(s, st) for st in strategies for s in scenes]
    pool = None
    if a.domain is not None:
        try:
            pool = tactex_pool.Pool(a.tactex, a.domain, a.service, a.transport, a.discovery_server)
        except tactex_pool.PoolError as e:
            ap.error(str(e))
    t0 = time.time()
    results = run_batch(a, [(s, os.path.join(a.out, st, s), a.steps, st, None) for s, st in jobs], pool)
    rows = [row(r, catalogue) for r in results]
    print(write_tables(a.out, rows))
    print("results written to %s/results.md and results.json" % a.out)
    ok = all(r["rc"] == 0 for r in results)
    if a.poses:
        pose_runs = run_batch(a, [(s, os.path.join(a.out, "poses", st, "%s_%.4f" % (s, d)), a.steps, st, d)
                                  for s, st in jobs for d in standoffs(a.poses)], pool)
        print(write_poses(a.out, pose_runs, jobs, a.poses))
        print("start-pose statistics written to %s/poses.md and poses.json" % a.out)
        ok = ok and all(r["rc"] == 0 for r in pose_runs)
    print(tactex_quality.write_quality(a.out, pose_runs if a.poses else results, SCENE_FILES, a.jobs))
    print("coverage over steps and contact distances written to %s/quality.md and quality.json" % a.out)
    if pool is not None:
        write_pool(a.out, pool, results + (pose_runs if a.poses else []), time.time() - t0)
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
