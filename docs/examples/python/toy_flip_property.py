"""A property test of a toy edge flip: Hypothesis finds a planted bug and shrinks it.

The toy flip (below) flips every interior edge of a triangle mesh whose other diagonal
is shorter, if the quad around it is convex. Its convexity test has a planted bug:
`>= 0` where `> 0` belongs, so it also flips quads with three vertices on one line,
which leaves a flat triangle. The property: every flip it makes, written with
revmesh.TraceWriter, is a valid operation for revmesh.replay. Hypothesis draws meshes
from revmesh.strategies (Delaunay meshes of lattice points: exactly collinear points are
common), finds one that fails and shrinks it to a few points.

    PYTHONPATH=build/python /usr/bin/python3 docs/examples/python/toy_flip_property.py

prints the shrunk mesh and replay's verdict on it; with --fixed it runs the corrected
flip, and the property holds.
"""

import sys

import numpy as np
from hypothesis import HealthCheck, given, settings

import revmesh
from revmesh.strategies import meshes


def orient(p, a, b, c):
    """Twice the signed area of (a, b, c): exact on lattice points (dyadic doubles)."""
    return (p[b][0] - p[a][0]) * (p[c][1] - p[a][1]) - (p[b][1] - p[a][1]) * (p[c][0] - p[a][0])


def toy_flips(points, cells, writer, strict):
    """Flips interior edges to the shorter diagonal, each flip a line of `writer`."""
    p = points
    cells = [tuple(int(v) for v in c) for c in cells]
    flipped = set()
    changed = True
    budget = 4 * len(cells)  # a bound, so that even a broken mesh cannot make it loop
    while changed and budget > 0:
        changed = False
        budget -= 1
        edges = {}
        for k, (a, b, c) in enumerate(cells):
            for u, v, w in ((a, b, c), (b, c, a), (c, a, b)):
                edges[(u, v)] = (k, w)  # triangle k holds the directed edge u -> v, apex w
        for (a, b), (k1, c) in edges.items():
            if (b, a) not in edges or frozenset((a, b)) in flipped:
                continue
            k2, d = edges[(b, a)]
            # The quad a, d, b, c; the new diagonal c - d.
            if strict:
                convex = orient(p, a, d, c) > 0 and orient(p, d, b, c) > 0
            else:
                convex = orient(p, a, d, c) >= 0 and orient(p, d, b, c) >= 0  # the bug
            shorter = np.linalg.norm(p[c] - p[d]) < np.linalg.norm(p[a] - p[b])
            if not (convex and shorter):
                continue
            new = [(a, d, c), (d, b, c)]
            writer.flip(remove=[cells[k1], cells[k2]], add=new)
            cells = [t for i, t in enumerate(cells) if i not in (k1, k2)] + new
            flipped.add(frozenset((c, d)))
            changed = True
            break
    return np.array(cells)


def make_property(strict):
    @settings(max_examples=300, derandomize=True, suppress_health_check=list(HealthCheck),
              deadline=None, database=None)
    @given(meshes(dim=2, max_cells=40, kinds=["snapped", "grid"], lattice=4))
    def every_toy_flip_is_valid(m):
        w = revmesh.TraceWriter(None, m.points, m.cells)
        toy_flips(m.points, m.cells, w, strict)
        verdict = revmesh.replay(m.points, m.cells, w)
        if not verdict["valid"]:
            print("shrunk mesh:\n  points =", m.points.tolist(), "\n  cells =", m.cells.tolist())
            f = verdict["first_failure"]
            print("replay: line %d: %s %s: %s" % (f["line"], f["invariant"], f["kind"], f["message"]))
        assert verdict["valid"], verdict["first_failure"]["message"]

    return every_toy_flip_is_valid


if __name__ == "__main__":
    fixed = "--fixed" in sys.argv
    try:
        make_property(strict=fixed)()
    except AssertionError as e:
        print("the property fails:", e)
        sys.exit(1)
    print("the property holds (%s flip)" % ("fixed" if fixed else "buggy"))
