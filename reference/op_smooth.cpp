// Vertex smoothing (2D and 3D): an interior vertex v moves towards a target, to the best
// of the points v + s (target - v) for s = 1, 1/2, 1/4, 1/8 (a short line search along
// that direction). The target is
//   2D: the average of v's neighbours (Laplacian smoothing);
//   3D: the Chebyshev centre of v's star (thesis section 4.4.3): the centre of the
//       largest ball inside the polyhedron bounded by the faces opposite v, i.e. the
//       point deepest inside the region where v may go and keep every tet positive.
//
//      x---x---x             x---x---x
//      |  /|\  |             |\  |  /|
//      | / | \ |    ==>      | \ | / |       same elements, v moved
//      x---v---x             x---v---x
//
// The material position follows by barycentric interpolation, through the world
// element of v's star (before the move) that contains the new world position.
// Precondition: v is interior (boundary vertices never move); the target lies in v's
//   star in world space.
// Postcondition: same connectivity; every element of the star positive in both spaces
//   and the worst one strictly better (judged by attempt()).
// Inverse: moving v back (undone through the journal).
#include <algorithm>
#include <limits>

#include "predicates/chebyshev.hpp"
#include "predicates/predicates.hpp"
#include "reference/remesher.hpp"

namespace revmesh {

template <int D>
Reason Remesher<D>::can_smooth_vertex(VId v) const {
  if (!m_.vertex_alive(v) || m_.incident(v).empty()) return Reason::no_such_edge;
  if (m_.is_boundary_vertex(v)) return Reason::boundary_vertex;
  return Reason::ok;
}

template <>
bool Remesher<2>::smoothing_target(VId v, Point<2>& avg) const {
  avg = {0, 0};
  const auto nb = m_.vertex_neighbors(v);
  for (VId w : nb)
    for (int k = 0; k < 2; ++k) avg[k] += m_.world(w)[k] / nb.size();
  return !nb.empty();
}

template <>
bool Remesher<3>::smoothing_target(VId v, Point<3>& centre) const {
  // Each face f opposite v, ordered so that (f, v) is positive, bounds the half-space
  // n_f·x >= n_f·f0 with n_f = (f1 - f0) x (f2 - f0): the side where v keeps its tet
  // positive.
  std::vector<pred::HalfSpace<3>> h;
  Point<3> lo = m_.world(v), hi = m_.world(v);
  for (EId e : m_.incident(v)) {
    const Facet<3> f = m_.facet(e, m_.local_index(e, v));
    const Point<3>&p0 = m_.world(f[0]), &p1 = m_.world(f[1]), &p2 = m_.world(f[2]);
    const double u[3] = {p1[0] - p0[0], p1[1] - p0[1], p1[2] - p0[2]};
    const double w[3] = {p2[0] - p0[0], p2[1] - p0[1], p2[2] - p0[2]};
    pred::HalfSpace<3> hs;
    hs.n = {u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]};
    hs.b = hs.n[0] * p0[0] + hs.n[1] * p0[1] + hs.n[2] * p0[2];
    h.push_back(hs);
    for (VId x : f)
      for (int k = 0; k < 3; ++k) {
        lo[k] = std::min(lo[k], m_.world(x)[k]);
        hi[k] = std::max(hi[k], m_.world(x)[k]);
      }
  }
  const auto c = pred::chebyshev_centre<3>(h, lo, hi);
  if (!c.found) return false;
  centre = c.centre;
  return true;
}

template <int D>
Reason Remesher<D>::smooth_vertex(VId v) {
  // Everything below depends only on v's star (RejectionMemory).
  const RejectionMemory::Key key{Op::smoothing, {v, kNone, kNone}};
  Reason why;
  if (recalled(key, why)) return why;
  why = can_smooth_vertex(v);
  if (why != Reason::ok) {
    note(Op::smoothing, why);
    return remembered(key, why);
  }
  const std::vector<EId> star = m_.incident(v);
  Point<D> target;
  if (!smoothing_target(v, target)) {
    note(Op::smoothing, Reason::degenerate);
    return remembered(key, Reason::degenerate);
  }
  // Evaluate the candidates (each tried and rolled back), keep the best valid one.
  double best = -std::numeric_limits<double>::infinity();
  Point<D> best_world{}, best_material{};
  bool found = false;
  Reason why_not = Reason::outside_star;  // the most informative failure seen
  const Point<D> x = m_.world(v);
  for (double s : {1.0, 0.5, 0.25, 0.125}) {
    Point<D> candidate;
    for (int k = 0; k < D; ++k) candidate[k] = x[k] + s * (target[k] - x[k]);
    Point<D> material;
    if (!interpolate_material(star, candidate, material)) continue;
    Transaction<Mesh<D>> probe(m_);
    m_.set_world(v, candidate);
    m_.set_material(v, material);
    bool valid = true;
    for (EId e : star) {
      if (pred::orient<D>(m_.corners(Space::world, e).data()) <= 0) {
        valid = false;
        why_not = Reason::inverted_world;
      } else if (cfg_.control_mesh && pred::orient<D>(m_.corners(Space::material, e).data()) <= 0) {
        valid = false;
        why_not = Reason::inverted_material;
      }
    }
    const double worst = worst_goodness(star);
    if (valid && worst > best) {
      best = worst;
      best_world = candidate;
      best_material = material;
      found = true;
    }
  }
  if (!found) {
    note(Op::smoothing, why_not);
    return remembered(key, why_not);
  }
  return remembered(key, attempt(Op::smoothing, [&] {
                      m_.set_world(v, best_world);
                      m_.set_material(v, best_material);
                      return Reason::ok;
                    }));
}

template Reason Remesher<2>::can_smooth_vertex(VId) const;
template Reason Remesher<3>::can_smooth_vertex(VId) const;
template Reason Remesher<2>::smooth_vertex(VId);
template Reason Remesher<3>::smooth_vertex(VId);

}  // namespace revmesh
