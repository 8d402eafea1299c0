#!/usr/bin/python3
"""Figures for the 2D experiments of the thesis, section 5.1.

Usage: plot_experiment.py DIR NAME     NAME: 2d-stretch | 2d-compress | 2d-threshold

2d-stretch, 2d-compress (figures 5.2 and 5.3)
    DIR holds stats.csv, summary.json, frames/step_00000.vtu (the undeformed
    input) and final.vtu.  Writes DIR/worst.png, DIR/mesh_before.png,
    DIR/mesh_after.png and DIR/mesh_before_after.png, and prints element
    counts and the number of triangles crossed by the horizontal line
    y = (ymin + ymax) / 2 before and after.

2d-threshold (figure 5.4)
    DIR holds subdirectories q0.10 ... q0.70, each with stats.csv and
    summary.json.  Writes DIR/threshold.png (one panel per q_min: worst
    quality against the cumulative number of applied operations) and
    DIR/threshold_overlay.png (all runs over the step number), and prints a
    table per q_min.
"""

import contextlib
import io
import math
import os
import re
import sys

sys.dont_write_bytecode = True  # no __pycache__ beside the scripts
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import plot_stats as ps  # noqa: E402  (sets the Agg backend and style)
from plot_stats import InputError  # noqa: E402

import matplotlib  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.tri import Triangulation  # noqa: E402

NAMES = ("2d-stretch", "2d-compress", "2d-threshold")

# darker = lower quality (thesis, figs. 5.2b/5.3b); inverted elements
# (quality < 0) are drawn in red.
QUALITY_CMAP = matplotlib.colormaps["viridis"].with_extremes(under="#e41a1c")
MIDLINE_COLOR = "#e41a1c"


# --------------------------------------------------------------------------
# meshes


def read_triangles(path):
    """Return (points Nx2, triangles Mx3, quality M) of a 2D .vtu."""
    if not os.path.isfile(path):
        raise InputError(f"{path}: no such file")
    try:
        import meshio
    except ImportError:
        raise InputError("meshio is not installed for this python") from None
    # meshio reports some failures by printing and calling sys.exit(), and
    # raises many different exceptions on others: capture both.
    chatter = io.StringIO()
    try:
        with contextlib.redirect_stdout(chatter), \
                contextlib.redirect_stderr(chatter):
            mesh = meshio.read(path)
    except (Exception, SystemExit) as e:
        lines = [ln.strip() for ln in
                 (str(e) if isinstance(e, Exception) else "").splitlines()
                 + chatter.getvalue().splitlines() if ln.strip()]
        msg = re.sub(r"^error:\s*", "", lines[0], flags=re.I) if lines \
            else type(e).__name__
        raise InputError(f"{path}: cannot read mesh ({msg})") from None
    tris, qual = [], []
    qdata = mesh.cell_data.get("quality")
    other = set()
    for i, block in enumerate(mesh.cells):
        if block.type == "triangle":
            tris.append(np.asarray(block.data, dtype=np.int64))
            if qdata is not None:
                qual.append(np.asarray(qdata[i], dtype=float).reshape(-1))
        else:
            other.add(block.type)
    if not tris:
        kinds = ", ".join(sorted(other)) or "none"
        raise InputError(f"{path}: no triangle cells (cells: {kinds}); "
                         "only 2D meshes are drawn")
    if qdata is None:
        raise InputError(f"{path}: no cell data 'quality'")
    tri = np.concatenate(tris)
    q = np.concatenate(qual)
    if len(q) != len(tri):
        raise InputError(f"{path}: 'quality' has {len(q)} values for "
                         f"{len(tri)} triangles")
    pts = np.asarray(mesh.points, dtype=float)
    if pts.ndim != 2 or pts.shape[1] < 2:
        raise InputError(f"{path}: bad point array")
    if pts.shape[1] > 2 and np.any(np.abs(pts[:, 2]) > 1e-12):
        raise InputError(f"{path}: points are not planar (z != 0)")
    if tri.size and (tri.min() < 0 or tri.max() >= len(pts)):
        raise InputError(f"{path}: triangle refers to a missing point")
    if not np.all(np.isfinite(pts[:, :2])):
        raise InputError(f"{path}: non-finite point coordinates")
    return pts[:, :2], tri, q


def midline_crossings(pts, tri):
    """Triangles crossed by y = c, c = (ymin + ymax) / 2 of the mesh.

    A triangle is crossed when the line passes through its interior, i.e.
    when one of its edges has its end points strictly on opposite sides of
    the line (equivalently min y < c < max y).  Exact: only comparisons of
    the stored coordinates with c.  Returns (c, count, vertices on line)."""
    y = pts[:, 1]
    used = np.unique(tri)
    c = (y[used].min() + y[used].max()) / 2.0
    ty = y[tri]
    below = (ty < c).any(axis=1)
    above = (ty > c).any(axis=1)
    crossed = below & above
    on_line = int(np.count_nonzero(y[used] == c))
    return c, int(np.count_nonzero(crossed)), on_line


def draw_mesh(ax, pts, tri, q, title, limits, midline=None):
    t = Triangulation(pts[:, 0], pts[:, 1], tri)
    coll = ax.tripcolor(t, facecolors=q, cmap=QUALITY_CMAP, vmin=0.0,
                        vmax=1.0, edgecolors="black", linewidth=0.45)
    ax.set_aspect("equal")
    ax.set_xlim(limits[0], limits[1])
    ax.set_ylim(limits[2], limits[3])
    ax.set_title(title)
    ax.set_xlabel("x")
    ax.set_ylabel("y")
    ax.grid(False)
    if midline is not None:
        c, n = midline
        ax.axhline(c, color=MIDLINE_COLOR, lw=0.9, ls=(0, (4, 3)), alpha=0.9)
        ax.annotate(f"y = {c:.3g}: {n} triangles crossed", xy=(0.01, 0.01),
                    xycoords="axes fraction", ha="left", va="bottom",
                    fontsize=8.5, color=MIDLINE_COLOR,
                    bbox=dict(boxstyle="round,pad=0.2", fc="white",
                              ec="none", alpha=0.85))
    return coll


def mesh_limits(*meshes):
    xs = np.concatenate([m[0][:, 0] for m in meshes])
    ys = np.concatenate([m[0][:, 1] for m in meshes])
    x0, x1, y0, y1 = xs.min(), xs.max(), ys.min(), ys.max()
    pad = 0.04 * max(x1 - x0, y1 - y0, 1e-9)
    return (x0 - pad, x1 + pad, y0 - pad, y1 + pad)


def colorbar(fig, coll, ax, any_inverted):
    cb = fig.colorbar(coll, ax=ax, extend="min" if any_inverted else
                      "neither", shrink=0.9, pad=0.02)
    cb.set_label("element quality (darker = lower)"
                 + ("; red: inverted" if any_inverted else ""))
    return cb


def experiment_2d(directory, name):
    stats_csv = os.path.join(directory, "stats.csv")
    before_vtu = os.path.join(directory, "frames", "step_00000.vtu")
    after_vtu = os.path.join(directory, "final.vtu")
    for p in (stats_csv, before_vtu, after_vtu):
        if not os.path.isfile(p):
            raise InputError(f"{p}: no such file (is {directory} the output "
                             "of a 2D revmesh run with frames?)")
    summary = ps.read_summary(directory, required=True)
    stats = ps.read_stats(stats_csv)
    before = read_triangles(before_vtu)
    after = read_triangles(after_vtu)

    kind = name.split("-", 1)[1]
    run = ps.describe_run(summary)
    thr = summary.get("threshold")
    thr_text = f", $q_{{min}}$ = {thr:g}" if thr is not None else ""

    ps.plot_stats_figure(
        stats, summary, os.path.join(directory, "worst.png"),
        title=f"2D {kind} experiment: worst element quality per step\n"
              f"{run}{thr_text}")

    facts = {}
    for label, (pts, tri, q) in (("before", before), ("after", after)):
        c, n, on = midline_crossings(pts, tri)
        facts[label] = dict(elements=len(tri), vertices=len(np.unique(tri)),
                            c=c, crossed=n, on_line=on,
                            worst=float(q.min()), mean=float(q.mean()),
                            inverted=int(np.count_nonzero(q < 0)),
                            xmin=float(pts[np.unique(tri), 0].min()),
                            xmax=float(pts[np.unique(tri), 0].max()))

    limits = mesh_limits(before, after)
    width = limits[1] - limits[0]
    height = limits[3] - limits[2]
    titles = {"before": "(a) mesh before deformation",
              "after": "(b) after deformation and remeshing"}
    any_inv = facts["before"]["inverted"] + facts["after"]["inverted"] > 0

    # single panels
    for label, mesh in (("before", before), ("after", after)):
        fig, ax = plt.subplots(figsize=(8, 5))
        coll = draw_mesh(ax, *mesh, titles[label], limits,
                         (facts[label]["c"], facts[label]["crossed"]))
        colorbar(fig, coll, ax, any_inv)
        f = facts[label]
        ax.text(0.99, 0.99, f"{f['elements']} triangles, "
                f"{f['vertices']} vertices\nworst {f['worst']:.3f}, "
                f"mean {f['mean']:.3f}", transform=ax.transAxes,
                ha="right", va="top", fontsize=8.5,
                bbox=dict(boxstyle="round,pad=0.25", fc="white", ec="0.7",
                          alpha=0.9))
        fig.suptitle(f"2D {kind} experiment ({run})", fontsize=11)
        fig.tight_layout()
        ps.save_png(fig, os.path.join(directory, f"mesh_{label}.png"), tight=True)

    # side by side, same colour scale and same axes
    side_by_side = width / max(height, 1e-9) > 1.2
    if side_by_side:
        fig_h = min(5.5, max(3.2, 1.7 + 4.9 * height / width))
        fig, axes = plt.subplots(1, 2, figsize=(11, fig_h), sharey=True)
    else:
        fig, axes = plt.subplots(2, 1, figsize=(8, 7), sharex=True)
    colls = []
    for ax, (label, mesh) in zip(axes, (("before", before),
                                        ("after", after))):
        f = facts[label]
        colls.append(draw_mesh(
            ax, *mesh, f"{titles[label]}\n{f['elements']} triangles, worst "
            f"{f['worst']:.3f}", limits, (f["c"], f["crossed"])))
    if side_by_side:
        axes[1].set_ylabel("")
    else:
        axes[0].set_xlabel("")
    fig.suptitle(f"2D {kind} experiment ({run}{thr_text})", fontsize=11)
    fig.tight_layout(rect=(0, 0, 0.92, 1))
    # a colour bar exactly as tall as the (aspect-locked) right/bottom panel
    cax = axes[1].inset_axes([1.03, 0.0, 0.025 if side_by_side else 0.03,
                              1.0])
    cax.grid(False)
    cb = fig.colorbar(colls[1], cax=cax, extend="min" if any_inv
                      else "neither")
    cb.set_label("element quality (darker = lower)"
                 + ("; red: inverted" if any_inv else ""))
    ps.save_png(fig, os.path.join(directory, "mesh_before_after.png"),
                tight=True)

    b, a = facts["before"], facts["after"]
    print(f"experiment: {name} ({run}{', q_min = %g' % thr if thr is not None else ''})")
    print(f"elements: {b['elements']} -> {a['elements']}")
    print(f"vertices: {b['vertices']} -> {a['vertices']}")
    print(f"x extent: [{b['xmin']:.4g}, {b['xmax']:.4g}] -> "
          f"[{a['xmin']:.4g}, {a['xmax']:.4g}]")
    print(f"worst quality: {b['worst']:.4f} -> {a['worst']:.4f}")
    print(f"mean quality: {b['mean']:.4f} -> {a['mean']:.4f}")
    print(f"triangles crossed by y = (ymin+ymax)/2: {b['crossed']} -> "
          f"{a['crossed']}   (line y = {b['c']:.6g} before, "
          f"y = {a['c']:.6g} after)")
    for label, f in (("before", b), ("after", a)):
        if f["on_line"]:
            print(f"note: {f['on_line']} vertices lie exactly on the line "
                  f"({label}); triangles only touching it are not counted")
    if a["inverted"] or b["inverted"]:
        print(f"inverted elements: {b['inverted']} -> {a['inverted']}")
    inv_steps = sum(1 for r in stats["remeshed"] if r["inverted"] > 0)
    ops = sum(r["ops_applied"] for r in stats["rows"])
    print(f"steps: {len(stats['remeshed'])}, operations applied: {ops}, "
          f"steps ending with inverted elements: {inv_steps}")
    print("wrote " + ", ".join(os.path.join(directory, f) for f in (
        "worst.png", "mesh_before.png", "mesh_after.png",
        "mesh_before_after.png")))


# --------------------------------------------------------------------------
# threshold sweep


def threshold_runs(directory):
    if not os.path.isdir(directory):
        raise InputError(f"{directory}: no such directory")
    runs = []
    for entry in sorted(os.listdir(directory)):
        m = re.fullmatch(r"q(\d+(?:\.\d*)?)", entry)
        sub = os.path.join(directory, entry)
        if not m or not os.path.isdir(sub):
            continue
        stats = ps.read_stats(os.path.join(sub, "stats.csv"))
        summary = ps.read_summary(sub, required=True)
        metric = ps.metric_of(summary)
        if metric != "quality":
            raise InputError(f"{sub}: metric is {metric!r}, the threshold "
                             "experiment expects 'quality'")
        qmin = summary.get("threshold")
        if qmin is None:
            qmin = float(m.group(1))
        runs.append(dict(name=entry, dir=sub, qmin=float(qmin), stats=stats,
                         summary=summary))
    if not runs:
        raise InputError(f"{directory}: no subdirectories q0.10, q0.20, ... "
                         "found")
    runs.sort(key=lambda r: r["qmin"])
    return runs


def sawtooth(stats, x_of):
    """Two points per step (after deformation, after remeshing), in order."""
    rows = sorted(stats["rows"], key=lambda r: (r["step"],
                                                ps.PHASES.index(r["phase"])))
    xs, ys, cum = [], [], 0
    for r in rows:
        cum += r["ops_applied"]
        xs.append(x_of(r, cum))
        ys.append(r["worst"])
    return np.array(xs, dtype=float), np.array(ys, dtype=float), rows


def run_colors(n):
    cmap = matplotlib.colormaps["plasma"]
    return [cmap(0.0 + 0.8 * i / max(n - 1, 1)) for i in range(n)]


def experiment_threshold(directory):
    runs = threshold_runs(directory)
    n = len(runs)
    colors = run_colors(n)
    descs = {ps.describe_run(r["summary"]) for r in runs}
    desc = descs.pop() if len(descs) == 1 else "runs with differing settings"

    curves = []
    for r in runs:
        x, y, rows = sawtooth(r["stats"], lambda row, cum: cum)
        curves.append((x, y, rows))
    finite = np.concatenate([c[1][np.isfinite(c[1])] for c in curves])
    ylo = min(0.0, float(finite.min()) if finite.size else 0.0)
    yhi = max(1.0, float(finite.max()) if finite.size else 1.0)
    ypad = 0.04 * (yhi - ylo)
    xmax = max(1.0, max(float(c[0].max()) for c in curves))

    # ---- grid of panels, worst quality against cumulative operations
    ncols = 4 if n > 6 else (3 if n > 4 else min(n, 2))
    nrows = math.ceil(n / ncols)
    fig, axes = plt.subplots(nrows, ncols, sharex=True, sharey=True,
                             figsize=(8 if ncols <= 3 else 10,
                                      1.1 + 2.1 * nrows), squeeze=False)
    for i, (r, (x, y, rows), col) in enumerate(zip(runs, curves, colors)):
        ax = axes[i // ncols][i % ncols]
        deformed = np.array([row["phase"] == "deformed" for row in rows])
        ax.plot(x, y, color=col, lw=1.0, zorder=3)
        ax.plot(x[deformed], y[deformed], "v", ms=2.0, color="#d95f02",
                zorder=4, label="after deformation")
        ax.plot(x[~deformed], y[~deformed], "o", ms=1.6, color="#1f5fa8",
                zorder=4, label="after remeshing")
        ax.axhline(r["qmin"], color="black", ls="--", lw=0.9, zorder=2,
                   label="threshold")
        inv = [(xx, row) for xx, row in zip(x, rows)
               if row["phase"] == "remeshed" and row["inverted"] > 0]
        if inv:
            ax.plot([p[0] for p in inv], [ylo] * len(inv), "x", ms=4,
                    color="red", zorder=5, label="inverted after remeshing")
        ax.set_title(f"$q_{{min}}$ = {r['qmin']:g}", fontsize=10, pad=3)
        ax.set_ylim(ylo - ypad, yhi + ypad)
        ax.set_xlim(-0.02 * xmax, 1.02 * xmax)
        ax.tick_params(labelsize=8)
    for j in range(n, nrows * ncols):
        axes[j // ncols][j % ncols].set_visible(False)
    for row_axes in axes:
        row_axes[0].set_ylabel("worst quality", fontsize=9)
    for j in range(ncols):
        # the lowest visible axis in each column carries the x label
        for i in range(nrows - 1, -1, -1):
            if i * ncols + j < n:
                axes[i][j].set_xlabel("operations applied (cumulative)",
                                      fontsize=8.5)
                axes[i][j].xaxis.set_tick_params(labelbottom=True)
                break
    handles, labels = [], []
    for ax in axes.flat:
        for h, lab in zip(*ax.get_legend_handles_labels()):
            if lab not in labels:
                handles.append(h)
                labels.append(lab)
    if n < nrows * ncols:
        spare = axes[nrows - 1][ncols - 1]
        spare.set_visible(True)
        spare.axis("off")
        spare.legend(handles, labels, loc="center", fontsize=8.5,
                     frameon=False)
    else:
        fig.legend(handles, labels, loc="lower center", ncol=len(labels),
                   fontsize=8.5, frameon=False)
    fig.suptitle("Worst element quality against the number of operations "
                 f"for different thresholds\n{desc}", fontsize=11)
    fig.tight_layout(rect=(0, 0.04 if n == nrows * ncols else 0, 1, 1))
    out1 = os.path.join(directory, "threshold.png")
    ps.save_png(fig, out1)

    # ---- overlay over the step number
    fig, ax = plt.subplots(figsize=(8, 5))
    for r, col in zip(runs, colors):
        x, y, _ = sawtooth(r["stats"], lambda row, cum: row["step"])
        ax.plot(x, y, color=col, lw=1.2, label=f"$q_{{min}}$ = {r['qmin']:g}")
        ax.axhline(r["qmin"], color=col, ls="--", lw=0.7, alpha=0.8)
    ax.set_xlabel("step (two measures per step: after deformation, "
                  "after remeshing)")
    ax.set_ylabel("worst element quality")
    ax.set_ylim(ylo - ypad, yhi + ypad)
    ax.set_title("Worst element quality per step for different thresholds "
                 f"(dashed: $q_{{min}}$)\n{desc}")
    ax.legend(loc="upper right", ncol=2 if n > 4 else 1, framealpha=0.9)
    fig.tight_layout()
    out2 = os.path.join(directory, "threshold_overlay.png")
    ps.save_png(fig, out2)

    # ---- table
    print(f"experiment: 2d-threshold ({desc})")
    head = (f"{'q_min':>6}  {'steps':>5}  {'final worst':>11}  "
            f"{'min worst (remeshed)':>20}  {'ops applied':>11}  "
            f"{'steps w/ inverted':>17}")
    print(head)
    print("-" * len(head))
    for r in runs:
        rem = r["stats"]["remeshed"]
        worst = [row["worst"] for row in rem]
        ops = sum(row["ops_applied"] for row in r["stats"]["rows"])
        inv = sum(1 for row in rem if row["inverted"] > 0)
        print(f"{r['qmin']:>6.2f}  {len(rem):>5}  {worst[-1]:>11.4f}  "
              f"{min(worst):>20.4f}  {ops:>11}  {inv:>17}")
    print(f"wrote {out1}, {out2}")


def main(argv):
    prog = os.path.basename(argv[0])
    if len(argv) != 3 or argv[1] in ("-h", "--help"):
        print(f"usage: {prog} DIR {{{'|'.join(NAMES)}}}", file=sys.stderr)
        return 2
    directory, name = argv[1], argv[2]
    try:
        if name not in NAMES:
            raise InputError(f"unknown experiment {name!r} (expected one of "
                             f"{', '.join(NAMES)})")
        if not os.path.isdir(directory):
            raise InputError(f"{directory}: no such directory")
        if name == "2d-threshold":
            experiment_threshold(directory)
        else:
            experiment_2d(directory, name)
    except InputError as e:
        print(f"{prog}: error: {e}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
