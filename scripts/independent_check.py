#!/usr/bin/python3
"""Independent exact checker for triangle / tetrahedral meshes (cross-checks `revmesh check`).

    /usr/bin/python3 scripts/independent_check.py MESH

Reads MESH with meshio (tetra cells if there are any, else triangle cells; everything else is
ignored), and prints JSON with
  - orientation counts, computed exactly with fractions.Fraction (every double converts
    exactly); 2D uses x, y only. Positive = orient2d > 0 / det[b-a, c-a, d-a] > 0;
  - repeated_vertex: elements naming a vertex twice (counted as degenerate, and left out of
    the facet analysis below);
  - facets_in_more_than_2: facets (edges in 2D, triangles in 3D) lying in > 2 elements;
  - facets_same_orientation: facets in exactly 2 elements that both induce the same
    orientation on the facet (the elements are not consistently oriented);
  - boundary_ridges_not_in_2: ridges (vertices in 2D, edges in 3D) of boundary facets
    (facets in exactly 1 element) that lie in a number of boundary facets other than 2;
  - boundary_ridges_same_orientation: ridges in exactly 2 boundary facets that both induce
    the same orientation on it (the boundary is not consistently oriented there).
Exit 0 if every count of a defect is zero, 1 if not, 2 if the file cannot be read or is
malformed (non-finite coordinate, vertex index out of range).

    /usr/bin/python3 scripts/independent_check.py --measure MESH

prints only the exact total signed measure (sum of the signed areas / volumes of the
elements, det/2 or det/6, as fractions.Fraction) as a Fraction string ("2", "-1/6",
"7/9007199254740992"), exit 0; exit 2 as above if the file cannot be read.
Deliberately uses nothing from the revmesh project.
"""
import contextlib
import io
import json
import math
import sys
import warnings
from collections import Counter, defaultdict
from fractions import Fraction

warnings.filterwarnings("ignore")
import meshio  # noqa: E402

MAX_IDS = 10  # how many offending element ids to list per kind


def die(msg):
    print(f"independent_check: {msg}", file=sys.stderr)
    sys.exit(2)


def orientation(p):
    """Exact sign of orient2d(p0,p1,p2) or orient3d(p0,p1,p2,p3); p: tuples of Fractions."""
    a = p[0]
    if len(p) == 3:
        (bx, by), (cx, cy) = [(q[0] - a[0], q[1] - a[1]) for q in p[1:]]
        det = bx * cy - by * cx
    else:
        b, c, d = [[q[k] - a[k] for k in range(3)] for q in p[1:]]
        det = (b[0] * (c[1] * d[2] - c[2] * d[1])
               - b[1] * (c[0] * d[2] - c[2] * d[0])
               + b[2] * (c[0] * d[1] - c[1] * d[0]))
    return (det > 0) - (det < 0)


def parity(seq):
    """+1 if seq is an even permutation of sorted(seq), -1 if odd (entries distinct)."""
    s, inversions = list(seq), 0
    for i in range(len(s)):
        for j in range(i + 1, len(s)):
            inversions += s[i] > s[j]
    return -1 if inversions % 2 else 1


# Facets of an element with the orientation it induces on them (outward for a positive one).
FACETS = {2: [(0, 1), (1, 2), (2, 0)],
          3: [(1, 2, 3), (0, 3, 2), (0, 1, 3), (0, 2, 1)]}


def signed_measure(p):
    """Exact signed area (2D) / volume (3D) of the simplex p (tuples of Fractions)."""
    a = p[0]
    if len(p) == 3:
        (bx, by), (cx, cy) = [(q[0] - a[0], q[1] - a[1]) for q in p[1:]]
        return (bx * cy - by * cx) / 2
    b, c, d = [[q[k] - a[k] for k in range(3)] for q in p[1:]]
    return (b[0] * (c[1] * d[2] - c[2] * d[1])
            - b[1] * (c[0] * d[2] - c[2] * d[0])
            + b[2] * (c[0] * d[1] - c[1] * d[0])) / 6


def main():
    measure = len(sys.argv) == 3 and sys.argv[1] == "--measure"
    if len(sys.argv) != 2 and not measure:
        die("usage: independent_check.py [--measure] MESH")
    path = sys.argv[-1]
    try:
        if measure:  # meshio prints a blank line for some formats: keep stdout to the number
            with contextlib.redirect_stdout(io.StringIO()):
                mesh = meshio.read(path)
        else:
            mesh = meshio.read(path)
    except Exception as e:  # meshio raises many kinds of exceptions on bad input
        die(f"{path}: cannot read: {type(e).__name__}: {e}")

    tets = [c.data for c in mesh.cells if c.type == "tetra"]
    tris = [c.data for c in mesh.cells if c.type == "triangle"]
    dim = 3 if tets else 2
    blocks = tets if tets else tris
    elements = [tuple(int(v) for v in row) for b in blocks for row in b]
    nv = len(mesh.points)

    for e, el in enumerate(elements):
        for v in el:
            if not 0 <= v < nv:
                die(f"{path}: element {e} names vertex {v}, out of range [0, {nv})")
    for v, p in enumerate(mesh.points):
        for x in p[:dim]:
            if not math.isfinite(float(x)):
                die(f"{path}: vertex {v} has a non-finite coordinate {float(x)!r}")
    used = {v for el in elements for v in el}
    pts = {v: tuple(Fraction(float(x)) for x in mesh.points[v][:dim]) for v in used}
    if measure:
        print(sum((signed_measure([pts[v] for v in el]) for el in elements), Fraction(0)))
        sys.exit(0)

    counts = Counter()
    ids = defaultdict(list)

    def note(kind, example):  # example: an element id, or a ridge's vertex ids
        counts[kind] += 1
        if len(ids[kind]) < MAX_IDS:
            ids[kind].append(example)

    facets = defaultdict(list)  # sorted facet -> [(element, induced parity)]
    for e, el in enumerate(elements):
        s = orientation([pts[v] for v in el])
        note({1: "positive", -1: "negative", 0: "degenerate"}[s], e)
        if len(set(el)) != len(el):
            note("repeated_vertex", e)
            continue
        for f in FACETS[dim]:
            fv = tuple(el[i] for i in f)
            facets[tuple(sorted(fv))].append((e, parity(fv)))

    # ridge -> induced orientations (+1/-1) of the boundary facets containing it. A facet f
    # (sorted, with parity p) induces on the ridge without f[i] the sign p * (-1)^i.
    ridges = defaultdict(list)
    boundary = 0
    for f, inc in facets.items():
        if len(inc) > 2:
            note("facets_in_more_than_2", inc[0][0])
        elif len(inc) == 2 and inc[0][1] == inc[1][1]:
            note("facets_same_orientation", inc[0][0])
        elif len(inc) == 1:
            boundary += 1
            for i in range(len(f)):
                ridges[f[:i] + f[i + 1:]].append(inc[0][1] * (-1) ** i)
    for r, signs in ridges.items():
        kind = ("boundary_ridges_not_in_2" if len(signs) != 2 else
                "boundary_ridges_same_orientation" if signs[0] == signs[1] else None)
        if kind:
            note(kind, list(r))

    defects = ["negative", "degenerate", "repeated_vertex", "facets_in_more_than_2",
               "facets_same_orientation", "boundary_ridges_not_in_2",
               "boundary_ridges_same_orientation"]
    out = {
        "file": path,
        "dimension": dim,
        "vertices": nv,
        "elements": len(elements),
        "orientation": {k: counts[k] for k in ("positive", "negative", "degenerate")},
        "boundary_facets": boundary,
        **{k: counts[k] for k in defects[2:]},
        "valid": not any(counts[k] for k in defects),
        "examples": {k: ids[k] for k in defects if ids[k]},
    }
    print(json.dumps(out, indent=2))
    sys.exit(0 if out["valid"] else 1)


if __name__ == "__main__":
    main()
