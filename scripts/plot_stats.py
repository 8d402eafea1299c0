#!/usr/bin/python3
"""Plot the per-step statistics of a `revmesh run` (stats.csv).

Usage: plot_stats.py STATS_CSV OUT_PNG

Draws the worst element value after the deformation step and after the
remeshing step, the threshold (from summary.json next to the csv, if present)
as a dashed line, the mean after remeshing as a thin line, and the element
count in a second panel.  For energy metrics (dirichlet) the y-axis is
logarithmic and infinite values are clipped to a marked top value.

Also used as a module by plot_experiment.py.
"""

import csv
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
matplotlib.rcParams["svg.hashsalt"] = "revmesh"
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.ticker import MaxNLocator  # noqa: E402

COLUMNS = ["step", "phase", "worst", "mean", "elements", "vertices",
           "inverted", "ops_applied", "ops_rejected", "seconds"]
INT_COLUMNS = {"step", "elements", "vertices", "inverted", "ops_applied",
               "ops_rejected"}
FLOAT_COLUMNS = {"worst", "mean", "seconds"}
PHASES = ("deformed", "remeshed")

COLOR_DEFORMED = "#d95f02"
COLOR_REMESHED = "#1f5fa8"
COLOR_MEAN = "#6baed6"
COLOR_ELEMENTS = "#4d4d4d"
DPI = 150

STYLE = {
    "font.size": 10,
    "axes.titlesize": 11,
    "axes.labelsize": 10,
    "legend.fontsize": 8.5,
    "xtick.labelsize": 9,
    "ytick.labelsize": 9,
    "axes.grid": True,
    "grid.alpha": 0.3,
    "grid.linewidth": 0.6,
}
matplotlib.rcParams.update(STYLE)


class InputError(Exception):
    """An expected problem with the input: reported as a one-line error."""


# --------------------------------------------------------------------------
# reading


def read_stats(path):
    """Return a dict with 'deformed' and 'remeshed' lists of row dicts,
    each sorted by step, plus 'rows' (all rows in file order)."""
    if not os.path.isfile(path):
        raise InputError(f"{path}: no such file")
    try:
        with open(path, newline="") as f:
            reader = csv.reader(f)
            try:
                header = next(reader)
            except StopIteration:
                raise InputError(f"{path}: empty file") from None
            header = [h.strip() for h in header]
            missing = [c for c in COLUMNS if c not in header]
            if missing:
                raise InputError(f"{path}: not a revmesh stats.csv (missing "
                                 f"column(s) {', '.join(missing)})")
            index = {c: header.index(c) for c in COLUMNS}
            rows = []
            for lineno, rec in enumerate(reader, start=2):
                if not rec or all(not x.strip() for x in rec):
                    continue
                if len(rec) < len(header):
                    raise InputError(f"{path}:{lineno}: expected "
                                     f"{len(header)} fields, got {len(rec)}")
                row = {}
                for c in COLUMNS:
                    text = rec[index[c]].strip()
                    try:
                        if c in INT_COLUMNS:
                            row[c] = int(text)
                        elif c in FLOAT_COLUMNS:
                            row[c] = float(text)
                            if math.isnan(row[c]):
                                raise ValueError
                        else:
                            row[c] = text
                    except ValueError:
                        raise InputError(f"{path}:{lineno}: bad value "
                                         f"{text!r} in column {c}") from None
                if row["phase"] not in PHASES:
                    raise InputError(f"{path}:{lineno}: unknown phase "
                                     f"{row['phase']!r}")
                rows.append(row)
    except UnicodeDecodeError:
        raise InputError(f"{path}: not a text file") from None
    except csv.Error as e:
        raise InputError(f"{path}: malformed csv ({e})") from None
    except OSError as e:
        raise InputError(f"{path}: cannot read ({e.strerror})") from None
    if not rows:
        raise InputError(f"{path}: no data rows")
    out = {"rows": rows, "path": path}
    for ph in PHASES:
        out[ph] = sorted((r for r in rows if r["phase"] == ph),
                         key=lambda r: r["step"])
    if not out["remeshed"]:
        raise InputError(f"{path}: no 'remeshed' rows")
    return out


def read_summary(directory, required=False):
    """summary.json in `directory` as a dict, or {} if absent (and not
    required)."""
    path = os.path.join(directory, "summary.json")
    if not os.path.isfile(path):
        if required:
            raise InputError(f"{path}: no such file")
        return {}
    try:
        with open(path) as f:
            data = json.load(f)
    except (ValueError, UnicodeDecodeError) as e:
        raise InputError(f"{path}: not valid JSON ({e})") from None
    except OSError as e:
        raise InputError(f"{path}: cannot read ({e.strerror})") from None
    if not isinstance(data, dict):
        raise InputError(f"{path}: expected a JSON object")
    thr = data.get("threshold")
    if thr is not None and not isinstance(thr, (int, float)):
        raise InputError(f"{path}: 'threshold' is not a number")
    return data


def metric_of(summary):
    m = summary.get("metric", "quality")
    return m if isinstance(m, str) else "quality"


def is_energy(metric):
    return metric != "quality"


def metric_label(metric):
    if metric == "quality":
        return "quality"
    if metric == "dirichlet":
        return "Dirichlet energy"
    return metric


def threshold_symbol(metric):
    return "$q_{min}$" if metric == "quality" else "$d_{max}$"


def describe_run(summary):
    """Short text like 'compress 0.66, 60 steps, boundary moved'."""
    d = summary.get("deformation")
    if not isinstance(d, dict):
        return ""
    parts = []
    kind, amount = d.get("kind"), d.get("amount")
    if kind:
        if isinstance(amount, (int, float)):
            if kind in ("twist", "bend"):
                parts.append(f"{kind} {amount:g}°")
            else:
                parts.append(f"{kind} ×{amount:g}")
        else:
            parts.append(str(kind))
    if isinstance(d.get("steps"), int):
        text = f"{d['steps']} steps"
        done = summary.get("steps_completed")
        if isinstance(done, int) and done < d["steps"]:
            text += f" (stopped after {done})"
        parts.append(text)
    if d.get("move"):
        parts.append(f"{d['move']} vertices moved")
    return ", ".join(parts)


# --------------------------------------------------------------------------
# plotting helpers


def clip_infinite(values, energy, finite_pool):
    """Replace +/-inf by a plotting value.  Returns (values, clip_top, mask)
    where mask marks the clipped entries.  `finite_pool` is the list of all
    finite values that share the axis, used to place the clip value."""
    finite = [v for v in finite_pool if math.isfinite(v)]
    hi = max(finite) if finite else 1.0
    if energy:
        lo = min((v for v in finite if v > 0), default=1.0)
        top = hi * 3.0 if hi > 0 else 10.0
        top = max(top, lo * 10.0)
    else:
        top = hi + 0.1 * (abs(hi) + 1.0)
    mask = [not math.isfinite(v) for v in values]
    out = [top if m else v for v, m in zip(values, mask)]
    return out, top, mask


def save_png(fig, path, tight=False):
    extra = {"bbox_inches": "tight", "pad_inches": 0.12} if tight else {}
    try:
        fig.savefig(path, dpi=DPI, metadata={"Software": None}, **extra)
    except OSError as e:
        raise InputError(f"{path}: cannot write ({e.strerror})") from None
    finally:
        plt.close(fig)


def check_out_path(path):
    d = os.path.dirname(os.path.abspath(path))
    if not os.path.isdir(d):
        raise InputError(f"{path}: output directory {d} does not exist")
    if not path.lower().endswith(".png"):
        raise InputError(f"{path}: output file must end in .png")


def plot_stats_figure(stats, summary, out_png, title=None):
    metric = metric_of(summary)
    energy = is_energy(metric)
    thr = summary.get("threshold")
    de, re_ = stats["deformed"], stats["remeshed"]

    fig, (ax, axn) = plt.subplots(
        2, 1, sharex=True, figsize=(8, 5),
        gridspec_kw={"height_ratios": [3, 1], "hspace": 0.08})

    pool = [r["worst"] for r in de + re_] + [r["mean"] for r in re_]
    if thr is not None:
        pool.append(float(thr))
    if energy:
        pool = [v for v in pool if v > 0]

    def series(rows, key):
        xs = [r["step"] for r in rows]
        ys, top, mask = clip_infinite([r[key] for r in rows], energy, pool)
        return xs, ys, top, mask

    xd, yd, top, md = series(de, "worst")
    xr, yr, _, mr = series(re_, "worst")
    xm, ym, _, mm = series(re_, "mean")
    n = max(len(xd), len(xr))
    ms = 3.2 if n <= 80 else (2.0 if n <= 300 else 0)

    ax.plot(xd, yd, color=COLOR_DEFORMED, lw=1.2, marker="o", ms=ms,
            label="worst after deformation", zorder=3)
    ax.plot(xr, yr, color=COLOR_REMESHED, lw=1.6, marker="o", ms=ms,
            label="worst after remeshing", zorder=4)
    ax.plot(xm, ym, color=COLOR_MEAN, lw=0.9, label="mean after remeshing",
            zorder=2)
    if thr is not None:
        ax.axhline(float(thr), color="black", ls="--", lw=1.1, zorder=1,
                   label=f"threshold {threshold_symbol(metric)} = {thr:g}")

    any_inf = any(md) or any(mr) or any(mm)
    if any_inf:
        ax.axhline(top, color="red", lw=0.6, ls=":", zorder=1)
        for xs, ys, mask, col in ((xd, yd, md, COLOR_DEFORMED),
                                  (xr, yr, mr, COLOR_REMESHED),
                                  (xm, ym, mm, COLOR_MEAN)):
            px = [x for x, m in zip(xs, mask) if m]
            if px:
                ax.scatter(px, [top] * len(px), marker="^", s=30,
                           color=col, edgecolor="red", linewidth=0.8,
                           zorder=5)
        ax.scatter([], [], marker="^", s=30, color="white", edgecolor="red",
                   label="∞ (inverted element), clipped")
        ax.annotate("∞", xy=(1.0, top), xycoords=("axes fraction", "data"),
                    xytext=(3, 0), textcoords="offset points", va="center",
                    color="red", fontsize=11)

    # steps that still contain inverted elements after remeshing
    inv_steps = [r["step"] for r in re_ if r["inverted"] > 0]
    if inv_steps and not energy:
        lo_val = min(v for v in yd + yr if math.isfinite(v))
        ax.scatter(inv_steps, [lo_val] * len(inv_steps), marker="x", s=22,
                   color="red", lw=1.0, zorder=6,
                   label="inverted elements after remeshing")

    if energy:
        ax.set_yscale("log")
    else:
        lo = min([0.0] + [v for v in yd + yr + ym if math.isfinite(v)])
        hi = max([1.0] + [v for v in yd + yr + ym if math.isfinite(v)])
        pad = 0.04 * (hi - lo)
        ax.set_ylim(lo - (pad if lo < 0 else 0), hi + pad)
    ylabel = ("worst element quality" if metric == "quality"
              else f"worst element {metric_label(metric)}")
    ax.set_ylabel(ylabel)
    ax.legend(loc="best", framealpha=0.9)

    xe = [r["step"] for r in re_]
    ye = [r["elements"] for r in re_]
    axn.step(xe, ye, where="post", color=COLOR_ELEMENTS, lw=1.3,
             marker="o" if len(xe) == 1 else None, ms=3)
    axn.set_ylabel("elements")
    axn.set_xlabel("step")
    emin, emax = min(ye), max(ye)
    pad = max(0.15 * (emax - emin), 2)
    axn.set_ylim(emin - pad, emax + pad)
    axn.yaxis.set_major_locator(MaxNLocator(integer=True, nbins=4))
    axn.yaxis.get_major_formatter().set_useOffset(False)
    axn.xaxis.set_major_locator(MaxNLocator(integer=True, min_n_ticks=1,
                                            steps=[1, 2, 2.5, 5, 10]))
    first = min([r["step"] for r in stats["rows"]])
    last = max([r["step"] for r in stats["rows"]])
    axn.set_xlim(first - 0.5, last + 0.5)

    if title is None:
        what = f"worst element {metric_label(metric)}"
        title = f"revmesh: {what} per step"
        run = describe_run(summary)
        if run:
            title += f"\n{run}"
    ax.set_title(title)
    fig.subplots_adjust(left=0.1, right=0.95, top=0.89 if "\n" in title
                        else 0.93, bottom=0.1)
    save_png(fig, out_png)


def plot_stats_file(stats_csv, out_png, title=None):
    check_out_path(out_png)
    stats = read_stats(stats_csv)
    summary = read_summary(os.path.dirname(os.path.abspath(stats_csv)))
    plot_stats_figure(stats, summary, out_png, title)


def main(argv):
    prog = os.path.basename(argv[0])
    if len(argv) != 3 or argv[1] in ("-h", "--help"):
        print(f"usage: {prog} STATS_CSV OUT_PNG", file=sys.stderr)
        return 2
    try:
        plot_stats_file(argv[1], argv[2])
    except InputError as e:
        print(f"{prog}: error: {e}", file=sys.stderr)
        return 1
    print(f"wrote {argv[2]}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
