"""TraceWriter: a trace of your own remesher's operations, in revmesh's format.

Instrumenting a remesher takes one call per kept operation::

    with revmesh.TraceWriter("run.jsonl", points, cells) as w:
        ...
        w.flip(remove=[t0, t1], add=[n0, n1])
        v = w.insertion(remove=cavity, add=fan, world=p, material=q)
        ...
    revmesh.replay(points, cells, "run.jsonl")

Given the start mesh, the writer writes the header line that ties the trace to it,
names each removed element with the orientation the mesh stores (pass its vertices in
any order), gives new vertices their ids (the next free slot, unless you pass ``id``)
and forgets vertices left in no element, as replay does. Added elements are written as
you give them: their orientation is what replay judges. Without the start mesh it writes
what it is given, and new vertices need an ``id``.

The file appears when the writer is closed (it is written under a temporary name and
renamed); ``lines`` holds every line so far, which :func:`revmesh.replay` also takes.
"""

import json
import math
import os

import numpy as np

_OPS_2D = ("flip",)
_OPS_3D = ("flip23", "flip32", "flip22", "flip44", "edge_removal", "multi_face_removal")


class TraceWriter:
    """Writes a revmesh trace (docs/trace-format.md), one line per operation.

    ``points``, ``cells`` and ``rest`` are the start mesh (as for :func:`revmesh.check`);
    ``path`` is where the trace goes (``None``: only ``lines``).
    """

    def __init__(self, path, points=None, cells=None, rest=None):
        self.path = None if path is None else os.fspath(path)
        self.lines = []
        self._tmp = None
        self._file = None
        self.dim = None
        self._elements = None  # sorted vertex tuple -> the stored tuple
        self._slots = 0
        self._alive = set()
        self._use = {}  # vertex -> number of elements holding it
        if points is not None or cells is not None:
            if points is None or cells is None:
                raise ValueError("give both points and cells, or neither")
            from . import trace_start

            points = np.asarray(points)
            cells = np.asarray(cells)
            self.dim = cells.shape[1] - 1
            self._slots = len(points)
            self._alive = set(range(self._slots))
            self._elements = {}
            for c in cells.tolist():
                self._store(tuple(int(v) for v in c))
            header = trace_start(points, cells, rest)["header"]
        if self.path is not None:
            self._tmp = "%s.tmp.%d" % (self.path, os.getpid())
            self._file = open(self._tmp, "w", encoding="utf-8")
        if self._elements is not None:
            self._emit(header)

    # ---- the file ------------------------------------------------------------------

    def close(self):
        """Finishes the file: renames it into place."""
        if self._file is not None:
            self._file.close()
            self._file = None
            os.replace(self._tmp, self.path)

    def abandon(self):
        """Closes and removes the temporary file: no trace is written."""
        if self._file is not None:
            self._file.close()
            self._file = None
            os.unlink(self._tmp)

    def __enter__(self):
        return self

    def __exit__(self, exc_type, exc, tb):
        # A trace up to an exception is still a record of what happened: keep it.
        self.close()
        return False

    def _emit(self, text):
        self.lines.append(text)
        if self._file is not None:
            self._file.write(text + "\n")

    # ---- the mesh it follows -------------------------------------------------------

    def _store(self, element):
        self._elements[tuple(sorted(element))] = element
        for v in element:
            self._use[v] = self._use.get(v, 0) + 1

    def _ids(self, element, what):
        ids = [int(v) for v in element]
        if any(v != e for v, e in zip(ids, element)):
            raise ValueError("%s: vertex ids must be integers: %r" % (what, element))
        if self.dim is not None and len(ids) != self.dim + 1:
            raise ValueError(
                "%s: an element has %d vertex ids in %dD, not %d: %r"
                % (what, self.dim + 1, self.dim, len(ids), element)
            )
        return ids

    def _point(self, p, what):
        xs = [float(x) for x in np.asarray(p, dtype=float).ravel()]
        if not all(math.isfinite(x) for x in xs):
            raise ValueError("%s: coordinates must be finite: %r" % (what, p))
        d = self.dim if self.dim is not None else len(xs)
        if len(xs) == 3 and d == 2:
            if xs[2] != 0:
                raise ValueError("%s: a 2D position's z must be exactly 0: %r" % (what, p))
            xs = xs[:2]
        if len(xs) != d:
            raise ValueError("%s: expected %d coordinates: %r" % (what, d, p))
        return xs

    def _removed(self, remove):
        out = []
        for element in remove:
            ids = self._ids(element, "remove")
            if self._elements is not None:
                stored = self._elements.get(tuple(sorted(ids)))
                if stored is not None:
                    ids = list(stored)
            out.append(ids)
        return out

    def _apply(self, removed, added, new_ids):
        if self._elements is None:
            return
        touched = set()
        for element in removed:
            key = tuple(sorted(element))
            if key in self._elements:
                del self._elements[key]
                for v in element:
                    self._use[v] -= 1
                    touched.add(v)
        for v in new_ids:
            self._alive.add(v)
            self._slots = max(self._slots, v + 1)
        for element in added:
            self._store(tuple(element))
        for v in touched:  # left in no element: it dies, as in replay
            if self._use.get(v, 0) == 0:
                self._alive.discard(v)

    def _moved(self, moved, world_only=False):
        """``moved``: a dict {id: position} or a list of (id, position) pairs; a position
        is a world point (``world_only``) or a pair (world, material), either None to
        leave it unchanged, or a dict with "world" and / or "material"."""
        out = []
        for v, pos in moved.items() if isinstance(moved, dict) else moved:
            v = int(v)
            record = {"id": v}
            if world_only:
                record["world"] = self._point(pos, "moved[%d]" % v)
            else:
                w, m = (pos.get("world"), pos.get("material")) if isinstance(pos, dict) else pos
                if w is not None:
                    record["world"] = self._point(w, "moved[%d].world" % v)
                if m is not None:
                    record["material"] = self._point(m, "moved[%d].material" % v)
            out.append(record)
        return out

    def operation(self, op, remove=(), add=(), new_vertices=(), moved=None):
        """Writes one line: the generic form behind the named methods.

        ``new_vertices`` is a list of ``(id_or_None, world, material)``; ``moved`` maps a
        vertex id to ``(world, material)`` (either may be None: unchanged). Returns the
        ids of the new vertices.
        """
        removed = self._removed(remove)
        added = [self._ids(e, "add") for e in add]
        line = {"op": op, "remove": removed, "add": added}
        ids = []
        if new_vertices:
            records = []
            for vid, world, material in new_vertices:
                if vid is None:
                    if self._elements is None:
                        raise ValueError("without the start mesh, a new vertex needs an id")
                    vid = self._slots + len(ids)
                vid = int(vid)
                ids.append(vid)
                records.append(
                    {
                        "id": vid,
                        "world": self._point(world, "new vertex %d world" % vid),
                        "material": self._point(material, "new vertex %d material" % vid),
                    }
                )
            line["new_vertices"] = records
        if moved:
            line["moved"] = self._moved(moved)
        self._emit(json.dumps(line, separators=(",", ":"), allow_nan=False))
        self._apply(removed, added, ids)
        return ids

    # ---- one method per operation --------------------------------------------------

    def flip(self, remove, add):
        """2D edge flip: the two triangles on an edge -> the two on the other diagonal."""
        self.operation("flip", remove, add)

    def flip23(self, remove, add):
        """3D 2-3 flip: two tetrahedra on a face -> three around the apexes' edge."""
        self.operation("flip23", remove, add)

    def flip32(self, remove, add):
        """3D 3-2 flip: three tetrahedra around an edge -> two on a face."""
        self.operation("flip32", remove, add)

    def flip22(self, remove, add):
        """3D 2-2 flip of two tetrahedra on exactly coplanar faces."""
        self.operation("flip22", remove, add)

    def flip44(self, remove, add):
        """3D 4-4 flip: four tetrahedra around an edge -> four around another."""
        self.operation("flip44", remove, add)

    def edge_removal(self, remove, add):
        """3D edge removal: the n tetrahedra around an edge -> 2n - 4 without it."""
        self.operation("edge_removal", remove, add)

    def multi_face_removal(self, remove, add):
        """3D multi-face removal: 2m tetrahedra -> m + 2 around a new edge."""
        self.operation("multi_face_removal", remove, add)

    def contraction(self, remove, add, moved=None):
        """Edge contraction: the removed vertex's star -> the same with it replaced by a
        kept neighbour; ``moved`` as in :meth:`operation` (e.g. the smoothing after it)."""
        self.operation("contraction", remove, add, moved=moved)

    def insertion(self, remove, add, world, material, id=None, moved=None):
        """Vertex insertion into a cavity; returns the new vertex's id."""
        return self.operation("insertion", remove, add, [(id, world, material)], moved)[0]

    def smoothing(self, moved):
        """Vertex smoothing: ``moved`` maps ids to ``(world, material)``."""
        self.operation("smoothing", moved=moved)

    def deform(self, moved):
        """A deformation step: world positions only. ``moved`` maps ids to world
        positions (a dict or (id, position) pairs), or is an n x D array of every
        vertex's world position (every row is written)."""
        if isinstance(moved, np.ndarray):
            moved = {i: moved[i] for i in range(len(moved))}
        records = self._moved(moved, world_only=True)
        line = {"op": "deform", "remove": [], "add": [], "moved": records}
        self._emit(json.dumps(line, separators=(",", ":"), allow_nan=False))
