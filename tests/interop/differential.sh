#!/usr/bin/env bash
# Differential use of revmesh on real third-party output:
#   tests/interop/differential.sh REVMESH WORKDIR
# Meshes small shapes with gmsh (2D rectangle, disk, L-shape; 3D box, sphere, cylinder:
# tests/interop/*.geo) and TetGen (tests/interop/box.poly, and gmsh surface meshes turned
# into .smesh), improves / refines them with gmsh (-optimize, -optimize_netgen,
# -optimize_ho, -smooth, -refine, several algorithms), TetGen (-r refinement, -q quality
# bounds, -a volume bounds, -Y) and, where python3-netgen is installed, Netgen's
# optimizer and refinement, across tools (gmsh -> TetGen, TetGen -> gmsh, both -> Netgen).
# Every result goes through `revmesh check --json` and scripts/independent_check.py, and
# the exact (Fraction) total signed measure of every result is compared with that of the
# mesh it came from (independent_check.py --measure): a change of domain is reported, never
# a failure (refinement against curved geometry legitimately moves the boundary).
# One line per mesh:
#   PASS|FAIL CHAIN: dimension, elements, VALID|INVALID, violations (with ids), worst
#   quality, min dihedral / min angle, domain equal|DIFFERENT|n/a
#   SKIP CHAIN: a tool failed or is missing (not counted)
#   UNSUPPORTED CHAIN: the tool wrote a file in a format revmesh does not read (e.g. high-order
#   elements, msh 2.0) and revmesh refused it with exit 2 (not counted)
# FAIL means revmesh and the independent checker disagree (exit code, validity, orientation
# or manifold counts), or revmesh cannot read a file of a supported format. An INVALID mesh
# on which both agree is a finding, counted as passed and listed at the end.
# The last line is `N passed, M failed`; exit 1 iff M > 0.
set -uo pipefail
[ $# -eq 2 ] || { echo "usage: $0 REVMESH WORKDIR" >&2; exit 2; }
REVMESH=$(realpath "$1")
WORK=$2
HERE=$(cd "$(dirname "$0")" && pwd)
CHECKER=$(realpath "$HERE/../../scripts/independent_check.py")
PY=/usr/bin/python3
mkdir -p "$WORK" && cd "$WORK" || exit 2
rm -rf ./chains && mkdir chains && cd chains || exit 2
TOP=$PWD  # helpers and measures.txt live here; the TetGen chains run in $TOP/tetgen

passed=0
failed=0
findings=()
notes=()

# ---- helpers (Python, written here so the script is self-contained) --------------------
cat >convert.py <<'PYEOF'
"""Mesh conversions between gmsh .msh and TetGen files, coordinates written exactly (repr).
  msh2tetgen IN.msh BASE       BASE.node/.ele (tets as stored), BASE.face (boundary faces)
  surf2smesh IN.msh BASE.smesh surface triangles of IN as a TetGen .smesh PLC
  tetgen2msh IN.ele OUT.msh    gmsh 2.2 ASCII (tets as stored)
"""
import sys, warnings, contextlib, io
warnings.filterwarnings("ignore")
import meshio

def read(path):
    with contextlib.redirect_stdout(io.StringIO()):
        return meshio.read(path)

def cells(m, kind):
    return [[int(v) for v in row] for c in m.cells if c.type == kind for row in c.data]

def boundary(tets):
    faces = {}
    for t in tets:
        for f in ((1, 2, 3), (0, 3, 2), (0, 1, 3), (0, 2, 1)):
            fv = [t[i] for i in f]
            faces.setdefault(tuple(sorted(fv)), []).append(fv)
    return [v[0] for v in faces.values() if len(v) == 1]

def write_node(path, pts):
    with open(path, "w") as f:
        f.write("%d 3 0 0\n" % len(pts))
        for i, p in enumerate(pts):
            f.write("%d %r %r %r\n" % (i + 1, float(p[0]), float(p[1]), float(p[2])))

def write_msh22(path, pts, tets):
    with open(path, "w") as f:
        f.write("$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n%d\n" % len(pts))
        for i, p in enumerate(pts):
            f.write("%d %r %r %r\n" % (i + 1, float(p[0]), float(p[1]), float(p[2])))
        f.write("$EndNodes\n$Elements\n%d\n" % len(tets))
        for i, t in enumerate(tets):
            f.write("%d 4 2 0 1 %s\n" % (i + 1, " ".join(str(v + 1) for v in t)))
        f.write("$EndElements\n")

cmd, src, dst = sys.argv[1:]
m = read(src)
if cmd == "msh2tetgen":
    tets = cells(m, "tetra")
    write_node(dst + ".node", m.points)
    with open(dst + ".ele", "w") as f:
        f.write("%d 4 0\n" % len(tets))
        for i, t in enumerate(tets):
            f.write("%d %s\n" % (i + 1, " ".join(str(v + 1) for v in t)))
    faces = boundary(tets)
    with open(dst + ".face", "w") as f:
        f.write("%d 0\n" % len(faces))
        for i, t in enumerate(faces):
            f.write("%d %s\n" % (i + 1, " ".join(str(v + 1) for v in t)))
elif cmd == "surf2smesh":
    tris = cells(m, "triangle")
    used = sorted({v for t in tris for v in t})
    new = {v: i + 1 for i, v in enumerate(used)}
    with open(dst, "w") as f:
        f.write("%d 3 0 0\n" % len(used))
        for v in used:
            p = m.points[v]
            f.write("%d %r %r %r\n" % (new[v], float(p[0]), float(p[1]), float(p[2])))
        f.write("%d 0\n" % len(tris))
        for t in tris:
            f.write("3 %s\n" % " ".join(str(new[v]) for v in t))
        f.write("0\n0\n")
elif cmd == "tetgen2msh":
    write_msh22(dst, m.points, cells(m, "tetra"))
else:
    sys.exit("unknown command " + cmd)
PYEOF

cat >netgen_improve.py <<'PYEOF'
"""Netgen (python3-netgen) improves a tet mesh:  netgen_improve.py IN.msh OUT OPS
OPS: comma-separated optimize|refine. Writes OUT.msh (gmsh 2.2, written here from Netgen's
points and elements) and OUT.netgen.msh (Netgen's own "Gmsh2 Format" export).
Netgen's tetrahedra have the opposite orientation to gmsh's and revmesh's: two vertices are
swapped on the way in and back on the way out of OUT.msh; the own export is left as is."""
import sys, warnings, contextlib, io
warnings.filterwarnings("ignore")
import meshio
import netgen.meshing as ng
src, dst, ops = sys.argv[1], sys.argv[2], sys.argv[3].split(",")
with contextlib.redirect_stdout(io.StringIO()):
    m = meshio.read(src)
tets = [[int(v) for v in row] for c in m.cells if c.type == "tetra" for row in c.data]
mesh = ng.Mesh(dim=3)
pid = [mesh.Add(ng.MeshPoint(ng.Pnt(*map(float, p)))) for p in m.points]
fd = mesh.Add(ng.FaceDescriptor(surfnr=1, domin=1, bc=1))
faces = {}
for t in tets:
    for f in ((1, 2, 3), (0, 3, 2), (0, 1, 3), (0, 2, 1)):
        fv = [t[i] for i in f]
        faces.setdefault(tuple(sorted(fv)), []).append(fv)
for v in faces.values():
    if len(v) == 1:
        a, b, c = v[0]
        mesh.Add(ng.Element2D(fd, [pid[a], pid[c], pid[b]]))
for t in tets:
    mesh.Add(ng.Element3D(1, [pid[t[1]], pid[t[0]], pid[t[2]], pid[t[3]]]))
for op in ops:
    {"optimize": mesh.OptimizeVolumeMesh, "refine": mesh.Refine}[op]()
mesh.Export(dst + ".netgen.msh", "Gmsh2 Format")
pts = [tuple(p.p) for p in mesh.Points()]
els = [[v.nr - 1 for v in e.vertices] for e in mesh.Elements3D()]
with open(dst + ".msh", "w") as f:
    f.write("$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n%d\n" % len(pts))
    for i, p in enumerate(pts):
        f.write("%d %r %r %r\n" % (i + 1, *map(float, p)))
    f.write("$EndNodes\n$Elements\n%d\n" % len(els))
    for i, e in enumerate(els):
        f.write("%d 4 2 0 1 %d %d %d %d\n" % (i + 1, e[1] + 1, e[0] + 1, e[2] + 1, e[3] + 1))
    f.write("$EndElements\n")
PYEOF

# summarize.py NAME REV_RC REV_JSON IND_RC IND_JSON OUT_MEASURE REF_MEASURE: one line; exit 0
# iff both checkers agree; prints "INVALID" in the line for a finding.
cat >summarize.py <<'PYEOF'
import json, re, sys
from fractions import Fraction
name, rrc, rpath, irc, ipath, mout, mref = sys.argv[1:]
rev, ind = json.load(open(rpath)), json.load(open(ipath))
vc = rev["violation_counts"]
ro = rev["orientation"]["world"]
ours = {"exit": int(rrc), "valid": rev["valid"], "dimension": rev["dimension"],
        "vertices": rev["vertices"], "elements": rev["elements"],
        "positive": ro["positive"], "negative": ro["negative"], "degenerate": ro["degenerate"],
        "repeated_vertex": vc.get("repeated_vertex", 0),
        "facets_in_more_than_2": sum(n for k, n in vc.items() if re.fullmatch(r"facet_in_\d+_elements", k)),
        "facets_same_orientation": vc.get("facet_orientation", 0),
        "boundary_ridges": vc.get("boundary_not_closed", 0)}
io_ = ind["orientation"]
theirs = {"exit": int(irc), "valid": ind["valid"], "dimension": ind["dimension"],
          "vertices": ind["vertices"], "elements": ind["elements"],
          "positive": io_["positive"], "negative": io_["negative"], "degenerate": io_["degenerate"],
          "repeated_vertex": ind["repeated_vertex"],
          "facets_in_more_than_2": ind["facets_in_more_than_2"],
          "facets_same_orientation": ind["facets_same_orientation"],
          "boundary_ridges": ind["boundary_ridges_not_in_2"] + ind["boundary_ridges_same_orientation"]}
# revmesh checks more than the independent checker (star connectivity, local injectivity at
# interior vertices): a mesh invalid only for such a reason is compared on the counts alone.
only_rev = {k for k in vc if k.startswith(("star_not_connected", "star_not_injective"))}
errors = [f"{k}: revmesh {ours[k]} vs independent {theirs[k]}" for k in ours
          if ours[k] != theirs[k] and not (k in ("exit", "valid") and only_rev)]
q = rev.get("quality", {})
angle = ("min dihedral %.2f deg" % q["min_dihedral_degrees"] if "min_dihedral_degrees" in q
         else "min angle %.2f deg" % q["min_angle_degrees"] if "min_angle_degrees" in q else "")
worst = "worst q %.4g" % q["worst"] if "worst" in q else "worst q n/a"
if vc:
    parts = []
    for kind, n in vc.items():
        hits = [v for v in rev["violations"] if v["kind"] == kind]
        ids = [i for v in hits for i in v.get("elements", [])][:5]
        vids = [i for v in hits for i in v.get("vertices", [])][:5]
        parts.append(f"{kind}={n}" + (f" elements {ids}" if ids else "") +
                     (f" vertices {vids}" if vids and not ids else ""))
    viol = "violations " + "; ".join(parts)
else:
    viol = "violations none"
if mref == "-":
    dom = "domain n/a (measure %.10g)" % float(Fraction(mout))
elif Fraction(mout) == Fraction(mref):
    dom = "domain equal (%.10g)" % float(Fraction(mout))
else:
    a, b = Fraction(mref), Fraction(mout)
    dom = "domain DIFFERENT (%.10g -> %.10g, rel %+.3g)" % (float(a), float(b), float((b - a) / a))
state = "VALID" if rev["valid"] else "INVALID"
line = (f"{rev['dimension']}D {rev['elements']} elements {rev['vertices']} vertices, {state}, {viol}, "
        f"{worst}, {angle}, {dom}")
if errors:
    print(line + "; DISAGREEMENT: " + "; ".join(errors))
    sys.exit(1)
print(line + "; independent checker agrees")
PYEOF

measure() {  # measure FILE -> exact total signed measure (cached in FILE.measure)
  [ -s "$1.measure" ] || $PY "$CHECKER" --measure "$1" >"$1.measure" 2>"$1.measure.err"
  cat "$1.measure"
}

# judge CHAIN FILE REF: check FILE with both checkers; REF is the file it was improved from,
# "=FRACTION" for a known exact measure, or "-" for none.
judge() {
  local name=$1 file=$2 ref=$3 rc irc mout mref line
  local tag=${name//[^A-Za-z0-9_.-]/_}
  if [ ! -s "$file" ]; then
    echo "SKIP $name: no output file $file"; return
  fi
  "$REVMESH" check --json "$file" >"$tag.rev.json" 2>"$tag.rev.err"
  rc=$?
  $PY "$CHECKER" "$file" >"$tag.ind.json" 2>"$tag.ind.err"
  irc=$?
  if [ "$rc" = 2 ]; then
    echo "FAIL $name: revmesh cannot read $file: $(head -c 300 "$tag.rev.err") (independent checker exit $irc)"
    failed=$((failed + 1)); return
  fi
  if [ "$irc" = 2 ]; then
    echo "FAIL $name: independent checker cannot read $file: $(head -c 300 "$tag.ind.err") (revmesh exit $rc)"
    failed=$((failed + 1)); return
  fi
  mout=$(measure "$file")
  case $ref in
    -) mref=- ;;
    =*) mref=${ref#=} ;;
    *) mref=$(measure "$ref") ;;
  esac
  [ -n "$mout" ] && [ -n "$mref" ] || { mout=0; mref=-; }
  if line=$($PY "$TOP/summarize.py" "$name" "$rc" "$tag.rev.json" "$irc" "$tag.ind.json" "$mout" "$mref"); then
    echo "PASS $name: $line"
    passed=$((passed + 1))
    case $line in *INVALID*) findings+=("$name: $line") ;; esac
    case $line in *DIFFERENT*) notes+=("$name: ${line##*domain }") ;; esac
  else
    echo "FAIL $name: $line"
    failed=$((failed + 1))
  fi
  echo "$name|$file|$ref|$mout|$mref" >>"$TOP/measures.txt"
}

# unsupported CHAIN FILE WHY: revmesh must refuse FILE (a format revmesh does not read) with exit 2
# and one stderr line naming it; reported, not counted, unless revmesh misbehaves.
unsupported() {
  local name=$1 file=$2 why=$3 rc irc tag=${1//[^A-Za-z0-9_.-]/_}
  [ -s "$file" ] || { echo "SKIP $name: no output file $file"; return; }
  "$REVMESH" check --json "$file" >"$tag.rev.json" 2>"$tag.rev.err"
  rc=$?
  $PY "$CHECKER" "$file" >"$tag.ind.json" 2>"$tag.ind.err"
  irc=$?
  local indsum
  indsum=$($PY -c 'import json,sys; d=json.load(open(sys.argv[1])); o=d["orientation"]; print("%dD %d elements, orientation +%d/-%d/0:%d, valid %s" % (d["dimension"], d["elements"], o["positive"], o["negative"], o["degenerate"], d["valid"]))' "$tag.ind.json" 2>/dev/null || head -c 200 "$tag.ind.err")
  if [ "$rc" = 2 ] && [ "$(wc -l <"$tag.rev.err")" = 1 ] && grep -qF "$file" "$tag.rev.err" &&
    $PY -c 'import json,sys; d=json.load(open(sys.argv[1])); sys.exit(0 if d["valid"] is False and d["exit_code"] == 2 and d["error"]["message"] else 1)' "$tag.rev.json" 2>/dev/null; then
    echo "UNSUPPORTED $name: $why; revmesh exit 2: $(cat "$tag.rev.err"); independent checker (meshio) exit $irc: $indsum"
    notes+=("$name: unsupported ($why): $(cat "$tag.rev.err")")
  elif [ "$rc" = 2 ]; then
    echo "FAIL $name: revmesh exit 2 without a one-line message naming $file (and a JSON error object on stdout): $(head -c 300 "$tag.rev.err")"
    failed=$((failed + 1))
  else
    echo "UNSUPPORTED $name: $why; revmesh read it anyway (exit $rc); independent checker exit $irc: $indsum"
  fi
}

# tool NAME CMD...: run a tool, log to NAME.log; on failure print SKIP and return 1.
tool() {
  local name=$1 tag=${1//[^A-Za-z0-9_.-]/_}
  shift
  if ! timeout 120 "$@" >"$tag.log" 2>&1; then
    echo "SKIP $name: tool failed: $* ($(grep -E 'Error|error' "$tag.log" | head -1 | cut -c1-160))"
    return 1
  fi
  if grep -q '^Error' "$tag.log"; then  # gmsh exits 0 after some errors
    echo "SKIP $name: tool reported an error: $(grep '^Error' "$tag.log" | head -1 | cut -c1-160)"
    return 1
  fi
}

# georefine NAME DIM GEO H OUT EXTRA: mesh GEO as the raw chains do, then RefineMesh with the
# geometry loaded (new boundary vertices are projected onto curved curves / surfaces).
# `gmsh X.geo -2 -refine` does not do this: -refine replaces -2 and writes an empty mesh.
georefine() {
  local name=$1 dim=$2 geo=$3 h=$4 out=$5 extra=$6
  printf 'Merge "%s";\nMesh.CharacteristicLengthMax = %s;\n%s\nMesh %s;\nRefineMesh;\nSave "%s";\n' \
    "$geo" "$h" "$extra" "$dim" "$out" >"drv_$out.geo"
  tool "$name" gmsh -format msh22 "drv_$out.geo" -0
}

command -v gmsh >/dev/null || { echo "FAIL setup: gmsh not installed"; echo "0 passed, 1 failed"; exit 1; }
command -v tetgen >/dev/null || { echo "FAIL setup: tetgen not installed"; echo "0 passed, 1 failed"; exit 1; }
HAVE_NETGEN=0
$PY -c 'import netgen.meshing' >/dev/null 2>&1 && HAVE_NETGEN=1
echo "tools: $(gmsh --version 2>&1 | tail -1) (gmsh), tetgen $(dpkg-query -W -f '${Version}' tetgen 2>/dev/null || echo '?')," \
  "netgen $([ $HAVE_NETGEN = 1 ] && (dpkg-query -W -f '${Version}' python3-netgen 2>/dev/null || echo yes) || echo 'not installed: netgen chains skipped')"

H2=0.2   # 2D mesh size
H3=0.4  # 3D mesh size
declare -A EXACT=([rect]=2 [lshape]=3 [box]=2)  # exact measures of the polygonal shapes

# ---- gmsh 2D ----------------------------------------------------------------------------
for g in rect disk lshape; do
  ref=${EXACT[$g]:+=${EXACT[$g]}}; ref=${ref:--}
  raw=g2_${g}_raw.msh
  tool "gmsh2d $g del2d smooth0" gmsh -2 -algo del2d -smooth 0 -clmax $H2 -format msh22 "$HERE/$g.geo" -o $raw &&
    judge "gmsh -2 $g -algo del2d -smooth 0" $raw "$ref"
  for a in del2d frontal meshadapt; do
    tool "gmsh2d $g $a" gmsh -2 -algo $a -clmax $H2 -format msh41 "$HERE/$g.geo" -o g2_${g}_$a.msh &&
      judge "gmsh -2 $g -algo $a" g2_${g}_$a.msh $raw
  done
  tool "gmsh2d $g smooth10" gmsh -2 -algo del2d -smooth 10 -clmax $H2 -format msh22 "$HERE/$g.geo" -o g2_${g}_smooth.msh &&
    judge "gmsh -2 $g -smooth 10" g2_${g}_smooth.msh $raw
  tool "gmsh2d $g optimize" gmsh -2 -algo del2d -smooth 0 -optimize -clmax $H2 -format msh22 "$HERE/$g.geo" -o g2_${g}_opt.msh &&
    judge "gmsh -2 $g -optimize" g2_${g}_opt.msh $raw
  georefine "gmsh2d $g RefineMesh" 2 "$HERE/$g.geo" $H2 g2_${g}_refine.msh "Mesh.Algorithm = 5; Mesh.Smoothing = 0;" &&
    judge "gmsh $g.geo: Mesh 2; RefineMesh" g2_${g}_refine.msh $raw
  [ -s $raw ] && tool "gmsh2d $g post-refine" gmsh $raw -refine -format msh41 -o g2_${g}_postrefine.msh &&
    judge "gmsh -2 $g > gmsh .msh -refine" g2_${g}_postrefine.msh $raw
done

# ---- gmsh 3D ----------------------------------------------------------------------------
for g in box sphere cylinder; do
  ref=${EXACT[$g]:+=${EXACT[$g]}}; ref=${ref:--}
  raw=g3_${g}_raw.msh
  tool "gmsh3d $g raw" gmsh -3 -algo del3d -string "Mesh.Optimize=0;" -clmax $H3 -format msh22 "$HERE/$g.geo" -o $raw &&
    judge "gmsh -3 $g -algo del3d Mesh.Optimize=0" $raw "$ref"
  tool "gmsh3d $g optimize" gmsh -3 -algo del3d -optimize -clmax $H3 -format msh22 "$HERE/$g.geo" -o g3_${g}_opt.msh &&
    judge "gmsh -3 $g -optimize" g3_${g}_opt.msh $raw
  tool "gmsh3d $g optimize_netgen" gmsh -3 -algo del3d -optimize_netgen -clmax $H3 -format msh41 "$HERE/$g.geo" -o g3_${g}_ngopt.msh &&
    judge "gmsh -3 $g -optimize_netgen" g3_${g}_ngopt.msh $raw
  [ $g = box ] && tool "gmsh3d $g optimize_ho" gmsh -3 -algo del3d -optimize_ho -clmax $H3 -format msh22 "$HERE/$g.geo" -o g3_${g}_ho.msh &&
    judge "gmsh -3 $g -optimize_ho (linear)" g3_${g}_ho.msh $raw
  algos="hxt"; [ $g = box ] && algos="hxt frontal front3d mmg3d"
  for a in $algos; do
    tool "gmsh3d $g $a" gmsh -3 -algo $a -clmax $H3 -format msh22 "$HERE/$g.geo" -o g3_${g}_$a.msh &&
      judge "gmsh -3 $g -algo $a" g3_${g}_$a.msh $raw
  done
  georefine "gmsh3d $g RefineMesh" 3 "$HERE/$g.geo" $H3 g3_${g}_refine.msh "Mesh.Algorithm3D = 1; Mesh.Optimize = 0;" &&
    judge "gmsh $g.geo: Mesh 3; RefineMesh" g3_${g}_refine.msh $raw
  [ -s $raw ] || continue
  tool "gmsh3d $g post-refine" gmsh $raw -refine -format msh22 -o g3_${g}_postrefine.msh &&
    judge "gmsh -3 $g > gmsh .msh -refine" g3_${g}_postrefine.msh $raw
  # gmsh -> TetGen: refine the existing mesh (-r), with a quality bound, keeping the boundary.
  $PY convert.py msh2tetgen $raw tg_${g}.1
  tool "gmsh>tetgen $g rq" tetgen -rq1.2 tg_${g}.1 && $PY convert.py tetgen2msh tg_${g}.2.ele tg_${g}_rq.msh &&
    judge "gmsh -3 $g > tetgen -rq1.2" tg_${g}.2.ele $raw
  mkdir -p y_$g && cp tg_${g}.1.node tg_${g}.1.ele tg_${g}.1.face y_$g/
  (cd y_$g && tool "gmsh>tetgen $g rqY" tetgen -rq1.2Y tg_${g}.1) &&
    judge "gmsh -3 $g > tetgen -rq1.2Y" y_$g/tg_${g}.2.ele $raw
  # TetGen -> gmsh: refine TetGen's result again with gmsh.
  [ $g = box ] && [ -s tg_${g}_rq.msh ] && tool "gmsh>tetgen>gmsh $g" gmsh tg_${g}_rq.msh -refine -format msh22 -o tg_${g}_rq_refine.msh &&
    judge "gmsh -3 $g > tetgen -rq1.2 > gmsh -refine" tg_${g}_rq_refine.msh tg_${g}_rq.msh
  # gmsh surface mesh -> TetGen PLC -> tetgen -pq / -pqY.
  tool "gmsh2d-surface $g" gmsh -2 -clmax $H3 -format msh22 "$HERE/$g.geo" -o s_${g}.msh &&
    $PY convert.py surf2smesh s_${g}.msh s_${g}.smesh && {
      tool "gmsh surface>tetgen $g pq" tetgen -pq1.2 s_${g}.smesh &&
        judge "gmsh -2 $g surface > tetgen -pq1.2" s_${g}.1.ele $raw
      mkdir -p sy_$g && cp s_${g}.smesh sy_$g/
      (cd sy_$g && tool "gmsh surface>tetgen $g pqY" tetgen -pq1.2Y s_${g}.smesh) &&
        judge "gmsh -2 $g surface > tetgen -pq1.2Y" sy_$g/s_${g}.1.ele $raw
    }
  # Netgen's optimizer and refinement on gmsh's mesh.
  if [ $HAVE_NETGEN = 1 ]; then
    tool "gmsh>netgen $g optimize" $PY netgen_improve.py $raw ng_${g}_opt optimize &&
      judge "gmsh -3 $g > netgen OptimizeVolumeMesh" ng_${g}_opt.msh $raw
    tool "gmsh>netgen $g optimize,refine" $PY netgen_improve.py $raw ng_${g}_optref optimize,refine &&
      judge "gmsh -3 $g > netgen OptimizeVolumeMesh,Refine" ng_${g}_optref.msh $raw
    [ $g = box ] && unsupported "gmsh -3 box > netgen OptimizeVolumeMesh > netgen Export \"Gmsh2 Format\"" \
      ng_${g}_opt.netgen.msh "msh format 2.0 (revmesh reads 2.2 and 4.1)"
  else
    echo "SKIP gmsh -3 $g > netgen: python3-netgen not installed"
  fi
done
# High-order output: gmsh -order 2 with the high-order optimizer writes 10-node tets.
tool "gmsh3d box order2" gmsh -3 -order 2 -optimize_ho -clmax 0.5 -format msh22 "$HERE/box.geo" -o g3_box_o2.msh &&
  unsupported "gmsh -3 box -order 2 -optimize_ho" g3_box_o2.msh "second-order elements (revmesh reads linear triangles and tets)"

# ---- TetGen -----------------------------------------------------------------------------
mkdir -p tetgen && cd tetgen || exit 2
t() {  # t DIR: fresh directory with box.poly
  rm -rf "$1" && mkdir "$1" && cp "$HERE/box.poly" "$1/box.poly"
}
t pq && (cd pq && tool "tetgen pq" tetgen -pq box.poly) && judge "tetgen -pq box.poly" pq/box.1.ele =1
if [ -s pq/box.1.ele ]; then
  for opts in rq1.2 ra0.005 rq1.2Y; do
    d=${opts//[^A-Za-z0-9.]/_}
    rm -rf "$d" && mkdir "$d" && cp pq/box.1.node pq/box.1.ele pq/box.1.face pq/box.1.edge "$d"/
    (cd "$d" && tool "tetgen $opts" tetgen -$opts box.1) && judge "tetgen -pq > tetgen -$opts box.1" "$d/box.2.ele" pq/box.1.ele
  done
  # A second refinement of the refined mesh (box.2 -> box.3).
  [ -s rq1.2/box.2.ele ] && (cd rq1.2 && tool "tetgen rq again" tetgen -ra0.002 box.2) &&
    judge "tetgen -pq > -rq1.2 > -ra0.002 box.2" rq1.2/box.3.ele rq1.2/box.2.ele
  # TetGen -> gmsh -refine, and TetGen -> Netgen.
  $PY "$TOP/convert.py" tetgen2msh pq/box.1.ele pq_box.msh &&
    tool "tetgen>gmsh refine" gmsh pq_box.msh -refine -format msh22 -o pq_box_refine.msh &&
    judge "tetgen -pq > gmsh -refine" pq_box_refine.msh pq/box.1.ele
  if [ $HAVE_NETGEN = 1 ]; then
    tool "tetgen>netgen optimize" $PY "$TOP/netgen_improve.py" pq_box.msh pq_box_ng optimize &&
      judge "tetgen -pq > netgen OptimizeVolumeMesh" pq_box_ng.msh pq/box.1.ele
  fi
fi
for opts in pq1.1/10 pq1.2Y pqa0.002 pq1.4a0.01Y; do
  d=${opts//[^A-Za-z0-9.]/_}
  t "$d" && (cd "$d" && tool "tetgen $opts" tetgen -$opts box.poly) && judge "tetgen -$opts box.poly" "$d/box.1.ele" =1
done
cd ..

# ---- summary ----------------------------------------------------------------------------
echo "findings (invalid meshes on which both checkers agree): ${#findings[@]}"
for f in "${findings[@]}"; do echo "  $f"; done
echo "notes (domain changed, unsupported output): ${#notes[@]}"
for f in "${notes[@]}"; do echo "  $f"; done
echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
