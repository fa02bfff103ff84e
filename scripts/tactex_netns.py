#!/usr/bin/python3
"""Virtual hosts on this machine: Linux network namespaces joined by veth pairs
to one bridge, for the multi-host tests and the pool scaling benchmark.

Each host is a namespace with its own loopback and one veth addressed in
198.18.S.0/24 (the benchmarking range 198.18.0.0/15, which no real network of
this machine uses); the bridge lives in a namespace of its own, so nothing sent
between the hosts reaches the machine's own interfaces. A process started on a
host also gets its own UTS namespace (its host name is the host's) and, with a
CPU share, a cgroup (v1 cpu controller) whose CFS quota bounds it and every
process it starts: hosts on a 2-core machine are then each worth a fixed part
of a core. The namespaces share the file system and /dev/shm, which is why
the hosts' tactex processes use `--transport udp` (no shared memory).

Needs root. Every name carries this process's pid (tx<PID>-...); namespaces
and cgroups left by a process that no longer lives are removed at the start.

  with VirtualNet(["a", "b", "c"], subnet=7, multicast=True) as net:
      p = net.spawn("a", ["tactex-server", ...], log="a.log", cpu=0.5)
      net.address("a")  # "198.18.7.1"
"""
import os
import re
import signal
import subprocess
import time

CGROUP_CPU = "/sys/fs/cgroup/cpu"


def _ip(*args, check=True):
    return subprocess.run(["ip"] + list(args), check=check, capture_output=True, text=True)


def _alive(pid):
    try:
        os.kill(pid, 0)
        return True
    except ProcessLookupError:
        return False
    except PermissionError:
        return True


def remove_stale():
    """Namespaces and cgroups tx<PID>-* whose creating process is gone."""
    listing = _ip("netns", "list", check=False).stdout
    for line in listing.splitlines():
        m = re.match(r"(tx(\d+)-\S+)", line)
        if m and not _alive(int(m.group(2))):
            for pid in _ip("netns", "pids", m.group(1), check=False).stdout.split():
                try:  # a process its creator left running there (each in a session of its own)
                    os.kill(int(pid), signal.SIGKILL)
                except (ProcessLookupError, ValueError):
                    pass
            _ip("netns", "del", m.group(1), check=False)
    if os.path.isdir(CGROUP_CPU):
        for name in os.listdir(CGROUP_CPU):
            m = re.match(r"tactex-tx(\d+)-", name)
            if m and not _alive(int(m.group(1))):
                try:
                    os.rmdir(os.path.join(CGROUP_CPU, name))
                except OSError:
                    pass


class VirtualNet:
    def __init__(self, hosts, subnet=0, multicast=True):
        if os.geteuid() != 0:
            raise PermissionError("virtual hosts need root (network namespaces, veth pairs, cgroups)")
        if not 0 <= subnet <= 255:
            raise ValueError("subnet must be in [0, 255] (198.18.SUBNET.0/24)")
        if not 1 <= len(hosts) <= 200:
            raise ValueError("1..200 hosts")
        self.hosts = list(hosts)
        self.subnet = subnet
        self.multicast = multicast
        self.tag = "tx%d" % os.getpid()
        self.switch = self.tag + "-sw"
        self.procs = []
        self.cgroups = []

    def ns(self, host):
        return "%s-%s" % (self.tag, host)

    def address(self, host):
        return "198.18.%d.%d" % (self.subnet, self.hosts.index(host) + 1)

    def __enter__(self):
        remove_stale()
        try:
            self._up()
        except Exception:
            self.close()
            raise
        return self

    def __exit__(self, *exc):
        self.close()

    def _up(self):
        _ip("netns", "add", self.switch)
        _ip("-n", self.switch, "link", "add", "br0", "type", "bridge", "mcast_snooping", "0")
        _ip("-n", self.switch, "link", "set", "br0", "up")
        for i, h in enumerate(self.hosts):
            ns, host_if, sw_if = self.ns(h), "%sh%d" % (self.tag, i), "%ss%d" % (self.tag, i)
            _ip("netns", "add", ns)
            _ip("-n", ns, "link", "set", "lo", "up")
            # both ends created in their namespaces at once: nothing is left in this machine's own
            _ip("link", "add", host_if, "netns", ns, "type", "veth", "peer", "name", sw_if, "netns", self.switch)
            _ip("-n", self.switch, "link", "set", sw_if, "master", "br0", "up")
            _ip("-n", ns, "link", "set", host_if, "name", "eth0")
            _ip("-n", ns, "addr", "add", self.address(h) + "/24", "dev", "eth0")
            _ip("-n", ns, "link", "set", "eth0", "up")
            if self.multicast:
                _ip("-n", ns, "route", "add", "224.0.0.0/4", "dev", "eth0")
            else:  # no multicast on the wire: discovery must go through a server
                _ip("-n", ns, "link", "set", "eth0", "multicast", "off")

    def spawn(self, host, argv, log, cpu=None, env=None):
        """Starts argv on `host` (its own process group), output to `log`.
        cpu: the host's CPU share in cores (CFS quota), None for no bound."""
        cg = None
        if cpu is not None:
            if not 0.01 <= cpu <= os.cpu_count():
                raise ValueError("cpu share must be in [0.01, %d] cores" % os.cpu_count())
            if not os.path.isfile(os.path.join(CGROUP_CPU, "cpu.cfs_quota_us")):
                raise RuntimeError("a CPU share needs the cgroup v1 cpu controller at %s (cpu.cfs_quota_us)" %
                                   CGROUP_CPU)
            cg = os.path.join(CGROUP_CPU, "tactex-%s-%d" % (self.ns(host), len(self.cgroups)))
            self.cgroups.append(cg)
            os.makedirs(cg, exist_ok=True)
            with open(os.path.join(cg, "cpu.cfs_period_us"), "w") as f:
                f.write("100000")
            with open(os.path.join(cg, "cpu.cfs_quota_us"), "w") as f:
                f.write(str(int(cpu * 100000)))

        def enter():
            os.setsid()
            if cg:
                with open(os.path.join(cg, "cgroup.procs"), "w") as f:
                    f.write(str(os.getpid()))

        cmd = ["ip", "netns", "exec", self.ns(host), "unshare", "--uts", "sh", "-c",
               'hostname "$0" && exec "$@"', host] + list(argv)
        out = open(log, "w")
        p = subprocess.Popen(cmd, stdout=out, stderr=subprocess.STDOUT, preexec_fn=enter,
                             env=dict(os.environ if env is None else env))
        out.close()
        self.procs.append(p)
        return p

    def run(self, host, argv, timeout, log=None, env=None):
        """Runs argv on `host` to its end (at most `timeout` s); returns (rc, output)."""
        cmd = ["ip", "netns", "exec", self.ns(host), "unshare", "--uts", "sh", "-c",
               'hostname "$0" && exec "$@"', host] + list(argv)
        p = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout,
                           env=dict(os.environ if env is None else env))
        if log:
            with open(log, "w") as f:
                f.write(p.stdout + p.stderr)
        return p.returncode, p.stdout + p.stderr

    @staticmethod
    def stop(p, sig=signal.SIGTERM, timeout=20.0):
        """Signals p's process group; SIGKILL after `timeout` s. Returns its status."""
        if p.poll() is None:
            try:
                os.killpg(p.pid, sig)
            except ProcessLookupError:
                pass
            try:
                p.wait(timeout)
            except subprocess.TimeoutExpired:
                os.killpg(p.pid, signal.SIGKILL)
                p.wait(5)
        return p.returncode

    def close(self):
        for p in self.procs:
            self.stop(p, signal.SIGTERM, 10.0)
        for h in self.hosts:
            _ip("netns", "del", self.ns(h), check=False)
        _ip("netns", "del", self.switch, check=False)
        for cg in self.cgroups:
            for _ in range(50):  # emptied once its processes are reaped
                try:
                    os.rmdir(cg)
                    break
                except OSError:
                    time.sleep(0.1)
