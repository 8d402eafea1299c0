// Face removal (thesis section 4.4.1 and Algorithm 4; Shewchuk, "Two discrete
// optimization algorithms for the topological improvement of tetrahedral meshes", 2002):
// the 2-3 flip and its generalisation, multi-face removal, chosen by one dynamic programme.
//
// Face f between the tets (f, p) and (f, q). A face g is *sandwiched* between p and q if
// its two tets are (g, p) and (g, q). Across an edge x-y of a sandwiched face g = (x, y, z)
// lies the next one if the tets beyond the faces (x, y, p) and (x, y, q) share their apex
// w: then (y, x, w) is sandwiched too. From f these faces form a tree. Removing a connected
// set F of m of them, f included, replaces their 2m tets by the m + 2 tets (x, y, q, p)
// around the new edge p-q, one for each edge x-y of F's outline:
//
//              p                               p
//            / | \                           / | \ .
//      ...  x--+--y  ...        ==>    ...  x  |  y  ...    (g, p), (g, q) for g in F
//            \ | /                           \ | /          -> (x, y, q, p) per outline
//              q                               q            edge
//
// m = 1 is the 2-3 flip (trace op `flip23`); m >= 2 is `multi_face_removal`.
// Which F: Shewchuk's dynamic programme over the tree. For a face g entered across one of
// its edges, each other edge e either ends F (the tet (e, q, p) is made) or continues
// into the sandwiched face beyond e; value(g) is the worst goodness over its edges of the
// better choice, and F is the choice at f that maximizes it. A tet that is not positive
// in material space (the control mesh) or in world space is worth -inf, so F's new tets
// are all positive. The removal is then kept if its worst new tet is better than the
// worst of the 2m tets it removes (attempt() judges it again), and if the edge p-q does
// not exist already (else the new tets would share it with the rest of the mesh).
// Precondition: f is an interior face (boundary_face otherwise).
// Postcondition: the same region, tessellated around p-q.
// Inverse: edge removal of p-q (undone through the journal).
#include <algorithm>
#include <limits>
#include <vector>

#include "reference/remesh/ops/op3_candidates.hpp"
#include "reference/remesh/remesher.hpp"

namespace revmesh {

using namespace op3;

namespace {

constexpr int kMaxFaces = 16;  // faces of the tree looked at (Shewchuk's trees are small)

struct SandwichNode {
  std::array<VId, 3> g;  // oriented: (g, p) positive
  EId tp = kNone, tq = kNone;
  int entry = -1;  // the edge (index k: g[k]-g[k+1]) shared with the parent; -1 at f
  int child[3] = {-1, -1, -1};
  double stop[3] = {0, 0, 0};  // goodness of the tet (g[k], g[k+1], q, p), -inf if not positive
  double value = 0;            // the dynamic programme's value of the subtree
  bool extend[3] = {false, false, false};
};

// The tet across the facet of t opposite vertex `opposite`, and its vertex not in t (its
// apex); kNone if there is none (the mesh boundary).
EId across(const Mesh<3>& m, EId t, VId opposite, VId& apex) {
  apex = kNone;
  const int i = m.local_index(t, opposite);
  if (i < 0) return kNone;
  const EId n = m.neighbor(t, i);
  if (n == kNone) return kNone;
  const Simplex<3>& s = m.element(n);
  const Simplex<3>& st = m.element(t);
  for (VId v : s)
    if (std::find(st.begin(), st.end(), v) == st.end()) apex = v;
  return n;
}

}  // namespace

template <>
Reason Remesher<3>::remove_face(VId a, VId b, VId c) {
  if (!m_.vertex_alive(a) || !m_.vertex_alive(b) || !m_.vertex_alive(c)) {
    note(Op::flip23, Reason::no_such_edge);
    return Reason::no_such_edge;
  }
  const FaceConfig fc = face_config(m_, a, b, c);
  if (fc.count == 0) {
    note(Op::flip23, Reason::no_such_edge);
    return Reason::no_such_edge;
  }
  if (fc.count != 2) {
    note(Op::flip23, Reason::boundary_face);
    return Reason::boundary_face;
  }
  const VId p = fc.d, q = fc.e;
  // Every tet looked at holds p or q: the verdict depends on their stars only.
  const RejectionMemory::Key key{Op::multi_face_removal, sorted3(a, b, c)};
  const RejectionMemory::Watch watch{p, q, kNone, kNone};
  Reason why;
  if (recalled(key, watch, why)) return why;

  // The tree of sandwiched faces, breadth first from f.
  thread_local std::vector<SandwichNode> tree;
  tree.clear();
  {
    SandwichNode root;
    root.g = {fc.f[0], fc.f[1], fc.f[2]};
    root.tp = fc.t1;
    root.tq = fc.t2;
    tree.push_back(root);
  }
  for (std::size_t k = 0; k < tree.size(); ++k)
    for (int e = 0; e < 3; ++e) {
      if (e == tree[k].entry || static_cast<int>(tree.size()) >= kMaxFaces) continue;
      const VId x = tree[k].g[e], y = tree[k].g[(e + 1) % 3], z = tree[k].g[(e + 2) % 3];
      VId w = kNone, w2 = kNone;
      const EId np = across(m_, tree[k].tp, z, w);
      const EId nq = across(m_, tree[k].tq, z, w2);
      if (np == kNone || nq == kNone || w == kNone || w != w2 || w == p || w == q) continue;
      // Not a face already in the tree (a broken mesh could make a cycle).
      const auto key3 = sorted3(y, x, w);
      bool seen = false;
      for (const auto& n : tree) seen = seen || sorted3(n.g[0], n.g[1], n.g[2]) == key3;
      if (seen) continue;
      SandwichNode child;
      child.g = {y, x, w};
      child.tp = np;
      child.tq = nq;
      child.entry = 0;  // edge y-x, the one shared with the parent
      tree[k].child[e] = static_cast<int>(tree.size());
      tree.push_back(child);
    }
  const Op op = tree.size() == 1 ? Op::flip23 : Op::multi_face_removal;
  auto refuse = [&](Reason r) {
    note(op, r);
    return remembered(key, r, watch);
  };
  // The stop tets: orientation first (material, then world), then the goodness.
  const double kNo = -std::numeric_limits<double>::infinity();
  for (auto& n : tree)
    for (int e = 0; e < 3; ++e) {
      if (e == n.entry) continue;
      const std::array<VId, 4> t = {n.g[e], n.g[(e + 1) % 3], q, p};
      const bool positive = (!cfg_.control_mesh || orientation(m_, Space::material, t) > 0) &&
                            orientation(m_, Space::world, t) > 0;
      n.stop[e] = positive ? goodness_of(m_, measure_, t) : kNo;
    }
  // The dynamic programme, leaves first (children come after their parents).
  for (std::size_t k = tree.size(); k-- > 0;) {
    SandwichNode& n = tree[k];
    n.value = std::numeric_limits<double>::infinity();
    for (int e = 0; e < 3; ++e) {
      if (e == n.entry) continue;
      double best = n.stop[e];
      n.extend[e] = false;
      if (n.child[e] >= 0 && tree[n.child[e]].value > best) {
        best = tree[n.child[e]].value;
        n.extend[e] = true;
      }
      n.value = std::min(n.value, best);
    }
  }
  if (!(tree[0].value > kNo)) return refuse(Reason::not_convex);
  // The faces chosen, and the worst of the tets they remove.
  thread_local std::vector<int> chosen;  // (scratch, like the tree: no allocation per try)
  chosen.assign(1, 0);
  for (std::size_t k = 0; k < chosen.size(); ++k)
    for (int e = 0; e < 3; ++e)
      if (e != tree[chosen[k]].entry && tree[chosen[k]].extend[e])
        chosen.push_back(tree[chosen[k]].child[e]);
  const Op chosen_op = chosen.size() == 1 ? Op::flip23 : Op::multi_face_removal;
  thread_local std::vector<EId> removed;
  removed.clear();
  for (int k : chosen) {
    removed.push_back(tree[k].tp);
    removed.push_back(tree[k].tq);
  }
  if (!(tree[0].value > worst_of(m_, measure_, removed))) {
    note(chosen_op, Reason::no_improvement);
    return remembered(key, Reason::no_improvement, watch);
  }
  const VId pq[2] = {p, q};
  if (m_.any_element_containing(pq, 2)) {
    note(chosen_op, Reason::link_condition);
    return Reason::link_condition;  // not remembered: it looks beyond p's and q's stars
  }
  thread_local std::vector<std::array<VId, 4>> made;
  made.clear();
  for (int k : chosen)
    for (int e = 0; e < 3; ++e)
      if (e != tree[k].entry && !tree[k].extend[e])
        made.push_back({tree[k].g[e], tree[k].g[(e + 1) % 3], q, p});
  return remembered(key,
                    attempt(chosen_op,
                            [&] {
                              for (EId t : removed) m_.remove_element(t);
                              for (const auto& t : made) m_.add_element(t);
                              return Reason::ok;
                            }),
                    watch);
}

}  // namespace revmesh
