#!/usr/bin/env bash
# Mutation check of the test suite: applies one deliberate bug at a time to a copy of the
# committed source tree (git archive HEAD), rebuilds, runs the property tests
# (fuzz_properties, seed 20261213, 300 cases each; one rare mutant gets 50,000 cases of
# one property), and reports whether they caught the bug. A mutant that survives is a
# hole in the properties. A mutant may also name one unit-test binary (`unit=NAME try ...`):
# if the properties miss it, that whole binary runs, and a failing (or crashing) test of it
# catches the mutant. Usage: scripts/mutation-check.sh [WORKDIR]
# (default build-mutation/); ONLY=TEXT runs only the mutants whose name contains TEXT.
set -euo pipefail
cd "$(dirname "$0")/.."
src=$(pwd)
work=${1:-$src/build-mutation}
tree=$work/tree
mkdir -p "$work"
rm -rf "$tree"
mkdir -p "$tree"
# The committed tree (HEAD), without build directories or uncommitted work.
git -C "$src" archive HEAD | tar xmf - -C "$tree"
cmake -S "$tree" -B "$work/build" -DCMAKE_BUILD_TYPE=Release -DREVMESH_BENCH=OFF \
  -DREVMESH_VIEWER=OFF >/dev/null

# mutate FILE PYTHON-OLD PYTHON-NEW : replaces one exact snippet (fails if it is absent).
mutate() {
  /usr/bin/python3 - "$tree/$1" "$2" "$3" <<'EOF'
import sys
path, old, new = sys.argv[1:]
text = open(path).read()
if text.count(old) < 1:
    sys.exit(f"mutation-check: snippet not found in {path}: {old!r}")
open(path, "w").write(text.replace(old, new))
EOF
}

run_props() {  # run_props [FILTER [CASES]]: default all properties, 300 cases each
  cmake --build "$work/build" --target fuzz_properties -j "$(nproc)" >"$work/build.log" 2>&1 ||
    { echo "BUILD FAILED" >"$work/last.log"; return 1; }
  RC_PARAMS="seed=20261213 max_success=${2:-300} verbose_progress=0" \
    "$work/build/fuzz_properties" --gtest_filter="${1:-*}" >"$work/last.log" 2>&1
}

run_unit() {  # run_unit TARGET: every test of one unit-test binary (tests/ or fuzz/)
  cmake --build "$work/build" --target "$1" -j "$(nproc)" >"$work/build.log" 2>&1 ||
    { echo "BUILD FAILED" >"$work/last_unit.log"; return 1; }
  local bin="$work/build/tests/$1"
  [ -x "$bin" ] || bin="$work/build/fuzz/$1"
  case "$1" in
    fuzz_trace_regressions) "$bin" "$tree/fuzz/corpus/trace" >"$work/last_unit.log" 2>&1 ;;
    *) (cd "$work/build" && "$bin") >"$work/last_unit.log" 2>&1 ;;
  esac
}

caught=0
missed=0
unit=""
try() {  # try NAME [FILTER CASES] : run the properties on the mutated tree, then restore it
  local name=$1
  if [ -n "${ONLY:-}" ] && [[ "$name" != *"$ONLY"* ]]; then
    git -C "$src" archive HEAD | tar xmf - -C "$tree"
    unit=""
    return
  fi
  local failing=""
  if ! run_props "${2:-*}" "${3:-300}"; then
    failing=$( (grep -E '^\[  FAILED  \] [A-Za-z]+\.' "$work/last.log" || true) | sed 's/\[  FAILED  \] //; s/ (.*//' | sort -u | tr '\n' ' ')
    [ -n "$failing" ] || failing="fuzz_properties (crashed) "
  fi
  rm -f "$work/last_unit.log"
  if [ -z "$failing" ] && [ -n "$unit" ] && ! run_unit "$unit"; then
    failing=$( (grep -E '^\[  FAILED  \] [A-Za-z0-9_]+\.' "$work/last_unit.log" || true) | sed 's/\[  FAILED  \] //; s/ (.*//' | sort -u | sed "s/^/$unit:/" | tr '\n' ' ')
    [ -n "$failing" ] || failing="$unit (failed or crashed) "
  fi
  if grep -q "BUILD FAILED" "$work/last.log" "$work/last_unit.log" 2>/dev/null; then
    echo "BROKEN  $name  (the mutated tree does not build: $work/build.log)"
    exit 1
  elif [ -z "$failing" ]; then
    echo "MISSED  $name${unit:+  (properties and $unit)}"
    missed=$((missed + 1))
  else
    echo "CAUGHT  $name  by: $failing"
    caught=$((caught + 1))
  fi
  unit=""
  # -m: restored files get a new mtime, so the next build recompiles them.
  git -C "$src" archive HEAD | tar xmf - -C "$tree"
}

echo "baseline (no mutation):"
if ! run_props; then
  echo "the unmutated properties fail; see $work/last.log"
  exit 1
fi
echo "  properties pass"
for u in test_checker test_replay test_ops2d test_ops3d test_predicates; do
  if ! run_unit "$u"; then
    echo "the unmutated $u fails; see $work/last_unit.log"
    exit 1
  fi
done
echo "  unit binaries pass"

mutate predicates/predicates.cpp \
  "int orient2d(const double* a, const double* b, const double* c) {
  return filtered::orient2d(a, b, c);" \
  "int orient2d(const double* a, const double* b, const double* c) {
  const double d = orient2d_double(a, b, c);
  return (d > 0) - (d < 0);"
mutate predicates/predicates.cpp \
  "int orient3d(const double* a, const double* b, const double* c, const double* d) {
  return filtered::orient3d(a, b, c, d);" \
  "int orient3d(const double* a, const double* b, const double* c, const double* d) {
  const double x = orient3d_double(a, b, c, d);
  return (x > 0) - (x < 0);"
try "orientation predicates made inexact (plain double sign)"

mutate reference/mesh/mesh_impl.hpp \
  "      case RecordKind::set_world:
        for (int k = 0; k < D; ++k) world_[r.id][k] = data[k];" \
  "      case RecordKind::set_world:
        for (int k = 1; k < D; ++k) world_[r.id][k] = data[k];"
try "undo does not restore the x coordinate of a world move"

mutate reference/remesh/remesher.cpp \
  "if (cfg_.control_mesh && pred::orient<D>(m_.corners(Space::material, e).data()) <= 0)" \
  "if (false && cfg_.control_mesh && pred::orient<D>(m_.corners(Space::material, e).data()) <= 0)"
mutate reference/remesh/ops/op_smooth.cpp \
  "      } else if (cfg_.control_mesh &&" \
  "      } else if (false && cfg_.control_mesh &&"
try "material-space validity check skipped in the acceptance rule and smoothing"

mutate reference/remesh/ops/op_smooth.cpp \
  "  if (m_.is_boundary_vertex(v)) return Reason::boundary_vertex;" \
  ""
mutate reference/remesh/passes.cpp \
  "    const Reason r = m_.is_boundary_vertex(v) ? smooth_boundary_vertex(v) : smooth_vertex(v);" \
  "    const Reason r = smooth_vertex(v);"
try "boundary vertices smoothed like interior ones (anywhere in their star)"

mutate reference/remesh/ops/op3_contract.cpp \
  "      common(lk.edges, lg.edges) != ring_edges.size() || common(lk.triangles, lg.triangles) != 0)
    return Reason::link_condition;" \
  "      common(lk.edges, lg.edges) != ring_edges.size() || common(lk.triangles, lg.triangles) != 0)
    {}"
# Survives (docs/testing.md): where the link condition refuses a contraction in these
# meshes, the contraction would also invert a tet.
try "3D contraction without the link condition"

# Rare: the nested flips of a 3D insertion are where such an edge can arise, so this one
# gets 50,000 cases of the single-operation property (about 20 s).
mutate reference/remesh/ops/op3_flip.cpp \
  "  if (m_.any_element_containing(de, 2)) return Reason::link_condition;" \
  ""
mutate reference/remesh/ops/op3_flip.cpp \
  "      if (diagonal && m_.any_element_containing(pq, 2)) return refuse(Reason::link_condition);" \
  ""
mutate reference/remesh/ops/op3_flip.cpp \
  "    if (m_.any_element_containing(face, 3)) return refuse(Reason::link_condition);" \
  ""
mutate reference/remesh/ops/op3_face_removal.cpp \
  "  if (m_.any_element_containing(pq, 2)) {" \
  "  if (false) {"
try "3D flips, face and edge removal may create an edge or face that already exists" \
  "Operations.KeepInvariantsAndUndoToSnapshot" 50000

# The operations that change the boundary (3D unless noted): each may do so only within
# exactly flat pieces of it, and the checker (full mode, inside every operation) must see
# any other change of the domain.
mutate reference/remesh/ops/op_boundary_smooth.cpp \
  "  return on_flat_pieces<D>(pts);" \
  "  (void)pts;
  return true;"
unit=test_ops2d try "boundary smoothing (2D and 3D) without its flatness test"

mutate reference/remesh/ops/op3_contract.cpp \
  "    if (!exactly_flat<3>(world) || !exactly_flat<3>(material)) {" \
  "    if (false) {"
try "boundary contraction of a boundary vertex whose boundary is not one plane"

mutate reference/remesh/ops/op3_contract.cpp \
  "    if (!on_boundary_edge) return Reason::boundary_vertex;" \
  ""
try "boundary contraction of a boundary vertex into an interior one"

mutate reference/remesh/ops/op3_flip22.cpp \
  "                       m_.position(sp, r0).data(), m_.position(sp, r2).data()) != 0)" \
  "                       m_.position(sp, r0).data(), m_.position(sp, r2).data()) == 2)"
try "2-2 flip of a boundary edge whose two boundary faces are not coplanar"

mutate reference/remesh/ops/op3_split.cpp \
  "    if (!on_flat_pieces<3>(pts)) {" \
  "    if (false) {"
try "edge split of a boundary edge whose rounded midpoint leaves the boundary"

# ---- issue 14: one mutant per bug class that no test caught, and per precondition of the
# operations (each named "[14]" so that ONLY=[14] runs just these).

mutate invariants/checker.cpp \
  "      if (o > 0) {
        ++counts.positive;" \
  "      if (o > 0 || (sp == Space::material && o == 0)) {
        ++counts.positive;"
mutate invariants/checker.cpp \
  "    const int om = orientation_of(m, s, Space::material);
    if (om <= 0)" \
  "    const int om = orientation_of(m, s, Space::material);
    if (om < 0)"
unit=test_checker try "[14] checker: an element degenerate in material space only is accepted"

mutate reference/replay/replay.cpp \
  "    if (!seen.insert(key).second)" \
  "    if (false && !seen.insert(key).second)"
unit=test_replay try "[14] replay: no guard against an element removed twice in one line"

mutate reference/replay/replay.cpp \
  "there != kNone) {" \
  "false && there != kNone) {"
unit=test_replay try "[14] replay: an added element that is already in the mesh is not named"

mutate reference/remesh/ops/op3_flip.cpp \
  "      const bool diagonal = (q - p + n) % n != 1 && (p - q + n) % n != 1;" \
  "      const bool diagonal = p != 0 && q != 0 && (q - p + n) % n != 1 && (p - q + n) % n != 1;"
unit=test_ops3d try "[14] edge removal: ring diagonals from the first ring vertex not link-checked"

mutate invariants/checker.cpp \
  "      if (m.vertex_alive(v) && m.incident(v).empty()) {" \
  "      if (false) {"
unit=test_checker try "[14] checker: an operation may leave a vertex in no element"

mutate reference/remesh/ops/op3_insert.cpp \
  "          for (VId w : touched)
            if (m_.incident(w).empty()) m_.remove_vertex(w);" \
  ""
mutate reference/remesh/ops/op_insert.cpp \
  "    for (VId w : touched)
      if (m_.incident(w).empty()) m_.remove_vertex(w);" \
  ""
unit=test_ops3d try "[14] insertion (2D and 3D) leaves a swallowed vertex alive in no element"

mutate predicates/filter.hpp \
  "  const double bound = kOrient3dBound * permanent + kUnderflow * (1.0 + (auz + avz + awz));" \
  "  const double bound = kOrient2dBound * permanent + kUnderflow * (1.0 + (auz + avz + awz));"
unit=test_predicates try "[14] orient3d filter with the smaller 2D error bound"

mutate invariants/checker.cpp \
  "    const bool ok = (b - a == 2) && ridges[a].parity != ridges[a + 1].parity;" \
  "    const bool ok = (b - a == 2);"
unit=test_checker try "[14] checker: boundary ridges of equal orientation accepted"

mutate invariants/checker.cpp \
  "      if (n_holders > 2) {" \
  "      if (n_holders > 3) {"
unit=test_checker try "[14] checker (local): a facet in three elements reported only for four or more"

# Preconditions of the operations.
mutate reference/remesh/ops/op_flip.cpp \
  "  if (m_.any_element_containing(cd, 2)) return Reason::link_condition;" \
  ""
unit=test_ops2d try "[14] 2D flip: the new diagonal may exist already"

mutate reference/remesh/ops/op_flip.cpp \
  "  if (!positive(m_, Space::world, a, q.d, q.c) || !positive(m_, Space::world, q.d, b, q.c))
    return Reason::not_convex;" \
  ""
unit=test_ops2d try "[14] 2D flip of a quadrilateral that is not convex in world space"

mutate reference/remesh/ops/op_contract.cpp \
  "  if (common.size() != ring.size()) return Reason::link_condition;" \
  ""
unit=test_ops2d try "[14] 2D contraction without the link condition"

mutate reference/remesh/ops/op_contract.cpp \
  "    if (ring.size() != 1) return Reason::boundary_vertex;" \
  ""
unit=test_ops2d try "[14] 2D contraction of a boundary vertex along an interior edge"

mutate reference/remesh/ops/op_contract.cpp \
  "        return Reason::boundary_not_straight;" \
  "        {}"
unit=test_ops2d try "[14] 2D contraction of a boundary vertex where the boundary bends"

mutate reference/remesh/ops/op3_flip.cpp \
  "  if (q.count != 2) return Reason::boundary_face;" \
  "  if (q.count < 1) return Reason::boundary_face;"
unit=test_ops3d try "[14] 2-3 flip of a boundary face"

mutate reference/remesh/ops/op3_flip.cpp \
  "  if (n == 0) return refuse(Reason::boundary_edge);" \
  ""
unit=test_ops3d try "[14] edge removal of a boundary edge"

mutate reference/remesh/ops/op3_face_removal.cpp \
  "  if (m_.any_element_containing(pq, 2)) {" \
  "  if (false) {"
unit=test_ops3d try "[14] multi-face removal: the new edge may exist already"

mutate reference/remesh/ops/op3_flip22.cpp \
  "  if (m_.any_element_containing(bd, 2)) {" \
  "  if (false) {"
unit=test_ops3d try "[14] 2-2 flip: the new diagonal may exist already"

mutate reference/remesh/ops/op_smooth.cpp \
  "  if (m_.is_boundary_vertex(v)) return Reason::boundary_vertex;" \
  ""
unit=test_ops2d try "[14] interior smoothing (2D and 3D) of a boundary vertex"

echo "mutants: $caught caught, $missed missed"
[ "$missed" -eq 0 ]
