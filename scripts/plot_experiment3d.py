#!/usr/bin/python3
"""Figures for the 3D experiments of the thesis, section 5.2.

Usage: plot_experiment3d.py DIR NAME   NAME: 3d-twist-threshold |
       3d-stretch-threshold | 3d-twist-timesteps | 3d-control-mesh |
       3d-twist-angles | 3d-stretch-timesteps | 3d-stretch-factors |
       3d-reverse | 3d-pass-timings

Each subdirectory of DIR holds the stats.csv and summary.json of one `revmesh
run` of the built-in bar, remeshed with the symmetric Dirichlet energy (larger
= worse) against a threshold d_max.  Exit status 0, or 2 on bad input.

3d-twist-threshold (fig. 5.6), 3d-stretch-threshold (fig. 5.10)
    DIR/d30, DIR/d35, ...: one run per d_max.  DIR/threshold.png shows the
    worst energy per step, after deformation and then after remeshing at
    x = step (peaks and dips), each d_max dashed in its run's colour.  The
    table gives each run's category (section 5.2.2.1): successful if no step
    ends above d_max after remeshing, partially successful if some do but the
    last does not, unsuccessful if the last step ends above d_max.

3d-twist-timesteps (fig. 5.7)
    DIR/s9, DIR/s18, ...: the same half turn in N steps.  DIR/timesteps.png:
    wall-clock seconds (left axis), final worst and mean energy (right) over N.

3d-control-mesh (fig. 5.13)
    DIR/control, DIR/no-control.  DIR/control_mesh.png: the worst energy per
    step with and without the control mesh, the whole run and a close up from
    the first applied operation.

3d-twist-angles (fig. 5.8), 3d-stretch-factors (fig. 5.12)
    DIR/a90 ... DIR/a360 (degrees), DIR/f150 ... DIR/f200 (factor x 100):
    DIR/angles.png, DIR/factors.png, as the time-step figure over the amount.

3d-stretch-timesteps (fig. 5.11)
    DIR/d35-s10 ...: the stretch in N steps for two thresholds;
    DIR/timesteps.png, one panel per threshold.

3d-reverse (5.2.5)
    DIR/there-and-back: the twist and its reverse in one run, with --undo;
    DIR/input.vtu: the start.  Table: is the shape back (the boundary
    vertices at their start positions), is the topology back (the same tets),
    and did the journal restore the input bit-for-bit.  DIR/reverse.png: the
    worst energy per step.

3d-pass-timings (5.2.1)
    DIR/twist, DIR/stretch: the half turn at d_max 45 and the stretch to 1.7
    at d_max 40.  Table and DIR/passes.png: the time spent in each pass of
    Algorithm 9 and its operations kept and rejected.
"""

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
from matplotlib.ticker import (FuncFormatter, LogLocator,  # noqa: E402
                               MaxNLocator, NullFormatter)

matplotlib.rcParams["svg.hashsalt"] = "revmesh"

NAMES = ("3d-twist-threshold", "3d-stretch-threshold", "3d-twist-timesteps",
         "3d-control-mesh", "3d-twist-angles", "3d-stretch-timesteps",
         "3d-stretch-factors", "3d-reverse", "3d-pass-timings")
COLOR_TIME, COLOR_WORST, COLOR_MEAN = "#1f5fa8", "#e41a1c", "#1b9e77"
CLOSE_UP_STEPS = 60


# --------------------------------------------------------------------------
# reading


def number(summary, keys, where):
    """summary[k1][k2]... as a float; InputError if absent or not a number."""
    value = summary
    for k in keys:
        value = value.get(k) if isinstance(value, dict) else None
    if not isinstance(value, (int, float)) or isinstance(value, bool):
        raise InputError(f"{where}/summary.json: no number '{'.'.join(keys)}'")
    return float(value)


def load_run(sub):
    """One run: stats, summary and the numbers the tables need."""
    stats = ps.read_stats(os.path.join(sub, "stats.csv"))
    summary = ps.read_summary(sub, required=True)
    if ps.metric_of(summary) != "dirichlet":
        raise InputError(f"{sub}: metric is {ps.metric_of(summary)!r}, the 3D "
                         "experiments expect 'dirichlet'")
    rem = stats["remeshed"]
    d_max = number(summary, ["threshold"], sub)
    above = sum(1 for r in rem if r["worst"] > d_max)
    final = rem[-1]["worst"]
    category = ("successful" if above == 0 else
                "partially successful" if final <= d_max else "unsuccessful")
    amount = deformation(summary).get("amount")
    return dict(name=os.path.basename(sub), stats=stats, summary=summary,
                d_max=d_max, above=above, steps=len(rem), final=final,
                final_mean=rem[-1]["mean"], category=category,
                max_rem=max(r["worst"] for r in rem),
                per_step=(amount / len(rem) if isinstance(amount, (int, float))
                          else math.nan),
                ops=int(number(summary, ["totals", "ops_applied"], sub)),
                rejected=int(number(summary, ["totals", "ops_rejected"], sub)),
                seconds=number(summary, ["wall_seconds"], sub),
                control=summary.get("control_mesh") is not False)


def deformation(summary):
    d = summary.get("deformation")
    return d if isinstance(d, dict) else {}


def numbered_runs(directory, prefix):
    """The runs in DIR/<prefix><number>, sorted by the number."""
    found = [(int(m.group(1)), e) for e in os.listdir(directory)
             if (m := re.fullmatch(re.escape(prefix) + r"(\d+)", e))
             and os.path.isdir(os.path.join(directory, e))]
    if not found:
        raise InputError(f"{directory}: no subdirectories {prefix}<number>")
    return [load_run(os.path.join(directory, e)) for _, e in sorted(found)]


def set_up(summary, steps=None):
    """'Twist 180° in 360 steps, surface driven' from summary.json."""
    d = deformation(summary)
    kind, amount = str(d.get("kind", "deformation")), d.get("amount")
    if isinstance(amount, (int, float)):
        kind += f" {amount:g}°" if kind in ("twist", "bend") else f" ×{amount:g}"
    driven = {"boundary": "surface driven", "all": "all vertices driven"}
    text = f"{kind.capitalize()} in {steps or d.get('steps', '?')} steps"
    return text + (f", {driven[d['move']]}" if d.get("move") in driven else "")


# --------------------------------------------------------------------------
# drawing and printing


def sawtooth(stats):
    """Both measures of every step at x = step, deformed before remeshed."""
    rows = sorted(stats["rows"],
                  key=lambda r: (r["step"], ps.PHASES.index(r["phase"])))
    return [r["step"] for r in rows], [r["worst"] for r in rows]


def draw_worst(ax, runs, colors, labels, shared_d_max=None):
    """Worst energy per step of each run; inf is clipped to a marked top.
    Each run's d_max is dashed in its colour, or shared_d_max in black."""
    pool = [v for r in runs for v in sawtooth(r["stats"])[1]]
    pool += [r["d_max"] for r in runs]
    inf_label = "∞ (inverted element), clipped"
    for run, color, label in zip(runs, colors, labels):
        x, y = sawtooth(run["stats"])
        y, top, mask = ps.clip_infinite(y, True, pool)
        ax.plot(x, y, color=color, lw=0.9, label=label, zorder=3)
        if any(mask):
            ax.plot([a for a, m in zip(x, mask) if m], [top] * sum(mask),
                    "^", ms=5, color=color, mec="red", zorder=4,
                    label=inf_label)
            inf_label = "_nolegend_"  # one legend entry is enough
        if shared_d_max is None:
            ax.axhline(run["d_max"], color=color, ls="--", lw=0.9, zorder=2)
    if shared_d_max is not None:
        ax.axhline(shared_d_max, color="black", ls="--", lw=1.0, zorder=2,
                   label=f"$d_{{max}}$ = {shared_d_max:g}")
    finite = [v for v in pool if math.isfinite(v) and v > 0]
    decades = math.log10(max(finite) / min(finite)) if finite else 0
    if decades > 1.1:
        ax.set_yscale("log")
    if 1.1 < decades < 3:  # label 2, 5, 10, 20, 50 rather than only 10^n
        ax.yaxis.set_major_locator(LogLocator(subs=(1, 2, 5)))
        ax.yaxis.set_major_formatter(FuncFormatter(lambda v, _: f"{v:g}"))
        ax.yaxis.set_minor_formatter(NullFormatter())
    ax.xaxis.set_major_locator(MaxNLocator(integer=True))
    ax.set_xlabel("step (after deformation, then after remeshing)")
    ax.set_ylabel("worst Dirichlet energy")


def print_table(title, head, rows):
    cells = [[str(c) for c in row] for row in rows]
    width = [max(len(h), *(len(r[i]) for r in cells))
             for i, h in enumerate(head)]
    line = "  ".join(h.rjust(w) for h, w in zip(head, width))
    print(f"{title}\n{line}\n{'-' * len(line)}")
    for r in cells:
        print("  ".join(c.rjust(w) for c, w in zip(r, width)))


def save(fig, directory, name):
    fig.tight_layout()
    ps.save_png(fig, os.path.join(directory, name))
    print(f"wrote {os.path.join(directory, name)}")


# --------------------------------------------------------------------------
# the experiments


def experiment_threshold(directory, name):
    runs = numbered_runs(directory, "d")
    desc = set_up(runs[0]["summary"])
    cmap = matplotlib.colormaps["plasma"]
    colors = [cmap(0.8 * i / max(len(runs) - 1, 1)) for i in range(len(runs))]
    fig, ax = plt.subplots(figsize=(9, 5.5))
    draw_worst(ax, runs, colors, [f"$d_{{max}}$ = {r['d_max']:g} "
                                  f"({r['category']})" for r in runs])
    ax.set_title(f"{desc} — worst Dirichlet energy\n"
                 "for different thresholds $d_{max}$ (dashed)")
    ax.legend(loc="lower right", framealpha=0.9)
    print_table(f"experiment: {name} ({desc})",
                ["d_max", "category", "steps above d_max", "max remeshed",
                 "final worst", "ops applied", "wall s"],
                [[f"{r['d_max']:g}", r["category"],
                  f"{r['above']} / {r['steps']}", f"{r['max_rem']:.3f}",
                  f"{r['final']:.3f}", r["ops"], f"{r['seconds']:.2f}"]
                 for r in runs])
    save(fig, directory, "threshold.png")


def draw_sweep(ax, runs, x, xlabel, log):
    """Time (left axis), final worst and mean energy (right) over x."""
    d_max = runs[0]["d_max"]
    ax.plot(x, [r["seconds"] for r in runs], "o-", color=COLOR_TIME,
            label="wall-clock time")
    ax.set(xlabel=xlabel, ylim=(0, None))
    if log:
        ax.set_xscale("log")
    ax.set_xticks(x, [f"{v:g}" for v in x], minor=False)
    ax.minorticks_off()
    ax.set_ylabel("wall-clock seconds", color=COLOR_TIME)
    right = ax.twinx()
    right.grid(False)
    finals = [r["final"] if math.isfinite(r["final"]) else math.nan
              for r in runs]
    right.plot(x, finals, "s-", color=COLOR_WORST, label="final worst energy")
    right.plot(x, [r["final_mean"] for r in runs], "^-", color=COLOR_MEAN,
               label="final mean energy")
    right.axhline(d_max, color=COLOR_WORST, ls="--", lw=1.0,
                  label=f"$d_{{max}}$ = {d_max:g}")
    top = max([d_max] + [f for f in finals if math.isfinite(f)])
    right.set(ylim=(0, 1.15 * top), ylabel="final Dirichlet energy")
    handles = [h for a in (ax, right) for h in a.get_legend_handles_labels()[0]]
    ax.legend(handles=handles, loc="center", framealpha=0.9)


def experiment_timesteps(directory, name):
    runs = numbered_runs(directory, "s")
    steps = [r["steps"] for r in runs]
    desc = set_up(runs[0]["summary"], f"{min(steps)} … {max(steps)}")
    fig, ax = plt.subplots(figsize=(8, 5))
    draw_sweep(ax, runs, steps, "number of steps", True)
    ax.set_title(f"{desc} — time and final energy")
    print_table(f"experiment: {name} ({desc})",
                ["steps", "deg/step", "wall s", "final worst", "final mean",
                 "ops applied", "max remeshed", "category"],
                [[r["steps"], f"{r['per_step']:.3g}", f"{r['seconds']:.2f}",
                  f"{r['final']:.3f}", f"{r['final_mean']:.3f}", r["ops"],
                  f"{r['max_rem']:.3f}", r["category"]] for r in runs])
    save(fig, directory, "timesteps.png")


def experiment_control_mesh(directory, name):
    runs = [load_run(os.path.join(directory, sub))
            for sub in ("control", "no-control")]
    d_max = runs[0]["d_max"]
    desc = set_up(runs[0]["summary"])
    first = min((row["step"] for r in runs for row in r["stats"]["remeshed"]
                 if row["ops_applied"] > 0), default=1)
    last = first + CLOSE_UP_STEPS
    fig, (top, close) = plt.subplots(2, 1, figsize=(8, 8))
    for ax in (top, close):
        draw_worst(ax, runs, [ps.COLOR_DEFORMED, ps.COLOR_REMESHED],
                   ["with control mesh", "without control mesh"], d_max)
    top.legend(loc="lower right", framealpha=0.9)
    close.set_xlim(first - 1, last)
    y = [v for r in runs for s, v in zip(*sawtooth(r["stats"]))
         if first - 1 <= s <= last and math.isfinite(v)] + [d_max]
    close.set_ylim(min(y) / 1.1, max(y) * 1.1)
    top.set_title(f"{desc}, $d_{{max}}$ = {d_max:g} — worst Dirichlet energy"
                  "\n(a) the whole run")
    close.set_title(f"(b) close up: {CLOSE_UP_STEPS} steps from step "
                    f"{first}, the first with an applied operation")
    print_table(f"experiment: {name} ({desc}, d_max = {d_max:g})",
                ["run", "control mesh", "ops applied", "ops rejected",
                 "max remeshed", "final worst", "wall s"],
                [[r["name"], "yes" if r["control"] else "no", r["ops"],
                  r["rejected"], f"{r['max_rem']:.3f}", f"{r['final']:.3f}",
                  f"{r['seconds']:.2f}"] for r in runs])
    save(fig, directory, "control_mesh.png")


def sweep_table(name, desc, runs, first=None, values=None):
    """One row per run; `first`: a leading column (the swept amount)."""
    head = ["steps", "wall s", "final worst", "final mean", "ops applied",
            "max remeshed", "steps above", "category"]
    rows = [[r["steps"], f"{r['seconds']:.2f}", f"{r['final']:.3f}",
             f"{r['final_mean']:.3f}", r["ops"], f"{r['max_rem']:.3f}",
             f"{r['above']} / {r['steps']}", r["category"]] for r in runs]
    if first:
        head = [first] + head
        rows = [[v] + row for v, row in zip(values, rows)]
    print_table(f"experiment: {name} ({desc})", head, rows)


def experiment_amounts(directory, name):
    """3d-twist-angles (DIR/a<degrees>) or 3d-stretch-factors (DIR/f<100 x>)."""
    angles = name == "3d-twist-angles"
    runs = numbered_runs(directory, "a" if angles else "f")
    values = [deformation(r["summary"]).get("amount") for r in runs]
    d_max = runs[0]["d_max"]
    kind = "Twist" if angles else "Stretch"
    desc = (f"{kind} of {values[0]:g} … {values[-1]:g}"
            f"{'°' if angles else '×'}, d_max = {d_max:g}")
    fig, ax = plt.subplots(figsize=(8, 5))
    draw_sweep(ax, runs, values,
               "twist angle (degrees)" if angles else "stretch factor", False)
    ax.set_title(f"{desc} — time and final energy")
    sweep_table(name, desc, runs, "angle" if angles else "factor",
                [f"{v:g}" for v in values])
    save(fig, directory, "angles.png" if angles else "factors.png")


def experiment_stretch_timesteps(directory, name):
    by_d = {}
    for e in sorted(os.listdir(directory)):
        if (m := re.fullmatch(r"d(\d+)-s(\d+)", e)):
            by_d.setdefault(int(m.group(1)), []).append(
                (int(m.group(2)), load_run(os.path.join(directory, e))))
    if not by_d:
        raise InputError(f"{directory}: no subdirectories d<d_max>-s<steps>")
    fig, axes = plt.subplots(1, len(by_d), figsize=(8 * len(by_d), 5))
    axes = axes if len(by_d) > 1 else [axes]
    for ax, (d, pairs) in zip(axes, sorted(by_d.items())):
        pairs.sort(key=lambda p: p[0])
        runs = [r for _, r in pairs]
        steps = [n for n, _ in pairs]
        desc = set_up(runs[0]["summary"], f"{min(steps)} … {max(steps)}")
        draw_sweep(ax, runs, steps, "number of steps", True)
        ax.set_title(f"{desc}, $d_{{max}}$ = {d}")
        sweep_table(name, f"{desc}, d_max = {d}", runs)
    save(fig, directory, "timesteps.png")


def experiment_reverse(directory, name):
    import meshio
    import numpy as np
    sub = os.path.join(directory, "there-and-back")
    run = load_run(sub)
    start = meshio.read(os.path.join(directory, "input.vtu"))
    final = meshio.read(os.path.join(sub, "final.vtu"))
    tets = final.cells_dict["tetra"]
    world, material = final.points[:, :3], final.point_data["material"][:, :3]
    # Boundary vertices: those on a face of exactly one tet.
    faces = {}
    for t in tets.tolist():
        for f in ((t[0], t[1], t[2]), (t[0], t[1], t[3]), (t[0], t[2], t[3]),
                  (t[1], t[2], t[3])):
            key = tuple(sorted(f))
            faces[key] = faces.get(key, 0) + 1
    boundary = sorted({v for f, n in faces.items() if n == 1 for v in f})
    shape_gap = float(np.max(np.abs(world[boundary] - material[boundary])))
    interior_gap = float(np.max(np.abs(world - material)))
    ta = start.cells_dict["tetra"]
    # The same topology: the same tets over the same vertices, named by the trace's
    # vertex ids (point data `vertex_id`; the input's ids are its file order).
    ids = final.point_data["vertex_id"].astype(int).ravel()
    same_topology = ({tuple(sorted(t)) for t in ta.tolist()} ==
                     {tuple(sorted(ids[v] for v in t)) for t in tets.tolist()})
    restored = run["summary"].get("restored")
    fig, ax = plt.subplots(figsize=(9, 5))
    draw_worst(ax, [run], [COLOR_WORST], ["there and back"], run["d_max"])
    ax.set_title(f"{set_up(run['summary'])}, there and back — worst energy")
    ax.legend(loc="upper right", framealpha=0.9)
    print_table(f"experiment: {name} ({set_up(run['summary'])}, there and back, "
                f"d_max = {run['d_max']:g})",
                ["tets in", "tets out", "shape back: max |world - material| on "
                 "the boundary", "max |world - material|", "same topology",
                 "final worst", "undo restores the input"],
                [[len(ta), len(tets), f"{shape_gap:g}", f"{interior_gap:.3g}",
                  "yes" if same_topology else "no", f"{run['final']:.3f}",
                  "yes" if restored else "no"]])
    save(fig, directory, "reverse.png")


def experiment_pass_timings(directory, name):
    runs = [load_run(os.path.join(directory, sub)) for sub in ("twist", "stretch")]
    order = ["topological", "contraction", "insertion", "smoothing"]
    rows = []
    fig, ax = plt.subplots(figsize=(8, 5))
    width = 0.38
    for k, run in enumerate(runs):
        passes = run["summary"].get("passes", {})
        total = sum(passes.get(p, {}).get("seconds", 0.0) for p in order)
        secs = [passes.get(p, {}).get("seconds", 0.0) for p in order]
        ax.bar([i + (k - 0.5) * width for i in range(len(order))], secs, width,
               label=f"{run['name']}: {set_up(run['summary'])}")
        for p, t in zip(order, secs):
            c = passes.get(p, {})
            rows.append([run["name"], p, c.get("kept", 0), c.get("rejected", 0),
                         f"{t:.3f}", f"{100 * t / total:.1f} %" if total else "-"])
    ax.set_xticks(range(len(order)), order)
    ax.set_ylabel("seconds in the pass (all steps)")
    ax.set_title("Time per pass of Algorithm 9")
    ax.legend(framealpha=0.9)
    print_table(f"experiment: {name} (twist at d_max {runs[0]['d_max']:g}, "
                f"stretch at d_max {runs[1]['d_max']:g})",
                ["run", "pass", "kept", "rejected", "seconds", "share"], rows)
    save(fig, directory, "passes.png")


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
        if name.endswith("-threshold"):
            experiment_threshold(directory, name)
        elif name == "3d-twist-timesteps":
            experiment_timesteps(directory, name)
        elif name in ("3d-twist-angles", "3d-stretch-factors"):
            experiment_amounts(directory, name)
        elif name == "3d-stretch-timesteps":
            experiment_stretch_timesteps(directory, name)
        elif name == "3d-reverse":
            experiment_reverse(directory, name)
        elif name == "3d-pass-timings":
            experiment_pass_timings(directory, name)
        else:
            experiment_control_mesh(directory, name)
    except InputError as e:
        print(f"{prog}: error: {e}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
