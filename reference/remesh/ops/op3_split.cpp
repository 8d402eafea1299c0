// Edge split (3D; trace op `insertion`) and the boundary refinement pass (thesis section
// 5.2.2, fig. 5.5c: "an additional global refinement pass on the boundary tetrahedra").
//
//          a                      a
//         /|\                    /|\ .
//        / | \                  / m \        every tet (a, b, x, y) around the edge
//       x--|--y      ==>       x--|--y       becomes (m, b, x, y) and (a, m, x, y)
//        \ | /                  \ | /
//         \|/                    \|/
//          b                      b
//
// The new vertex m is the edge's midpoint, in both spaces, rounded. Inside the mesh that
// is enough: the old tets' outer faces bound the new ones, and if all are positive they
// fill the same region. On the boundary, the boundary facets holding the edge are split
// too, and m must lie on them exactly (in both spaces): true where the coordinates of a and
// b agree, as on the faces of a box; the split is refused (boundary_not_flat) otherwise.
// A split refines, it does not improve: attempt() keeps it if it is valid.
// Precondition: a-b an edge; m on the boundary exactly if the edge is.
// Postcondition: the same region with twice as many tets around a-b; all positive.
// Inverse: the contraction of m into a (undone through the journal).
#include <algorithm>

#include "invariants/checker.hpp"
#include "reference/remesh/ops/op3_candidates.hpp"
#include "reference/remesh/remesher.hpp"

namespace revmesh {

using namespace op3;

template <>
Reason Remesher<3>::split_edge(VId a, VId b) {
  const std::vector<EId> ring = m_.elements_around_edge(a, b);
  if (ring.empty()) {
    note(Op::edge_split, Reason::no_such_edge);
    return Reason::no_such_edge;
  }
  Point<3> mw, mm;
  for (int k = 0; k < 3; ++k) {
    mw[k] = 0.5 * (m_.world(a)[k] + m_.world(b)[k]);
    mm[k] = 0.5 * (m_.material(a)[k] + m_.material(b)[k]);
  }
  // The boundary facets holding the edge, before and after, on the flat pieces.
  for (Space sp : {Space::world, Space::material}) {
    const Point<3>& mid = sp == Space::world ? mw : mm;
    std::vector<const double*> pts;
    for (EId e : ring)
      for (int i = 0; i < 4; ++i) {
        if (m_.neighbor(e, i) != kNone) continue;
        const Facet<3> f = m_.facet(e, i);
        if (std::find(f.begin(), f.end(), a) == f.end() ||
            std::find(f.begin(), f.end(), b) == f.end())
          continue;
        for (VId w : f) pts.push_back(m_.position(sp, w).data());
        for (VId end : {a, b})
          for (VId w : f) pts.push_back(w == end ? mid.data() : m_.position(sp, w).data());
      }
    if (!on_flat_pieces<3>(pts)) {
      note(Op::edge_split, Reason::boundary_not_flat);
      return Reason::boundary_not_flat;
    }
  }
  refining_ = true;
  struct Reset {
    bool& flag;
    ~Reset() { flag = false; }
  } reset{refining_};
  return attempt(Op::edge_split, [&] {
    std::vector<Simplex<3>> halves;
    for (EId e : ring) {
      Simplex<3> s = m_.element(e);
      Simplex<3> t = s;
      std::replace(s.begin(), s.end(), b, kNone);  // (m, ...) placeholders, set below
      std::replace(t.begin(), t.end(), a, kNone);
      halves.push_back(s);
      halves.push_back(t);
    }
    const VId mv = m_.add_vertex(mw, mm);
    for (EId e : ring) m_.remove_element(e);
    for (auto& h : halves) {
      std::replace(h.begin(), h.end(), kNone, mv);
      m_.add_element(h);
    }
    return Reason::ok;
  });
}

template <>
std::size_t Remesher<3>::refine_boundary() {
  std::vector<std::pair<VId, VId>> edges;
  for (EId e = 0; e < m_.element_slots(); ++e) {
    if (!m_.element_alive(e)) continue;
    for (int i = 0; i < 4; ++i) {
      if (m_.neighbor(e, i) != kNone) continue;
      const Facet<3> f = m_.facet(e, i);
      for (int k = 0; k < 3; ++k)
        edges.emplace_back(std::min(f[k], f[(k + 1) % 3]), std::max(f[k], f[(k + 1) % 3]));
    }
  }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  std::size_t kept = 0;
  for (const auto& [a, b] : edges) kept += split_edge(a, b) == Reason::ok;
  return kept;
}

}  // namespace revmesh
