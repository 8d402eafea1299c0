// Helpers shared by the 3D topological operations (op3_flip.cpp, op3_face_removal.cpp):
// what attempt() would judge of candidate tets before they exist, and the configuration
// of a face with its two tets.
#pragma once

#include <algorithm>
#include <array>
#include <limits>

#include "predicates/predicates.hpp"
#include "reference/mesh/mesh.hpp"
#include "reference/mesh/quality.hpp"

namespace revmesh::op3 {

// True iff the tuple t lists the vertices of s as an even permutation.
inline bool same_parity(const Simplex<3>& s, const std::array<VId, 4>& t) {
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

// The orientation of a candidate tet t (which need not exist) in one space.
inline int orientation(const Mesh<3>& m, Space sp, const std::array<VId, 4>& t) {
  return pred::orient3d(m.position(sp, t[0]).data(), m.position(sp, t[1]).data(),
                        m.position(sp, t[2]).data(), m.position(sp, t[3]).data());
}

// The world goodness of a candidate tet t.
inline double goodness_of(const Mesh<3>& m, const Measure<3>& measure,
                          const std::array<VId, 4>& t) {
  const double* w[4];
  const double* mat[4];
  for (int i = 0; i < 4; ++i) {
    w[i] = m.world(t[i]).data();
    mat[i] = m.material(t[i]).data();
  }
  return measure.goodness_of(measure.value_of(w, mat));
}

// The worst world goodness of existing elements.
template <class Ids>
double worst_of(const Mesh<3>& m, const Measure<3>& measure, const Ids& es) {
  double worst = std::numeric_limits<double>::infinity();
  for (EId e : es) worst = std::min(worst, measure.goodness(m, e));
  return worst;
}

// The two tets on face a-b-c (t1 with apex d, t2 with apex e) and the face ordered as
// seen from d, so that (f, d) keeps t1's orientation. `count` is the number of tets on
// the face (2 for an interior face; 1 on the boundary; 0 if there is no such face).
struct FaceConfig {
  int count = 0;
  EId t1 = kNone, t2 = kNone;
  VId d = kNone, e = kNone;
  Facet<3> f{};
};

inline FaceConfig face_config(const Mesh<3>& m, VId a, VId b, VId c) {
  FaceConfig q;
  const VId fv[3] = {a, b, c};
  EId two[2];
  q.count = m.elements_containing(fv, 3, two, 2);
  if (q.count != 2) return q;
  q.t1 = two[0];
  q.t2 = two[1];
  for (VId v : m.element(q.t1))
    if (v != a && v != b && v != c) q.d = v;
  for (VId v : m.element(q.t2))
    if (v != a && v != b && v != c) q.e = v;
  q.f = m.facet(q.t1, m.local_index(q.t1, q.d));
  return q;
}

// The 2-3 flip's tets and their vertex order depend on the face's two tets, not on the
// order in which a, b, c are given: its memory key sorts them.
inline std::array<VId, 3> sorted3(VId a, VId b, VId c) {
  std::array<VId, 3> v = {a, b, c};
  std::sort(v.begin(), v.end());
  return v;
}

}  // namespace revmesh::op3
