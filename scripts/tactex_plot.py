#!/usr/bin/python3
"""Turns one exploration's outputs into PNG figures like the paper's Fig. 5/6.

usage: tactex_plot.py OUTDIR

Reads OUTDIR/progress.csv, OUTDIR/events.csv, OUTDIR/cloud.pcd,
OUTDIR/attractive_remaining.csv and OUTDIR/report.json when present, and writes
OUTDIR/progress.png (contacts and visited attractive sources per step),
OUTDIR/reconfiguration.png (filtered nu_rcp, nu_tcp, thresholds, start/end
marks) and OUTDIR/cloud.png (final cloud from three viewpoints: P_r blue,
remaining P_a red, the true surface faintly where known). Renders headless.
"""
import csv
import json
import math
import os
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def read_csv(path):
    if not os.path.exists(path):
        return []
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def column(rows, *names, cast=float):
    for n in names:
        if rows and n in rows[0]:
            return np.array([cast(r[n]) for r in rows])
    return None


def read_pcd(path):
    """x, y, z of a PCD file (ascii or binary, as PCL writes them)."""
    with open(path, "rb") as f:
        header = {}
        while True:
            line = f.readline()
            if not line:
                return np.zeros((0, 3))
            parts = line.decode("latin-1").split()
            if not parts or parts[0].startswith("#"):
                continue
            header[parts[0]] = parts[1:]
            if parts[0] == "DATA":
                break
        fields, n = header["FIELDS"], int(header["POINTS"][0])
        if header["DATA"][0] == "ascii":
            rows = np.loadtxt(f, ndmin=2) if n else np.zeros((0, len(fields)))
            return rows[:, [fields.index(c) for c in "xyz"]]
        if header["DATA"][0] != "binary":
            raise ValueError("%s: compressed PCD is not supported" % path)
        kinds = {"F": "f", "U": "u", "I": "i"}
        dtype = np.dtype([(name, "<%s%s" % (kinds[t], sz)) for name, t, sz in
                          zip(fields, header["TYPE"], header["SIZE"])])
        data = np.frombuffer(f.read(n * dtype.itemsize), dtype=dtype, count=n)
        return np.stack([data["x"], data["y"], data["z"]], -1).astype(float)


def read_points(outdir):
    """Points of the contact cloud (cloud.pcd as written by tactex)."""
    path = os.path.join(outdir, "cloud.pcd")
    return read_pcd(path) if os.path.exists(path) else np.zeros((0, 3))


def surface_points(obj):
    """A faint sampling of the true surface for analytic objects."""
    if not obj:
        return None
    kind = obj.get("kind")
    pose = obj.get("pose", [0, 0, 0, 0, 0, 0])
    x, y, z, roll, pitch, yaw = pose
    cr, sr, cp, sp, cy, sy = map(lambda f, a: f(a), [math.cos, math.sin] * 3,
                                 [roll, roll, pitch, pitch, yaw, yaw])
    R = np.array([[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                  [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
                  [-sp, cp * sr, cp * cr]])
    u, v = np.meshgrid(np.linspace(0, 2 * np.pi, 40), np.linspace(0, np.pi, 20))
    if kind == "sphere":
        r = obj["radius"]
        p = np.stack([r * np.cos(u) * np.sin(v), r * np.sin(u) * np.sin(v), r * np.cos(v)], -1)
    elif kind in ("cylinder", "capsule"):
        r, h = obj["radius"], obj["length"] / 2
        t = np.linspace(-h, h, 20)
        uu, tt = np.meshgrid(np.linspace(0, 2 * np.pi, 40), t)
        p = np.stack([r * np.cos(uu), r * np.sin(uu), tt], -1)
    else:
        return None
    p = p.reshape(-1, 3) @ R.T + np.array([x, y, z])
    return p


def plot_progress(outdir, prog, report):
    steps = column(prog, "step")
    contacts = column(prog, "contacts")
    remaining = column(prog, "attractive_remaining")
    if steps is None:
        return
    fig, ax = plt.subplots(figsize=(7, 4))
    ax.plot(steps, contacts, color="tab:blue", label="contacts")
    ax.set_xlabel("step")
    ax.set_ylabel("contacts", color="tab:blue")
    if remaining is not None and len(remaining):
        initial = report.get("attractive_initial", remaining[0])
        # visited = every source consumed so far; the grid refinement adds
        # sources (|P_a| rises), marked by a dotted line, so count decreases only
        drops = np.maximum(-np.diff(np.concatenate(([initial], remaining))), 0)
        visited = np.cumsum(drops)
        ax2 = ax.twinx()
        ax2.plot(steps, visited, color="tab:red", label="visited attractive sources")
        rises = np.nonzero(np.diff(remaining) > 0)[0]
        for i, k in enumerate(rises):
            ax2.axvline(steps[k + 1], color="tab:red", linestyle=":", linewidth=1,
                        label="grid refined" if i == 0 else None)
        if len(rises):
            ax2.legend(loc="lower right", fontsize=8)
        ax2.set_ylabel("visited attractive sources", color="tab:red")
        ax2.set_ylim(0, max(float(visited[-1]), initial, 1))
    ax.set_title("Exploration progress: %s" % report.get("scene", os.path.basename(outdir)))
    fig.tight_layout()
    fig.savefig(os.path.join(outdir, "progress.png"), dpi=110)
    plt.close(fig)


def plot_reconfiguration(outdir, prog, events, report):
    steps = column(prog, "step")
    nu_tcp = column(prog, "nu_tcp", "nu_tcp_mps")
    nu_rcp = column(prog, "nu_rcp", "nu_rcp_mps")
    if steps is None or nu_tcp is None:
        return
    fig, ax = plt.subplots(figsize=(7, 4))
    ax.plot(steps, nu_rcp, color="tab:blue", lw=0.8, label=r"$\nu_{rcp}$")
    ax.plot(steps, nu_tcp, color="tab:red", lw=0.8, label=r"$\nu_{tcp}$")
    th = report.get("thresholds", {})
    styles = {"nu_tcp_min": ("black", r"$\nu_{tcp}^{min}$"), "nu_rcp_min": ("dimgray", r"$\nu_{rcp}^{min}$"),
              "nu_tcp_max": ("green", r"$\nu_{tcp}^{max}$"), "nu_rcp2_min": ("blue", r"$\nu_{rcp,2}^{min}$")}
    for key, (color, label) in styles.items():
        if key in th:
            ax.axhline(th[key], color=color, lw=0.8, ls="--", label=label)
    for e in events:
        kind = e.get("kind", "")
        s = float(e.get("step", 0))
        if kind.endswith("start"):
            ax.axvline(s, color="turquoise", lw=0.6)
        elif kind.endswith("end"):
            ax.axvline(s, color="black", lw=0.6)
    ax.set_xlabel("step")
    ax.set_ylabel("filtered speed [m/s]")
    ax.set_title("Reconfiguration progress (%d reconfigurations)" %
                 sum(1 for e in events if e.get("kind", "").endswith("start")))
    ax.legend(fontsize=7, loc="upper right")
    fig.tight_layout()
    fig.savefig(os.path.join(outdir, "reconfiguration.png"), dpi=110)
    plt.close(fig)


def plot_cloud(outdir, report):
    pts = read_points(outdir)
    pa = read_csv(os.path.join(outdir, "attractive_remaining.csv"))
    pa = np.array([[float(r["x"]), float(r["y"]), float(r["z"])] for r in pa]) if pa else np.zeros((0, 3))
    surf = surface_points(report.get("object"))
    fig = plt.figure(figsize=(12, 4.2))
    for i, (elev, azim) in enumerate([(20, -60), (20, 30), (-30, 120)]):
        ax = fig.add_subplot(1, 3, i + 1, projection="3d")
        if surf is not None:
            ax.scatter(*surf.T, s=0.5, c="lightgray", alpha=0.3)
        if len(pts):
            ax.scatter(*pts.T, s=1.5, c="tab:blue", label="P_r (contacts)")
        if len(pa):
            ax.scatter(*pa.T, s=12, c="tab:red", label="P_a remaining")
        ax.view_init(elev=elev, azim=azim)
        ax.set_box_aspect((1, 1, 1))
        every = np.vstack([p for p in (pts, pa) if len(p)]) if (len(pts) or len(pa)) else np.zeros((1, 3))
        c, r = every.mean(0), max(np.ptp(every, 0).max() / 2, 0.02)
        ax.set_xlim(c[0] - r, c[0] + r)
        ax.set_ylim(c[1] - r, c[1] + r)
        ax.set_zlim(c[2] - r, c[2] + r)
        ax.tick_params(labelsize=6)
        if i == 0 and (len(pts) or len(pa)):
            ax.legend(fontsize=7, loc="upper left")
    left = len(pa) if len(pa) else report.get("attractive_remaining", 0)
    fig.suptitle("Final cloud: %d contacts (P_r, blue), %d attractive sources left (P_a, red)" % (len(pts), left))
    fig.tight_layout()
    fig.savefig(os.path.join(outdir, "cloud.png"), dpi=110)
    plt.close(fig)


def main(argv):
    if len(argv) != 2 or not os.path.isdir(argv[1]):
        sys.stderr.write("usage: tactex_plot.py OUTDIR  (a folder written by 'tactex explore')\n")
        return 2
    outdir = argv[1]
    report_path = os.path.join(outdir, "report.json")
    report = json.load(open(report_path)) if os.path.exists(report_path) else {}
    prog = read_csv(os.path.join(outdir, "progress.csv"))
    events = read_csv(os.path.join(outdir, "events.csv"))
    if not prog:
        sys.stderr.write("tactex_plot: %s has no progress.csv\n" % outdir)
        return 1
    plot_progress(outdir, prog, report)
    plot_reconfiguration(outdir, prog, events, report)
    plot_cloud(outdir, report)
    print("figures written to %s: progress.png reconfiguration.png cloud.png" % outdir)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
