// Edge contraction (3D): the precondition of the half-edge collapse of op_contract.cpp.
//
// Vertex `gone` is merged into `keep`; the tets on the edge disappear and the rest of
// gone's star is re-attached to keep. A boundary `gone` may disappear only into a
// neighbour along a boundary edge, where the boundary around it is one exact plane in
// both spaces (trace op `contraction`; counted as boundary_contraction): its boundary
// facets are then re-tessellated within that plane, and the boundary as a point set is
// the same.
//
// The link condition (Dey, Edelsbrunner et al.): the collapse keeps the mesh a manifold
// iff  Lk(keep) ∩ Lk(gone) = Lk(keep-gone), where the link of a vertex is the set of
// vertices, edges and triangles of its star's tets not containing it, and the link of
// the edge is the ring of vertices and edges of its tets not containing either end.
// At the boundary the links are those of the mesh coned to a "ghost" vertex (Dey et al.
// 1999), so that the contraction cannot glue the boundary onto itself either.
// Positivity of the re-attached tets in both spaces is judged by attempt().
#include <algorithm>

#include "invariants/checker.hpp"
#include "predicates/predicates.hpp"
#include "reference/remesh/remesher.hpp"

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

// How many entries two sorted, unique vectors have in common.
template <class T>
std::size_t common(const std::vector<T>& x, const std::vector<T>& y) {
  std::size_t n = 0;
  for (auto i = x.begin(), j = y.begin(); i != x.end() && j != y.end();) {
    if (*i < *j) {
      ++i;
    } else if (*j < *i) {
      ++j;
    } else {
      ++n, ++i, ++j;
    }
  }
  return n;
}

// The ghost vertex: the mesh's boundary coned to one extra vertex, so that the link
// condition also sees the boundary (Dey, Edelsbrunner, Guha and Nekhayev, "Topology
// preserving edge contraction", 1999).
constexpr VId kGhost = -2;

// The link of v, with the ghost: each boundary facet (v, x, y) adds the ghost tet's
// triangle (x, y, ghost), its edges and the ghost. Into l, whose room is reused.
void vertex_link(const Mesh<3>& m, VId v, Link& l) {
  l.vertices.clear();
  l.edges.clear();
  l.triangles.clear();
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
    const int lv = m.local_index(e, v);
    for (int i = 0; i < 4; ++i) {
      if (i == lv || m.neighbor(e, i) != kNone) continue;
      VId xy[2];
      int j = 0;
      for (VId w : m.facet(e, i))
        if (w != v) xy[j++] = w;
      Tri g = {kGhost, xy[0], xy[1]};
      std::sort(g.begin(), g.end());
      l.triangles.push_back(g);
      l.vertices.push_back(kGhost);
      l.edges.push_back(edge(kGhost, xy[0]));
      l.edges.push_back(edge(kGhost, xy[1]));
      l.edges.push_back(edge(xy[0], xy[1]));
    }
  }
  sort_unique(l.vertices);
  sort_unique(l.edges);
  sort_unique(l.triangles);
}

// The tets on the edge keep-gone, into ring.
void edge_tets(const Mesh<3>& m, VId keep, VId gone, std::vector<EId>& ring) {
  ring.clear();
  for (EId e : m.incident(keep))
    if (m.local_index(e, gone) >= 0) ring.push_back(e);
}

}  // namespace

// (Scratch below is thread_local, its room reused from call to call: these run for every
// contraction tried.)
template <>
Reason Remesher<3>::contraction_allowed(VId keep, VId gone) const {
  if (keep == gone || !m_.vertex_alive(keep) || !m_.vertex_alive(gone)) return Reason::no_such_edge;
  thread_local std::vector<EId> ring;
  thread_local std::vector<const double*> world, material;
  edge_tets(m_, keep, gone, ring);
  if (ring.empty()) return Reason::no_such_edge;
  if (m_.is_boundary_vertex(gone)) {
    // gone may disappear into keep along a boundary edge of an exactly flat piece of
    // boundary (in both spaces): the boundary facets around it are re-tessellated within it.
    bool on_boundary_edge = false;
    world.clear();
    material.clear();
    for (EId e : m_.incident(gone)) {
      const int lg = m_.local_index(e, gone);
      for (int i = 0; i < 4; ++i) {
        if (i == lg || m_.neighbor(e, i) != kNone) continue;
        const Facet<3> f = m_.facet(e, i);
        on_boundary_edge = on_boundary_edge || std::find(f.begin(), f.end(), keep) != f.end();
        for (VId w : f) {
          world.push_back(m_.world(w).data());
          material.push_back(m_.material(w).data());
        }
      }
    }
    if (!on_boundary_edge) return Reason::boundary_vertex;
    if (!exactly_flat<3>(world) || !exactly_flat<3>(material)) {
      // Not one plane: then gone must be on a feature edge (its boundary two planes, with
      // exactly two crease edges along the line where they meet) and keep its neighbour
      // along it; the boundary facets around gone are then re-tessellated within the two
      // planes (world and material hold the facets in groups of three).
      if (!on_flat_pieces<3>(world) || !on_flat_pieces<3>(material))
        return Reason::boundary_not_flat;
      thread_local std::vector<VId> creases;  // scratch, its room reused
      crease_neighbours(m_, gone, creases);
      if (creases.size() != 2 || std::find(creases.begin(), creases.end(), keep) == creases.end())
        return Reason::boundary_not_flat;
    }
  }
  return Reason::ok;
}

template <>
Reason Remesher<3>::link_condition(VId keep, VId gone) const {
  thread_local std::vector<EId> ring;
  thread_local std::vector<VId> ring_vertices;
  thread_local std::vector<Edge> ring_edges;
  thread_local Link lk, lg;
  edge_tets(m_, keep, gone, ring);
  // Lk(keep-gone): the other two vertices of each ring tet and the edge between them; with
  // the ghost, each boundary facet (keep, gone, x) adds the edge (x, ghost).
  ring_vertices.clear();
  ring_edges.clear();
  for (EId e : ring) {
    VId o[2];
    int k = 0;
    for (VId w : m_.element(e))
      if (w != keep && w != gone) o[k++] = w;
    ring_vertices.push_back(o[0]);
    ring_vertices.push_back(o[1]);
    ring_edges.push_back(edge(o[0], o[1]));
    for (int i = 0; i < 4; ++i) {
      if (m_.neighbor(e, i) != kNone) continue;
      const Facet<3> f = m_.facet(e, i);
      if (std::find(f.begin(), f.end(), keep) == f.end() ||
          std::find(f.begin(), f.end(), gone) == f.end())
        continue;
      const VId x = m_.element(e)[i] == o[0] ? o[1] : o[0];  // the facet's third vertex
      ring_vertices.push_back(kGhost);
      ring_vertices.push_back(x);
      ring_edges.push_back(edge(kGhost, x));
    }
  }
  sort_unique(ring_vertices);
  sort_unique(ring_edges);
  vertex_link(m_, keep, lk);
  vertex_link(m_, gone, lg);
  // Lk(edge) lies in both links; the condition is that nothing else does.
  if (common(lk.vertices, lg.vertices) != ring_vertices.size() ||
      common(lk.edges, lg.edges) != ring_edges.size() || common(lk.triangles, lg.triangles) != 0)
    return Reason::link_condition;
  return Reason::ok;
}

}  // namespace revmesh
