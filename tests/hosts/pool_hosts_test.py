#!/usr/bin/python3
"""A service pool across hosts: virtual hosts (network namespaces joined by
veth pairs to a bridge, 198.18.S.0/24; scripts/tactex_netns.py), each running
its own tactex-server under one service name with the multi-host profile
(--transport udp), the clients on a third host.

usage: pool_hosts_test.py CASE BUILD_DIR SOURCE_DIR
  multicast         8 goals from host c: each runs exactly once, on a or b, both used;
                    a pool goal's cloud equals the same goal's on a --local service;
                    tactex_sweep.py --domain runs its goals on the pool
  discovery_server  the same with multicast off on every host and a Fast DDS
                    Discovery Server (fastdds discovery) on host ds; without it
                    the client finds nothing
  instance_killed   tactex_experiments.py --domain on host c over a and b; a is
                    killed (SIGKILL) while it runs goals (8 goals of 3 s); the batch completes on b,
                    every goal accounted for, the lost ones sent again

Exit 77 (ctest: skipped) when not root. Every wait is bounded in time.
"""
import json
import os
import re
import shutil
import signal
import sys
import time

SRC = sys.argv[3] if len(sys.argv) > 3 else os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(SRC, "scripts"))
sys.path.insert(0, os.path.join(SRC, "tests"))
from tactex_netns import VirtualNet  # noqa: E402
from test_domain import test_domain  # noqa: E402

RUN_DIRS = []  # removed when the case passes
SENT = re.compile(r"goal (\S+) sent to '(\S+)' instance (\S+) on host (\S*)")


def fail(msg):
    print("FAIL: " + msg, flush=True)
    sys.exit(1)


def until(pred, timeout_s, what):
    deadline = time.time() + timeout_s
    while time.time() < deadline:
        if pred():
            return
        time.sleep(0.2)
    fail("%s: not within %.0f s" % (what, timeout_s))


def slurp(path):
    try:
        with open(path) as f:
            return f.read()
    except OSError:
        return ""


class Case:
    def __init__(self, name, build, hosts, multicast=True):
        self.build = build
        self.bin = os.path.join(build, "apps")
        self.domain = test_domain()
        self.dir = os.path.join(build, "tests", "hosts", "runs", "%s_%d" % (name, os.getpid()))
        os.makedirs(self.dir, exist_ok=True)
        RUN_DIRS.append(self.dir)
        self.env = dict(os.environ)
        self.env.pop("TACTEX_DDS_LOCALHOST", None)  # the hosts' own network: udp on their veths
        self.net = VirtualNet(hosts, subnet=self.domain, multicast=multicast)
        self.ds = []  # --discovery-server ... for every participant, when one runs

    def dds(self):
        return ["--domain", str(self.domain), "--transport", "udp"] + self.ds

    def server(self, host, time_scale, max_goals=2):
        return self.net.spawn(host, [os.path.join(self.bin, "tactex-server"), "--backend", "stub",
                                     "--backend-options", "{time_scale: %g}" % time_scale, "--name", "pool",
                                     "--max-goals", str(max_goals), "--state-dir", "none", "--no-ros2"] + self.dds(),
                              os.path.join(self.dir, "server_%s.log" % host), env=self.env)

    def listed(self, host="c", extra=None):
        rc, out = self.net.run(host, [os.path.join(self.bin, "tactex"), "list", "--json", "--service", "pool"] +
                               (extra if extra is not None else self.dds()), 30, env=self.env)
        if rc != 0:
            fail("tactex list failed: " + out)
        return json.loads(out[out.index("["):])

    def wait_for_pool(self, hosts):
        until(lambda: sorted(s["host"] for s in self.listed()) == sorted(hosts), 30,
              "instances on %s in tactex list" % ", ".join(hosts))

    def server_goals(self, host):
        """goal id -> its lines in that server's log"""
        goals = {}
        for line in slurp(os.path.join(self.dir, "server_%s.log" % host)).splitlines():
            m = re.search(r"\] goal (\S+) ", line)
            if m:
                goals.setdefault(m.group(1), []).append(line)
        return goals


# 2500 steps on the stub: 4276 contacts, a result and cloud chunks over the
# 64 KB a UDP datagram holds, so every sample of a goal is fragmented
def explore_args(out, scene="sphere_r50_close", steps=2500):
    return ["--scene", scene, "--steps", str(steps), "--quiet", "--out", out]


def goals_run_once_on_both(c, n=8):
    c.wait_for_pool(["a", "b"])
    clients = []
    for k in range(n):
        out = os.path.join(c.dir, "goal%d" % k)
        clients.append((out, c.net.spawn("c", [os.path.join(c.bin, "tactex"), "explore", "--service", "pool"] +
                                         c.dds() + explore_args(out), out + ".log", env=c.env)))
        time.sleep(0.4)  # independent users, a moment apart: each sees the loads the others caused
    deadline = time.time() + 120
    for out, p in clients:
        try:
            p.wait(max(1.0, deadline - time.time()))
        except Exception:
            fail("a client did not end within 120 s: " + slurp(out + ".log"))
        if p.returncode != 0:
            fail("client %s exited %d: %s" % (out, p.returncode, slurp(out + ".log")))
    on = {"a": c.server_goals("a"), "b": c.server_goals("b")}
    per_host = {"a": 0, "b": 0}
    for out, _ in clients:
        m = SENT.search(slurp(out + ".log"))
        if not m:
            fail("no 'sent to' line in " + out + ".log")
        goal, host = m.group(1), m.group(4)
        runs = [h for h in on if any("ACCEPTED" in line for line in on[h].get(goal, []))]
        if runs != [host]:
            fail("goal %s: sent to host %s, accepted on %s" % (goal, host, runs))
        if not any("SUCCEEDED" in line for line in on[host][goal]):
            fail("goal %s did not succeed on %s: %s" % (goal, host, on[host][goal]))
        with open(os.path.join(out, "report.json")) as f:
            rep = json.load(f)
        if rep["instance_host"] != host or rep["final_state"] != "SUCCEEDED":
            fail("report.json of %s: instance_host %s, %s" % (goal, rep["instance_host"], rep["final_state"]))
        per_host[host] += 1
    accepted = sum(1 for h in on for lines in on[h].values() if any("ACCEPTED" in x for x in lines))
    if accepted != n:
        fail("%d goals accepted over both hosts for %d sent" % (accepted, n))
    if min(per_host.values()) < 1:
        fail("the goals were not spread: %s" % per_host)
    for h in on:
        log = slurp(os.path.join(c.dir, "server_%s.log" % h))
        if "Buffer too small" in log or "Error" in log:
            fail("host %s's server logged Fast DDS errors:\n%s" % (h, log[-2000:]))
    for out, _ in clients:
        if "no result" in slurp(out + ".log"):
            fail("%s: the result did not arrive: %s" % (out, slurp(out + ".log")))
    print("%d goals, each accepted once: %d on host a, %d on host b" % (n, per_host["a"], per_host["b"]))
    return clients[0][0]


def same_as_local(c, pool_out):
    """the pool's result is the result: a --local stub service gives the same cloud, byte for byte"""
    local = os.path.join(c.dir, "local")
    rc, out = c.net.run("c", [os.path.join(c.bin, "tactex"), "explore", "--local", "--backend", "stub",
                              "--backend-options", "{time_scale: 0}"] + explore_args(local), 120, env=c.env)
    if rc != 0:
        fail("--local run failed: " + out)
    with open(os.path.join(pool_out, "cloud.pcd"), "rb") as f:
        a = f.read()
    with open(os.path.join(local, "cloud.pcd"), "rb") as f:
        b = f.read()
    if not a or a != b:
        fail("the pool's cloud.pcd differs from the --local run's")
    print("the pool's cloud equals the --local service's (%d bytes)" % len(a))


def sweep_on_pool(c):
    """tactex_sweep.py --domain: its runs as goals on the pool, the same summary line"""
    rc, out = c.net.run("c", ["/usr/bin/python3", os.path.join(SRC, "scripts", "tactex_sweep.py"), "--domain",
                              str(c.domain), "--service", "pool", "--transport", "udp", "--build", c.build,
                              "--scenes", "sphere_r32_close,sphere_r50_close", "--standoffs", "0.057,0.063",
                              "--steps", "300", "--tag", "pool"], 180, env=c.env)
    m = re.search(r"pool: mean coverage ([0-9.]+) over 4 runs \(0 failed\)", out)
    if rc != 0 or not m:
        fail("the sweep on the pool failed (%d): %s" % (rc, out[-2000:]))
    print("tactex_sweep.py --domain: 4 runs on the pool, mean coverage %s" % m.group(1))


def case_multicast(build):
    c = Case("multicast", build, ["a", "b", "c"])
    with c.net:
        c.server("a", 0.02)  # 2 s per goal
        c.server("b", 0.02)
        same_as_local(c, goals_run_once_on_both(c))
        sweep_on_pool(c)


def case_discovery_server(build):
    c = Case("discovery_server", build, ["a", "b", "c", "ds"], multicast=False)
    with c.net:
        addr = c.net.address("ds")
        ds = c.net.spawn("ds", ["fastdds", "discovery", "-i", "0", "-l", addr, "-p", "11811"],
                         os.path.join(c.dir, "discovery_server.log"), env=c.env)
        until(lambda: "Server is running" in slurp(os.path.join(c.dir, "discovery_server.log")), 20,
              "fastdds discovery running")
        c.ds = ["--discovery-server", addr + ":11811"]
        c.server("a", 0.02)
        c.server("b", 0.02)
        goals_run_once_on_both(c)
        # multicast is off: a client that does not use the server finds nothing
        seen = c.listed(extra=["--domain", str(c.domain), "--transport", "udp"])
        if seen:
            fail("without the discovery server the client still found %s" % seen)
        print("without --discovery-server: no instance found (multicast is off)")
        if ds.poll() is not None:
            fail("the discovery server ended: " + slurp(os.path.join(c.dir, "discovery_server.log")))


def case_instance_killed(build):
    c = Case("instance_killed", build, ["a", "b", "c"])
    with c.net:
        a = c.server("a", 0.25)  # 300 steps of 40 ms at a quarter: 3 s per goal
        c.server("b", 0.25)
        c.wait_for_pool(["a", "b"])
        out = os.path.join(c.dir, "experiments")
        scenes = "sphere_r32_close,sphere_r50_close"
        exp = c.net.spawn("c", ["/usr/bin/python3", os.path.join(SRC, "scripts", "tactex_experiments.py"),
                                "--tactex", os.path.join(c.bin, "tactex"), "--service", "pool", "--domain",
                                str(c.domain), "--transport", "udp", "--out", out, "--steps", "300",
                                "--scenes", scenes, "--presets", "tactex", "--poses", "3"],
                          os.path.join(c.dir, "experiments.log"), env=c.env)

        def running_on_a():
            goals = c.server_goals("a")
            return sum(1 for v in goals.values() if any("ACCEPTED" in x for x in v)) >= 2 and \
                any(not any("SUCCEEDED" in x for x in v) for v in goals.values())

        until(running_on_a, 60, "host a running goals")
        os.kill(a.pid, signal.SIGKILL)
        print("killed the instance on host a (SIGKILL) while it ran goals", flush=True)
        try:
            exp.wait(240)
        except Exception:
            fail("the batch did not end within 240 s: " + slurp(os.path.join(c.dir, "experiments.log"))[-2000:])
        log = slurp(os.path.join(c.dir, "experiments.log"))
        if exp.returncode != 0:
            fail("the batch failed (%d): %s" % (exp.returncode, log[-3000:]))
        with open(os.path.join(out, "pool.json")) as f:
            pool = json.load(f)
        runs = pool["runs"]
        if len(runs) != 2 + 2 * 3 or any(r["rc"] != 0 for r in runs):
            fail("runs: %d, failed: %s" % (len(runs), [r for r in runs if r["rc"] != 0]))
        if not pool["resent"]:
            fail("no goal was sent again although host a died running goals: " + json.dumps(pool, indent=1))
        died = [k for k, v in pool["instances"].items() if v["died"]]
        if [pool["instances"][k]["host"] for k in died] != ["a"]:
            fail("instances marked dead: %s" % died)
        for r in runs:
            final = r["attempts"][-1]
            if final["rc"] != 0 or any(x["rc"] == 0 for x in r["attempts"][:-1]):
                fail("run %s: attempts %s" % (r["dir"], r["attempts"]))
            with open(os.path.join(out, r["dir"], "report.json")) as f:
                rep = json.load(f)
            if rep["final_state"] != "SUCCEEDED" or rep["instance_host"] != final["host"]:
                fail("%s: %s on %s" % (r["dir"], rep["final_state"], rep["instance_host"]))
        b_done = sum(1 for v in c.server_goals("b").values() if any("SUCCEEDED" in x for x in v))
        a_done = sum(1 for r in runs if r["attempts"][-1]["host"] == "a")
        if a_done + b_done != len(runs):
            fail("%d runs succeeded on a before it died and %d on b, for %d runs" % (a_done, b_done, len(runs)))
        print("%d runs, all SUCCEEDED: %d on a before it died, %d on b; %d sent again after a died" %
              (len(runs), a_done, b_done, len(pool["resent"])))


def main():
    if len(sys.argv) < 3:
        print(__doc__)
        return 2
    if os.geteuid() != 0:
        print("SKIP: network namespaces need root")
        return 77
    case, build = sys.argv[1], os.path.abspath(sys.argv[2])
    cases = {"multicast": case_multicast, "discovery_server": case_discovery_server,
             "instance_killed": case_instance_killed}
    if case not in cases:
        print("unknown case %s (%s)" % (case, ", ".join(cases)))
        return 2
    cases[case](build)
    for d in RUN_DIRS:
        shutil.rmtree(d, ignore_errors=True)
    print("PASS")
    return 0


if __name__ == "__main__":
    sys.exit(main())
