#!/usr/bin/python3
"""Runs tactex-server (stub backend, unpaced) and the Cyclone DDS client
against it on a domain of this test's own, on this host only.

  run_vendor_test.py --mode native|xcdr2|ros2 --client BIN --server BIN --workdir DIR

native: a goal over the native protocol through to its Result; then the
        client stops the server with SIGINT and reports what its ServiceInfo
        reader saw (the dispose, or only the writer's end).
xcdr2:  a goal writer offering XCDR2 only: never answered (and why).
ros2:   the ROS 2 face (send_goal, feedback, get_result, PointCloud2 against
        the goal's native Result); then the server restarts on its state dir
        and `tactex fetch` writes the goal's cloud.pcd, which must hold the
        same points as the last PointCloud2.
Exit 0 pass, 1 fail.
"""
import argparse
import os
import re
import shutil
import signal
import subprocess
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from test_domain import test_domain  # noqa: E402

SERVER_START_S = 30
CLIENT_S = 90  # ctest TIMEOUT is 120 s for the whole test


def fail(msg):
    print(f"[driver] FAIL: {msg}", flush=True)
    return 1


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--mode", required=True, choices=["native", "xcdr2", "ros2"])
    ap.add_argument("--client", required=True)
    ap.add_argument("--server", required=True)
    ap.add_argument("--workdir", required=True)
    ap.add_argument("--cli", default="", help="the tactex CLI (ros2: fetch the goal's cloud.pcd)")
    ap.add_argument("--steps", type=int, default=300)
    ap.add_argument("--keep", action="store_true", help="keep the logs of a passing run")
    a = ap.parse_args()

    if not os.access(a.server, os.X_OK):
        return fail(f"no server binary {a.server}")

    pid = os.getpid()
    domain = test_domain()  # a domain of this test's own (tests/test_domain.py)
    # no '-': Cyclone DDS 0.10 refuses topic names with a hyphen (BAD_PARAMETER),
    # and the service's name is part of its topic names
    name = f"cyc_{a.mode}_{pid}"
    run = os.path.join(a.workdir, f"{a.mode}_{pid}")
    os.makedirs(run, exist_ok=True)
    env = dict(os.environ)
    # the service: UDPv4 on 127.0.0.1 and shared memory (Cyclone uses the UDP)
    env["TACTEX_DDS_LOCALHOST"] = "1"
    env.pop("TACTEX_DDS_TRANSPORT", None)
    env.pop("CYCLONEDDS_URI", None)  # the client configures Cyclone itself

    server_log = os.path.join(run, "server.log")
    server_args = [a.server, "--backend", "stub", "--backend-options", "{time_scale: 0}", "--domain", str(domain),
            "--name", name, "--state-dir", os.path.join(run, "state"), "--isolation", "thread"]
    server, why = start_server(server_args, server_log, env)
    if not server:
        return fail(why)
    try:

        cmd = [a.client, a.mode, "--domain", str(domain), "--service", name, "--steps", str(a.steps),
               "--server-pid", str(server.pid), "--timeout", "60", "--trace", os.path.join(run, "cyclone.log")]
        if a.mode == "ros2":
            cmd += ["--dump-cloud", os.path.join(run, "pointcloud2.txt")]
        if a.mode == "native":
            # what is true of Cyclone 0.10 against Fast DDS 2.9.1 (see cyclone_report.md):
            # the dispose of ServiceInfo (a key hash that is an MD5) is not decoded
            cmd += ["--expect-dispose", "no_writers"]
        print("[driver] " + " ".join(cmd), flush=True)
        try:
            client = subprocess.run(cmd, env=env, timeout=CLIENT_S, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                    text=True)
        except subprocess.TimeoutExpired as e:
            sys.stdout.write(e.stdout or "")
            return fail(f"client still running after {CLIENT_S} s")
        sys.stdout.write(client.stdout)
        out = client.stdout
        rc = 0
        if client.returncode != 0:
            rc = fail(f"client exited {client.returncode}")

        if a.mode in ("native", "ros2"):
            # the client sent SIGINT: a clean stop
            try:
                st = server.wait(timeout=20)
            except subprocess.TimeoutExpired:
                return fail("server still running 20 s after the client's SIGINT")
            print(f"[driver] server exited {st}", flush=True)
            if st != 0:
                rc = fail(f"server exit status {st} after SIGINT (expected a clean 0)")
            trace = os.path.join(run, "cyclone.log")
            if os.path.exists(trace):
                summarize_dispose(trace)
        if a.mode == "xcdr2":
            try:
                server.send_signal(signal.SIGINT)
                server.wait(timeout=20)
            except subprocess.TimeoutExpired:
                return fail("server still running 20 s after SIGINT")
        stats = server_stats(open(server_log).read())  # the first run's stop
        print(f"[driver] server's goal counters: {stats}", flush=True)
        if a.mode == "native":
            # the goal arrived once; Cyclone's unregister of the goal instance
            # (dispose+unregister with a key-only payload) is dropped and
            # counted as malformed by the service (cyclone_report.md)
            if stats.get("received") != 1 or stats.get("succeeded") != 1:
                rc = fail(f"the service did not receive and succeed exactly one goal: {stats}")
            if stats.get("malformed") not in (0, 1):
                rc = fail(f"malformed samples dropped: {stats.get('malformed')} (0 or 1 expected)")
        if a.mode == "xcdr2":
            # documented: the goal is never answered; with Cyclone it is refused at matching
            if "RESULT xcdr2_answers=0" not in out:
                rc = fail("the XCDR2 goal was answered")
            m = re.search(r"RESULT xcdr2_matched=(\d+)", out)
            print(f"[driver] XCDR2 writer matched the service's goal reader: {m and m.group(1)}", flush=True)
            if m and m.group(1) == "0" and "policy DATA_REPRESENTATION" not in out:
                rc = fail("the XCDR2 writer did not match, and the client logged no data representation reason")
            # only the XCDR1 control goal reached the service; an XCDR2 sample
            # that matched (Fast DDS peers) would count as malformed instead
            if stats.get("received") != 1:
                rc = fail(f"the service received {stats.get('received')} goals (1 expected: the XCDR1 control)")
            if m and m.group(1) == "0" and "written in XCDR2" in open(server_log).read():
                rc = fail("unmatched XCDR2 writer, yet the service logged XCDR2 samples")
            if m and m.group(1) == "0" and stats.get("malformed") != 0:
                rc = fail(f"unmatched XCDR2 writer, yet {stats.get('malformed')} malformed samples at the service")
            if m and m.group(1) != "0" and stats.get("malformed", 0) < 1:
                rc = fail("a matched XCDR2 writer's sample was not counted malformed (PROTOCOL.md)")
        if a.mode == "ros2" and rc == 0:
            rc = compare_with_fetched_pcd(a, run, server_args, env, out, domain, name)
        if rc == 0 and not a.keep:
            shutil.rmtree(run, ignore_errors=True)
            print("[driver] PASS", flush=True)
        else:
            print(f"[driver] {'PASS' if rc == 0 else 'FAIL'} (logs in {run}: server.log, cyclone.log)", flush=True)
        return rc
    finally:
        if server.poll() is None:
            stop_server(server, 10)


def stop_server(server, timeout_s):
    """SIGINT, then SIGKILL if it is still running after timeout_s."""
    server.send_signal(signal.SIGINT)
    try:
        server.wait(timeout=timeout_s)
    except subprocess.TimeoutExpired:
        server.kill()
        server.wait()


def start_server(args, log_path, env):
    """(process, "") once it serves, or (None, why)."""
    print("[driver] " + " ".join(args), flush=True)
    start = os.path.getsize(log_path) if os.path.exists(log_path) else 0  # this run's lines only
    with open(log_path, "a") as log:
        server = subprocess.Popen(args, stdout=log, stderr=subprocess.STDOUT, env=env)
    end = time.monotonic() + SERVER_START_S
    while time.monotonic() < end:
        if "serving on domain" in open(log_path).read()[start:]:
            return server, ""
        if server.poll() is not None:
            return None, f"server exited {server.returncode}:\n" + open(log_path).read()
        time.sleep(0.05)
    server.kill()
    server.wait()
    return None, "server did not start:\n" + open(log_path).read()


def read_pcd(path):
    """(x, y, z, pad, step) per point of a tactex cloud.pcd (binary PCD, fields
    found by name: x y z normal_x normal_y normal_z float32, pad step int32)."""
    import struct
    data = open(path, "rb").read()
    head_end = data.index(b"DATA binary\n") + len(b"DATA binary\n")
    header = dict(line.split(" ", 1) for line in data[:head_end].decode().splitlines() if line and line[0] != "#")
    fields = header["FIELDS"].split()
    kinds = {("F", "4"): "f", ("I", "4"): "i", ("U", "4"): "I"}
    fmt = "<" + "".join(kinds[k] for k in zip(header["TYPE"].split(), header["SIZE"].split()))
    n = int(header["POINTS"])
    size = struct.calcsize(fmt)
    out = []
    for i in range(n):
        v = dict(zip(fields, struct.unpack_from(fmt, data, head_end + i * size)))
        out.append((v["x"], v["y"], v["z"], v["pad"], v["step"]))
    return out


def compare_with_fetched_pcd(a, run, server_args, env, client_out, domain, name):
    """The goal's cloud.pcd (written by `tactex fetch` from the restarted
    service's stored result) against the Cyclone client's decoded PointCloud2."""
    import struct
    m = re.search(r"RESULT ros2_goal_id=([0-9a-f-]{36})", client_out)
    if not m or not a.cli:
        return fail("no goal id from the client, or no --cli to fetch with")
    server, why = start_server(server_args, os.path.join(run, "server.log"), env)
    if not server:
        return fail(why)
    try:
        out_dir = os.path.join(run, "fetch")
        cmd = [a.cli, "fetch", m.group(1), "--domain", str(domain), "--service", name, "--out", out_dir]
        print("[driver] " + " ".join(cmd), flush=True)
        f = subprocess.run(cmd, env=env, timeout=60, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        if f.returncode != 0:
            return fail(f"tactex fetch exited {f.returncode}:\n{f.stdout}")
        pcd = read_pcd(os.path.join(out_dir, "cloud.pcd"))
        f32 = lambda v: struct.unpack("<f", struct.pack("<f", float(v)))[0]
        pc2 = []
        for line in open(os.path.join(run, "pointcloud2.txt")):
            x, y, z, pad, step = line.split()
            pc2.append((f32(x), f32(y), f32(z), int(pad), int(step)))
        print(f"[driver] cloud.pcd: {len(pcd)} points; last PointCloud2: {len(pc2)} points", flush=True)
        if len(pcd) != len(pc2) or not pcd:
            return fail("cloud.pcd and the PointCloud2 differ in size (or are empty)")
        for i, (p, q) in enumerate(zip(pcd, pc2)):
            if p != q:
                return fail(f"point {i} differs: cloud.pcd {p}, PointCloud2 {q}")
        print("[driver] the last PointCloud2 holds cloud.pcd's points, in order (float32 equality)", flush=True)
        return 0
    finally:
        stop_server(server, 20)


def server_stats(log):
    """The counters tactex-server prints when it stops ("goals: 1 received, ...; malformed samples dropped: 1")."""
    m = re.search(r"goals: (\d+) received, (\d+) accepted, (\d+) rejected, (\d+) succeeded.*?"
                  r"malformed samples dropped: (\d+)", log)
    if not m:
        return {}
    keys = ["received", "accepted", "rejected", "succeeded", "malformed"]
    return {k: int(v) for k, v in zip(keys, m.groups())}


def summarize_dispose(trace):
    """What Cyclone's trace says of the ServiceInfo writer's non-data samples."""
    lines = []
    with open(trace, errors="replace") as f:
        for line in f:
            if ("tactex/services" in line or "ServiceInfo" in line) and (
                    "dispose" in line.lower() or "unregister" in line.lower() or "deserial" in line.lower()
                    or "keyhash" in line.lower() or "statusinfo" in line.lower()):
                lines.append(line.rstrip())
    print(f"[driver] Cyclone trace lines about ServiceInfo disposal/unregistration: {len(lines)}", flush=True)
    for line in lines[-10:]:
        print("[driver]   " + line[:400], flush=True)


if __name__ == "__main__":
    sys.exit(main())
