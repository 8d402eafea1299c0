// Vertex insertion (3D) into a star-shaped cavity (thesis section 4.4.2, after the
// "galaxies" of Hinderink and Campen): Algorithms 6 (dig) and 7 (fill) for one star.
//
// Dig: the star S starts as the bad tet t and grows, one tet at a time, across its rim
//   (the faces of S's tets not shared with another tet of S). The candidates are the rim
//   faces with a tet behind them, tried in the order of eq. 4.1: the face nearest to the
//   current Chebyshev centre x0 first (argmax n_f·x0 - n_f·a_f with n_f the outward unit
//   normal), since its plane is what limits the inscribed ball. A candidate is kept if S
//   stays star-shaped: its rim is a closed 2-manifold and the Chebyshev centre c of the
//   rim (the centre of the largest ball inside it, predicates/chebyshev.hpp) sees every
//   rim face from inside, decided exactly on the rounded c. Growth stops at kStarSize
//   tets, or when no candidate keeps S star-shaped.
// Fill: remove S, add the vertex c (material position interpolated through the world tet
//   of S that contains it), and cone every rim face to c. Vertices left in no tet are
//   removed. Then c is smoothed and a topological pass runs on the new tets, at most
//   twice (Algorithm 7); the whole insertion is one operation, kept only if the worst
//   world goodness of the region improved (attempt()).
//
// Why the cone is a valid re-tessellation: the rim is the oriented boundary of S. If
// every cone tet (f, c) is positive, the cone covers each point of S exactly as often
// as the rim winds around it, i.e. once, and nothing outside (the same argument in
// material space, where c's interpolated position is judged again by attempt()).
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "predicates/chebyshev.hpp"
#include "predicates/predicates.hpp"
#include "reference/remesher.hpp"

namespace revmesh {

namespace {

constexpr std::size_t kStarSize = 5;  // N of Algorithm 6 ("empirically set")

// The rim of S: each face with its tet and whether another tet lies behind it. Faces are
// ordered so that (face, x) is positive for x on S's side.
struct RimFace {
  Facet<3> f;
  EId behind;  // the tet across the face, kNone on the mesh boundary
};

std::vector<RimFace> rim_of(const Mesh<3>& m, const std::vector<EId>& S) {
  std::vector<RimFace> rim;
  for (EId e : S)
    for (int i = 0; i < 4; ++i) {
      const EId g = m.neighbor(e, i);
      if (g != kNone && std::find(S.begin(), S.end(), g) != S.end()) continue;
      rim.push_back({m.facet(e, i), g});
    }
  return rim;
}

// Every rim edge lies in exactly two rim faces (else the cavity is pinched along it).
bool rim_is_closed_manifold(const std::vector<RimFace>& rim) {
  std::map<std::pair<VId, VId>, int> count;
  for (const auto& r : rim)
    for (int k = 0; k < 3; ++k) {
      const VId x = r.f[k], y = r.f[(k + 1) % 3];
      ++count[{std::min(x, y), std::max(x, y)}];
    }
  for (const auto& [e, n] : count)
    if (n != 2) return false;
  return true;
}

pred::HalfSpace<3> inward(const Mesh<3>& m, const Facet<3>& f) {
  const Point<3>&p0 = m.world(f[0]), &p1 = m.world(f[1]), &p2 = m.world(f[2]);
  const double u[3] = {p1[0] - p0[0], p1[1] - p0[1], p1[2] - p0[2]};
  const double w[3] = {p2[0] - p0[0], p2[1] - p0[1], p2[2] - p0[2]};
  pred::HalfSpace<3> h;
  h.n = {u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]};
  h.b = h.n[0] * p0[0] + h.n[1] * p0[1] + h.n[2] * p0[2];
  return h;
}

// The Chebyshev centre of S's rim, if S is star-shaped from it (exactly).
bool star_centre(const Mesh<3>& m, const std::vector<RimFace>& rim, Point<3>& c) {
  if (!rim_is_closed_manifold(rim)) return false;
  std::vector<pred::HalfSpace<3>> h;
  Point<3> lo = m.world(rim[0].f[0]), hi = lo;
  for (const auto& r : rim) {
    h.push_back(inward(m, r.f));
    for (VId x : r.f)
      for (int k = 0; k < 3; ++k) {
        lo[k] = std::min(lo[k], m.world(x)[k]);
        hi[k] = std::max(hi[k], m.world(x)[k]);
      }
  }
  const auto res = pred::chebyshev_centre<3>(h, lo, hi);
  if (!res.found) return false;
  c = res.centre;
  for (const auto& r : rim)
    if (pred::orient3d(m.world(r.f[0]).data(), m.world(r.f[1]).data(), m.world(r.f[2]).data(),
                       c.data()) <= 0)
      return false;
  return true;
}

// Algorithm 6 for one star: grow S from t while it stays star-shaped.
std::vector<EId> grow_star(const Mesh<3>& m, EId t, Point<3>& centre) {
  std::vector<EId> S = {t};
  if (!star_centre(m, rim_of(m, S), centre)) return {};
  while (S.size() < kStarSize) {
    // Candidates, nearest face plane to the centre first (eq. 4.1).
    std::vector<std::pair<double, EId>> candidates;
    for (const auto& r : rim_of(m, S)) {
      if (r.behind == kNone) continue;
      const auto h = inward(m, r.f);
      const double norm = std::sqrt(h.n[0] * h.n[0] + h.n[1] * h.n[1] + h.n[2] * h.n[2]);
      const double distance =
          (h.n[0] * centre[0] + h.n[1] * centre[1] + h.n[2] * centre[2] - h.b) / norm;
      candidates.emplace_back(distance, r.behind);
    }
    std::sort(candidates.begin(), candidates.end());
    bool grown = false;
    for (const auto& [dist, g] : candidates) {
      if (std::find(S.begin(), S.end(), g) != S.end()) continue;
      std::vector<EId> bigger = S;
      bigger.push_back(g);
      Point<3> c;
      if (!star_centre(m, rim_of(m, bigger), c)) continue;
      S = std::move(bigger);
      centre = c;
      grown = true;
      break;
    }
    if (!grown) break;
  }
  return S;
}

}  // namespace

template <>
Reason Remesher<3>::insert_vertex(EId t) {
  return attempt(
      Op::insertion,
      [&] {
        if (!m_.element_alive(t)) return Reason::no_such_edge;
        Point<3> c;
        const std::vector<EId> S = grow_star(m_, t, c);
        if (S.empty()) return Reason::degenerate;
        Point<3> material;
        if (!interpolate_material(S, c, material)) return Reason::degenerate;
        const std::vector<RimFace> rim = rim_of(m_, S);
        // The cone must be positive in material space too (judged again by attempt(); this
        // saves the smoothing and flips of a filling that cannot be kept).
        if (cfg_.control_mesh)
          for (const auto& r : rim)
            if (pred::orient3d(m_.material(r.f[0]).data(), m_.material(r.f[1]).data(),
                               m_.material(r.f[2]).data(), material.data()) <= 0)
              return Reason::inverted_material;
        std::vector<VId> touched;
        for (EId e : S)
          for (VId w : m_.element(e)) touched.push_back(w);
        const VId cv = m_.add_vertex(c, material);
        for (EId e : S) m_.remove_element(e);
        std::vector<EId> filled;
        for (const auto& r : rim) filled.push_back(m_.add_element({r.f[0], r.f[1], r.f[2], cv}));
        std::sort(touched.begin(), touched.end());
        touched.erase(std::unique(touched.begin(), touched.end()), touched.end());
        for (VId w : touched)
          if (m_.incident(w).empty()) m_.remove_vertex(w);
        // Algorithm 7: smooth the centre, then up to two topological passes on the new tets.
        smooth_vertex(cv);
        std::vector<EId> A = m_.incident(cv);
        for (int round = 0; round < 2; ++round)
          if (!topological_pass(A)) break;
        return Reason::ok;
      },
      /*nested_pieces=*/true);
}

}  // namespace revmesh
