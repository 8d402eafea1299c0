// Edge contraction (3D): the precondition of the half-edge collapse of op_contract.cpp.
//
// Vertex `gone` is merged into `keep`; the tets on the edge disappear and the rest of
// gone's star is re-attached to keep. In 3D only an interior `gone` may disappear (the
// boundary as a point set is then untouched; collapsing along an exactly flat boundary
// face is not implemented, docs/decisions.md).
//
// The link condition (Dey, Edelsbrunner et al.): the collapse keeps the mesh a manifold
// iff  Lk(keep) ∩ Lk(gone) = Lk(keep-gone), where the link of a vertex is the set of
// vertices, edges and triangles of its star's tets not containing it, and the link of
// the edge is the ring of vertices and edges of its tets not containing either end.
// For an interior `gone` no "ghost" vertex is needed (gone's link touches no boundary).
// Positivity of the re-attached tets in both spaces is judged by attempt().
#include <algorithm>
#include <iterator>

#include "reference/remesher.hpp"

namespace revmesh {

namespace {

using Edge = std::pair<VId, VId>;
using Tri = std::array<VId, 3>;

Edge edge(VId x, VId y) {
  return {std::min(x, y), std::max(x, y)};
}

// The link of v: its vertices, edges and triangles, each sorted and unique.
struct Link {
  std::vector<VId> vertices;
  std::vector<Edge> edges;
  std::vector<Tri> triangles;
};

template <class T>
void sort_unique(std::vector<T>& v) {
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
}

template <class T>
std::size_t common(const std::vector<T>& x, const std::vector<T>& y) {
  std::vector<T> out;
  std::set_intersection(x.begin(), x.end(), y.begin(), y.end(), std::back_inserter(out));
  return out.size();
}

Link vertex_link(const Mesh<3>& m, VId v) {
  Link l;
  for (EId e : m.incident(v)) {
    Tri t;
    int k = 0;
    for (VId w : m.element(e))
      if (w != v) t[k++] = w;
    std::sort(t.begin(), t.end());
    l.triangles.push_back(t);
    for (int i = 0; i < 3; ++i) {
      l.vertices.push_back(t[i]);
      l.edges.push_back(edge(t[i], t[(i + 1) % 3]));
    }
  }
  sort_unique(l.vertices);
  sort_unique(l.edges);
  sort_unique(l.triangles);
  return l;
}

}  // namespace

template <>
Reason Remesher<3>::can_contract_edge(VId keep, VId gone) const {
  if (keep == gone || !m_.vertex_alive(keep) || !m_.vertex_alive(gone)) return Reason::no_such_edge;
  const std::vector<EId> ring = m_.elements_around_edge(keep, gone);
  if (ring.empty()) return Reason::no_such_edge;
  if (m_.is_boundary_vertex(gone)) return Reason::boundary_vertex;
  // Lk(keep-gone): the other two vertices of each ring tet and the edge between them.
  std::vector<VId> ring_vertices;
  std::vector<Edge> ring_edges;
  for (EId e : ring) {
    VId o[2];
    int k = 0;
    for (VId w : m_.element(e))
      if (w != keep && w != gone) o[k++] = w;
    ring_vertices.push_back(o[0]);
    ring_vertices.push_back(o[1]);
    ring_edges.push_back(edge(o[0], o[1]));
  }
  sort_unique(ring_vertices);
  sort_unique(ring_edges);
  const Link lk = vertex_link(m_, keep), lg = vertex_link(m_, gone);
  // Lk(edge) lies in both links; the condition is that nothing else does.
  if (common(lk.vertices, lg.vertices) != ring_vertices.size() ||
      common(lk.edges, lg.edges) != ring_edges.size() || common(lk.triangles, lg.triangles) != 0)
    return Reason::link_condition;
  return Reason::ok;
}

}  // namespace revmesh
