// Vertex smoothing (2D and 3D): an interior vertex v moves towards a target, to the best
// of the points v + s (target - v) for s = 1, 1/2, 1/4, 1/8 (a short line search along
// that direction). The target is
//   2D: the average of v's neighbours (Laplacian smoothing);
//   3D: the Chebyshev centre of v's star (thesis section 4.4.3): the centre of the
//       largest ball inside the polyhedron bounded by the faces opposite v, i.e. the
//       point deepest inside the region where v may go and keep every tet positive;
//       then, unless RemeshConfig::smoothing_ascent is off, a few steps up the gradient
//       of the star's worst goodness from the best of those points (climb_worst).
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
//
// The move is planned without touching the mesh (plan_smoothing), from v's star given as
// simplices: the star as it is, or as an enclosing operation would leave it (a
// contraction plans the smoothing of its kept vertex before it collapses anything). The
// star is taken in a canonical order (its simplices sorted), so that the plan depends on
// the star's elements and positions only, not on element ids.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "predicates/chebyshev.hpp"
#include "predicates/predicates.hpp"
#include "reference/mesh/barycentric.hpp"
#include "reference/remesh/remesher.hpp"

namespace revmesh {

namespace {

// Corner pointers of simplex s in space sp, with vertex v at position at (if given).
template <int D>
std::array<const double*, D + 1> corners_with(const Mesh<D>& m, const Simplex<D>& s, Space sp,
                                              VId v, const double* at) {
  std::array<const double*, D + 1> p;
  for (int i = 0; i <= D; ++i) p[i] = (s[i] == v && at) ? at : m.position(sp, s[i]).data();
  return p;
}

// The material position of v at world position `world`: by barycentric interpolation
// through the element of v's star (v where it is now) that contains it in world space.
// False if none does.
template <int D>
bool material_through_star(const Mesh<D>& m, VId v, const std::vector<Simplex<D>>& star,
                           const Point<D>& world, Point<D>& material) {
  for (const auto& el : star)
    if (map_through<D>(corners_with(m, el, Space::world, v, nullptr).data(),
                       corners_with(m, el, Space::material, v, nullptr).data(), world.data(),
                       material.data()))
      return true;
  return false;
}

template <int D>
double dot(const Point<D>& a, const Point<D>& b) {
  double s = 0;
  for (int k = 0; k < D; ++k) s += a[k] * b[k];
  return s;
}

// a minus its component along the unit vector u.
template <int D>
void take_out(Point<D>& a, const Point<D>& u) {
  const double c = dot<D>(a, u);
  for (int k = 0; k < D; ++k) a[k] -= c * u[k];
}

// a scaled to length 1; false (a unchanged) if its length is not above `at_least`.
template <int D>
bool normalise(Point<D>& a, double at_least) {
  const double len = std::sqrt(dot<D>(a, a));
  if (!(len > at_least)) return false;
  for (int k = 0; k < D; ++k) a[k] /= len;
  return true;
}

// The first D entries of a.
template <int D>
Point<D> first_of(const std::array<double, D + 1>& a) {
  Point<D> p;
  for (int k = 0; k < D; ++k) p[k] = a[k];
  return p;
}

template <int D>
double signed_measure(const std::array<const double*, D + 1>& c) {
  if constexpr (D == 2)
    return pred::orient2d_double(c[0], c[1], c[2]);
  else
    return pred::orient3d_double(c[0], c[1], c[2], c[3]);
}

}  // namespace

template <int D>
Reason Remesher<D>::can_smooth_vertex(VId v) const {
  if (!m_.vertex_alive(v) || m_.incident(v).empty()) return Reason::no_such_edge;
  if (m_.is_boundary_vertex(v)) return Reason::boundary_vertex;
  return Reason::ok;
}

template <>
bool Remesher<2>::smoothing_target(VId v, const std::vector<Simplex<2>>& star,
                                   Point<2>& avg) const {
  std::vector<VId> nb;
  for (const auto& s : star)
    for (VId w : s)
      if (w != v) nb.push_back(w);
  std::sort(nb.begin(), nb.end());
  nb.erase(std::unique(nb.begin(), nb.end()), nb.end());
  avg = {0, 0};
  for (VId w : nb)
    for (int k = 0; k < 2; ++k) avg[k] += m_.world(w)[k] / nb.size();
  return !nb.empty();
}

template <>
bool Remesher<3>::smoothing_target(VId v, const std::vector<Simplex<3>>& star,
                                   Point<3>& centre) const {
  // Each face f opposite v, ordered so that (f, v) is positive, bounds the half-space
  // n_f·x >= n_f·f0 with n_f = (f1 - f0) x (f2 - f0): the side where v keeps its tet
  // positive.
  thread_local std::vector<pred::HalfSpace<3>> h;
  h.clear();
  Point<3> lo = m_.world(v), hi = m_.world(v);
  for (const auto& s : star) {
    const int lv = static_cast<int>(std::find(s.begin(), s.end(), v) - s.begin());
    const Facet<3> f = facet_of<3>(s, lv);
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

// Steepest ascent of the star's worst goodness (on by default; --no-smoothing-ascent
// turns it off; Freitag and Ollivier-Gooch 1997, as Stellar smooths): from the best
// position so far, the gradient of the worst element's goodness with respect to v's world
// position, by central differences, and steps of 1/5, 1/10, ..., 1/160 of the star's mean
// edge length along it. When none of them improves the plan, the direction is bent along
// the elements that block it (bend_along_blocking) and the steps are tried again. Up to
// four times, while a step improves the plan. The gradient, the bend and the positions
// are constructions in floating point: each position is judged by `consider` exactly as
// the Chebyshev centre's line search judges its own.
namespace {
// No element of a star (an index of none).
constexpr std::size_t kNoElement = static_cast<std::size_t>(-1);
// The steps of the ascent, as fractions of the star's mean edge length.
constexpr std::array<double, 6> kAscentSteps = {0.2, 0.1, 0.05, 0.025, 0.0125, 0.00625};
// An element blocks the ascent if a step of this fraction would at least halve its measure.
constexpr double kBlockingStep = 0.025;
}  // namespace

template <int D>
template <class Consider>
void Remesher<D>::climb_worst(VId v, const std::vector<Simplex<D>>& star, Point<D> p,
                              Consider&& consider, SmoothingPlan& plan,
                              const std::size_t* plan_worst_element) const {
  // The scale of the steps: the mean distance from v, where it is now, to the other
  // corners of its star's elements (a link vertex counted once per element holding it).
  double scale = 0;
  int edges = 0;
  const Point<D>& x = m_.world(v);
  for (const auto& el : star)
    for (VId w : el)
      if (w != v) {
        double d2 = 0;
        for (int k = 0; k < D; ++k) d2 += (m_.world(w)[k] - x[k]) * (m_.world(w)[k] - x[k]);
        scale += std::sqrt(d2), ++edges;
      }
  if (edges == 0) return;
  scale /= edges;
  auto goodness_at = [&](const Simplex<D>& el, const Point<D>& q) {
    const auto w = corners_with(m_, el, Space::world, v, q.data());
    const auto mat = corners_with(m_, el, Space::material, v, nullptr);
    return measure_.goodness_of(measure_.value_of(w.data(), mat.data()));
  };
  for (int iteration = 0; iteration < 4; ++iteration) {
    const Simplex<D>* worst = nullptr;
    double g_worst = std::numeric_limits<double>::infinity();
    if (plan_worst_element && p == plan.world) {
      // consider() evaluated the star here when it took this position.
      if (*plan_worst_element != kNoElement) worst = &star[*plan_worst_element];
      g_worst = plan.worst;
    } else {
      for (const auto& el : star) {
        const double g = goodness_at(el, p);
        if (g < g_worst) g_worst = g, worst = &el;
      }
    }
    if (!worst || !std::isfinite(g_worst)) return;
    Point<D> dir;  // the gradient, then its direction
    const double h = 1e-6 * scale;
    for (int k = 0; k < D; ++k) {
      Point<D> up = p, down = p;
      up[k] += h;
      down[k] -= h;
      dir[k] = (goodness_at(*worst, up) - goodness_at(*worst, down)) / (2 * h);
    }
    if (!std::isfinite(dot<D>(dir, dir)) || !normalise<D>(dir, 0)) return;
    const double before = plan.worst;
    auto step_along = [&](const Point<D>& d) {
      for (double s : kAscentSteps) {
        Point<D> q;
        for (int k = 0; k < D; ++k) q[k] = p[k] + s * scale * d[k];
        consider(q);
      }
      return plan.worst > before;
    };
    if (!step_along(dir) &&
        !(bend_along_blocking(v, star, p, kBlockingStep * scale, dir) && step_along(dir)))
      return;
    p = plan.world;
  }
}

// The direction of the ascent bent along the elements that block it. When no step
// along the gradient improves the plan, the gradient most often points across the
// zero-measure plane of an element of the star that a short step already inverts, most
// often in material space (where v's star can be far from convex while its world star is
// not). Near p, each element's signed measure is an affine function of v's world
// position (in material space through the piecewise-affine map of the star); its
// gradient comes by central differences. The element that a step of length `shortest`
// along dir would shrink the most, if at least by half, is blocking: dir becomes the
// ascent projected onto the space orthogonal to the gradients of the blocking elements
// found so far, up to D - 1 of them (which leave a line). A projection never descends.
// False if nothing blocks, if p is too close to the star's boundary to take the
// differences, or if the ascent lies (nearly) across the blocking planes.
template <int D>
bool Remesher<D>::bend_along_blocking(VId v, const std::vector<Simplex<D>>& star, const Point<D>& p,
                                      double shortest, Point<D>& dir) const {
  // Per element and space: its measure at p and the measure's gradient.
  thread_local std::vector<std::array<double, D + 1>> affine;
  affine.assign(2 * star.size(), {});
  const Point<D> ascent = dir;
  // Calls use(i, world measure, material measure) for each element i of the star with v
  // at world position q; false if q is outside the star.
  auto measures_at = [&](const Point<D>& q, auto&& use) {
    Point<D> qm;
    if (!material_through_star<D>(m_, v, star, q, qm)) return false;
    for (std::size_t i = 0; i < star.size(); ++i)
      use(i, signed_measure<D>(corners_with(m_, star[i], Space::world, v, q.data())),
          signed_measure<D>(corners_with(m_, star[i], Space::material, v, qm.data())));
    return true;
  };
  if (!measures_at(p, [&](std::size_t i, double mw, double mm) {
        affine[2 * i][D] = mw, affine[2 * i + 1][D] = mm;
      }))
    return false;
  const double h = 1e-3 * shortest;
  for (int k = 0; k < D; ++k)
    for (int sign : {1, -1}) {
      Point<D> q = p;
      q[k] += sign * h;
      if (!measures_at(q, [&](std::size_t i, double mw, double mm) {
            affine[2 * i][k] += sign * mw / (2 * h);
            affine[2 * i + 1][k] += sign * mm / (2 * h);
          }))
        return false;
    }
  // The directions removed so far, orthonormal: dir is the ascent's projection onto the
  // space orthogonal to them.
  std::array<Point<D>, D - 1> removed;
  int n_removed = 0;
  while (n_removed < D - 1) {
    const std::array<double, D + 1>* blocking = nullptr;
    double most = -0.5;  // the relative change in measure a blocking element must reach
    for (std::size_t i = 0; i < affine.size(); ++i) {
      if (i % 2 == 1 && !cfg_.control_mesh) continue;
      const auto& a = affine[i];
      if (!(a[D] > 0)) continue;
      const double change = shortest * dot<D>(first_of<D>(a), dir) / a[D];
      if (change <= most) most = change, blocking = &a;
    }
    if (!blocking) break;
    // Gram-Schmidt: the blocking gradient's part orthogonal to those removed before.
    Point<D> e = first_of<D>(*blocking);
    for (int j = 0; j < n_removed; ++j) take_out<D>(e, removed[j]);
    if (!normalise<D>(e, 0)) return false;
    removed[n_removed++] = e;
    dir = ascent;
    for (int j = 0; j < n_removed; ++j) take_out<D>(dir, removed[j]);
    if (!normalise<D>(dir, 1e-6)) return false;  // the ascent is (nearly) all across them
  }
  return n_removed > 0;
}

template <int D>
typename Remesher<D>::SmoothingPlan Remesher<D>::plan_smoothing(
    VId v, const std::vector<Simplex<D>>& star_given) const {
  // Sorted, so that the plan does not depend on the order of the incidence lists (into
  // scratch whose room is reused: this runs for every smoothing and contraction tried).
  thread_local std::vector<Simplex<D>> star;
  star.assign(star_given.begin(), star_given.end());
  std::sort(star.begin(), star.end());
  SmoothingPlan plan;
  Point<D> target;
  if (!smoothing_target(v, star, target)) {
    plan.reason = Reason::degenerate;
    return plan;
  }
  plan.reason = Reason::outside_star;  // the most informative failure seen
  const Point<D> x = m_.world(v);
  bool found = false;
  // Once a move is found, a cheap necessary condition for a candidate to replace it, in
  // world space only: every element positive and better than the plan's worst. Most
  // candidates of the ascent fail it on one element, before their material position is
  // looked up. The element that refused the last candidate is tried first: along a line
  // the same one tends to refuse. (NaN goodness refuses nothing, as in consider below.)
  // A candidate that passes keeps its elements' goodness in `seen` for consider.
  thread_local std::vector<double> seen;
  seen.resize(star.size());
  std::size_t refuser = 0;
  // The star's index of the element whose goodness is plan.worst (the first such), for the
  // ascent, which starts from the plan's position.
  std::size_t plan_worst_element = kNoElement;
  auto may_beat_plan = [&](const Point<D>& world) {
    for (std::size_t k = 0; k < star.size(); ++k) {
      const std::size_t i = k == 0 ? refuser : (k - 1 < refuser ? k - 1 : k);
      const auto w = corners_with(m_, star[i], Space::world, v, world.data());
      const auto mat = corners_with(m_, star[i], Space::material, v, nullptr);  // unused
      const bool positive = pred::orient<D>(w.data()) > 0;
      if (positive)
        seen[i] = measure_.goodness_of(measure_.value_of_positive(w.data(), mat.data()));
      if (!positive || seen[i] <= plan.worst) {
        refuser = i;
        return false;
      }
    }
    return true;
  };
  const bool world_only = !measure_.needs_material();
  // Judges v at world position p: the plan takes it if every element of the star is
  // positive in both spaces there and its worst goodness is the best so far.
  auto consider = [&](const Point<D>& world) {
    // Past may_beat_plan, the world orientations are known and the goodness is in `seen`.
    const bool seen_all = found && world_only;
    if (seen_all && !may_beat_plan(world)) return;
    Point<D> material;
    if (!material_through_star<D>(m_, v, star, world, material)) return;
    bool valid = true;
    double worst = std::numeric_limits<double>::infinity();
    std::size_t worst_element = kNoElement;
    for (std::size_t i = 0; i < star.size(); ++i) {
      const auto w = corners_with(m_, star[i], Space::world, v, world.data());
      const auto mat = corners_with(m_, star[i], Space::material, v, material.data());
      if (!seen_all && pred::orient<D>(w.data()) <= 0) {
        valid = false;
        plan.reason = Reason::inverted_world;
      } else if (cfg_.control_mesh && pred::orient<D>(mat.data()) <= 0) {
        valid = false;
        plan.reason = Reason::inverted_material;
      }
      if (!valid) break;
      const double g = seen_all
                           ? seen[i]
                           : measure_.goodness_of(measure_.value_of_positive(w.data(), mat.data()));
      if (g < worst) worst = g, worst_element = i;  // the first of the worst; NaN never
      // Once a move is found, a candidate whose star is already no better cannot replace
      // it: the rest of its star need not be evaluated (the plan is the same).
      if (found && !(worst > plan.worst)) {
        valid = false;
        break;
      }
    }
    if (valid && worst > plan.worst) {
      plan.world = world;
      plan.material = material;
      plan.worst = worst;
      plan_worst_element = worst_element;
      found = true;
    }
  };
  for (double s : {1.0, 0.5, 0.25, 0.125}) {
    Point<D> world;
    for (int k = 0; k < D; ++k) world[k] = x[k] + s * (target[k] - x[k]);
    consider(world);
  }
  if (D == 3 && cfg_.smoothing_ascent)
    climb_worst(v, star, found ? plan.world : x, consider, plan,
                world_only ? &plan_worst_element : nullptr);
  if (found) plan.reason = Reason::ok;
  return plan;
}

template <int D>
std::vector<Simplex<D>> Remesher<D>::star_simplices(VId v) const {
  std::vector<Simplex<D>> star;
  star.reserve(m_.incident(v).size());
  for (EId e : m_.incident(v)) star.push_back(m_.element(e));
  return star;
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
  const SmoothingPlan plan = plan_smoothing(v, star_simplices(v));
  if (plan.reason != Reason::ok) {
    note(Op::smoothing, plan.reason);
    return remembered(key, plan.reason);
  }
  return remembered(key, smooth_vertex_as_planned(v, plan));
}

template <int D>
Reason Remesher<D>::smooth_vertex_as_planned(VId v, const SmoothingPlan& plan) {
  return attempt(Op::smoothing, [&] {
    m_.set_world(v, plan.world);
    m_.set_material(v, plan.material);
    return Reason::ok;
  });
}

template Reason Remesher<2>::can_smooth_vertex(VId) const;
template Reason Remesher<3>::can_smooth_vertex(VId) const;
template typename Remesher<2>::SmoothingPlan Remesher<2>::plan_smoothing(
    VId, const std::vector<Simplex<2>>&) const;
template typename Remesher<3>::SmoothingPlan Remesher<3>::plan_smoothing(
    VId, const std::vector<Simplex<3>>&) const;
template std::vector<Simplex<2>> Remesher<2>::star_simplices(VId) const;
template std::vector<Simplex<3>> Remesher<3>::star_simplices(VId) const;
template Reason Remesher<2>::smooth_vertex(VId);
template Reason Remesher<3>::smooth_vertex(VId);
template Reason Remesher<2>::smooth_vertex_as_planned(VId, const SmoothingPlan&);
template Reason Remesher<3>::smooth_vertex_as_planned(VId, const SmoothingPlan&);

}  // namespace revmesh
