// Edge contraction (2D; the collapse is shared with 3D), as a half-edge collapse: vertex `gone` is
// merged into vertex `keep`, which stays where it is in both spaces; then `keep` is smoothed.
//
//      x-----x                x-----x
//      |\   /|                |\   /|
//      | keep|       ==>      | keep|      the triangles on keep-gone disappear,
//      |/ | \|                |/   \|      the others of gone's star are re-attached
//      x--gone-x              x------x     to keep
//
// Precondition: keep-gone is an edge. If `gone` is on the boundary, keep-gone must be a
//   boundary edge and gone must lie exactly on the straight line through its two
//   boundary neighbours in both spaces (the boundary as a point set is unchanged). The
//   link condition holds: the only common neighbours of keep and gone are the apexes of
//   the triangles on the edge (else the collapse would glue the mesh onto itself).
//   Every re-attached triangle must be positive (judged by attempt()).
// Postcondition: gone and the triangles on the edge are removed; same region.
// Inverse: a vertex split (undone through the journal).
#include <algorithm>
#include <limits>

#include "predicates/predicates.hpp"
#include "reference/remesh/remesher.hpp"

namespace revmesh {

namespace {
// The other ends of the boundary edges at a boundary vertex v.
std::vector<VId> boundary_neighbours(const Mesh<2>& m, VId v) {
  std::vector<VId> out;
  for (EId e : m.incident(v)) {
    const int lv = m.local_index(e, v);
    for (int i = 0; i < 3; ++i) {
      if (i == lv || m.neighbor(e, i) != kNone) continue;
      // Facet opposite i holds v and one other vertex.
      for (VId w : m.facet(e, i))
        if (w != v) out.push_back(w);
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}
}  // namespace

template <>
Reason Remesher<2>::contraction_allowed(VId keep, VId gone) const {
  if (keep == gone || !m_.vertex_alive(keep) || !m_.vertex_alive(gone)) return Reason::no_such_edge;
  const auto ring = m_.elements_around_edge(keep, gone);
  if (ring.empty()) return Reason::no_such_edge;
  if (m_.is_boundary_vertex(gone)) {
    if (ring.size() != 1) return Reason::boundary_vertex;
    const auto nb = boundary_neighbours(m_, gone);
    if (nb.size() != 2) return Reason::boundary_vertex;
    for (Space s : {Space::world, Space::material})
      if (pred::orient2d(m_.position(s, nb[0]).data(), m_.position(s, gone).data(),
                         m_.position(s, nb[1]).data()) != 0)
        return Reason::boundary_not_straight;
  }
  return Reason::ok;
}

template <>
Reason Remesher<2>::link_condition(VId keep, VId gone) const {
  // The common neighbours of keep and gone are the apexes of the ring.
  const auto ring = m_.elements_around_edge(keep, gone);
  const auto nk = m_.vertex_neighbors(keep);
  const auto ng = m_.vertex_neighbors(gone);
  std::vector<VId> common;
  std::set_intersection(nk.begin(), nk.end(), ng.begin(), ng.end(), std::back_inserter(common));
  if (common.size() != ring.size()) return Reason::link_condition;
  return Reason::ok;
}

// Whether a contraction can possibly be kept, decided before the mesh is touched. It ends
// in one of two states: keep where it is (when the smoothing of keep is not kept), or keep
// where its smoothing moves it (planned here exactly as the smoothing will plan it). If
// the acceptance rule refuses both (a new tet not positive, or no strict improvement of
// the worst one), the contraction is refused; otherwise it is built and attempt() judges
// the state it really reaches (including what cannot be foreseen here: the stars'
// winding).
template <int D>
Reason Remesher<D>::contraction_outlook(VId keep, VId gone, SmoothingPlan& planned) const {
  planned.reason = Reason::degenerate;  // not planned
  // Scratch, its room reused from call to call: this runs for every contraction tried.
  thread_local std::vector<Simplex<D>> removed, reattached, kept_old, star_after;
  removed.clear();
  reattached.clear();
  kept_old.clear();
  for (EId e : m_.incident(gone)) removed.push_back(m_.element(e));
  for (Simplex<D> s : removed) {
    if (std::find(s.begin(), s.end(), keep) != s.end()) continue;  // on the edge
    std::replace(s.begin(), s.end(), gone, keep);
    reattached.push_back(s);
  }
  for (EId e : m_.incident(keep)) {
    const Simplex<D>& s = m_.element(e);
    if (std::find(s.begin(), s.end(), gone) == s.end()) kept_old.push_back(s);
  }
  auto goodness = [&](const Simplex<D>& s, const double* keep_world, const double* keep_material) {
    std::array<const double*, D + 1> w, mat;
    for (int i = 0; i <= D; ++i) {
      const bool k = s[i] == keep && keep_world;
      w[i] = k ? keep_world : m_.world(s[i]).data();
      mat[i] = k ? keep_material : m_.material(s[i]).data();
    }
    return measure_.goodness_of(measure_.value_of(w.data(), mat.data()));
  };
  // The worst goodness of the removed elements, evaluated when first needed: most
  // contractions are refused on orientations alone.
  double worst_removed_value = std::numeric_limits<double>::infinity();
  bool worst_removed_known = false;
  auto worst_removed = [&] {
    if (!worst_removed_known)
      for (const auto& s : removed)
        worst_removed_value = std::min(worst_removed_value, goodness(s, nullptr, nullptr));
    worst_removed_known = true;
    return worst_removed_value;
  };
  // Keep where it is: the re-attached elements, material space first.
  Reason stay = Reason::ok;
  if (cfg_.control_mesh)
    for (const auto& s : reattached) {
      std::array<const double*, D + 1> mat;
      for (int i = 0; i <= D; ++i) mat[i] = m_.material(s[i]).data();
      if (pred::orient<D>(mat.data()) <= 0) stay = Reason::inverted_material;
    }
  if (stay == Reason::ok)
    for (const auto& s : reattached) {
      std::array<const double*, D + 1> w;
      for (int i = 0; i <= D; ++i) w[i] = m_.world(s[i]).data();
      if (pred::orient<D>(w.data()) <= 0) stay = Reason::inverted_world;
    }
  if (stay == Reason::ok) {
    double worst = std::numeric_limits<double>::infinity();
    for (const auto& s : reattached) worst = std::min(worst, goodness(s, nullptr, nullptr));
    if (!(worst > worst_removed())) stay = Reason::no_improvement;
  }
  if (stay == Reason::ok || m_.is_boundary_vertex(keep)) return stay;
  // Keep where its smoothing would move it, if that smoothing would be kept (it must
  // improve keep's new star on its own).
  star_after.assign(kept_old.begin(), kept_old.end());
  star_after.insert(star_after.end(), reattached.begin(), reattached.end());
  const SmoothingPlan plan = plan_smoothing(keep, star_after);
  if (plan.reason != Reason::ok) return stay;
  double worst_here = std::numeric_limits<double>::infinity();
  for (const auto& s : star_after) worst_here = std::min(worst_here, goodness(s, nullptr, nullptr));
  if (!(plan.worst > worst_here)) return stay;
  // Then every element of the star is positive in both spaces (the plan's condition), and
  // the worst must beat the removed elements and keep's old elements where they were.
  double worst_before = worst_removed();
  for (const auto& s : kept_old)
    worst_before = std::min(worst_before, goodness(s, nullptr, nullptr));
  if (!(plan.worst > worst_before)) return Reason::no_improvement;
  planned = plan;
  return Reason::ok;
}

// The collapse itself is the same in 2D and 3D; only the precondition differs (the 3D
// one is in op3_contract.cpp).
template <int D>
Reason Remesher<D>::contract_edge(VId keep, VId gone) {
  // The verdict depends only on the stars of keep and gone (RejectionMemory).
  const RejectionMemory::Key key{Op::contraction, {keep, gone, kNone}};
  Reason why;
  if (recalled(key, why)) return why;
  const Op op = m_.vertex_alive(gone) && m_.is_boundary_vertex(gone) ? Op::boundary_contraction
                                                                     : Op::contraction;
  // The link condition last: it is the costliest of the three in 3D (two vertex links,
  // sorted), and it almost never refuses (on the h = 0.0625 bar, 3,700 of 230,000
  // contractions tried). The order only decides which reason a refusal is counted under.
  why = contraction_allowed(keep, gone);
  SmoothingPlan planned;  // keep's smoothing, if the outlook made it
  if (why == Reason::ok) why = contraction_outlook(keep, gone, planned);
  if (why == Reason::ok) why = link_condition(keep, gone);
  if (why != Reason::ok) {
    note(op, why);
    return remembered(key, why);
  }
  return remembered(key, attempt(op, [&] {
                      const auto list = m_.incident(gone);
                      const std::vector<EId> star(list.begin(), list.end());  // copy: changes below
                      std::vector<Simplex<D>> reattached;
                      for (EId e : star) {
                        Simplex<D> s = m_.element(e);
                        m_.remove_element(e);
                        if (std::find(s.begin(), s.end(), keep) != s.end())
                          continue;  // on the edge
                        std::replace(s.begin(), s.end(), gone, keep);
                        reattached.push_back(s);
                      }
                      for (const auto& s : reattached) m_.add_element(s);
                      m_.remove_vertex(gone);
                      // Smoothing the kept vertex is part of the contraction; it is kept
                      // only if it helps. Its star is now star_after of the outlook, so
                      // the outlook's plan, if it made one, is the plan.
                      if (planned.reason == Reason::ok)
                        smooth_vertex_as_planned(keep, planned);
                      else if (!m_.is_boundary_vertex(keep))
                        smooth_vertex(keep);
                      return Reason::ok;
                    }));
}

template Reason Remesher<2>::contraction_outlook(VId, VId, SmoothingPlan&) const;
template Reason Remesher<3>::contraction_outlook(VId, VId, SmoothingPlan&) const;
template Reason Remesher<2>::contract_edge(VId, VId);
template Reason Remesher<3>::contract_edge(VId, VId);

}  // namespace revmesh
