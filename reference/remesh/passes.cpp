// The passes and the loop: thesis Algorithms 1, 2, 9 (and the insertion, contraction
// and smoothing passes). A is the working set of elements: it starts as one bad element
// and gathers the elements each kept operation creates or changes. Ids in A may go
// stale when elements disappear; every pass skips dead ones.
#include <algorithm>
#include <numeric>

#include "reference/remesh/remesher.hpp"

namespace revmesh {

namespace {
template <int D>
std::vector<std::pair<VId, VId>> edges_of(const Mesh<D>& m, const std::vector<EId>& A) {
  std::vector<std::pair<VId, VId>> edges;
  for (EId e : A) {
    if (!m.element_alive(e)) continue;
    const auto& s = m.element(e);
    for (int i = 0; i <= D; ++i)
      for (int j = i + 1; j <= D; ++j)
        edges.emplace_back(std::min(s[i], s[j]), std::max(s[i], s[j]));
  }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  return edges;
}

template <int D>
void keep_alive_unique(const Mesh<D>& m, std::vector<EId>& A) {
  std::sort(A.begin(), A.end());
  A.erase(std::unique(A.begin(), A.end()), A.end());
  A.erase(std::remove_if(A.begin(), A.end(), [&](EId e) { return !m.element_alive(e); }), A.end());
}
}  // namespace

template <int D>
void Remesher<D>::merge_touched(std::vector<EId>& A) const {
  A.insert(A.end(), last_touched_.begin(), last_touched_.end());
}

// Algorithm 2 (2D): try to flip every edge of A; keep a flip only if it improves.
// Algorithm 4 (3D): for every tet of A, try to remove each of its edges (3-2 flip or
// edge removal); if none went, try to remove each of its faces (the better of a 2-3 flip
// and a multi-face removal).
template <int D>
bool Remesher<D>::topological_pass(std::vector<EId>& A) {
  bool changed = false;
  if constexpr (D == 2) {
    for (const auto& [a, b] : edges_of(m_, A)) {
      const Reason r = flip_edge(a, b);
      in_pass(Pass::topological, r);
      if (r == Reason::ok) {
        changed = true;
        merge_touched(A);
      }
    }
  } else {
    const std::vector<EId> current = A;
    for (EId t : current) {
      if (!m_.element_alive(t)) continue;
      const Simplex<3> s = m_.element(t);
      bool removed = false;
      for (int i = 0; i < 4 && !removed; ++i)
        for (int j = i + 1; j < 4 && !removed; ++j) {
          Reason r = remove_edge(s[i], s[j]);
          // A boundary edge: its 2-2 flip, where its two boundary faces are coplanar.
          if (r == Reason::boundary_edge) r = flip22(s[i], s[j]);
          in_pass(Pass::topological, r);
          removed = r == Reason::ok;
        }
      for (int i = 0; i < 4 && !removed; ++i) {
        const Facet<3> f = m_.facet(t, i);
        const Reason r = remove_face(f[0], f[1], f[2]);  // a 2-3 flip or a multi-face removal
        in_pass(Pass::topological, r);
        removed = r == Reason::ok;
      }
      if (removed) {
        changed = true;
        merge_touched(A);
      }
    }
  }
  keep_alive_unique(m_, A);
  return changed;
}

// Contract every edge of A that still exists, in whichever direction is allowed first.
template <int D>
void Remesher<D>::contraction_pass(std::vector<EId>& A) {
  for (const auto& [a, b] : edges_of(m_, A)) {
    if (!m_.vertex_alive(a) || !m_.vertex_alive(b)) continue;
    Reason r = contract_edge(a, b);
    if (r != Reason::ok) r = contract_edge(b, a);
    in_pass(Pass::contraction, r);
    if (r == Reason::ok) merge_touched(A);
  }
  keep_alive_unique(m_, A);
}

// Algorithm 3: insert a vertex into every element of A that is still bad. In 3D the
// bad elements seed one galaxy of stars (Algorithms 6 and 7), worst first.
template <int D>
void Remesher<D>::insertion_pass(std::vector<EId>& A) {
  if constexpr (D == 3) {
    std::vector<std::pair<double, EId>> bad;
    for (EId t : A)
      if (m_.element_alive(t)) {
        const double g = measure_.goodness(m_, t);
        if (is_bad_goodness(g)) bad.emplace_back(g, t);
      }
    std::sort(bad.begin(), bad.end());
    std::vector<EId> seeds;
    for (const auto& [g, t] : bad) seeds.push_back(t);
    if (!seeds.empty()) {
      const Reason r = insert_galaxy(seeds);
      in_pass(Pass::insertion, r);
      if (r == Reason::ok) merge_touched(A);
    }
  } else {
    const std::vector<EId> current = A;
    for (EId t : current) {
      if (!m_.element_alive(t) || !is_bad_goodness(measure_.goodness(m_, t))) continue;
      const Reason r = insert_vertex(t);
      in_pass(Pass::insertion, r);
      if (r == Reason::ok) merge_touched(A);
    }
  }
  keep_alive_unique(m_, A);
}

// Algorithm 8: smooth every vertex of A; a kept move adds the vertex's star to A.
template <int D>
void Remesher<D>::smoothing_pass(std::vector<EId>& A) {
  std::vector<VId> verts;
  for (EId e : A)
    if (m_.element_alive(e))
      for (VId v : m_.element(e)) verts.push_back(v);
  std::sort(verts.begin(), verts.end());
  verts.erase(std::unique(verts.begin(), verts.end()), verts.end());
  for (VId v : verts) {
    if (!m_.vertex_alive(v)) continue;
    const Reason r = m_.is_boundary_vertex(v) ? smooth_boundary_vertex(v) : smooth_vertex(v);
    in_pass(Pass::smoothing, r);
    if (r == Reason::ok) A.insert(A.end(), m_.incident(v).begin(), m_.incident(v).end());
  }
  keep_alive_unique(m_, A);
}

// Algorithm 9. Returns as soon as the worst element of A is no longer bad.
template <int D>
std::vector<EId> Remesher<D>::improve_element(EId t) {
  std::vector<EId> A = {t};
  for (int it = 0; it < cfg_.iterations; ++it) {
    for (int round = 0; round < cfg_.max_topological_rounds; ++round) {
      bool changed = false;
      timed(Pass::topological, [&] { changed = topological_pass(A); });
      if (settled(A)) return A;
      if (!changed) break;
    }
    timed(Pass::contraction, [&] { contraction_pass(A); });
    if (settled(A)) return A;
    timed(Pass::insertion, [&] { insertion_pass(A); });
    if (settled(A)) return A;
    timed(Pass::smoothing, [&] { smoothing_pass(A); });
    if (settled(A)) return A;
  }
  return A;
}

template <int D>
typename Remesher<D>::BadList Remesher<D>::bad_elements() const {
  BadList bad;
  for (EId e = 0; e < m_.element_slots(); ++e) {
    if (!m_.element_alive(e)) continue;
    const double g = measure_.goodness(m_, e);
    if (is_bad_goodness(g)) bad.emplace_back(g, e);
  }
  return bad;
}

template <int D>
std::size_t Remesher<D>::remesh_step() {
  return remesh_step(bad_elements());
}

// The elements of `bad`, worst first, each one still bad when its turn comes. The
// simplices are listed first: a slot may be freed, or reused by another element, before
// its turn.
template <int D>
template <class F>
std::vector<Simplex<D>> Remesher<D>::visit_still_bad(BadList& bad, F&& f) {
  std::sort(bad.begin(), bad.end());
  std::vector<Simplex<D>> listed;
  listed.reserve(bad.size());
  for (const auto& [g, e] : bad) listed.push_back(m_.element(e));
  for (std::size_t k = 0; k < bad.size(); ++k) {
    const EId e = bad[k].second;
    if (!m_.element_alive(e) || m_.element(e) != listed[k]) continue;
    if (!is_bad_goodness(measure_.goodness(m_, e))) continue;
    f(e, listed[k]);
  }
  return listed;
}

// Algorithm 1: the bad elements, worst first; each one still bad when its turn comes
// is improved.
template <int D>
std::size_t Remesher<D>::remesh_step(BadList bad) {
  // Inside the step only the remesher changes the mesh, so its rejection memory and its
  // world-winding memo are valid (the deformation before it has moved the world: forget
  // the last step's).
  memory_.new_step();
  world_memo_.clear();
  in_step_ = true;
  struct Leave {
    bool& in_step;
    ~Leave() { in_step = false; }
  } leave{in_step_};
  const bool sweep = D == 3 && cfg_.closing_sweep;
  std::vector<EId> changed;  // what the kept operations created or changed (for the sweep)
  std::vector<Simplex<D>> originals = visit_still_bad(bad, [&](EId e, const Simplex<D>&) {
    const std::vector<EId> A = improve_element(e);
    if (sweep) changed.insert(changed.end(), A.begin(), A.end());
  });
  if (sweep) {
    for (const auto& [g, e] : bad) changed.push_back(e);
    closing_sweep(std::move(originals), std::move(changed));
  }
  return bad.size();
}

// An element bad at the end of the step is among `changed` or was bad at its start: any
// other kept its corners and their positions.
template <int D>
void Remesher<D>::closing_sweep(std::vector<Simplex<D>> before, std::vector<EId> changed) {
  // Elements are compared as vertex sets: an operation may re-create one in another order.
  auto key = [](Simplex<D> s) {
    std::sort(s.begin(), s.end());
    return s;
  };
  for (auto& s : before) s = key(s);
  std::sort(before.begin(), before.end());
  keep_alive_unique(m_, changed);
  BadList bad;
  for (EId e : changed) {
    const double g = measure_.goodness(m_, e);
    if (is_bad_goodness(g)) bad.emplace_back(g, e);
  }
  visit_still_bad(bad, [&](EId e, const Simplex<D>& s) {
    // Counted as repaired when the working set it ends with (itself and what the sweep
    // changed) is settled.
    if (std::binary_search(before.begin(), before.end(), key(s))) {
      // Had its turn: Algorithm 9 found nothing then, but its neighbourhood has changed.
      std::vector<EId> A = {e};
      timed(Pass::smoothing, [&] { smoothing_pass(A); });
      ++stats_.swept_still_bad[settled(A)];
    } else {
      // Made bad during the step: its first turn.
      ++stats_.swept_newly_bad[settled(improve_element(e))];
    }
  });
}

template class Remesher<2>;
template class Remesher<3>;

}  // namespace revmesh
