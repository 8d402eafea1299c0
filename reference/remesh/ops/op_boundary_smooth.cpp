// Boundary smoothing (2D and 3D; trace op `smoothing`): a boundary vertex v whose boundary
// around it is flat, on one exact line (2D) or plane (3D) in both spaces, moves within it,
// in material space towards the average of its boundary neighbours, to the best of
// v + s (target - v) for s = 1, 1/2, 1/4, 1/8; its world position follows as the
// deformation (which drives the boundary) places it.
//
//      x-----x-----x            x-----x-----x
//      |\    |    /|            | \   |   / |
//      | \   |   / |   ==>      |  \  |  /  |     v slides along the flat boundary;
//      x--x--v--x--x            x--x-v---x--x     the boundary stays the same point set
//
// The boundary as a point set stays the same only if v stays exactly on that line or
// plane, in both spaces: a rounded position generally is not. Where the flat piece is
// perpendicular to a coordinate axis (all its points share one coordinate exactly, as on
// the faces of a box), that coordinate of the candidate is set to the shared value; then
// every candidate is judged exactly (its points flat in both spaces), and one that is not
// is refused (boundary_not_flat). On a feature edge (3D: the boundary around v is two
// planes, v on the line where they meet, with two crease edges along it) v moves along
// that line, towards its two neighbours on it. Corners (three or more creases) never move.
// Precondition: v on the boundary, its boundary facets flat in both spaces.
// Postcondition: the same connectivity; every element of v's star positive in both spaces,
//   the worst one strictly better (attempt()); v on the same flat piece of boundary.
// Inverse: moving v back (undone through the journal).
#include <algorithm>
#include <limits>

#include "invariants/checker.hpp"
#include "predicates/predicates.hpp"
#include "reference/mesh/barycentric.hpp"
#include "reference/remesh/remesher.hpp"

namespace revmesh {

namespace {

// v's boundary facets, as consecutive groups of D vertices, into out.
template <int D>
void boundary_facets(const Mesh<D>& m, VId v, std::vector<VId>& out) {
  out.clear();
  for (EId e : m.incident(v)) {
    const int lv = m.local_index(e, v);
    for (int i = 0; i <= D; ++i)
      if (i != lv && m.neighbor(e, i) == kNone)
        for (VId w : m.facet(e, i)) out.push_back(w);
  }
}

// Whether v's boundary facets, with v at `at` (if given), lie on the flat pieces the
// checker accepts: one exact line (2D), at most two exact planes (3D).
template <int D>
bool flat_with(const Mesh<D>& m, const std::vector<VId>& facets, Space sp, const Point<D>* at,
               VId v) {
  thread_local std::vector<const double*> pts;  // scratch, its room reused
  pts.clear();
  for (VId w : facets) pts.push_back(w == v && at ? at->data() : m.position(sp, w).data());
  return on_flat_pieces<D>(pts);
}

// Sets the coordinates of p that every patch point shares exactly (the flat piece is
// perpendicular to those axes) to the shared value.
template <int D>
void snap(const Mesh<D>& m, const std::vector<VId>& patch, Space sp, Point<D>& p) {
  for (int k = 0; k < D; ++k) {
    const double x = m.position(sp, patch[0])[k];
    bool shared = true;
    for (VId w : patch) shared = shared && m.position(sp, w)[k] == x;
    if (shared) p[k] = x;
  }
}

}  // namespace

// (remesher.hpp)
void crease_neighbours(const Mesh<3>& m, VId v, std::vector<VId>& out) {
  thread_local std::vector<std::pair<VId, std::array<VId, 3>>> by_edge;  // (u, facet)
  by_edge.clear();
  out.clear();
  for (EId e : m.incident(v)) {
    const int lv = m.local_index(e, v);
    for (int i = 0; i < 4; ++i)
      if (i != lv && m.neighbor(e, i) == kNone) {
        const Facet<3> f = m.facet(e, i);
        for (VId u : f)
          if (u != v) by_edge.emplace_back(u, f);
      }
  }
  std::sort(by_edge.begin(), by_edge.end());
  for (std::size_t a = 0; a + 1 < by_edge.size(); ++a) {
    if (by_edge[a].first != by_edge[a + 1].first) continue;
    const auto& f = by_edge[a].second;
    const auto& g = by_edge[a + 1].second;
    VId other = kNone;  // g's vertex not in f
    for (VId w : g)
      if (std::find(f.begin(), f.end(), w) == f.end()) other = w;
    bool crease = false;
    for (Space sp : {Space::world, Space::material})
      crease =
          crease || pred::orient3d(m.position(sp, f[0]).data(), m.position(sp, f[1]).data(),
                                   m.position(sp, f[2]).data(), m.position(sp, other).data()) != 0;
    if (crease) out.push_back(by_edge[a].first);
  }
}

template <int D>
typename Remesher<D>::SmoothingPlan Remesher<D>::plan_boundary_smoothing(VId v) const {
  SmoothingPlan plan;
  // Scratch, its room reused from call to call (this runs for every boundary vertex of a
  // bad element); nothing below re-enters it.
  thread_local std::vector<VId> facets, patch;
  thread_local std::vector<const double*> patch_world, patch_material;
  thread_local std::vector<Simplex<D>> star;
  boundary_facets<D>(m_, v, facets);
  // The vertices v moves towards: its boundary neighbours where the boundary around it is
  // one line or plane; in 3D, on a feature edge (two planes), its two neighbours along it.
  // First the vertices of v's boundary facets (v included), sorted.
  patch.assign(facets.begin(), facets.end());
  std::sort(patch.begin(), patch.end());
  patch.erase(std::unique(patch.begin(), patch.end()), patch.end());
  bool one_piece = false;
  {
    patch_world.clear();
    patch_material.clear();
    for (VId u : patch) {
      patch_world.push_back(m_.world(u).data());
      patch_material.push_back(m_.material(u).data());
    }
    one_piece = exactly_flat<D>(patch_world) && exactly_flat<D>(patch_material);
  }
  if (!one_piece) {
    if constexpr (D == 3) {
      crease_neighbours(m_, v, patch);
      if (patch.size() != 2) patch.clear();  // a corner: three or more creases
      if (!patch.empty()) patch.push_back(v);
      std::sort(patch.begin(), patch.end());
    } else {
      patch.clear();
    }
  }
  if (patch.size() < 3 || !flat_with<D>(m_, facets, Space::world, nullptr, v) ||
      !flat_with<D>(m_, facets, Space::material, nullptr, v)) {
    plan.reason = Reason::boundary_not_flat;
    return plan;
  }
  // The boundary is where the deformation acts: the vertex moves in material space (the
  // rest shape), towards its boundary neighbours' average there, and its world position
  // follows, as the deformation places it (driven_world) or, without one, through the
  // star's piecewise-affine map from material to world.
  Point<D> target{};
  int n = 0;
  for (VId w : patch)
    if (w != v) {
      for (int k = 0; k < D; ++k) target[k] += m_.material(w)[k];
      ++n;
    }
  for (int k = 0; k < D; ++k) target[k] /= n;
  star.clear();
  for (EId e : m_.incident(v)) star.push_back(m_.element(e));
  std::sort(star.begin(), star.end());
  plan.reason = Reason::outside_star;
  const Point<D> x = m_.material(v);
  for (double s : {1.0, 0.5, 0.25, 0.125}) {
    Point<D> material;
    for (int k = 0; k < D; ++k) material[k] = x[k] + s * (target[k] - x[k]);
    snap<D>(m_, patch, Space::material, material);
    if (!flat_with<D>(m_, facets, Space::material, &material, v)) {
      plan.reason = Reason::boundary_not_flat;
      continue;
    }
    Point<D> world{};
    if (driven_world_) {
      world = driven_world_(v, material);
    } else {
      bool inside = false;
      for (const auto& el : star) {
        std::array<const double*, D + 1> from, to;
        for (int i = 0; i <= D; ++i)
          from[i] = m_.material(el[i]).data(), to[i] = m_.world(el[i]).data();
        if (!map_through<D>(from.data(), to.data(), material.data(), world.data())) continue;
        inside = true;
        break;
      }
      if (!inside) continue;
    }
    snap<D>(m_, patch, Space::world, world);
    if (!flat_with<D>(m_, facets, Space::world, &world, v)) {
      plan.reason = Reason::boundary_not_flat;
      continue;
    }
    bool valid = true;
    double worst = std::numeric_limits<double>::infinity();
    for (const auto& el : star) {
      std::array<const double*, D + 1> w, mat;
      for (int i = 0; i <= D; ++i) {
        w[i] = el[i] == v ? world.data() : m_.world(el[i]).data();
        mat[i] = el[i] == v ? material.data() : m_.material(el[i]).data();
      }
      if (cfg_.control_mesh && pred::orient<D>(mat.data()) <= 0) {
        valid = false;
        plan.reason = Reason::inverted_material;
      } else if (pred::orient<D>(w.data()) <= 0) {
        valid = false;
        plan.reason = Reason::inverted_world;
      }
      if (!valid) break;
      worst = std::min(worst, measure_.goodness_of(measure_.value_of(w.data(), mat.data())));
    }
    if (valid && worst > plan.worst) {
      plan.world = world;
      plan.material = material;
      plan.worst = worst;
      plan.reason = Reason::ok;
    }
  }
  return plan;
}

template <int D>
Reason Remesher<D>::smooth_boundary_vertex(VId v) {
  // Everything below depends only on v's star (RejectionMemory).
  const RejectionMemory::Key key{Op::boundary_smoothing, {v, kNone, kNone}};
  Reason why;
  if (recalled(key, why)) return why;
  if (!m_.vertex_alive(v) || m_.incident(v).empty()) {
    note(Op::boundary_smoothing, Reason::no_such_edge);
    return Reason::no_such_edge;
  }
  const SmoothingPlan plan = plan_boundary_smoothing(v);
  if (plan.reason != Reason::ok) {
    note(Op::boundary_smoothing, plan.reason);
    return remembered(key, plan.reason);
  }
  return remembered(key, attempt(Op::boundary_smoothing, [&] {
                      m_.set_world(v, plan.world);
                      m_.set_material(v, plan.material);
                      return Reason::ok;
                    }));
}

template typename Remesher<2>::SmoothingPlan Remesher<2>::plan_boundary_smoothing(VId) const;
template typename Remesher<3>::SmoothingPlan Remesher<3>::plan_boundary_smoothing(VId) const;
template Reason Remesher<2>::smooth_boundary_vertex(VId);
template Reason Remesher<3>::smooth_boundary_vertex(VId);

}  // namespace revmesh
