// Vertex smoothing (2D): an interior vertex v moves towards the average of its
// neighbours in world space, to the best of the points v + s (avg - v) for
// s = 1, 1/2, 1/4, 1/8 (a short line search along that direction).
//
//      x---x---x             x---x---x
//      |  /|\  |             |\  |  /|
//      | / | \ |    ==>      | \ | / |       same triangles, v moved
//      x---v---x             x---v---x
//
// The material position follows by barycentric interpolation, through the world
// triangle of v's star (before the move) that contains the new world position.
// Precondition: v is interior (boundary vertices never move); the target lies in v's
//   star in world space.
// Postcondition: same connectivity; every triangle of the star positive in both spaces
//   and the worst one strictly better (judged by attempt()).
// Inverse: moving v back (undone through the journal).
#include <limits>

#include "predicates/predicates.hpp"
#include "reference/remesher.hpp"

namespace revmesh {

template <>
Reason Remesher<2>::can_smooth_vertex(VId v) const {
  if (!m_.vertex_alive(v) || m_.incident(v).empty()) return Reason::no_such_edge;
  if (m_.is_boundary_vertex(v)) return Reason::boundary_vertex;
  return Reason::ok;
}

template <>
Reason Remesher<2>::smooth_vertex(VId v) {
  const Reason why = can_smooth_vertex(v);
  if (why != Reason::ok) {
    note("smoothing", why);
    return why;
  }
  const std::vector<EId> star = m_.incident(v);
  Point<2> avg{0, 0};
  const auto nb = m_.vertex_neighbors(v);
  for (VId w : nb)
    for (int k = 0; k < 2; ++k) avg[k] += m_.world(w)[k] / nb.size();
  // Evaluate the candidates (each tried and rolled back), keep the best valid one.
  double best = -std::numeric_limits<double>::infinity();
  Point<2> best_world{}, best_material{};
  bool found = false;
  Reason why_not = Reason::outside_star;  // the most informative failure seen
  const Point<2> x = m_.world(v);
  for (double s : {1.0, 0.5, 0.25, 0.125}) {
    const Point<2> target{x[0] + s * (avg[0] - x[0]), x[1] + s * (avg[1] - x[1])};
    Point<2> material;
    if (!interpolate_material(star, target, material)) continue;
    Transaction<Mesh<2>> probe(m_);
    m_.set_world(v, target);
    m_.set_material(v, material);
    bool valid = true;
    for (EId e : star) {
      if (pred::orient<2>(m_.corners(Space::world, e).data()) <= 0) {
        valid = false;
        why_not = Reason::inverted_world;
      } else if (cfg_.control_mesh && pred::orient<2>(m_.corners(Space::material, e).data()) <= 0) {
        valid = false;
        why_not = Reason::inverted_material;
      }
    }
    const double worst = worst_goodness(star);
    if (valid && worst > best) {
      best = worst;
      best_world = target;
      best_material = material;
      found = true;
    }
  }
  if (!found) {
    note("smoothing", why_not);
    return why_not;
  }
  return attempt("smoothing", [&] {
    m_.set_world(v, best_world);
    m_.set_material(v, best_material);
    return Reason::ok;
  });
}

}  // namespace revmesh
