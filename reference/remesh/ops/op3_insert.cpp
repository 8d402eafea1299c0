// Vertex insertion (3D) into a galaxy of star-shaped cavities (thesis section 4.4.2,
// Algorithms 6 and 7, after the "galaxies" of Hinderink and Campen).
//
// Dig (Algorithm 6): from each bad tet of A not yet in a star, a star S grows, one tet at
//   a time, across its rim (the faces of S's tets not shared with another tet of S). The
//   candidates are the rim faces with a tet behind them that is in no star yet, tried in
//   the order of eq. 4.1: the face nearest to the current Chebyshev centre x0 first
//   (argmax n_f·x0 - n_f·a_f with n_f the outward unit normal), since its plane is what
//   limits the inscribed ball. A candidate is kept if S stays star-shaped (below). Growth
//   stops at kStarSize tets, or when no candidate keeps S star-shaped. The stars are
//   disjoint; together they are the galaxy.
// Star-shaped, with respect to its Chebyshev centre c (the centre of the largest ball
//   inside the rim, predicates/chebyshev.hpp), in both spaces:
//     - the rim is a closed 2-manifold;
//     - the ball is not too small: radius >= kMinRadius times the rim's longest edge (a
//       smaller one would fill the cavity with slivers);
//     - every rim face sees c from inside in world space, decided exactly on the rounded c;
//     - c's material position, interpolated through the world tet of S that contains it,
//       sees every rim face from inside in material space, decided exactly.
// Fill (Algorithm 7): for each star, remove S, add the vertex c, cone every rim face to
//   c; vertices left in no tet are removed. Then each new vertex is smoothed and a
//   topological pass runs on its star's new tets, at most twice. The whole galaxy is one
//   operation, kept only if the worst world goodness of its region improved
//   (attempt()). If a galaxy of several stars is refused, each of its stars is tried on
//   its own.
//
//        rim                                 rim
//     x-------x                           x-------x
//     |\  S  /|                           |\  |  /|
//     | \   / |            ==>            | \ | / |       the star's tets are replaced by
//     |  \ /  |                           |---c---|       the cone from c over its rim
//     x---x---x                           x---x---x
//
// Why the cone is a valid re-tessellation: the rim is the oriented boundary of S. If
// every cone tet (f, c) is positive, the cone covers each point of S exactly as often
// as the rim winds around it, i.e. once, and nothing outside (the same argument in
// material space).
// Trace: each star's cone is a line of its own (`insertion`: one new vertex, every new tet
// holds it), then the smoothings and flips, each a line of its own; every piece leaves a
// valid mesh.
#include <algorithm>
#include <cmath>
#include <limits>

#include "predicates/chebyshev.hpp"
#include "predicates/predicates.hpp"
#include "reference/mesh/barycentric.hpp"
#include "reference/remesh/remesher.hpp"

namespace revmesh {

namespace {

constexpr std::size_t kStarSize = 5;  // N of Algorithm 6 ("empirically set")
// The smallest Chebyshev radius a star may have, relative to its rim's longest edge. (A
// regular tet's inscribed ball has 0.204 of its edge; a sliver's tends to 0. The thesis
// sets "a threshold"; this is revmesh's choice, docs/decisions.md.)
constexpr double kMinRadius = 0.05;

// The rim of S: each face with the tet behind it (kNone on the mesh boundary). Faces are
// ordered so that (face, x) is positive for x on S's side.
struct RimFace {
  Facet<3> f;
  EId behind;
};

void rim_of(const Mesh<3>& m, const std::vector<EId>& S, std::vector<RimFace>& rim) {
  rim.clear();
  for (EId e : S)
    for (int i = 0; i < 4; ++i) {
      const EId g = m.neighbor(e, i);
      if (g != kNone && std::find(S.begin(), S.end(), g) != S.end()) continue;
      rim.push_back({m.facet(e, i), g});
    }
}

// Every rim edge lies in exactly two rim faces (else the cavity is pinched along it).
bool rim_is_closed_manifold(const std::vector<RimFace>& rim) {
  thread_local std::vector<std::pair<VId, VId>> edges;
  edges.clear();
  for (const auto& r : rim)
    for (int k = 0; k < 3; ++k) {
      const VId x = r.f[k], y = r.f[(k + 1) % 3];
      edges.emplace_back(std::min(x, y), std::max(x, y));
    }
  std::sort(edges.begin(), edges.end());
  for (std::size_t a = 0; a < edges.size();) {
    std::size_t b = a;
    while (b < edges.size() && edges[b] == edges[a]) ++b;
    if (b - a != 2) return false;
    a = b;
  }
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

// Whether S (with rim `rim`) is star-shaped from its Chebyshev centre, in both spaces
// (material only with the control mesh); then its centre in both spaces.
bool star_shaped(const Mesh<3>& m, const std::vector<EId>& S, const std::vector<RimFace>& rim,
                 bool control_mesh, Point<3>& c, Point<3>& material) {
  if (!rim_is_closed_manifold(rim)) return false;
  thread_local std::vector<pred::HalfSpace<3>> h;
  h.clear();
  Point<3> lo = m.world(rim[0].f[0]), hi = lo;
  double longest2 = 0;
  for (const auto& r : rim) {
    h.push_back(inward(m, r.f));
    for (int k = 0; k < 3; ++k) {
      const Point<3>& x = m.world(r.f[k]);
      const Point<3>& y = m.world(r.f[(k + 1) % 3]);
      double l2 = 0;
      for (int j = 0; j < 3; ++j) {
        lo[j] = std::min(lo[j], x[j]);
        hi[j] = std::max(hi[j], x[j]);
        l2 += (x[j] - y[j]) * (x[j] - y[j]);
      }
      longest2 = std::max(longest2, l2);
    }
  }
  const auto res = pred::chebyshev_centre<3>(h, lo, hi);
  c = res.centre;  // the deepest point even when it is not deep enough (growth aims there)
  if (!res.found || !(res.radius >= kMinRadius * std::sqrt(longest2))) return false;
  for (const auto& r : rim)
    if (pred::orient3d(m.world(r.f[0]).data(), m.world(r.f[1]).data(), m.world(r.f[2]).data(),
                       c.data()) <= 0)
      return false;
  // The material position through the world tet of S holding c (exact containment).
  bool inside = false;
  for (EId e : S)
    if (map_through<3>(m.corners(Space::world, e).data(), m.corners(Space::material, e).data(),
                       c.data(), material.data())) {
      inside = true;
      break;
    }
  if (!inside) return false;
  if (control_mesh)
    for (const auto& r : rim)
      if (pred::orient3d(m.material(r.f[0]).data(), m.material(r.f[1]).data(),
                         m.material(r.f[2]).data(), material.data()) <= 0)
        return false;
  return true;
}

}  // namespace

// Algorithm 6 for one star: grow S from t, through tets no other star holds, to at most
// kStarSize tets. While S is star-shaped it grows only by a tet that keeps it so; a bad
// tet alone is often a sliver with no room for a ball, so until S is star-shaped it takes
// the first candidate that makes it so, or else the first candidate (eq. 4.1's order,
// from the deepest point found so far). Empty if S never becomes star-shaped.
template <>
typename Remesher<3>::Star Remesher<3>::grow_star(EId t, const std::vector<EId>& taken) const {
  // Scratch, its room reused from call to call (this runs for every bad tet of every
  // insertion pass); only a star-shaped result is copied out.
  thread_local std::vector<EId> S, bigger;
  thread_local std::vector<RimFace> rim, bigger_rim;
  thread_local std::vector<std::pair<double, EId>> candidates;
  Star star;
  S.assign(1, t);
  rim_of(m_, S, rim);
  Point<3> centre{}, material{};
  bool shaped = star_shaped(m_, S, rim, cfg_.control_mesh, centre, material);
  while (S.size() < kStarSize) {
    // Candidates, nearest face plane to the centre first (eq. 4.1).
    candidates.clear();
    for (const auto& r : rim) {
      if (r.behind == kNone || std::find(taken.begin(), taken.end(), r.behind) != taken.end() ||
          std::find(S.begin(), S.end(), r.behind) != S.end())
        continue;
      const auto h = inward(m_, r.f);
      const double norm = std::sqrt(h.n[0] * h.n[0] + h.n[1] * h.n[1] + h.n[2] * h.n[2]);
      const double distance =
          (h.n[0] * centre[0] + h.n[1] * centre[1] + h.n[2] * centre[2] - h.b) / norm;
      candidates.emplace_back(distance, r.behind);
    }
    std::sort(candidates.begin(), candidates.end());
    bool grown = false;
    for (const auto& [dist, g] : candidates) {
      bigger.assign(S.begin(), S.end());
      bigger.push_back(g);
      rim_of(m_, bigger, bigger_rim);
      Point<3> c, mat;
      if (!star_shaped(m_, bigger, bigger_rim, cfg_.control_mesh, c, mat)) continue;
      S.swap(bigger);
      rim.swap(bigger_rim);
      centre = c;
      material = mat;
      shaped = grown = true;
      break;
    }
    if (!grown && !shaped && !candidates.empty()) {
      // Not star-shaped yet, and no single tet makes it so: take the first candidate.
      S.push_back(candidates.front().second);
      rim_of(m_, S, rim);
      Point<3> c, mat;
      star_shaped(m_, S, rim, cfg_.control_mesh, c, mat);
      if (std::isfinite(c[0]) && std::isfinite(c[1]) && std::isfinite(c[2])) centre = c;
      grown = true;
    }
    if (!grown) break;
  }
  if (!shaped) return star;
  star.tets.assign(S.begin(), S.end());
  for (EId e : S) star.simplices.push_back(m_.element(e));
  star.centre = centre;
  star.material = material;
  for (const auto& r : rim) star.rim.push_back(r.f);
  return star;
}

// Algorithm 7 for a galaxy: one operation.
template <>
Reason Remesher<3>::insert_stars(const std::vector<Star>& stars) {
  return attempt(
      Op::insertion,
      [&] {
        std::vector<VId> centres;
        for (const Star& star : stars) {
          std::vector<VId> touched;
          for (EId e : star.tets)
            for (VId w : m_.element(e)) touched.push_back(w);
          const VId cv = m_.add_vertex(star.centre, star.material);
          for (EId e : star.tets) m_.remove_element(e);
          for (const auto& f : star.rim) m_.add_element({f[0], f[1], f[2], cv});
          std::sort(touched.begin(), touched.end());
          touched.erase(std::unique(touched.begin(), touched.end()), touched.end());
          for (VId w : touched)
            if (m_.incident(w).empty()) m_.remove_vertex(w);
          centres.push_back(cv);
          end_piece();  // each star's cone is a trace line of its own
        }
        // Smooth each centre, then up to two topological passes on its new tets.
        for (VId cv : centres) {
          if (!m_.vertex_alive(cv)) continue;
          smooth_vertex(cv);
          const auto star = m_.incident(cv);
          std::vector<EId> A(star.begin(), star.end());
          for (int round = 0; round < 2; ++round)
            if (!topological_pass(A)) break;
        }
        return Reason::ok;
      },
      /*nested_pieces=*/true);
}

// The galaxy grown from the bad tets (in the order given), inserted as one operation; if
// it is refused and has several stars, each star alone.
template <>
Reason Remesher<3>::insert_galaxy(const std::vector<EId>& seeds) {
  std::vector<Star> galaxy;
  std::vector<EId> taken;
  for (EId t : seeds) {
    if (!m_.element_alive(t) || std::find(taken.begin(), taken.end(), t) != taken.end()) continue;
    Star star = grow_star(t, taken);
    if (star.tets.empty()) continue;
    taken.insert(taken.end(), star.tets.begin(), star.tets.end());
    galaxy.push_back(std::move(star));
  }
  if (galaxy.empty()) {
    note(Op::insertion, Reason::not_star_shaped);
    return Reason::not_star_shaped;
  }
  Reason r = insert_stars(galaxy);
  if (r == Reason::ok || galaxy.size() == 1) return r;
  // Each star alone. One that an earlier one's smoothing or flips have changed is grown
  // again from its seed. What every kept star touched is what the galaxy touched
  // (merge_touched), not only what the last one did.
  Reason any = r;
  std::vector<EId> touched;
  for (const Star& star : galaxy) {
    bool unchanged = true;
    for (std::size_t k = 0; k < star.tets.size() && unchanged; ++k)
      unchanged = m_.element_alive(star.tets[k]) && m_.element(star.tets[k]) == star.simplices[k];
    Reason one;
    if (unchanged) {
      one = insert_stars({star});
    } else {
      const EId seed = star.tets[0];
      if (!m_.element_alive(seed) || m_.element(seed) != star.simplices[0]) continue;
      const Star again = grow_star(seed, {});
      if (again.tets.empty()) continue;
      one = insert_stars({again});
    }
    if (one == Reason::ok) {
      any = Reason::ok;
      touched.insert(touched.end(), last_touched_.begin(), last_touched_.end());
    }
  }
  if (any == Reason::ok) last_touched_ = std::move(touched);
  return any;
}

template <>
Reason Remesher<3>::insert_vertex(EId t) {
  return insert_galaxy({t});
}

}  // namespace revmesh
