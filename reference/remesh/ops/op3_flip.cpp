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
// Boundary faces and edges are never flipped here: a boundary edge whose two boundary faces
// are exactly coplanar gets the 2-2 flip (op3_flip22.cpp), and an edge removal of four
// tets whose new diagonal is coplanar with the old edge is the 4-4 flip (trace op
// `flip44`).
#include <algorithm>
#include <cstdint>
#include <limits>

#include "predicates/predicates.hpp"
#include "reference/remesh/ops/op3_candidates.hpp"
#include "reference/remesh/remesher.hpp"

namespace revmesh {

using namespace op3;

namespace {

// The tets around edge a-b and their ring r_0..r_{n-1}, cyclic, with every
// (a, b, r_i, r_{i+1}) an even permutation of tets[i]. Empty if the ring does not close
// (a boundary edge) or is not a single cycle.
struct EdgeRing {
  std::vector<EId> tets;
  std::vector<VId> ring;
};

// Fills out (emptied first) with the ring of a-b. Its vectors, and the scratch here, keep
// their room from call to call: an edge removal is tried for every edge of every tet of
// the working set, and allocates nothing once they have grown.
void edge_ring(const Mesh<3>& m, VId a, VId b, EdgeRing& out) {
  out.tets.clear();
  out.ring.clear();
  thread_local std::vector<EId> around;  // the tets holding a-b, sorted by id
  thread_local std::vector<char> used;
  const VId ab[2] = {a, b};
  // One scan of the shorter incidence list into the room there is; a second only if the
  // ring has more tets than any before.
  around.resize(std::max<std::size_t>(around.capacity(), 16));
  const int n = m.elements_containing(ab, 2, around.data(), static_cast<int>(around.size()));
  if (static_cast<std::size_t>(n) > around.size()) {
    around.resize(static_cast<std::size_t>(n));
    m.elements_containing(ab, 2, around.data(), n);
  }
  around.resize(static_cast<std::size_t>(n));
  if (around.size() < 3) return;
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
  used.assign(around.size(), 0);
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
    if (!stepped) break;  // the ring is open: a boundary edge (or a broken mesh)
  }
  if (next != out.ring.front() || out.tets.size() != around.size()) {
    out.tets.clear();
    out.ring.clear();
  }
}

}  // namespace

// Both flips below first evaluate the new tets without building them, cheapest test
// first: the exact orientation of every new tet in material space (where most candidate
// flips fail), then in world space, then their world goodness against the worst of the
// tets they replace (the region is exactly those tets). Only a flip that passes all three
// (and its combinatorial precondition) is built, inside attempt(), which judges it again.
// A flip rejected for one of these reasons depends only on the tets around its face or
// edge, i.e. on the stars of its key vertices, so it is remembered (RejectionMemory).

// ---- 2-3 flip -----------------------------------------------------------------------

template <>
Reason Remesher<3>::can_flip23(VId a, VId b, VId c) const {
  if (!m_.vertex_alive(a) || !m_.vertex_alive(b) || !m_.vertex_alive(c))
    return Reason::no_such_edge;
  const FaceConfig q = face_config(m_, a, b, c);
  if (q.count == 0) return Reason::no_such_edge;
  if (q.count != 2) return Reason::boundary_face;
  const VId de[2] = {q.d, q.e};
  if (m_.any_element_containing(de, 2)) return Reason::link_condition;
  return Reason::ok;
}

template <>
Reason Remesher<3>::flip23(VId a, VId b, VId c) {
  const RejectionMemory::Key key{Op::flip23, sorted3(a, b, c)};
  Reason why;
  if (recalled(key, why)) return why;
  why = can_flip23(a, b, c);
  if (why != Reason::ok && why != Reason::link_condition) {
    note(Op::flip23, why);
    return remembered(key, why);
  }
  const FaceConfig q = face_config(m_, a, b, c);
  const Facet<3>& f = q.f;
  const VId d = q.d, e = q.e;
  // Each new tet is (f, d) with one corner of the face replaced by e.
  const std::array<std::array<VId, 4>, 3> made = {
      {{e, f[1], f[2], d}, {f[0], e, f[2], d}, {f[0], f[1], e, d}}};
  auto refuse = [&](Reason r) {
    note(Op::flip23, r);
    return remembered(key, r);
  };
  if (cfg_.control_mesh)
    for (const auto& t : made)
      if (orientation(m_, Space::material, t) <= 0) return refuse(Reason::inverted_material);
  for (const auto& t : made)
    if (orientation(m_, Space::world, t) <= 0) return refuse(Reason::inverted_world);
  const EId two[2] = {q.t1, q.t2};
  const double worst_old = worst_of(m_, measure_, two);
  for (const auto& t : made)
    if (!(goodness_of(m_, measure_, t) > worst_old)) return refuse(Reason::no_improvement);
  if (why == Reason::link_condition) return refuse(why);  // the new edge d-e exists
  return remembered(key, attempt(Op::flip23, [&] {
                      m_.remove_element(q.t1);
                      m_.remove_element(q.t2);
                      for (const auto& t : made) m_.add_element(t);
                      return Reason::ok;
                    }));
}

// ---- edge removal (3-2 flip when n = 3) ---------------------------------------------

template <>
Reason Remesher<3>::remove_edge(VId a, VId b) {
  // (a, b) in this order: the ring's orientation, hence the vertex order of the new tets
  // and the rounding of their goodness, follows it.
  const RejectionMemory::Key key{Op::edge_removal, {a, b, kNone}};
  Reason why;
  if (recalled(key, why)) return why;
  const VId ab[2] = {a, b};
  if (!m_.vertex_alive(a) || !m_.vertex_alive(b) || !m_.any_element_containing(ab, 2)) {
    note(Op::edge_removal, Reason::no_such_edge);
    return remembered(key, Reason::no_such_edge);
  }
  thread_local EdgeRing er;  // (scratch: see edge_ring)
  edge_ring(m_, a, b, er);
  const int n = static_cast<int>(er.ring.size());
  const Op op = n == 3 ? Op::flip32 : Op::edge_removal;
  auto refuse = [&](Reason r) {
    note(op, r);
    return remembered(key, r);
  };
  if (n == 0) return refuse(Reason::boundary_edge);
  if (n > cfg_.max_ring) return refuse(Reason::ring_too_large);
  const std::vector<VId>& r = er.ring;
  const double worst_old = worst_of(m_, measure_, er.tets);
  // Ring triangle (i, k, j), i < k < j, gives the two new tets (r_i, r_k, r_j, b) and
  // (r_i, r_j, r_k, a). First, cheap: which triangles have both tets positive (material
  // space first, then world), and is there a triangulation made of such triangles at all
  // (not_convex if not)? Then, Klincsek's dynamic programme on the worst goodness, with
  // the goodness evaluated only for positive triangles, and a triangle no better than the
  // worst old tet counted as useless (-inf): it cannot be part of an improving
  // triangulation, so the triangulation chosen is the same.
  const double kNo = -std::numeric_limits<double>::infinity();
  const std::size_t nn = static_cast<std::size_t>(n);
  auto at3 = [nn](int i, int k, int j) { return (static_cast<std::size_t>(i) * nn + k) * nn + j; };
  auto at2 = [nn](int i, int j) { return static_cast<std::size_t>(i) * nn + j; };
  thread_local std::vector<std::uint8_t> positive;  // per triangle (i, k, j)
  thread_local std::vector<std::uint8_t> feasible;  // per sub-polygon (i, j)
  thread_local std::vector<double> best_buf;
  thread_local std::vector<int> split_buf;
  positive.assign(nn * nn * nn, 0);
  feasible.assign(nn * nn, 0);
  auto tets_of = [&](int i, int k, int j, std::array<VId, 4>& below, std::array<VId, 4>& above) {
    below = {r[i], r[k], r[j], b};
    above = {r[i], r[j], r[k], a};
  };
  for (int i = 0; i + 1 < n; ++i) feasible[at2(i, i + 1)] = 1;
  for (int len = 2; len < n; ++len)
    for (int i = 0; i + len < n; ++i) {
      const int j = i + len;
      for (int k = i + 1; k < j; ++k) {
        if (!feasible[at2(i, k)] || !feasible[at2(k, j)]) continue;
        std::array<VId, 4> below, above;
        tets_of(i, k, j, below, above);
        const bool ok = (!cfg_.control_mesh || (orientation(m_, Space::material, below) > 0 &&
                                                orientation(m_, Space::material, above) > 0)) &&
                        orientation(m_, Space::world, below) > 0 &&
                        orientation(m_, Space::world, above) > 0;
        positive[at3(i, k, j)] = ok;
        if (ok) feasible[at2(i, j)] = 1;
      }
    }
  if (!feasible[at2(0, n - 1)]) return refuse(Reason::not_convex);
  // best(i, j): the best worst-goodness over useful triangulations of r_i .. r_j;
  // split(i, j): the apex achieving it.
  best_buf.assign(nn * nn, kNo);
  split_buf.assign(nn * nn, -1);
  auto best = [&](int i, int j) -> double& { return best_buf[at2(i, j)]; };
  auto split = [&](int i, int j) -> int& { return split_buf[at2(i, j)]; };
  auto triangle = [&](int i, int k, int j) {
    std::array<VId, 4> below, above;
    tets_of(i, k, j, below, above);
    const double g1 = goodness_of(m_, measure_, below);
    if (!(g1 > worst_old)) return kNo;
    const double g2 = goodness_of(m_, measure_, above);
    return g2 > worst_old ? std::min(g1, g2) : kNo;
  };
  for (int i = 0; i + 1 < n; ++i) best(i, i + 1) = std::numeric_limits<double>::infinity();
  for (int len = 2; len < n; ++len)
    for (int i = 0; i + len < n; ++i) {
      const int j = i + len;
      for (int k = i + 1; k < j; ++k) {
        if (best(i, k) == kNo || best(k, j) == kNo || !positive[at3(i, k, j)]) continue;
        const double g = std::min({best(i, k), best(k, j), triangle(i, k, j)});
        if (g > best(i, j)) {
          best(i, j) = g;
          split(i, j) = k;
        }
      }
    }
  if (!(best(0, n - 1) > worst_old)) return refuse(Reason::no_improvement);
  thread_local std::vector<std::array<int, 3>> tris;  // (scratch)
  thread_local std::vector<std::pair<int, int>> todo;
  tris.clear();
  todo.assign(1, {0, n - 1});
  while (!todo.empty()) {
    const auto [i, j] = todo.back();
    todo.pop_back();
    if (j - i < 2) continue;
    const int k = split(i, j);
    tris.push_back({i, k, j});
    todo.push_back({i, k});
    todo.push_back({k, j});
  }
  // The new face (n = 3) or the diagonals (n > 3) must not exist elsewhere.
  if (n == 3) {
    const VId face[3] = {r[0], r[1], r[2]};
    if (m_.any_element_containing(face, 3)) return refuse(Reason::link_condition);
  }
  for (const auto& t : tris)
    for (int s = 0; s < 3; ++s) {
      const int p = t[s], q = t[(s + 1) % 3];
      const bool diagonal = (q - p + n) % n != 1 && (p - q + n) % n != 1;
      const VId pq[2] = {r[p], r[q]};
      if (diagonal && m_.any_element_containing(pq, 2)) return refuse(Reason::link_condition);
    }
  // Four tets around a-b whose ring diagonal r_p-r_q is coplanar with a and b (in both
  // spaces): the edge turns within that plane, a 4-4 flip (Wicke et al. 2010).
  Op chosen = op;
  if (n == 4) {
    const auto& t = tris.front();
    const int p = t[0] + 2 == t[2] ? t[0] : t[1];  // the diagonal: ring positions two apart
    const int q = (p + 2) % 4;
    bool coplanar = true;
    for (Space sp : {Space::world, Space::material})
      coplanar = coplanar &&
                 pred::orient3d(m_.position(sp, a).data(), m_.position(sp, b).data(),
                                m_.position(sp, r[p]).data(), m_.position(sp, r[q]).data()) == 0;
    if (coplanar) chosen = Op::flip44;
  }
  return remembered(key, attempt(chosen, [&] {
                      for (EId e : er.tets) m_.remove_element(e);
                      for (const auto& [i, k, j] : tris) {
                        m_.add_element({r[i], r[k], r[j], b});
                        m_.add_element({r[i], r[j], r[k], a});
                      }
                      return Reason::ok;
                    }));
}

}  // namespace revmesh
