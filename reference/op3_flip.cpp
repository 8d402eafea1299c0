// The 3D topological operations (thesis section 4.4.1, Shewchuk 2002):
//
// 2-3 flip: the two tets on an interior face a-b-c, with apexes d and e, become the
//   three tets around the new edge d-e.
//
//          d                     d
//         /|\                   /|\ .
//        / | \                 / | \ .
//       a--|--c     ==>       a  |  c      (a,b,c,d) + (c,b,a,e)
//        \ b /                 \ e /       -> (e,b,c,d) (a,e,c,d) (a,b,e,d)
//         \|/                   \|/ .
//          e                     e
//
//   Each new tet is (a,b,c,d) with one corner of the face replaced by e: it is positive
//   iff e lies beyond the face's edge opposite that corner, i.e. iff segment d-e
//   crosses the triangle a-b-c; the exact orientation tests say so.
//
// Edge removal: the n tets around an interior edge a-b, whose ring of opposite vertices
//   r_0 .. r_{n-1} is ordered so that every (a, b, r_i, r_{i+1}) is positive, become the
//   2n-4 tets (t, b) and (t reversed, a) over a triangulation of the ring polygon. The
//   triangulation is Shewchuk's optimal one: dynamic programming over the polygon's
//   sub-chains maximizes the worst world goodness of the new tets (Klincsek's
//   algorithm). A 3-2 flip is the case n = 3 (one triangle, no choice).
//
// Both are precondition-checked combinatorially (the new edge / face / diagonals must not
// exist already: the new tets would otherwise share them with the rest of the mesh) and
// judged by attempt(): every new tet positive in both spaces, the worst one better.
// Boundary faces and edges are never flipped here (the SPEC's coplanar 2-2 / 4-4 flips
// are not implemented; docs/decisions.md).
#include <algorithm>
#include <limits>

#include "predicates/predicates.hpp"
#include "reference/remesher.hpp"

namespace revmesh {

namespace {

// True iff the tuple t lists the vertices of s as an even permutation.
bool same_parity(const Simplex<3>& s, const std::array<VId, 4>& t) {
  int pos[4];
  for (int i = 0; i < 4; ++i) {
    pos[i] = -1;
    for (int j = 0; j < 4; ++j)
      if (s[j] == t[i]) pos[i] = j;
    if (pos[i] < 0) return false;
  }
  int inversions = 0;
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j) inversions += pos[i] > pos[j];
  return inversions % 2 == 0;
}

// The tets around edge a-b and their ring r_0..r_{n-1}, cyclic, with every
// (a, b, r_i, r_{i+1}) an even permutation of tets[i]. Empty if the ring does not close
// (a boundary edge) or is not a single cycle.
struct EdgeRing {
  std::vector<EId> tets;
  std::vector<VId> ring;
};

EdgeRing edge_ring(const Mesh<3>& m, VId a, VId b) {
  EdgeRing out;
  const std::vector<EId> around = m.elements_around_edge(a, b);
  if (around.size() < 3) return out;
  // (x, y): the other two vertices of tet e, in the order that follows the ring.
  auto others = [&](EId e, VId& x, VId& y) {
    VId o[2];
    int k = 0;
    for (VId v : m.element(e))
      if (v != a && v != b) o[k++] = v;
    if (same_parity(m.element(e), {a, b, o[0], o[1]})) {
      x = o[0], y = o[1];
    } else {
      x = o[1], y = o[0];
    }
  };
  std::vector<char> used(around.size(), 0);
  VId x, y;
  others(around[0], x, y);
  used[0] = 1;
  out.tets.push_back(around[0]);
  out.ring.push_back(x);
  VId next = y;
  while (next != out.ring.front()) {
    bool stepped = false;
    for (std::size_t k = 0; k < around.size() && !stepped; ++k) {
      if (used[k]) continue;
      VId p, q;
      others(around[k], p, q);
      if (p != next) continue;
      used[k] = 1;
      out.tets.push_back(around[k]);
      out.ring.push_back(p);
      next = q;
      stepped = true;
    }
    if (!stepped) return {};  // the ring is open: a boundary edge (or a broken mesh)
  }
  if (out.tets.size() != around.size()) return {};
  return out;
}

// What attempt() would judge of a candidate tet t before it exists: ok, or the first
// reason it would refuse it for (material before world, as attempt() does), and its
// world goodness.
Reason candidate(const Mesh<3>& m, const Measure<3>& measure, bool control_mesh,
                 const std::array<VId, 4>& t, double& goodness) {
  const double* w[4];
  const double* mat[4];
  for (int i = 0; i < 4; ++i) {
    w[i] = m.world(t[i]).data();
    mat[i] = m.material(t[i]).data();
  }
  goodness = -std::numeric_limits<double>::infinity();
  if (control_mesh && pred::orient3d(mat[0], mat[1], mat[2], mat[3]) <= 0)
    return Reason::inverted_material;
  if (pred::orient3d(w[0], w[1], w[2], w[3]) <= 0) return Reason::inverted_world;
  goodness = measure.goodness_of(measure.value_of(w, mat));
  return Reason::ok;
}

// The worst world goodness of existing elements.
double worst_of(const Mesh<3>& m, const Measure<3>& measure, const std::vector<EId>& es) {
  double worst = std::numeric_limits<double>::infinity();
  for (EId e : es) worst = std::min(worst, measure.goodness(m, e));
  return worst;
}

}  // namespace

// Both flips below first evaluate the new tets without building them: a flip that
// attempt() would refuse (a new tet not positive, or no strict improvement of the worst
// tet: the region is exactly the removed tets) is refused for the same reason without
// touching the mesh. Most candidate flips are refused, so this is where the time goes.

// ---- 2-3 flip -----------------------------------------------------------------------

template <>
Reason Remesher<3>::can_flip23(VId a, VId b, VId c) const {
  if (!m_.vertex_alive(a) || !m_.vertex_alive(b) || !m_.vertex_alive(c))
    return Reason::no_such_edge;
  const VId f[3] = {a, b, c};
  const std::vector<EId> two = m_.elements_containing(f, 3);
  if (two.empty()) return Reason::no_such_edge;
  if (two.size() != 2) return Reason::boundary_edge;
  VId apex[2];
  for (int k = 0; k < 2; ++k)
    for (VId v : m_.element(two[k]))
      if (v != a && v != b && v != c) apex[k] = v;
  if (!m_.elements_around_edge(apex[0], apex[1]).empty()) return Reason::link_condition;
  return Reason::ok;
}

template <>
Reason Remesher<3>::flip23(VId a, VId b, VId c) {
  return attempt("flip23", [&] {
    const Reason why = can_flip23(a, b, c);
    if (why != Reason::ok) return why;
    const VId fv[3] = {a, b, c};
    const std::vector<EId> two = m_.elements_containing(fv, 3);
    // The face ordered as seen from t1's apex d: (f0, f1, f2, d) keeps t1's orientation.
    const EId t1 = two[0], t2 = two[1];
    VId d = kNone, e = kNone;
    for (VId v : m_.element(t1))
      if (v != a && v != b && v != c) d = v;
    for (VId v : m_.element(t2))
      if (v != a && v != b && v != c) e = v;
    const Facet<3> f = m_.facet(t1, m_.local_index(t1, d));
    const std::array<std::array<VId, 4>, 3> made = {
        {{e, f[1], f[2], d}, {f[0], e, f[2], d}, {f[0], f[1], e, d}}};
    double worst_new = std::numeric_limits<double>::infinity();
    for (const auto& t : made) {
      double g;
      const Reason why_not = candidate(m_, measure_, cfg_.control_mesh, t, g);
      if (why_not != Reason::ok) return why_not;
      worst_new = std::min(worst_new, g);
    }
    if (!(worst_new > worst_of(m_, measure_, two))) return Reason::no_improvement;
    m_.remove_element(t1);
    m_.remove_element(t2);
    for (const auto& t : made) m_.add_element(t);
    return Reason::ok;
  });
}

// ---- edge removal (3-2 flip when n = 3) ---------------------------------------------

template <>
Reason Remesher<3>::remove_edge(VId a, VId b) {
  if (!m_.vertex_alive(a) || !m_.vertex_alive(b) || m_.elements_around_edge(a, b).empty()) {
    note("edge_removal", Reason::no_such_edge);
    return Reason::no_such_edge;
  }
  const EdgeRing er = edge_ring(m_, a, b);
  const int n = static_cast<int>(er.ring.size());
  const char* op = n == 3 ? "flip32" : "edge_removal";
  if (n == 0) {
    note(op, Reason::boundary_edge);
    return Reason::boundary_edge;
  }
  if (n > cfg_.max_ring) {
    note(op, Reason::ring_too_large);
    return Reason::ring_too_large;
  }
  const std::vector<VId>& r = er.ring;
  // Goodness of the two new tets over ring triangle (i, k, j), i < k < j: (r_i, r_k, r_j,
  // b) and (r_i, r_j, r_k, a); -inf if either is not positive where it must be.
  const double kNo = -std::numeric_limits<double>::infinity();
  auto tet_goodness = [&](const std::array<VId, 4>& t) {
    double g;
    candidate(m_, measure_, cfg_.control_mesh, t, g);
    return g;  // -inf if the tet would not be positive
  };
  auto triangle = [&](int i, int k, int j) {
    return std::min(tet_goodness({r[i], r[k], r[j], b}), tet_goodness({r[i], r[j], r[k], a}));
  };
  // Klincsek's dynamic programme: best[i][j] is the best worst-goodness over
  // triangulations of the sub-polygon r_i .. r_j, split[i][j] the apex achieving it.
  std::vector<std::vector<double>> best(n, std::vector<double>(n, kNo));
  std::vector<std::vector<int>> split(n, std::vector<int>(n, -1));
  for (int i = 0; i + 1 < n; ++i) best[i][i + 1] = std::numeric_limits<double>::infinity();
  for (int len = 2; len < n; ++len)
    for (int i = 0; i + len < n; ++i) {
      const int j = i + len;
      for (int k = i + 1; k < j; ++k) {
        const double g = std::min({best[i][k], best[k][j], triangle(i, k, j)});
        if (g > best[i][j]) {
          best[i][j] = g;
          split[i][j] = k;
        }
      }
    }
  if (split[0][n - 1] < 0) {
    note(op, Reason::not_convex);
    return Reason::not_convex;
  }
  if (!(best[0][n - 1] > worst_of(m_, measure_, er.tets))) {
    note(op, Reason::no_improvement);
    return Reason::no_improvement;
  }
  std::vector<std::array<int, 3>> tris;
  std::vector<std::pair<int, int>> todo = {{0, n - 1}};
  while (!todo.empty()) {
    const auto [i, j] = todo.back();
    todo.pop_back();
    if (j - i < 2) continue;
    const int k = split[i][j];
    tris.push_back({i, k, j});
    todo.push_back({i, k});
    todo.push_back({k, j});
  }
  return attempt(op, [&] {
    // The new face (n = 3) or the diagonals (n > 3) must not exist elsewhere.
    if (n == 3) {
      const VId f[3] = {r[0], r[1], r[2]};
      if (!m_.elements_containing(f, 3).empty()) return Reason::link_condition;
    }
    for (const auto& t : tris)
      for (int s = 0; s < 3; ++s) {
        const int p = t[s], q = t[(s + 1) % 3];
        const bool diagonal = (q - p + n) % n != 1 && (p - q + n) % n != 1;
        if (diagonal && !m_.elements_around_edge(r[p], r[q]).empty()) return Reason::link_condition;
      }
    for (EId e : er.tets) m_.remove_element(e);
    for (const auto& [i, k, j] : tris) {
      m_.add_element({r[i], r[k], r[j], b});
      m_.add_element({r[i], r[j], r[k], a});
    }
    return Reason::ok;
  });
}

}  // namespace revmesh
