// Vertex insertion (2D), Bowyer-Watson style (thesis Algorithm 3).
//
//      x-------x              x-------x
//      |\  t  /|              |\  |  /|
//      | \   / |     ==>      | \ | / |     the cavity (t and every neighbour whose
//      |  \ /  |              |---p---|     circumcircle strictly contains p) is
//      x---x---x              x---x---x     re-filled by joining p to its boundary
//
// p is the centroid of the bad triangle t in world space; its material position is
// interpolated through t. The cavity grows from t across facets, by exact incircle
// tests in world space (only through positive triangles). Vertices left inside the
// cavity are removed. Then p is smoothed.
// Precondition: t is positive in world space (so it contains its centroid).
// Postcondition: one new vertex p, the cavity re-triangulated as a fan around p; every
//   new triangle positive in both spaces (judged by attempt()).
// Inverse: undone through the journal.
#include <algorithm>

#include "predicates/predicates.hpp"
#include "reference/remesh/remesher.hpp"

namespace revmesh {

namespace {
std::vector<EId> dig_cavity(const Mesh<2>& m, EId t, const Point<2>& p) {
  std::vector<EId> cavity = {t};
  for (std::size_t k = 0; k < cavity.size(); ++k)
    for (int i = 0; i < 3; ++i) {
      const EId f = m.neighbor(cavity[k], i);
      if (f == kNone || std::find(cavity.begin(), cavity.end(), f) != cavity.end()) continue;
      const auto c = m.corners(Space::world, f);
      if (pred::orient2d(c[0], c[1], c[2]) <= 0) continue;
      if (pred::incircle(c[0], c[1], c[2], p.data()) > 0) cavity.push_back(f);
    }
  return cavity;
}
}  // namespace

template <>
Reason Remesher<2>::insert_vertex(EId t) {
  return attempt(Op::insertion, [&] {
    if (!m_.element_alive(t)) return Reason::no_such_edge;
    const auto c = m_.corners(Space::world, t);
    if (pred::orient2d(c[0], c[1], c[2]) <= 0) return Reason::degenerate;
    Point<2> p{(c[0][0] + c[1][0] + c[2][0]) / 3, (c[0][1] + c[1][1] + c[2][1]) / 3};
    Point<2> material;
    if (!interpolate_material({t}, p, material)) return Reason::degenerate;
    const std::vector<EId> cavity = dig_cavity(m_, t, p);
    // Boundary facets of the cavity, each oriented so that (facet, p) is positive when
    // p sees it from inside.
    std::vector<Facet<2>> rim;
    std::vector<VId> touched;
    for (EId e : cavity)
      for (int i = 0; i < 3; ++i) {
        const EId f = m_.neighbor(e, i);
        if (f == kNone || std::find(cavity.begin(), cavity.end(), f) == cavity.end())
          rim.push_back(m_.facet(e, i));
        for (VId w : m_.element(e)) touched.push_back(w);
      }
    const VId pv = m_.add_vertex(p, material);
    for (EId e : cavity) m_.remove_element(e);
    for (const auto& f : rim) m_.add_element({f[0], f[1], pv});
    // Vertices strictly inside the cavity now belong to no triangle.
    std::sort(touched.begin(), touched.end());
    touched.erase(std::unique(touched.begin(), touched.end()), touched.end());
    for (VId w : touched)
      if (m_.incident(w).empty()) m_.remove_vertex(w);
    smooth_vertex(pv);
    return Reason::ok;
  });
}

}  // namespace revmesh
