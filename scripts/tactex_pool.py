"""A batch of exploration goals on a service pool: every instance of one
service name on a DDS domain, on this host or others (tactex-server --name).

Each goal is one `tactex explore --instance ID` process, sent to the instance
with the most free slots (its max_concurrent_goals plus one queued goal, so an
instance starts its next goal while the client of the one after connects).
The instances come from `tactex list --json`, looked up again every few
seconds, so instances that join are used. A goal whose instance died or stopped
under it (ABORTED service_lost, shutdown or service_restart, or the instance gone
before the goal was sent) is sent again to another instance, after a cancel of
the first attempt (an instance that was only silent must not run it on: with the
services' default client_lost_policy cancel it would not anyway); a goal REJECTED
queue_full (other users filled the instance) is sent again later. Every attempt
is recorded. Every other end (SUCCEEDED, ABORTED by its own backend, CANCELED,
REJECTED for a bad goal) is the goal's result and never sent again, so each goal
runs to its own end once.

Used by tactex_experiments.py --domain and tactex_sweep.py --domain.
"""
import json
import os
import re
import subprocess
import threading
import time

LIST_EVERY_S = 3.0      # a listing listens 1.5 s; instances that join are used from the next
WAIT_FOR_POOL_S = 60.0  # no instance seen this long: the batch fails
MAX_ATTEMPTS = 5        # a goal sent this often to instances that died is given up
REVIVE_AFTER_S = 6.0    # a lost instance listed again this long after its loss is alive (3 s lease + margin)


class PoolError(RuntimeError):
    pass


class Pool:
    def __init__(self, tactex, domain, service="tactex", transport="", discovery_server="", log=None):
        if not 0 <= domain <= 232:
            raise PoolError("--domain must be in [0, 232], got %d" % domain)
        self.tactex = tactex
        self.common = ["--domain", str(domain), "--service", service]
        if transport:
            self.common += ["--transport", transport]
        if discovery_server:
            self.common += ["--discovery-server", discovery_server]
        self.service = service
        self.log = log or (lambda line: print(line, flush=True))
        self.lock = threading.Condition()
        self.instances = {}   # id -> {"host", "capacity", "inflight", "dead", "ran"}
        self.resent = []      # (goal key, dead instance, its host)

    def list_instances(self):
        out = subprocess.run([self.tactex, "list", "--json"] + self.common, capture_output=True, text=True,
                             timeout=30)
        if out.returncode != 0:
            raise PoolError("tactex list failed: " + out.stderr.strip())
        return [s for s in json.loads(out.stdout) if s["name"] == self.service]

    def refresh(self):
        started = time.time()
        seen = self.list_instances()
        with self.lock:
            for s in seen:
                i = self.instances.setdefault(s["instance"], {"host": s["host"], "inflight": 0, "dead": False,
                                                              "lost_at": None, "lost": 0, "ran": 0})
                i["capacity"] = s["max_concurrent_goals"] + min(1, s["max_queued_goals"])
                # a client counts an instance lost after 3 s without its announcement; one that a
                # listing begun well after that still finds was only silent, not dead: use it again
                if i["dead"] and started > i["lost_at"] + REVIVE_AFTER_S:
                    i["dead"] = False
                    self.log("pool: instance %s (host %s) announces itself again; sending it goals" %
                             (s["instance"], s["host"]))
            self.lock.notify_all()
        return seen

    def _cancel(self, explore_log):
        """Best effort: cancel the goal a lost attempt sent (its id and token from the explore log)."""
        m = re.search(r"goal (\S+) sent to .* cancel token ([0-9a-f]{32})", explore_log)
        if m:
            try:
                subprocess.run([self.tactex, "cancel", m.group(1), "--token", m.group(2)] + self.common,
                               capture_output=True, timeout=20)
            except subprocess.SubprocessError:
                pass

    def _pick(self):
        live = [(k, v) for k, v in self.instances.items() if not v["dead"] and v["capacity"] > v["inflight"]]
        if not live:
            return None
        return max(live, key=lambda kv: (kv[1]["capacity"] - kv[1]["inflight"], kv[0]))[0]

    def run(self, goals, command, finish):
        """goals: [(key, outdir)]; command(key, outdir) -> the explore arguments
        after `tactex explore <pool options> --instance ID`; finish(key, outdir, rc,
        wall_s, attempts) -> the goal's record. Returns the records in goal order."""
        t0 = time.time()
        while not self.refresh():
            if time.time() - t0 > WAIT_FOR_POOL_S:
                raise PoolError("no instance of service '%s' answered within %.0f s (%s)" %
                                (self.service, WAIT_FOR_POOL_S, " ".join(self.common)))
        stop = threading.Event()

        def lister():
            while not stop.wait(LIST_EVERY_S):
                try:
                    self.refresh()
                except (PoolError, subprocess.SubprocessError, ValueError) as e:
                    self.log("pool: listing failed: %s" % e)

        threading.Thread(target=lister, daemon=True).start()
        pending = list(range(len(goals)))
        attempts = {k: [] for k in range(len(goals))}
        records = [None] * len(goals)
        threads = []

        def one(idx, instance):
            try:
                attempt(idx, instance)
            except Exception as e:  # a record for every goal, or the batch would wait for it forever
                self.log("pool: %s failed in the pool's own code: %r" % (goals[idx][0], e))
                with self.lock:
                    if records[idx] is None and idx not in pending:
                        records[idx] = {"goal": str(goals[idx][0]), "rc": -1, "error": repr(e),
                                        "attempts": attempts[idx]}
            finally:
                with self.lock:  # the instance's slot back, whatever the attempt did
                    self.instances[instance]["inflight"] -= 1
                    self.lock.notify_all()

        def attempt(idx, instance):
            key, outdir = goals[idx]
            os.makedirs(outdir, exist_ok=True)
            log_path = outdir + ".explore.log"
            if os.path.exists(os.path.join(outdir, "explore.log")):  # an earlier attempt's: --force keeps others
                os.remove(os.path.join(outdir, "explore.log"))
            cmd = [self.tactex, "explore"] + self.common + ["--instance", instance] + command(key, outdir)
            start = time.time()
            with open(log_path, "w") as log:
                rc = subprocess.call(cmd, stdout=log, stderr=subprocess.STDOUT)
            wall = time.time() - start
            with open(log_path) as f:
                text = f.read()
            reason = None
            try:
                with open(os.path.join(outdir, "report.json")) as f:
                    reason = json.load(f).get("reason")
            except (OSError, ValueError):
                pass
            # the instance died or stopped under the goal: it never ran to its own end there
            lost = rc == 3 and reason in ("service_lost", "shutdown", "service_restart")
            if rc == 2 and ("no instance '%s'" % instance in text or "no service '" in text):
                lost = True  # gone between the listing and the send: nothing ran
            busy = rc == 2 and "queue_full" in text  # other users filled it: nothing ran
            if reason == "service_lost":
                self._cancel(text)  # it may only have been silent: never let it run on beside the resend
            with self.lock:
                inst = self.instances[instance]
                attempts[idx].append({"instance": instance, "host": inst["host"], "rc": rc, "reason": reason,
                                      "instance_lost": lost, "queue_full": busy, "wall_s": round(wall, 2)})
                if (lost or busy) and len(attempts[idx]) < MAX_ATTEMPTS:
                    if lost:
                        inst["dead"] = True
                        inst["lost_at"] = time.time()
                        inst["lost"] += 1
                        self.resent.append((key, instance, inst["host"]))
                    self.log("pool: %s %s instance %s (host %s); sending it again" %
                             (key, "lost with" if lost else "refused (queue full) by", instance, inst["host"]))
                    pending.insert(0 if lost else len(pending), idx)
                    return
                inst["ran"] += 1
            os.replace(log_path, os.path.join(outdir, "explore.log"))
            records[idx] = finish(key, outdir, rc, wall, attempts[idx])

        no_live_since = None
        with self.lock:
            while pending or any(r is None for r in records):
                choice = self._pick() if pending else None
                if choice is None:
                    live = any(not v["dead"] for v in self.instances.values())
                    no_live_since = None if live else (no_live_since or time.time())
                    if pending and no_live_since and time.time() - no_live_since > WAIT_FOR_POOL_S and \
                            not any(v["inflight"] for v in self.instances.values()):
                        stop.set()
                        raise PoolError("no live instance of '%s' for %.0f s with %d goal(s) left" %
                                        (self.service, WAIT_FOR_POOL_S, len(pending)))
                    self.lock.wait(1.0)
                    continue
                idx = pending.pop(0)
                self.instances[choice]["inflight"] += 1
                th = threading.Thread(target=one, args=(idx, choice))
                th.start()
                threads.append(th)
        for th in threads:
            th.join()
        stop.set()
        return records

    def summary(self):
        with self.lock:
            per = {k: {"host": v["host"], "goals": v["ran"], "died": v["dead"], "times_lost": v["lost"]}
                   for k, v in self.instances.items()}
            return {"instances": per,
                    "resent": [{"goal": str(k), "instance": i, "host": h} for k, i, h in self.resent]}
