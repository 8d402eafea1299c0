#!/usr/bin/env python3
"""The manual's operation figures, drawn from real runs (docs/manual/, docs/figures/op-*.png).

For every operation, the figure shows one real line of a real trace: revmesh runs the
thesis's 2D rectangle (stretched 2x in 50 steps) and 3D bar (twisted 180 degrees in 100
steps) with --trace, and this script follows the trace line by line (plain bookkeeping:
it removes and adds the elements a line names and sets the positions it gives; it
computes no geometry and judges nothing), stops at the chosen line of each operation and
draws it: before | after, world space above, material space below where they differ.
Removed elements are red, added ones green, the other elements around them grey; new
vertices are marked with a star, moved ones with a ring.

    draw_operations.py REVMESH OUTDIR            draw OUTDIR/op-*.png and OUTDIR/operations.json
    draw_operations.py REVMESH OUTDIR --check    compare with the committed OUTDIR/operations.json
                                                 and the captions in docs/manual/; draw nothing

operations.json holds, per figure, the run, the trace line and what it did (counts of
removed and added elements, new and moved vertices) and its caption. --check reruns the
runs and fails if any figure's line no longer does what its caption says, or if a caption
is missing from the manual. Runs under /usr/bin/python3 (meshio, matplotlib).
"""
import json
import os
import subprocess
import sys
import tempfile

RUNS = {
    "rect": {"dim": 2, "generate": ["rect"], "run": ["--deform", "stretch", "--amount", "2", "--steps", "50"],
             "what": "the 2 x 1 rectangle stretched 2x in 50 steps"},
    "bar": {"dim": 3, "generate": ["box"], "run": ["--deform", "twist", "--amount", "180", "--steps", "100"],
            "what": "the 1 x 1 x 3 bar twisted 180 degrees in 100 steps"},
}

# figure name, run, trace op, and which of its lines: the first with that op whose counts
# (removed, added) match when given. Names: op-<trace name>[-2d|-3d].
FIGURES = [
    ("op-flip", "rect", "flip", None),
    ("op-contraction-2d", "rect", "contraction", None),
    ("op-insertion-2d", "rect", "insertion", None),
    ("op-smoothing-2d", "rect", "smoothing", None),
    ("op-flip23", "bar", "flip23", None),
    ("op-flip32", "bar", "flip32", None),
    ("op-flip22", "bar", "flip22", None),
    ("op-flip44", "bar", "flip44", None),
    ("op-edge_removal", "bar", "edge_removal", (5, 6)),
    ("op-multi_face_removal", "bar", "multi_face_removal", None),
    ("op-contraction-3d", "bar", "contraction", None),
    ("op-insertion-3d", "bar", "insertion", None),
    ("op-smoothing-3d", "bar", "smoothing", None),
]


def fail(msg):
    print(f"draw_operations: {msg}", file=sys.stderr)
    sys.exit(1)


def key(e):
    return tuple(sorted(e))


class State:
    """The mesh as the trace has it so far: positions in both spaces and the elements."""

    def __init__(self, points, cells):
        self.world = {i: tuple(p) for i, p in enumerate(points)}
        self.material = dict(self.world)
        self.elements = {key(c): tuple(int(v) for v in c) for c in cells}

    def star(self, vertices):
        vs = set(vertices)
        return [e for e in self.elements.values() if vs & set(e)]

    def apply(self, line):
        for e in line.get("remove", []):
            del self.elements[key(e)]
        for e in line.get("add", []):
            self.elements[key(e)] = tuple(e)
        for v in line.get("new_vertices", []) + line.get("moved", []):
            if "world" in v:
                self.world[v["id"]] = tuple(v["world"])
            if "material" in v:
                self.material[v["id"]] = tuple(v["material"])


def run(revmesh, name, work):
    spec = RUNS[name]
    mesh = os.path.join(work, f"{name}.vtu")
    subprocess.run([revmesh, "generate", *spec["generate"], "-o", mesh], check=True, capture_output=True)
    trace = os.path.join(work, f"{name}.jsonl")
    subprocess.run([revmesh, "run", "--mesh", mesh, *spec["run"], "--trace", trace, "--frames", "none",
                    "--quiet", "--out", os.path.join(work, name)], check=True)
    import meshio
    m = meshio.read(mesh)
    cells = m.cells_dict["triangle" if spec["dim"] == 2 else "tetra"]
    points = m.points[:, : spec["dim"]]
    with open(trace) as f:
        lines = [json.loads(t) for t in f]
    return points, cells, lines


def pick(lines, op, counts):
    for n, line in enumerate(lines, 1):
        if line.get("op") != op:
            continue
        if counts and (len(line.get("remove", [])), len(line.get("add", []))) != counts:
            continue
        return n
    return None


def describe(name, run_name, n, line, before):
    """What the line did, and the caption that says so."""
    removed, added = len(line.get("remove", [])), len(line.get("add", []))
    new, moved = len(line.get("new_vertices", [])), len(line.get("moved", []))
    kind = "triangles" if RUNS[run_name]["dim"] == 2 else "tets"
    if removed or added:
        did = f"{removed} {kind} removed, {added} added"
    else:
        did = f"{len(before)} {kind} of its star reshaped"
    if new:
        did += f", {new} new vertex" + ("es" if new > 1 else "")
    if moved:
        did += f", {moved} vertex moved" if moved == 1 else f", {moved} vertices moved"
    caption = (f"`{line['op']}`, line {n} of the trace of {RUNS[run_name]['what']} "
               f"({name}.png): {did}.")
    return {"run": run_name, "line": n, "op": line["op"], "removed": removed, "added": added,
            "new_vertices": new, "moved": moved, "caption": caption}


def collect(revmesh):
    """Every figure's line, the state before it and its record."""
    out = []
    with tempfile.TemporaryDirectory() as work:
        for run_name in RUNS:
            points, cells, lines = run(revmesh, run_name, work)
            wanted = {}
            for fig, r, op, counts in FIGURES:
                if r == run_name:
                    n = pick(lines, op, counts)
                    if n is None:
                        fail(f"{fig}: no line with op {op} {counts or ''} in the {run_name} run")
                    wanted[n] = fig
            state = State(points, cells)
            for n, line in enumerate(lines, 1):
                if n in wanted:
                    fig = wanted[n]
                    touched = set(v for e in line.get("remove", []) for v in e)
                    touched |= set(v["id"] for v in line.get("moved", []))
                    before = [e for e in state.elements.values() if touched & set(e)]
                    snap = (dict(state.world), dict(state.material), list(state.elements.values()))
                    record = describe(fig, run_name, n, line, before)
                    state.apply(line)
                    after_touched = touched | set(v for e in line.get("add", []) for v in e)
                    after = state.star(after_touched)
                    out.append((fig, record, line, snap, (dict(state.world), dict(state.material)), after))
                else:
                    state.apply(line)
    order = {f[0]: i for i, f in enumerate(FIGURES)}
    return sorted(out, key=lambda x: order[x[0]])


def draw(fig_name, record, line, snap, after_pos, after_elems, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.collections import PolyCollection
    world0, material0, elems0 = snap
    world1, material1 = after_pos
    dim = RUNS[record["run"]]["dim"]
    removed = [tuple(e) for e in line.get("remove", [])]
    added = [tuple(e) for e in line.get("add", [])]
    moved = [v["id"] for v in line.get("moved", [])]
    new = [v["id"] for v in line.get("new_vertices", [])]
    focus = set(v for e in removed + added for v in e) | set(moved)
    ctx0 = [e for e in elems0 if focus & set(e) and key(e) not in {key(r) for r in removed}]
    ctx1 = [e for e in after_elems if key(e) not in {key(a) for a in added}]
    if not removed and not added:  # smoothing: the star of the moved vertices
        removed = [e for e in elems0 if set(moved) & set(e)]
        added = [e for e in after_elems if set(moved) & set(e)]
        ctx0 = [e for e in ctx0 if key(e) not in {key(r) for r in removed}]
        ctx1 = [e for e in ctx1 if key(e) not in {key(a) for a in added}]
    differ = any(world0[v] != material0[v] for v in focus)
    rows = [("world", world0, world1)] + ([("material", material0, material1)] if differ else [])
    proj = {} if dim == 2 else {"projection": "3d"}
    fig = plt.figure(figsize=(8, 3.6 * len(rows)))
    for r, (space, pos0, pos1) in enumerate(rows):
        for c, (label, pos, ctx, hi, colour, marks) in enumerate([
                ("before", pos0, ctx0, removed, "tab:red", moved),
                ("after", pos1, ctx1, added, "tab:green", moved + new)]):
            ax = fig.add_subplot(len(rows), 2, 2 * r + c + 1, **proj)
            ax.set_title(f"{space}, {label}", fontsize=10)
            if dim == 2:
                ax.add_collection(PolyCollection([[pos[v] for v in e] for e in ctx], facecolor="0.92",
                                                 edgecolor="0.6", linewidth=0.6))
                ax.add_collection(PolyCollection([[pos[v] for v in e] for e in hi], facecolor=colour,
                                                 alpha=0.35, edgecolor=colour, linewidth=1.2))
                ax.set_aspect("equal")
            else:
                from mpl_toolkits.mplot3d.art3d import Line3DCollection, Poly3DCollection
                faces = [[pos[e[i]] for i in f] for e in hi for f in ((0, 1, 2), (0, 1, 3), (0, 2, 3), (1, 2, 3))]
                ax.add_collection3d(Poly3DCollection(faces, facecolor=colour, alpha=0.12, edgecolor=colour,
                                                     linewidth=0.8))
                # Context in 3D: only the tets across a face of a highlighted one.
                near = [e for e in ctx if any(len(set(e) & set(h)) == 3 for h in hi)]
                segs = {tuple(sorted((e[i], e[j]))) for e in near for i in range(4) for j in range(i + 1, 4)}
                ax.add_collection3d(Line3DCollection([[pos[a], pos[b]] for a, b in segs], colors="0.6",
                                                     linewidths=0.5))
            # The edge every highlighted element shares (the flipped or removed edge, the new
            # edge of a 2-3 flip): thick.
            common = set.intersection(*[set(e) for e in hi]) if len(hi) > 1 else set()
            if len(common) == 2:
                a, b = sorted(common)
                ax.plot(*zip(pos[a], pos[b]), color=colour, linewidth=3)
            pts = [pos[v] for e in hi for v in e] or [pos[v] for v in focus]
            for v in marks:
                ax.scatter(*zip(pos[v]), s=60, marker="*" if v in new else "o",
                           facecolors="k" if v in new else "none", edgecolors="k", zorder=5)
            lo = [min(p[i] for p in pts) for i in range(dim)]
            hi_ = [max(p[i] for p in pts) for i in range(dim)]
            pad = (0.35 if dim == 2 else 0.05) * max(h - l for l, h in zip(lo, hi_))
            for i, setter in enumerate([ax.set_xlim, ax.set_ylim] + ([ax.set_zlim] if dim == 3 else [])):
                setter(lo[i] - pad, hi_[i] + pad)
            if dim == 3:
                ax.set_box_aspect([h - l + 2 * pad for l, h in zip(lo, hi_)])
                ax.view_init(elev=22, azim=-58)
                ax.set_axis_off()
            ax.tick_params(labelsize=6)
    fig.suptitle(record["caption"].replace("`", ""), fontsize=8, wrap=True)
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)


def main():
    args = [a for a in sys.argv[1:] if not a.startswith("--")]
    check = "--check" in sys.argv[1:]
    if len(args) != 2:
        print(__doc__, file=sys.stderr)
        sys.exit(2)
    revmesh, outdir = args
    items = collect(revmesh)
    records = {fig: record for fig, record, *_ in items}
    path = os.path.join(outdir, "operations.json")
    if check:
        with open(path) as f:
            committed = json.load(f)
        problems = [f"{fig}: now {records.get(fig)}, the figure says {want}"
                    for fig, want in committed.items() if records.get(fig) != want]
        problems += [f"{fig}: no committed figure record" for fig in records if fig not in committed]
        manual_dir = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "docs", "manual")
        manual = "".join(open(os.path.join(manual_dir, f)).read() for f in sorted(os.listdir(manual_dir))
                         if f.endswith(".md"))
        problems += [f"{fig}: caption not in docs/manual/: {r['caption']}" for fig, r in committed.items()
                     if r["caption"] not in manual]
        problems += [f"{fig}: figure not in docs/manual/" for fig in committed if f"{fig}.png" not in manual]
        if problems:
            fail("the figures no longer show what their captions say (rerun scripts/draw_operations.py):\n  "
                 + "\n  ".join(problems))
        print(f"draw_operations: {len(records)} figures still show what their captions say")
        return
    os.makedirs(outdir, exist_ok=True)
    for fig, record, line, snap, after_pos, after in items:
        draw(fig, record, line, snap, after_pos, after, os.path.join(outdir, f"{fig}.png"))
    with open(path + ".tmp", "w") as f:
        json.dump(records, f, indent=1, sort_keys=True)
        f.write("\n")
    os.replace(path + ".tmp", path)
    print(f"draw_operations: {len(records)} figures in {outdir}")


if __name__ == "__main__":
    main()
