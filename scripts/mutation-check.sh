#!/usr/bin/env bash
# Mutation check of the test suite: applies one deliberate bug at a time to a copy of the
# committed source tree (git archive HEAD), rebuilds, runs the property tests
# (fuzz_properties, seed 20261213, 300 cases each; one rare mutant gets 50,000 cases of
# one property), and reports whether they caught the bug. A mutant that survives is a
# hole in the properties. Usage: scripts/mutation-check.sh [WORKDIR]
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
cmake -S "$tree" -B "$work/build" -DCMAKE_BUILD_TYPE=Release -DREVMESH_BENCH=OFF >/dev/null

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
  cmake --build "$work/build" --target fuzz_properties -j "$(nproc)" >/dev/null
  RC_PARAMS="seed=20261213 max_success=${2:-300} verbose_progress=0" \
    "$work/build/fuzz_properties" --gtest_filter="${1:-*}" >"$work/last.log" 2>&1
}

caught=0
missed=0
try() {  # try NAME [FILTER CASES] : run the properties on the mutated tree, then restore it
  local name=$1
  if [ -n "${ONLY:-}" ] && [[ "$name" != *"$ONLY"* ]]; then
    git -C "$src" archive HEAD | tar xmf - -C "$tree"
    return
  fi
  if run_props "${2:-*}" "${3:-300}"; then
    echo "MISSED  $name"
    missed=$((missed + 1))
  else
    local failing
    failing=$(grep -E '^\[  FAILED  \] [A-Za-z]+\.' "$work/last.log" | sed 's/\[  FAILED  \] //; s/ (.*//' | sort -u | tr '\n' ' ')
    echo "CAUGHT  $name  by: $failing"
    caught=$((caught + 1))
  fi
  # -m: restored files get a new mtime, so the next build recompiles them.
  git -C "$src" archive HEAD | tar xmf - -C "$tree"
}

echo "baseline (no mutation):"
if ! run_props; then
  echo "the unmutated properties fail; see $work/last.log"
  exit 1
fi
echo "  properties pass"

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
try "boundary smoothing (2D and 3D) without its flatness test"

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

echo "mutants: $caught caught, $missed missed"
[ "$missed" -eq 0 ]
