#!/usr/bin/env bash
# Agreement of `revmesh check --json` with an independent exact checker
# (scripts/independent_check.py: meshio + fractions.Fraction, nothing from revmesh).
#   tests/interop/check_agreement.sh REVMESH WORKDIR
# Meshes: gmsh (2D rectangle, disk, L-shape, a clockwise rectangle; 3D box, sphere,
# cylinder; .msh 2.2 and 4.1, one Medit), TetGen (-pq on a box .poly), and small hand-made
# ASCII files (written below): near-degenerate triangles/tets whose double-precision
# orientation is wrong, an inverted element, a facet in three elements, tets meeting only
# at an edge, triangles meeting only at a vertex, a repeated vertex id, a NaN coordinate
# and a node id out of range. For each case the exit codes of both checkers are asserted,
# their orientation and manifold counts compared, and where a violation is expected, that
# revmesh reports it naming the offending element (or vertex) id.
# Prints one line per case and `N passed, M failed`; exits 1 on any failure.
set -uo pipefail
[ $# -eq 2 ] || { echo "usage: $0 REVMESH WORKDIR" >&2; exit 2; }
REVMESH=$(realpath "$1")
WORK=$2
HERE=$(cd "$(dirname "$0")" && pwd)
CHECKER=$HERE/../../scripts/independent_check.py
PY=/usr/bin/python3
mkdir -p "$WORK" && cd "$WORK" || exit 2
rm -f ./*.msh ./*.mesh ./*.json ./*.err ./*.node ./*.ele ./*.face ./*.edge ./*.poly

passed=0
failed=0
ok() { echo "PASS $1: $2"; passed=$((passed + 1)); }
ko() { echo "FAIL $1: $2"; failed=$((failed + 1)); }

# compare NAME REV_JSON IND_JSON [EXPECT...]: counts of both checkers must agree; each
# EXPECT is KIND:elements=ID or KIND:vertices=ID (revmesh must report a KIND violation whose
# element/vertex list holds ID and whose message names ID; elements are named as the file
# names them: gmsh tags, 1-based Medit numbers), or orient=P,N,D (the exact
# orientation counts, known analytically). Prints a summary, exits 1 on disagreement.
compare() {
  $PY - "$@" <<'PYEOF'
import json, re, sys
name, rev_path, ind_path, *expects = sys.argv[1:]
rev, ind = json.load(open(rev_path)), json.load(open(ind_path))
vc = rev["violation_counts"]
ro = rev["orientation"]["world"]
ours = {
    "dimension": rev["dimension"], "vertices": rev["vertices"], "elements": rev["elements"],
    "positive": ro["positive"], "negative": ro["negative"], "degenerate": ro["degenerate"],
    "repeated_vertex": vc.get("repeated_vertex", 0),
    "facets_in_more_than_2": sum(n for k, n in vc.items() if re.fullmatch(r"facet_in_\d+_elements", k)),
    "facets_same_orientation": vc.get("facet_orientation", 0),
    "boundary_ridges": vc.get("boundary_not_closed", 0),
}
io = ind["orientation"]
theirs = {
    "dimension": ind["dimension"], "vertices": ind["vertices"], "elements": ind["elements"],
    "positive": io["positive"], "negative": io["negative"], "degenerate": io["degenerate"],
    "repeated_vertex": ind["repeated_vertex"],
    "facets_in_more_than_2": ind["facets_in_more_than_2"],
    "facets_same_orientation": ind["facets_same_orientation"],
    # revmesh's boundary_not_closed covers both ways a boundary ridge can be wrong
    "boundary_ridges": ind["boundary_ridges_not_in_2"] + ind["boundary_ridges_same_orientation"],
}
errors = [f"{k}: revmesh {ours[k]} vs independent {theirs[k]}" for k in ours if ours[k] != theirs[k]]
for e in expects:
    if e.startswith("orient="):
        want = [int(x) for x in e[7:].split(",")]
        got = [ro["positive"], ro["negative"], ro["degenerate"]]
        if got != want:
            errors.append(f"orientation {got}, exact answer {want}")
        continue
    kind, spec = e.split(":")
    field, ident = spec.split("=")
    if kind not in vc:
        errors.append(f"no {kind} violation reported (kinds: {sorted(vc)})")
        continue
    hits = [v for v in rev["violations"] if v["kind"] == kind and int(ident) in v[field]]
    if not hits:
        errors.append(f"no {kind} violation lists {field} {ident}")
    elif not any(re.search(rf"(?<![\d.]){ident}(?![\d.])", v["message"]) for v in hits):
        errors.append(f"{kind} message does not name {ident}: {hits[0]['message']!r}")
if errors:
    print("; ".join(errors))
    sys.exit(1)
kinds = ",".join(f"{k}={n}" for k, n in vc.items()) or "none"
print(f"{rev['dimension']}D {rev['elements']} elements, orientation +{ro['positive']}/-{ro['negative']}"
      f"/0:{ro['degenerate']}, violations {kinds}; independent checker agrees")
PYEOF
}

# check NAME FILE EXIT [EXPECT...]: both checkers must exit EXIT and agree (see compare).
check() {
  local name=$1 file=$2 want=$3 rc irc msg
  shift 3
  "$REVMESH" check --json "$file" >"$name.rev.json" 2>"$name.rev.err"
  rc=$?
  $PY "$CHECKER" "$file" >"$name.ind.json" 2>"$name.ind.err"
  irc=$?
  if [ "$rc" != "$want" ] || [ "$irc" != "$want" ]; then
    ko "$name" "exit codes revmesh $rc, independent $irc, expected $want ($(head -c 300 "$name.rev.err"))"
  elif msg=$(compare "$name" "$name.rev.json" "$name.ind.json" "$@"); then
    ok "$name" "exit $rc; $msg"
  else
    ko "$name" "$msg"
  fi
}

# unreadable NAME FILE [PATTERN]: revmesh must exit 2 with a one-line stderr message naming
# FILE (and matching the extended regex PATTERN) and print the JSON error object; the
# independent checker must exit 2 too.
unreadable() {
  local name=$1 file=$2 pattern=${3:-} rc irc lines
  "$REVMESH" check --json "$file" >"$name.rev.json" 2>"$name.rev.err"
  rc=$?
  $PY "$CHECKER" "$file" >"$name.ind.json" 2>"$name.ind.err"
  irc=$?
  lines=$(wc -l <"$name.rev.err")
  if [ "$rc" != 2 ] || [ "$irc" != 2 ]; then
    ko "$name" "exit codes revmesh $rc, independent $irc, expected 2"
  elif [ "$lines" != 1 ] || ! grep -qF "$file" "$name.rev.err"; then
    ko "$name" "expected one stderr line naming $file, got $lines: $(head -c 300 "$name.rev.err")"
  elif [ -n "$pattern" ] && ! grep -qE "$pattern" "$name.rev.err"; then
    ko "$name" "message does not match /$pattern/: $(cat "$name.rev.err")"
  elif ! $PY -c "
import json, sys
j = json.load(open(sys.argv[1]))
sys.exit(not (j['exit_code'] == 2 and j['valid'] is False and j['error']['kind'] == 'unreadable'
              and sys.argv[2] in j['error']['message']))" "$name.rev.json" "$file"; then
    ko "$name" "exit 2 without the JSON error object on stdout: $(head -c 200 "$name.rev.json")"
  else
    ok "$name" "exit 2: $(cat "$name.rev.err")"
  fi
}

command -v gmsh >/dev/null || { ko setup "gmsh not installed"; echo "$passed passed, $failed failed"; exit 1; }
command -v tetgen >/dev/null || { ko setup "tetgen not installed"; echo "$passed passed, $failed failed"; exit 1; }

# ---- gmsh -----------------------------------------------------------------------------
for g in rect disk lshape; do
  for fmt in msh22 msh41; do
    gmsh -2 -clmax 0.05 -format $fmt "$HERE/$g.geo" -o "gmsh_${g}_$fmt.msh" >"gmsh_${g}_$fmt.log" 2>&1 ||
      { ko "gmsh_${g}_$fmt" "gmsh failed"; continue; }
    check "gmsh_${g}_$fmt" "gmsh_${g}_$fmt.msh" 0
  done
done
# The same rectangle bounded by a clockwise curve loop: gmsh writes clockwise triangles.
sed 's/Curve Loop(1) = {1, 2, 3, 4};/Curve Loop(1) = {-4, -3, -2, -1};/' "$HERE/rect.geo" >rect_cw.geo
# revmesh names the first inverted triangle by its gmsh tag (after the boundary lines).
if gmsh -2 -clmax 0.2 -format msh22 rect_cw.geo -o gmsh_rect_cw.msh >gmsh_rect_cw.log 2>&1; then
  tag=$(awk '/^\$Elements/ {on = 1; getline; next} on && $2 == 2 {print $1; exit}' gmsh_rect_cw.msh)
  check gmsh_rect_cw gmsh_rect_cw.msh 1 "inverted_world:elements=$tag"
fi
for g in box sphere cylinder; do
  for fmt in msh22 msh41; do
    gmsh -3 -clmax 0.15 -format $fmt "$HERE/$g.geo" -o "gmsh_${g}_$fmt.msh" >"gmsh_${g}_$fmt.log" 2>&1 ||
      { ko "gmsh_${g}_$fmt" "gmsh failed"; continue; }
    check "gmsh_${g}_$fmt" "gmsh_${g}_$fmt.msh" 0
  done
done
gmsh -3 -clmax 0.2 -format mesh "$HERE/box.geo" -o gmsh_box.mesh >gmsh_box_medit.log 2>&1 &&
  check gmsh_box_medit gmsh_box.mesh 0

# ---- TetGen ---------------------------------------------------------------------------
cp "$HERE/box.poly" tetgen_box.poly
if tetgen -pqa0.0005 tetgen_box.poly >tetgen_box.log 2>&1; then
  check tetgen_box tetgen_box.1.ele 0
else
  ko tetgen_box "tetgen failed: $(tail -1 tetgen_box.log)"
fi

# ---- revmesh's own generator and writers ------------------------------------------------
for kind in rect box; do
  for ext in msh mesh; do
    if "$REVMESH" generate $kind -o "generated_$kind.$ext" >/dev/null 2>"generated_$kind.$ext.err"; then
      check "generated_${kind}_$ext" "generated_$kind.$ext" 0
    else
      ko "generated_${kind}_$ext" "revmesh generate failed: $(head -c 200 "generated_$kind.$ext.err")"
    fi
  done
done

# ---- hand-made meshes -----------------------------------------------------------------
# Writes the files and prints, for the near-degenerate ones, how many orientations naive
# double-precision arithmetic gets wrong (must be > 0, or the case would prove nothing).
$PY - >handmade.log <<'PYEOF' || ko handmade "generator failed: $(tail -1 handmade.log)"
from fractions import Fraction
from itertools import permutations

def write_msh22(path, pts, cells, dim, raw_nodes=None):
    """gmsh 2.2 ASCII; node tags 1..n; element type 2 (triangle) or 4 (tet)."""
    t = 2 if dim == 2 else 4
    with open(path, "w") as f:
        f.write("$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n%d\n" % len(pts))
        for i, p in enumerate(pts):
            q = list(p) + [0.0] * (3 - len(p))
            f.write("%d %s\n" % (i + 1, " ".join((raw_nodes or {}).get((i, k), repr(float(x)))
                                               for k, x in enumerate(q))))
        f.write("$EndNodes\n$Elements\n%d\n" % len(cells))
        for e, c in enumerate(cells):
            f.write("%d %d 2 0 1 %s\n" % (e + 1, t, " ".join(str(v + 1) for v in c)))
        f.write("$EndElements\n")

def write_medit(path, pts, cells, dim, raw_nodes=None):
    """Medit .mesh ASCII; 1-based vertex ids."""
    with open(path, "w") as f:
        f.write("MeshVersionFormatted 2\nDimension %d\nVertices\n%d\n" % (dim, len(pts)))
        for i, p in enumerate(pts):
            f.write(" ".join((raw_nodes or {}).get((i, k), repr(float(x)))
                             for k, x in enumerate(p)) + " 0\n")
        f.write("%s\n%d\n" % ("Triangles" if dim == 2 else "Tetrahedra", len(cells)))
        for c in cells:
            f.write(" ".join(str(v + 1) for v in c) + " 0\n")
        f.write("End\n")

def det(p):
    """det[p1 - p0, p2 - p0 (, p3 - p0)] in whatever arithmetic the coordinates carry."""
    a = p[0]
    m = [[q[k] - a[k] for k in range(len(a))] for q in p[1:]]
    if len(a) == 2:
        return m[0][0] * m[1][1] - m[0][1] * m[1][0]
    return (m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
            - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]))

def orient(p):  # exact: doubles convert to Fractions without rounding
    return det([[Fraction(x) for x in q] for q in p])

def naive(p):  # plain doubles, rounding at every step
    return det(p)

def sign(x):
    return (x > 0) - (x < 0)

def positive(pts, cells):
    """Reorder each cell so that it is positively oriented (exactly)."""
    out = []
    for c in cells:
        c = list(c)
        if orient([pts[v] for v in c]) < 0:
            c[0], c[1] = c[1], c[0]
        out.append(c)
    return out

def grid2d(n):
    pts = [(i / n, j / n) for j in range(n + 1) for i in range(n + 1)]
    v = lambda i, j: j * (n + 1) + i
    cells = []
    for j in range(n):
        for i in range(n):
            cells += [[v(i, j), v(i + 1, j), v(i + 1, j + 1)], [v(i, j), v(i + 1, j + 1), v(i, j + 1)]]
    return pts, cells

def grid3d(n):
    """n^3 cubes, each cut into 6 Kuhn tets along its main diagonal."""
    pts = [(i / n, j / n, k / n) for k in range(n + 1) for j in range(n + 1) for i in range(n + 1)]
    v = lambda i, j, k: (k * (n + 1) + j) * (n + 1) + i
    cells = []
    for k in range(n):
        for j in range(n):
            for i in range(n):
                for perm in permutations(range(3)):
                    x, path = [i, j, k], [v(i, j, k)]
                    for axis in perm:
                        x[axis] += 1
                        path.append(v(*x))
                    cells.append(path)
    return pts, positive(pts, cells)

u = 2.0 ** -53
# Near-degenerate triangles: a = (0.5 + i u, 0.5 + j u) against the line through (12,12),
# (24,24); exactly positive iff j > i, degenerate iff i == j. Each triangle has its own
# three vertices, so the mesh is a set of disjoint (overlapping) triangles.
N = 16
for dim in (2, 3):
    pts, cells, wrong = [], [], 0
    for i in range(N):
        for j in range(N):
            if dim == 2:
                tri = [(0.5 + i * u, 0.5 + j * u), (12.0, 12.0), (24.0, 24.0)]
            else:  # same triangle in z = 0 and an apex above it: same sign as in 2D
                tri = [(0.5 + i * u, 0.5 + j * u, 0.0), (12.0, 12.0, 0.0), (24.0, 24.0, 0.0),
                       (0.3, 0.7, 1.0)]
            assert sign(orient(tri)) == sign(j - i)
            wrong += sign(naive(tri)) != sign(j - i)
            cells.append(list(range(len(pts), len(pts) + len(tri))))
            pts += tri
    (write_msh22 if dim == 2 else write_medit)("near%dd.%s" % (dim, "msh" if dim == 2 else "mesh"),
                                              pts, cells, dim)
    print("near%dd: %d of %d orientations wrong in naive double arithmetic" % (dim, wrong, len(cells)))

# Inverted element in an otherwise valid mesh.
pts, cells = grid2d(4)
cells[7] = [cells[7][1], cells[7][0], cells[7][2]]
write_msh22("inverted2d.msh", pts, cells, 2)
pts, cells = grid3d(2)
cells[13] = [cells[13][1], cells[13][0], cells[13][2], cells[13][3]]
write_medit("inverted3d.mesh", pts, cells, 3)

# A facet in three elements (two of them overlapping).
pts = [(0, 0), (1, 0), (0.5, 1), (0.5, -1), (0.3, 2)]
write_msh22("facet3_2d.msh", pts, positive(pts, [[0, 1, 2], [0, 1, 3], [0, 1, 4]]), 2)
pts = [(0, 0, 0), (1, 0, 0), (0, 1, 0), (0.2, 0.2, 1), (0.2, 0.2, -1), (0.3, 0.1, 2)]
write_msh22("facet3_3d.msh", pts, positive(pts, [[0, 1, 2, 3], [0, 1, 2, 4], [0, 1, 2, 5]]), 3)

# Two tets meeting only at the edge 0-1; two triangles meeting only at vertex 0.
pts = [(0, 0, 0), (0, 0, 1), (1, 0, 0), (1, 1, 0), (-1, 0, 0), (-1, -1, 0)]
write_medit("edge_only.mesh", pts, positive(pts, [[0, 1, 2, 3], [0, 1, 4, 5]]), 3)
pts = [(0, 0), (1, 0), (1, 1), (-1, 0), (-1, -1)]
write_msh22("vertex_only.msh", pts, positive(pts, [[0, 1, 2], [0, 3, 4]]), 2)

# A repeated vertex id: element 5 of a grid, and an extra tet appended to a grid.
pts, cells = grid2d(3)
cells[5] = [cells[5][0], cells[5][1], cells[5][1]]
write_msh22("repeated2d.msh", pts, cells, 2)
pts, cells = grid3d(1)
cells.append([0, 1, 2, 2])
write_medit("repeated3d.mesh", pts, cells, 3)

# A NaN coordinate (vertex 4, 0-based); a node id out of range (element 3 names node 99).
pts, cells = grid2d(2)
write_msh22("nan2d.msh", pts, cells, 2, raw_nodes={(4, 1): "nan"})
pts, cells = grid3d(1)
write_medit("nan3d.mesh", pts, cells, 3, raw_nodes={(4, 0): "NaN"})
pts, cells = grid2d(2)
cells[3] = [cells[3][0], cells[3][1], 98]
write_msh22("badid2d.msh", pts, cells, 2)
pts, cells = grid3d(1)
cells[3] = [cells[3][0], cells[3][1], cells[3][2], 98]
write_medit("badid3d.mesh", pts, cells, 3)
PYEOF

for d in 2 3; do
  if grep -q "^near${d}d: [1-9]" handmade.log; then
    ok "near${d}d_naive" "$(grep "^near${d}d:" handmade.log)"
  else
    ko "near${d}d_naive" "naive arithmetic gets every orientation right: $(grep "^near${d}d:" handmade.log)"
  fi
done
# 256 disjoint triangles/tets: 120 positive (j > i), 120 negative, 16 degenerate (i == j).
check near2d near2d.msh 1 orient=120,120,16 inverted_world:elements=17 degenerate_world:elements=1
check near3d near3d.mesh 1 orient=120,120,16 inverted_world:elements=17 degenerate_world:elements=1
check inverted2d inverted2d.msh 1 orient=31,1,0 inverted_world:elements=8
check inverted3d inverted3d.mesh 1 orient=47,1,0 inverted_world:elements=14
check facet3_2d facet3_2d.msh 1 facet_in_3_elements:elements=3
check facet3_3d facet3_3d.msh 1 facet_in_3_elements:elements=3
check edge_only edge_only.mesh 1 orient=2,0,0 boundary_not_closed:vertices=0 boundary_not_closed:vertices=1 \
  star_not_connected:vertices=0
check vertex_only vertex_only.msh 1 orient=2,0,0 boundary_not_closed:vertices=0 star_not_connected:vertices=0
check repeated2d repeated2d.msh 1 orient=17,0,1 repeated_vertex:elements=6
check repeated3d repeated3d.mesh 1 orient=6,0,1 repeated_vertex:elements=7
# The messages must name the line (node 5 is on line 10 / 9) or the element (tag 4, the
# 4th element of the file; 0-based id 3).
unreadable nan2d nan2d.msh 'nan2d\.msh:10:'
unreadable nan3d nan3d.mesh 'nan3d\.mesh:9:'
unreadable badid2d badid2d.msh 'element 4\b'
unreadable badid3d badid3d.mesh 'element 4\b'

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
