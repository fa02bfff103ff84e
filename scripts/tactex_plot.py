#!/usr/bin/python3
"""Turns one exploration's outputs into PNG figures like the paper's Fig. 5/6.

usage: tactex_plot.py OUTDIR

Reads OUTDIR/progress.csv, events.csv, cloud.pcd, attractive_remaining.csv and
report.json (those present) and writes, in OUTDIR:

  progress.png         contacts per step (top); attractive sources per step
                       (bottom): visited so far, remaining |P_a|, created (the
                       initial grid, report.json attractive_initial, plus the
                       refinements, marked by dotted lines)
  reconfiguration.png  filtered nu_rcp and nu_tcp [m/s], the deadlock thresholds,
                       the small and large reconfigurations shaded
  cloud.png            the final cloud from three viewpoints [mm]: P_r (contacts)
                       blue, remaining P_a red, the true surface faintly
  cloud_error.png      the contacts coloured by their distance to the true
                       surface [mm] (signed, outside > 0, for the primitives;
                       unsigned for an OBJ mesh), two viewpoints, a colour bar
  cloud_pads.png       the contacts coloured by the pad that made them
                       (report.json pad names), two viewpoints
  coverage.png         the fraction of the true surface within 5 mm of a contact
                       as the contacts accumulate, against step and simulated time
  coverage.csv         that curve: step, time_s, contacts, coverage_5mm

Every step axis carries the simulated time [s] on top (progress.csv's time_s).
The true surface is the report's object (tactex_truth.py): a mesh only if its
file is an OBJ; otherwise the figures say that it is not drawn. Coverage uses
5000 area-uniform surface samples (report.json's coverage_5mm: 20 000, so the
two agree within about 0.01). Renders headless.
"""
import csv
import json
import os
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
from matplotlib.patches import Patch  # noqa: E402
from mpl_toolkits.mplot3d.art3d import Poly3DCollection  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from tactex_truth import Truth  # noqa: E402

FIGURES = ("progress.png", "reconfiguration.png", "cloud.png", "cloud_error.png", "cloud_pads.png",
           "coverage.png", "coverage.csv")
COVER_RADIUS = 0.005   # [m], report.json's coverage_5mm
COVER_SAMPLES = 5000
DPI = 150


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
    """The fields of a PCD file (ascii or binary, as PCL writes them) by name, float arrays."""
    with open(path, "rb") as f:
        header = {}
        while True:
            line = f.readline()
            if not line:
                return {c: np.zeros(0) for c in "xyz"}
            parts = line.decode("latin-1").split()
            if not parts or parts[0].startswith("#"):
                continue
            header[parts[0]] = parts[1:]
            if parts[0] == "DATA":
                break
        fields, n = header["FIELDS"], int(header["POINTS"][0])
        if header["DATA"][0] == "ascii":
            rows = np.loadtxt(f, ndmin=2) if n else np.zeros((0, len(fields)))
            return {name: rows[:, i].astype(float) for i, name in enumerate(fields)}
        if header["DATA"][0] != "binary":
            raise ValueError("%s: compressed PCD is not supported" % path)
        kinds = {"F": "f", "U": "u", "I": "i"}
        dtype = np.dtype([(name, "<%s%s" % (kinds[t], sz)) for name, t, sz in
                          zip(fields, header["TYPE"], header["SIZE"])])
        data = np.frombuffer(f.read(n * dtype.itemsize), dtype=dtype, count=n)
        return {name: data[name].astype(float) for name in fields}


class Run:
    """What the figures need of one output folder."""

    def __init__(self, outdir):
        self.dir = outdir
        path = os.path.join(outdir, "report.json")
        self.report = json.load(open(path)) if os.path.exists(path) else {}
        self.prog = read_csv(os.path.join(outdir, "progress.csv"))
        self.events = read_csv(os.path.join(outdir, "events.csv"))
        pcd = os.path.join(outdir, "cloud.pcd")
        self.cloud = read_pcd(pcd) if os.path.exists(pcd) else {c: np.zeros(0) for c in "xyz"}
        self.pts = np.stack([self.cloud[c] for c in "xyz"], -1).reshape(-1, 3)
        pa = read_csv(os.path.join(outdir, "attractive_remaining.csv"))
        self.pa = np.array([[float(r[c]) for c in "xyz"] for r in pa]).reshape(-1, 3)
        obj = self.report.get("object")
        self.truth = Truth(obj, outdir) if obj else None
        self.steps = column(self.prog, "step")
        self.times = column(self.prog, "time_s")
        if self.times is None and self.steps is not None:
            self.times = self.steps * self.report.get("params", {}).get("control_period", 0.04)

    @property
    def name(self):
        return self.report.get("scene") or os.path.basename(os.path.normpath(self.dir))

    def truth_note(self):
        if self.truth is None:
            return "no ground truth (report.json has no object)"
        return self.truth.note

    def time_at(self, steps):
        return np.interp(steps, self.steps, self.times)

    def save(self, fig, name):
        fig.savefig(os.path.join(self.dir, name), dpi=DPI)
        plt.close(fig)


def time_axis(ax, run):
    """Simulated time [s] along the top of a step axis (which starts at step 0)."""
    if run.steps is None or len(run.steps) < 2:
        return
    ax.set_xlim(0, run.steps[-1] * 1.02)
    # time is linear in step (one control period each, after the approach)
    slope, t0 = np.polyfit(run.steps, run.times, 1)
    if slope <= 0:
        return
    top = ax.secondary_xaxis("top", functions=(lambda s: t0 + slope * s, lambda t: (t - t0) / slope))
    top.set_xlabel("simulated time [s]")


def plot_progress(run):
    contacts = column(run.prog, "contacts")
    remaining = column(run.prog, "attractive_remaining")
    fig, (ax, bx) = plt.subplots(2, 1, figsize=(7, 5.5), sharex=True)
    ax.plot(run.steps, contacts, color="tab:blue", label="contacts (points in P_r)")
    ax.set_ylabel("contacts")
    ax.legend(loc="upper left", fontsize=8)
    time_axis(ax, run)
    if remaining is not None and len(remaining):
        initial = run.report.get("attractive_initial", remaining[0])
        # remaining falls as sources are visited and rises where the grid is
        # refined: visited = the falls so far, created = the grid + the rises
        change = np.diff(np.concatenate(([initial], remaining)))
        visited, created = np.cumsum(np.maximum(-change, 0)), initial + np.cumsum(np.maximum(change, 0))
        bx.plot(run.steps, created, color="gray", ls="--", lw=1,
                label="created: initial grid (%d) + refinements" % initial)
        bx.plot(run.steps, remaining, color="tab:red", label="remaining |P_a| (%d at the end)" % remaining[-1])
        bx.plot(run.steps, visited, color="black", label="visited (%d at the end)" % visited[-1])
        for i, k in enumerate(np.nonzero(change[1:] > 0)[0]):
            bx.axvline(run.steps[k + 1], color="tab:red", ls=":", lw=1, label="grid refined" if i == 0 else None)
        if created[-1] > 3 * max(initial, 1):
            bx.set_yscale("log")  # a refined grid dwarfs the initial one
        else:
            bx.set_ylim(0, 1.05 * max(created.max(), 1))
        bx.legend(loc="best", fontsize=8)
    bx.set_ylabel("attractive sources")
    bx.set_xlabel("step (control period %g s)" % run.report.get("params", {}).get("control_period", 0.04))
    ax.set_title("Exploration progress: %s" % run.name)
    fig.tight_layout()
    run.save(fig, "progress.png")


RECONFIGURATION_STYLES = {"small": ("turquoise", "small reconfiguration"), "large": ("orange", "large reconfiguration")}


def plot_reconfiguration(run):
    nu_tcp = column(run.prog, "nu_tcp", "nu_tcp_mps")
    nu_rcp = column(run.prog, "nu_rcp", "nu_rcp_mps")
    fig, ax = plt.subplots(figsize=(7, 4.5))
    if nu_tcp is not None:
        ax.plot(run.steps, nu_rcp, color="tab:blue", lw=0.8, label=r"$\nu_{rcp}$ (filtered)")
        ax.plot(run.steps, nu_tcp, color="tab:red", lw=0.8, label=r"$\nu_{tcp}$ (filtered)")
    th = run.report.get("thresholds", {})
    styles = {"nu_tcp_min": ("black", r"$\nu_{tcp}^{min}$"), "nu_rcp_min": ("dimgray", r"$\nu_{rcp}^{min}$"),
              "nu_tcp_max": ("green", r"$\nu_{tcp}^{max}$"), "nu_rcp2_min": ("blue", r"$\nu_{rcp,2}^{min}$")}
    for key, (color, label) in styles.items():
        if key in th:
            ax.axhline(th[key], color=color, lw=0.8, ls="--", label="%s = %g m/s" % (label, th[key]))
    # a start and its end shaded; a start without an end runs to the last step
    counts, open_at = {"small": 0, "large": 0}, {}
    last = run.steps[-1] if run.steps is not None and len(run.steps) else 0
    for e in run.events + [{"kind": k + "_end", "step": last} for k in ("small", "large")]:
        size, _, edge = e.get("kind", "").partition("_")
        if size not in counts:
            continue
        if edge == "start":
            open_at[size] = float(e["step"])
        elif size in open_at:
            color, label = RECONFIGURATION_STYLES[size]
            ax.axvspan(open_at.pop(size), float(e["step"]), color=color, alpha=0.35, lw=0,
                       label=label if counts[size] == 0 else None)
            counts[size] += 1
    ax.set_xlabel("step")
    ax.set_ylabel("filtered speed [m/s]")
    time_axis(ax, run)
    ax.set_title("Reconfigurations: %d small, %d large" % (counts["small"], counts["large"]))
    ax.legend(fontsize=7, loc="upper right", ncol=2)
    fig.tight_layout()
    run.save(fig, "reconfiguration.png")


def cube_limits(ax, *clouds):
    """Equal scale on the three axes, around everything drawn [mm]."""
    every = np.vstack([c for c in clouds if c is not None and len(c)] or [np.zeros((1, 3))])
    lo, hi = every.min(0), every.max(0)
    c, r = (lo + hi) / 2, max((hi - lo).max() / 2 * 1.05, 20.0)
    ax.set_xlim(c[0] - r, c[0] + r)
    ax.set_ylim(c[1] - r, c[1] + r)
    ax.set_zlim(c[2] - r, c[2] + r)
    ax.set_box_aspect((1, 1, 1))


def axes_3d(fig, rows, cols, i, elev, azim):
    ax = fig.add_subplot(rows, cols, i, projection="3d")
    ax.view_init(elev=elev, azim=azim)
    for label, axis in (("x [mm]", ax.set_xlabel), ("y [mm]", ax.set_ylabel), ("z [mm]", ax.set_zlabel)):
        axis(label, fontsize=7, labelpad=-2)
    ax.tick_params(labelsize=6, pad=-1)
    ax.computed_zorder = False  # draw in zorder: the surface under P_a under the contacts
    return ax


def point_size(n, largest):
    """Marker area [pt^2]: large for a few hundred contacts, smaller for thousands."""
    return float(np.clip(largest * np.sqrt(1000.0 / max(n, 1)), 1.5, largest))


def draw_truth(ax, run):
    """The true surface, faint; its triangles [mm] (None if not known)."""
    if run.truth is None or not run.truth.known:
        return None
    tris = run.truth.triangles() * 1000
    ax.add_collection3d(Poly3DCollection(tris, facecolor=(0.6, 0.6, 0.6, 0.10), edgecolor=(0.4, 0.4, 0.4, 0.08),
                                         linewidths=0.2, zorder=1))
    return tris.reshape(-1, 3)


TRUTH_PATCH = Patch(facecolor=(0.6, 0.6, 0.6, 0.3), edgecolor="gray", label="true surface")
VIEWS = [(20, -60), (20, 30), (-30, 120)]


def plot_cloud(run):
    fig = plt.figure(figsize=(12, 4.6))
    pts, pa = run.pts * 1000, run.pa * 1000
    for i, (elev, azim) in enumerate(VIEWS):
        ax = axes_3d(fig, 1, 3, i + 1, elev, azim)
        surf = draw_truth(ax, run)
        if len(pa):
            ax.scatter(*pa.T, s=3, c="tab:red", alpha=0.35, lw=0, depthshade=False, zorder=2)
        if len(pts):
            ax.scatter(*pts.T, s=2, c="tab:blue", lw=0, depthshade=False, zorder=3)
        cube_limits(ax, pts, pa, surf)
    handles = [Line2D([], [], ls="", marker="o", ms=4, color="tab:blue", label="P_r: contacts (%d)" % len(pts)),
               Line2D([], [], ls="", marker="o", ms=5, color="tab:red",
                      label="P_a: attractive sources left (%d)" % len(pa))]
    if run.truth is not None and run.truth.known:
        handles.append(TRUTH_PATCH)
    fig.legend(handles=handles, loc="lower center", ncol=3, fontsize=8)
    note = run.truth_note()
    fig.suptitle("Final cloud: %s%s" % (run.name, " (%s)" % note if note else ""))
    fig.tight_layout(rect=(0, 0.06, 1, 1))
    run.save(fig, "cloud.png")


def plot_cloud_error(run):
    fig = plt.figure(figsize=(10, 4.8))
    pts = run.pts * 1000
    known = run.truth is not None and run.truth.known
    d = run.truth.distance(run.pts) * 1000 if known and len(pts) else np.zeros(len(pts))
    signed = known and run.truth.signed
    v = max(float(np.percentile(np.abs(d), 95)) if len(d) else 0.0, 0.5)
    cmap, lim = ("RdBu_r", (-v, v)) if signed else ("viridis", (0, v))
    for i, (elev, azim) in enumerate(VIEWS[:2]):
        ax = axes_3d(fig, 1, 2, i + 1, elev, azim)
        surf = draw_truth(ax, run)
        # a thin dark rim keeps the near-zero (pale) colours visible on the grey surface
        colour = dict(c=d, cmap=cmap, vmin=lim[0], vmax=lim[1]) if known else dict(c="tab:blue")
        sc = None if not len(pts) else ax.scatter(*pts.T, s=point_size(len(pts), 6), edgecolors=(0, 0, 0, 0.3),
                                                  linewidths=0.15, depthshade=False, zorder=3, **colour)
        cube_limits(ax, pts, surf)
    if known and sc is not None:
        what = "signed distance to the true surface [mm] (outside > 0)" if signed else \
            "distance to the true surface [mm] (unsigned: a mesh)"
        bar = fig.colorbar(sc, cax=fig.add_axes([0.86, 0.18, 0.015, 0.64]), extend="both" if signed else "max")
        bar.set_label(what)
        title = "Contact error: %s, %d contacts, mean |d| %.2f mm, max %.2f mm" % (
            run.name, len(pts), np.abs(d).mean() if len(d) else 0, np.abs(d).max() if len(d) else 0)
    else:
        title = "Contacts: %s (%s: no distances)" % (run.name, run.truth_note() or "no contacts")
    if known:
        fig.legend(handles=[TRUTH_PATCH], loc="lower center", fontsize=8)
    fig.suptitle(title, fontsize=10)
    fig.subplots_adjust(left=0.0, right=0.8, bottom=0.08, top=0.92, wspace=0.05)
    run.save(fig, "cloud_error.png")


def plot_cloud_pads(run):
    fig = plt.figure(figsize=(10, 4.8))
    pts = run.pts * 1000
    pad = run.cloud.get("pad")
    names = run.report.get("pads", [])
    if pad is None:
        pad = np.full(len(pts), -1.0)
    ids = sorted(set(int(p) for p in pad))
    colors = plt.get_cmap("tab10")
    handles = []
    for i, (elev, azim) in enumerate(VIEWS[:2]):
        ax = axes_3d(fig, 1, 2, i + 1, elev, azim)
        surf = draw_truth(ax, run)
        for k in ids:
            sel = pad == k
            color = colors(k % 10) if k >= 0 else "black"
            ax.scatter(*pts[sel].T, s=point_size(len(pts), 4), color=color, lw=0, depthshade=False, zorder=3)
            if i == 0:
                name = names[k] if 0 <= k < len(names) else ("no pad" if k < 0 else "pad %d" % k)
                handles.append(Line2D([], [], ls="", marker="o", ms=5, color=color,
                                      label="%s (%d)" % (name, sel.sum())))
        cube_limits(ax, pts, surf)
    if run.truth is not None and run.truth.known:
        handles.append(TRUTH_PATCH)
    fig.legend(handles=handles, loc="center right", fontsize=8, title="pad (contacts)")
    missing = "" if "pad" in run.cloud else " (cloud.pcd has no pad field)"
    fig.suptitle("Contacts by pad: %s%s" % (run.name, missing), fontsize=10)
    fig.tight_layout(rect=(0, 0, 0.8, 1))
    run.save(fig, "cloud_pads.png")


def coverage_curve(run, count=50):
    """(step, coverage) at about count steps up to the last: fraction of the surface within 5 mm."""
    last = int(run.steps[-1]) if run.steps is not None and len(run.steps) else 0
    at = np.unique(np.round(np.linspace(0, last, count + 1)).astype(int))
    steps = run.cloud.get("step")
    if steps is None:  # an older cloud without steps: the contact counts of progress.csv
        steps = np.searchsorted(column(run.prog, "contacts"), np.arange(len(run.pts)) + 1).astype(float)
        steps = run.steps[np.minimum(steps.astype(int), len(run.steps) - 1)]
    from tactex_quality import first_covered  # imports this module: not at the top
    first = first_covered(run.truth.sample(COVER_SAMPLES), run.pts, steps, COVER_RADIUS)
    return at, np.array([(first <= s).mean() for s in at]), np.array([(steps <= s).sum() for s in at])


def plot_coverage(run):
    fig, ax = plt.subplots(figsize=(7, 4.5))
    known = run.truth is not None and run.truth.known
    rows = []
    if known:
        at, cov, n = coverage_curve(run)
        times = run.time_at(at)
        rows = [(s, t, k, c) for s, t, k, c in zip(at, times, n, cov)]
        ax.plot(at, 100 * cov, color="tab:blue", marker=".", ms=3,
                label="within %g mm of a contact (%d surface samples)" % (1000 * COVER_RADIUS, COVER_SAMPLES))
        ref = run.report.get("coverage_5mm")
        if ref is not None:
            ax.axhline(100 * ref, color="gray", ls="--", lw=0.8, label="report.json coverage_5mm (%.1f %%)" % (100 * ref))
        ax.legend(loc="upper left", fontsize=8)
        ax.set_title("Surface coverage: %s" % run.name)
    else:
        ax.set_title("Surface coverage: %s (%s)" % (run.name, run.truth_note()), fontsize=9)
    ax.set_ylim(0, 100)
    ax.set_xlabel("step")
    ax.set_ylabel("true surface covered [%]")
    time_axis(ax, run)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    run.save(fig, "coverage.png")
    with open(os.path.join(run.dir, "coverage.csv"), "w") as f:
        f.write("step,time_s,contacts,coverage_5mm\n")
        for s, t, k, c in rows:
            f.write("%d,%.6g,%d,%.6f\n" % (s, t, k, c))
    return rows


def main(argv):
    if len(argv) != 2 or not os.path.isdir(argv[1]):
        sys.stderr.write("usage: tactex_plot.py OUTDIR  (a folder written by 'tactex explore')\n")
        return 2
    run = Run(argv[1])
    if not run.prog:
        sys.stderr.write("tactex_plot: %s has no progress.csv\n" % run.dir)
        return 1
    plot_progress(run)
    plot_reconfiguration(run)
    plot_cloud(run)
    plot_cloud_error(run)
    plot_cloud_pads(run)
    rows = plot_coverage(run)
    if rows:
        print("coverage at step %d: %.4f (report.json: %s)" % (rows[-1][0], rows[-1][3],
                                                               run.report.get("coverage_5mm")))
    print("figures written to %s: %s" % (run.dir, " ".join(FIGURES)))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
