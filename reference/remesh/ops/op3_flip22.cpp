// The 2-2 flip (Wicke et al. 2010; trace op `flip22`): the two tets around a boundary edge
// a-c whose boundary faces (a, c, b) and (a, c, d) lie in one exact plane become the two
// tets around the other diagonal b-d of that planar quadrilateral.
//
//        p                          p
//       /|\                        /|\ .
//      / | \                      / | \ .
//     b--a--d  (boundary)   ==>  b--+--d      faces a-c-b, a-c-d  ->  b-d-a, b-d-c
//      \ | /                      \ | /       (the quadrilateral a-b-c-d is flat)
//       \|/                        \|/
//        c                          c
//
// With the tets around a-c ordered (a, c, r0, r1) and (a, c, r1, r2) (r0 = b, r1 = p the
// apex both share, r2 = d), the new tets are (r0, r1, r2, c) and (r0, r2, r1, a): the
// ring triangle r0-r1-r2 with each end of the old edge, as in edge removal.
// Precondition: a-c is a boundary edge in exactly two tets; a, b, c, d exactly coplanar in
//   both spaces (then the boundary, as a point set, is the same); the edge b-d does not
//   exist.
// Postcondition: both new tets positive in both spaces and the worse one better than the
//   worse old one (attempt()).
// Inverse: the 2-2 flip of b-d (undone through the journal).
#include <algorithm>
#include <limits>

#include "predicates/predicates.hpp"
#include "reference/remesh/ops/op3_candidates.hpp"
#include "reference/remesh/remesher.hpp"

namespace revmesh {

using namespace op3;

template <>
Reason Remesher<3>::flip22(VId a, VId c) {
  // The verdict depends on the two tets around a-c (stars of a and c) but for the edge
  // b-d's existence, which is never remembered.
  const RejectionMemory::Key key{Op::flip22, {a, c, kNone}};
  Reason why;
  if (recalled(key, why)) return why;
  auto refuse = [&](Reason r) {
    note(Op::flip22, r);
    return remembered(key, r);
  };
  const VId ac[2] = {a, c};
  EId two[3];
  if (!m_.vertex_alive(a) || !m_.vertex_alive(c) || m_.elements_containing(ac, 2, two, 3) == 0)
    return refuse(Reason::no_such_edge);
  if (m_.elements_containing(ac, 2, two, 3) != 2) return refuse(Reason::boundary_edge);  // not 2-2
  // Order the two tets as (a, c, r0, r1) and (a, c, r1, r2).
  VId o[2][2];
  for (int t = 0; t < 2; ++t) {
    int k = 0;
    for (VId v : m_.element(two[t]))
      if (v != a && v != c) o[t][k++] = v;
    if (!same_parity(m_.element(two[t]), {a, c, o[t][0], o[t][1]})) std::swap(o[t][0], o[t][1]);
  }
  if (o[0][1] != o[1][0]) {
    if (o[1][1] != o[0][0]) return refuse(Reason::boundary_edge);  // not a 2-ring
    std::swap(o[0], o[1]);
  }
  const VId r0 = o[0][0], r1 = o[0][1], r2 = o[1][1];
  // Both faces (a, c, r0) and (a, c, r2) on the boundary: then the edge is a boundary edge
  // with an open ring of two tets.
  const VId f0[3] = {a, c, r0}, f2[3] = {a, c, r2};
  if (m_.elements_containing(f0, 3, nullptr, 0) != 1 ||
      m_.elements_containing(f2, 3, nullptr, 0) != 1)
    return refuse(Reason::boundary_edge);
  for (Space sp : {Space::world, Space::material})
    if (pred::orient3d(m_.position(sp, a).data(), m_.position(sp, c).data(),
                       m_.position(sp, r0).data(), m_.position(sp, r2).data()) != 0)
      return refuse(Reason::boundary_not_flat);
  const std::array<std::array<VId, 4>, 2> made = {{{r0, r1, r2, c}, {r0, r2, r1, a}}};
  if (cfg_.control_mesh)
    for (const auto& t : made)
      if (orientation(m_, Space::material, t) <= 0) return refuse(Reason::inverted_material);
  for (const auto& t : made)
    if (orientation(m_, Space::world, t) <= 0) return refuse(Reason::inverted_world);
  const EId old[2] = {two[0], two[1]};
  const double worst_old = worst_of(m_, measure_, old);
  for (const auto& t : made)
    if (!(goodness_of(m_, measure_, t) > worst_old)) return refuse(Reason::no_improvement);
  const VId bd[2] = {r0, r2};
  if (m_.any_element_containing(bd, 2)) {
    note(Op::flip22, Reason::link_condition);
    return Reason::link_condition;
  }
  return remembered(key, attempt(Op::flip22, [&] {
                      m_.remove_element(old[0]);
                      m_.remove_element(old[1]);
                      for (const auto& t : made) m_.add_element(t);
                      return Reason::ok;
                    }));
}

}  // namespace revmesh
