"""A small remesher written in Python against numpy arrays, checked step by step by revmesh.

It has the shape of a real one: a mesh in two spaces (material = rest, world = deformed),
a deformation moving world positions step by step, and after each step local operations
that improve the worst triangles -- edge flips, edge contractions, vertex smoothing (and,
in 3D, 2-3 flips). Every kept operation is written with revmesh.TraceWriter, and after
each step revmesh.replay judges the trace so far: the first invalid operation is named
at its line, with the invariant it breaks.

    PYTHONPATH=build/python /usr/bin/python3 docs/examples/python/remesher.py
    PYTHONPATH=build/python /usr/bin/python3 docs/examples/python/remesher.py --bug clockwise

`ToyRemesher(..., bugs={...})` plants known bugs (BUGS below); the differential test
(python/tests/test_differential.py) runs each and asserts that replay names it at its
line with the right invariant.
"""

import argparse
import sys

import numpy as np

import revmesh

#: Bugs this remesher can be told to have, and what each breaks.
BUGS = {
    "no_convexity": "flips an edge without checking that its quad is convex",
    "clockwise": "writes the triangles of a flip clockwise",
    "corner_contraction": "contracts boundary vertices too (a corner cuts the domain)",
    "keep_one": "forgets one triangle of the star it contracts",
    "boundary_smoothing": "smooths boundary vertices too",
    "one_based": "names vertices from 1 in its trace",
    "flip23_orientation": "writes the tetrahedra of a 2-3 flip with two vertices swapped",
}


def orient2(p, a, b, c):
    return (p[b][0] - p[a][0]) * (p[c][1] - p[a][1]) - (p[b][1] - p[a][1]) * (p[c][0] - p[a][0])


def orient3(p, a, b, c, d):
    return float(np.linalg.det(np.array([p[b] - p[a], p[c] - p[a], p[d] - p[a]])))


def quality2(p, t):
    """Freitag's triangle quality (1 equilateral, <= 0 degenerate or inverted)."""
    a, b, c = (p[v] for v in t)
    area = 0.5 * ((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]))
    s = ((a - b) ** 2).sum() + ((b - c) ** 2).sum() + ((c - a) ** 2).sum()
    return 4 * np.sqrt(3) * area / s


class ToyRemesher:
    """Triangles (dim 2) or tetrahedra (dim 3) in two spaces; every kept operation goes to
    `writer` (a revmesh.TraceWriter over the start mesh)."""

    def __init__(self, points, cells, writer, bugs=()):
        self.world = [np.array(p, dtype=float) for p in points]
        self.material = [np.array(p, dtype=float) for p in points]
        self.cells = [tuple(int(v) for v in c) for c in cells]
        self.dim = len(self.cells[0]) - 1
        self.writer = writer
        self.bugs = set(bugs)
        unknown = self.bugs - set(BUGS)
        if unknown:
            raise ValueError("unknown bugs: %s" % ", ".join(sorted(unknown)))
        self.bug_lines = []  # trace lines (1-based, the header is line 1) of buggy operations

    # ---- bookkeeping ---------------------------------------------------------------

    def _line(self, buggy):
        if buggy:
            self.bug_lines.append(len(self.writer.lines) + 1)

    def _ids(self, element):
        return [v + 1 for v in element] if "one_based" in self.bugs else list(element)

    def boundary_vertices(self):
        count = {}
        for c in self.cells:
            for i in range(len(c)):
                f = tuple(sorted(c[:i] + c[i + 1 :]))
                count[f] = count.get(f, 0) + 1
        return {v for f, n in count.items() if n == 1 for v in f}

    def star(self, v):
        return [c for c in self.cells if v in c]

    def worst(self):
        return min(quality2(self.world, c) for c in self.cells)

    def _replace(self, removed, added):
        for c in removed:
            self.cells.remove(c)
        self.cells.extend(added)

    # ---- 2D operations -------------------------------------------------------------

    def quality(self, t):
        q = quality2(self.world, t)
        return abs(q) if "no_convexity" in self.bugs else q  # the bug: unsigned areas

    def flip(self, a, b, force=False):
        """Flips edge a-b if its quad is convex in both spaces and the worst world
        quality improves (with `force`, whatever the quality). True if kept."""
        t1 = next((c for c in self.cells if (a, b) in zip(c, c[1:] + c[:1])), None)
        t2 = next((c for c in self.cells if (b, a) in zip(c, c[1:] + c[:1])), None)
        if t1 is None or t2 is None:
            return False
        c = next(v for v in t1 if v not in (a, b))
        d = next(v for v in t2 if v not in (a, b))
        new = [(a, d, c), (d, b, c)]
        convex = all(orient2(P, *t) > 0 for P in (self.world, self.material) for t in new)
        if not convex and "no_convexity" not in self.bugs:
            return False
        if not force and min(self.quality(t) for t in new) <= min(
            self.quality(t) for t in (t1, t2)
        ):
            return False
        written = [t[::-1] for t in new] if "clockwise" in self.bugs else new
        self._line(not convex or "clockwise" in self.bugs or "one_based" in self.bugs)
        self.writer.flip(remove=[self._ids(t1), self._ids(t2)], add=[self._ids(t) for t in written])
        self._replace([t1, t2], new)
        return True

    def contract(self, g, k, force=False):
        """Merges vertex g into its neighbour k (a half-edge collapse), if g is interior
        and every new triangle is positive in both spaces and better than the worst of
        the star."""
        star = self.star(g)
        if not any(k in c for c in star):
            return False
        boundary = g in self.boundary_vertices()
        if boundary and "corner_contraction" not in self.bugs:
            return False
        new = [tuple(k if v == g else v for v in c) for c in star if k not in c]
        if not new:
            return False
        if not all(orient2(P, *t) > 0 for P in (self.world, self.material) for t in new):
            return False
        if not force and min(self.quality(t) for t in new) <= min(self.quality(t) for t in star):
            return False
        removed = star[:-1] if "keep_one" in self.bugs else star
        self._line(boundary or "keep_one" in self.bugs or "one_based" in self.bugs)
        self.writer.contraction(remove=[self._ids(c) for c in removed], add=[self._ids(t) for t in new])
        self._replace(star, new)
        return True

    def _material_at(self, star, w):
        """The material position of world point w: barycentric interpolation through the
        world triangle of the star that contains it (None if none does)."""
        for a, b, c in star:
            T = np.column_stack([self.world[b] - self.world[a], self.world[c] - self.world[a]])
            l1, l2 = np.linalg.solve(T, w - self.world[a])
            if min(l1, l2, 1 - l1 - l2) >= 0:
                m = self.material
                return m[a] + l1 * (m[b] - m[a]) + l2 * (m[c] - m[a])
        return None

    def smooth(self, v, force=False):
        """Moves v towards the average of its neighbours (world; material by barycentric
        interpolation) if its star stays positive and its worst quality improves."""
        boundary = v in self.boundary_vertices()
        if boundary and "boundary_smoothing" not in self.bugs:
            return False
        star = self.star(v)
        ring = sorted({u for c in star for u in c if u != v})
        target = np.mean([self.world[u] for u in ring], axis=0)
        material = self._material_at(star, target)
        if material is None:
            material = self.material[v]
        before = min(quality2(self.world, c) for c in star)
        old = self.world[v], self.material[v]
        self.world[v], self.material[v] = target, material
        after = min(quality2(self.world, c) for c in star)
        positive = all(orient2(P, *c) > 0 for P in (self.world, self.material) for c in star)
        if not (positive and (force or after > before)):
            self.world[v], self.material[v] = old
            return False
        self._line(boundary or "one_based" in self.bugs)
        self.writer.smoothing({self._ids([v])[0]: (self.world[v], self.material[v])})
        return True

    # ---- 3D ------------------------------------------------------------------------

    def flip23(self, t1, t2):
        """2-3 flip of two tetrahedra sharing a face, if the three new ones are positive
        in both spaces."""
        face = [v for v in t1 if v in t2]
        p = next(v for v in t1 if v not in face)
        q = next(v for v in t2 if v not in face)
        # t1 = (face..., p) up to an even permutation: orient its face so that p is above.
        a, b, c = face
        if orient3(self.world, a, b, c, p) < 0:
            a, b = b, a
        new = [(a, b, q, p), (b, c, q, p), (c, a, q, p)]
        if not all(orient3(P, *t) > 0 for P in (self.world, self.material) for t in new):
            return False
        written = [(t[1], t[0], t[2], t[3]) for t in new] if "flip23_orientation" in self.bugs else new
        self._line("flip23_orientation" in self.bugs or "one_based" in self.bugs)
        self.writer.flip23(remove=[self._ids(t1), self._ids(t2)], add=[self._ids(t) for t in written])
        self._replace([t1, t2], new)
        return True

    # ---- a step ----------------------------------------------------------------------

    def deform(self, f):
        """world = f(material) for every vertex; one `deform` line."""
        moved = {}
        for v, m in enumerate(self.material):
            w = np.asarray(f(m), dtype=float)
            if not np.array_equal(w, self.world[v]):
                self.world[v] = w
                moved[self._ids([v])[0]] = w
        if moved:
            self.writer.deform(moved)

    def improve(self, threshold=0.5):
        """One pass over the bad triangles: flip an edge, else contract one, then
        smooth the vertices of bad triangles. Returns the number of operations kept."""
        kept = 0
        for c in [c for c in self.cells if quality2(self.world, c) < threshold]:
            if c not in self.cells:
                continue
            edges = [(c[i], c[(i + 1) % 3]) for i in range(3)]
            if any(self.flip(a, b) for a, b in edges):
                kept += 1
            elif any(self.contract(a, b) or self.contract(b, a) for a, b in edges):
                kept += 1
        for v in sorted({v for c in self.cells for v in c}):
            if any(quality2(self.world, c) < threshold for c in self.star(v)):
                kept += self.smooth(v)
        return kept


def stretched_grid_demo(bugs=(), steps=4, n=4):
    """A grid of the unit square stretched to 1.8 x along x: returns the remesher, its
    start mesh and the verdict of replay after each step."""
    points, cells = revmesh.generate("grid", 2, n)
    writer = revmesh.TraceWriter(None, points, cells)
    r = ToyRemesher(points, cells, writer, bugs)
    verdicts = []
    for k in range(1, steps + 1):
        s = 1 + 0.8 * k / steps
        r.deform(lambda X: np.array([X[0] * s, X[1] / s]))
        r.improve()
        verdicts.append(revmesh.replay(points, cells, writer))
        if not verdicts[-1]["valid"]:
            break
    return r, points, cells, verdicts


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--bug", choices=sorted(BUGS), action="append", default=[])
    args = parser.parse_args()
    r, points, cells, verdicts = stretched_grid_demo(args.bug)
    for k, v in enumerate(verdicts, 1):
        if v["valid"]:
            print("step %d: %d trace lines, all valid" % (k, v["lines"]))
        else:
            f = v["first_failure"]
            print("step %d: line %d (%s): %s %s: %s" % (k, f["line"], f["op"], f["invariant"], f["kind"], f["message"]))
            if f.get("hint"):
                print("  hint:", f["hint"])
            return 1
    final = revmesh.check(np.array(r.world), np.array(r.cells), np.array(r.material))
    print("final mesh: %d triangles, valid: %s, worst quality %.3g" % (final["elements"], final["valid"], final["quality"]["worst"]))
    return 0


if __name__ == "__main__":
    sys.exit(main())
