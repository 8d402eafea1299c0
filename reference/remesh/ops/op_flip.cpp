// Edge flip (2D): the two triangles on an interior edge a-b are replaced by the two on
// the other diagonal c-d of their quadrilateral.
//
//         c                 c
//        / \               /|\ .
//       /   \             / | \ .
//      a-----b    ==>    a  |  b
//       \   /             \ | / .
//        \ /               \|/ .
//         d                 d
//   (a,b,c) + (b,a,d)   (a,d,c) + (d,b,c)
//
// Precondition: a-b is an edge with exactly two triangles (a boundary edge has one and
//   is never flipped: a flip cannot change the boundary). The quadrilateral must be
//   strictly convex in world space (both new triangles positive, exact orient2d), and in
//   material space when the control mesh is on.
// Postcondition: same vertices, same region, edge c-d instead of a-b.
// Inverse: the flip of c-d (the journal undoes it; nobody calls it for that).
#include <algorithm>

#include "predicates/predicates.hpp"
#include "reference/remesh/remesher.hpp"

namespace revmesh {

namespace {
// The triangles on edge a-b: t1 = (a,b,c) and t2 = (b,a,d) up to rotation.
struct FlipQuad {
  EId t1 = kNone, t2 = kNone;
  VId c = kNone, d = kNone;
};

FlipQuad find_quad(const Mesh<2>& m, VId a, VId b) {
  FlipQuad q;
  if (!m.vertex_alive(a) || !m.vertex_alive(b)) return q;
  const auto ring = m.elements_around_edge(a, b);
  if (ring.size() != 2) return q;
  for (EId e : ring) {
    const auto& s = m.element(e);
    const int i = m.local_index(e, a);
    if (s[(i + 1) % 3] == b) {  // a -> b counter-clockwise in e
      q.t1 = e;
      q.c = s[(i + 2) % 3];
    } else {  // b -> a counter-clockwise: (b, a, d) up to rotation
      q.t2 = e;
      q.d = s[(i + 1) % 3];
    }
  }
  if (q.t1 == kNone || q.t2 == kNone) q.t1 = q.t2 = kNone;  // both same side: broken
  return q;
}

bool positive(const Mesh<2>& m, Space s, VId x, VId y, VId z) {
  return pred::orient2d(m.position(s, x).data(), m.position(s, y).data(), m.position(s, z).data()) >
         0;
}
}  // namespace

template <>
Reason Remesher<2>::can_flip_edge(VId a, VId b) const {
  if (!m_.vertex_alive(a) || !m_.vertex_alive(b)) return Reason::no_such_edge;
  const auto ring = m_.elements_around_edge(a, b);
  if (ring.empty()) return Reason::no_such_edge;
  if (ring.size() == 1) return Reason::boundary_edge;
  const FlipQuad q = find_quad(m_, a, b);
  if (q.t1 == kNone) return Reason::degenerate;
  if (q.c == q.d) return Reason::link_condition;
  // The geometry first: it depends only on the two triangles (see flip_edge).
  if (!positive(m_, Space::world, a, q.d, q.c) || !positive(m_, Space::world, q.d, b, q.c))
    return Reason::not_convex;
  if (cfg_.control_mesh &&
      (!positive(m_, Space::material, a, q.d, q.c) || !positive(m_, Space::material, q.d, b, q.c)))
    return Reason::inverted_material;
  const VId cd[2] = {q.c, q.d};
  if (m_.any_element_containing(cd, 2)) return Reason::link_condition;
  return Reason::ok;
}

template <>
Reason Remesher<2>::flip_edge(VId a, VId b) {
  // The verdict depends only on the two triangles on a-b, but for the link condition,
  // which is never remembered (RejectionMemory); and on the order of a and b, which
  // orders the new triangles' vertices (and so the rounding of their quality).
  const RejectionMemory::Key key{Op::flip, {a, b, kNone}};
  Reason why;
  if (recalled(key, why)) return why;
  return remembered(key, attempt(Op::flip, [&] {
                      const Reason why = can_flip_edge(a, b);
                      if (why != Reason::ok) return why;
                      const FlipQuad q = find_quad(m_, a, b);
                      m_.remove_element(q.t1);
                      m_.remove_element(q.t2);
                      m_.add_element({a, q.d, q.c});
                      m_.add_element({q.d, b, q.c});
                      return Reason::ok;
                    }));
}

}  // namespace revmesh
