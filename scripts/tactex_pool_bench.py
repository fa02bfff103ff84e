#!/usr/bin/python3
"""Throughput of a service pool on 1, 2, 3 ... hosts: a fixed batch of goals
(every shipped scene x K start poses, the tactex preset, the ODE simulation)
through tactex_pool.py from a client host, on N virtual hosts (network
namespaces on this machine, scripts/tactex_netns.py), each running one
tactex-server under one service name (--transport udp) bounded to a CPU share
(a CFS quota over the server and its goal workers). Prints and writes
goals per minute per host count and the ratio to one host (docs/BENCHMARKS.md).

usage (root): tactex_pool_bench.py [--hosts 1,2,3] [--cpu 0.5] [--max-goals 1]
              [--poses 5] [--steps 2500] [--scenes a,b] [--out DIR] [--domain D]

The client host (the tactex explore processes) has no CPU bound: on 2 cores,
3 hosts at 0.5 core leave it half a core. Each goal's result is checked
(SUCCEEDED); the batch's wall time runs from the first goal sent to the last
result written.
"""
import argparse
import json
import os
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, HERE)
import tactex_pool  # noqa: E402
from tactex_experiments import explore_args, standoffs  # noqa: E402
from tactex_netns import VirtualNet  # noqa: E402
from tactex_sweep import scenes  # noqa: E402


def batch(a):
    """Inside the client host: the batch on the pool; prints one JSON line."""
    pool = tactex_pool.Pool(a.tactex, a.domain, "pool", "udp", log=lambda line: print(line, file=sys.stderr))
    goals = [("%s_%.4f" % (s, d), os.path.join(a.out, "runs", "%s_%.4f" % (s, d)), s, d)
             for s in a.scene_list for d in standoffs(a.poses)]
    by_dir = {g[1]: g for g in goals}

    def command(key, outdir):
        g = by_dir[outdir]
        return explore_args(g[2], outdir, a.steps, "tactex", g[3])

    def done(key, outdir, rc, wall, attempts):
        state = None
        path = os.path.join(outdir, "report.json")
        if os.path.exists(path):
            with open(path) as f:
                state = json.load(f).get("final_state")
        return {"goal": key, "rc": rc, "state": state, "host": attempts[-1]["host"], "wall_s": wall}

    t0 = time.time()
    records = pool.run([(g[0], g[1]) for g in goals], command, done)
    wall = time.time() - t0
    hosts = [r.get("host", "?") for r in records]  # "?": a goal the pool's own code failed
    print(json.dumps({"goals": len(records), "succeeded": sum(r.get("state") == "SUCCEEDED" for r in records),
                      "wall_s": wall, "per_host": {h: hosts.count(h) for h in sorted(set(hosts))}}))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--hosts", default="1,2,3", help="host counts to measure, comma-separated")
    ap.add_argument("--cpu", type=float, default=0.5, help="each host's CPU share [cores]")
    ap.add_argument("--max-goals", type=int, default=1, help="each server's goals at once")
    ap.add_argument("--poses", type=int, default=5)
    ap.add_argument("--steps", type=int, default=2500)
    ap.add_argument("--scenes", default="")
    ap.add_argument("--out", default="pool_bench")
    ap.add_argument("--domain", type=int, default=201)
    ap.add_argument("--tactex", default=os.path.join(ROOT, "build", "apps", "tactex"))
    ap.add_argument("--batch", action="store_true", help=argparse.SUPPRESS)  # the client host's part
    a = ap.parse_args()
    known = scenes()
    a.scene_list = [s for s in a.scenes.split(",") if s] or known
    bad = [s for s in a.scene_list if s not in known]
    if bad:
        ap.error("--scenes: unknown %s (shipped: %s)" % (", ".join(bad), ", ".join(known)))
    if not 2 <= a.poses <= 20 or not 1 <= a.steps <= 100000 or not 1 <= a.max_goals <= 64:
        ap.error("--poses in [2, 20] (as tactex_experiments.py), --steps in [1, 100000], --max-goals in [1, 64]")
    if not 0 <= a.domain <= 232:
        ap.error("--domain must be in [0, 232]")
    a.out = os.path.abspath(a.out)
    if a.batch:
        batch(a)
        return 0
    try:
        counts = [int(x) for x in a.hosts.split(",") if x]
    except ValueError:
        ap.error("--hosts: comma-separated host counts, e.g. 1,2,3")
    if not counts or any(not 1 <= n <= 16 for n in counts):
        ap.error("--hosts: each count in [1, 16]")
    if os.geteuid() != 0:
        sys.exit("tactex_pool_bench: needs root (network namespaces, cgroups)")
    bin_dir = os.path.dirname(os.path.abspath(a.tactex))
    env = dict(os.environ)
    env.pop("TACTEX_DDS_LOCALHOST", None)
    rows = []
    for n in counts:
        hosts = ["h%d" % (i + 1) for i in range(n)]
        out = os.path.join(a.out, "hosts%d" % n)
        os.makedirs(out, exist_ok=True)
        with VirtualNet(hosts + ["client"], subnet=a.domain) as net:
            for h in hosts:
                net.spawn(h, [os.path.join(bin_dir, "tactex-server"), "--backend", "sim", "--name", "pool",
                              "--domain", str(a.domain), "--transport", "udp", "--max-goals", str(a.max_goals),
                              "--state-dir", "none", "--no-ros2", "--log-level", "warn"],
                          os.path.join(out, "server_%s.log" % h), cpu=a.cpu if a.cpu > 0 else None, env=env)
            deadline = time.time() + 60
            while True:  # every host's instance listed before the clock starts
                rc, text = net.run("client", [a.tactex, "list", "--json", "--service", "pool", "--domain",
                                              str(a.domain), "--transport", "udp"], 30, env=env)
                if rc == 0 and len(json.loads(text[text.index("["):])) == n:
                    break
                if time.time() > deadline:
                    sys.exit("the %d servers did not all appear within 60 s (%s)" % (n, out))
            cmd = [sys.executable, os.path.abspath(__file__), "--batch", "--domain", str(a.domain), "--out", out,
                   "--poses", str(a.poses), "--steps", str(a.steps), "--tactex", a.tactex,
                   "--scenes", ",".join(a.scene_list)]
            rc, text = net.run("client", cmd, 3600, log=os.path.join(out, "batch.log"), env=env)
            if rc != 0:
                sys.exit("the batch on %d host(s) failed (%d): %s" % (n, rc, text[-2000:]))
            r = json.loads(text.strip().splitlines()[-1])
        r.update({"hosts": n, "cpu_per_host": a.cpu, "max_goals": a.max_goals, "steps": a.steps,
                  "goals_per_minute": 60.0 * r["goals"] / r["wall_s"]})
        rows.append(r)
        print("%d host(s) x %.2f core: %d goals (%d SUCCEEDED) in %.1f s = %.2f goals/min, per host %s" %
              (n, a.cpu, r["goals"], r["succeeded"], r["wall_s"], r["goals_per_minute"], r["per_host"]), flush=True)
    base = rows[0]["goals_per_minute"]
    for r in rows:
        r["ratio_to_first"] = r["goals_per_minute"] / base
    with open(os.path.join(a.out, "pool_bench.json"), "w") as f:
        json.dump(rows, f, indent=2)
    print("| hosts | CPU per host | goals | wall s | goals/min | ratio |")
    print("|---|---|---|---|---|---|")
    for r in rows:
        print("| %d | %.2f core | %d | %.1f | %.2f | %.2f |" % (r["hosts"], r["cpu_per_host"], r["goals"], r["wall_s"],
                                                             r["goals_per_minute"], r["ratio_to_first"]))
    return 0 if all(r["succeeded"] == r["goals"] for r in rows) else 1


if __name__ == "__main__":
    sys.exit(main())
