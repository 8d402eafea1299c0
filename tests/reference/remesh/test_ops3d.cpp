// The 3D operations on hand-made configurations: each refusal asserts its typed reason,
// each application asserts the resulting tets, the invariants and the exact volume, and
// each rejection asserts that the mesh equals its snapshot bit-for-bit.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <set>
#include <string>

#include "fixtures.hpp"
#include "invariants/checker.hpp"
#include "reference/remesh/remesher.hpp"

using namespace revmesh;

namespace revmesh {
// gtest prints a Reason by name.
inline void PrintTo(Reason r, std::ostream* os) {
  *os << reason_name(r);
}
}  // namespace revmesh

namespace {
RemeshConfig config_full() {
  RemeshConfig c;
  c.verify = VerifyMode::full;
  return c;
}

// n tets around the edge 0-1 from (0,0,-h) to (0,0,h); ring of radius 1.
Mesh<3> ring_mesh(int n, double h) {
  std::vector<Point<3>> pts = {{0, 0, -h}, {0, 0, h}};
  std::vector<Simplex<3>> els;
  for (int k = 0; k < n; ++k) {
    const double a = 2 * M_PI * k / n;
    pts.push_back({std::cos(a), std::sin(a), 0});
  }
  for (int k = 0; k < n; ++k) els.push_back({0, 1, 2 + k, 2 + (k + 1) % n});
  return fixtures::make<3>(pts, els);
}

// A vertex 0 inside an icosahedron (vertices 1..12), joined to its 20 faces.
Mesh<3> icosahedral_star(Point<3> centre) {
  const double p = (1 + std::sqrt(5.0)) / 2;
  std::vector<Point<3>> pts = {centre};
  for (double s : {-1.0, 1.0})
    for (double t : {-1.0, 1.0}) {
      pts.push_back({0, s, t * p});
      pts.push_back({s, t * p, 0});
      pts.push_back({t * p, 0, s});
    }
  // Faces: the triples of mutually adjacent vertices (edge length 2), oriented outward.
  std::vector<Simplex<3>> els;
  auto d2 = [&](int i, int j) {
    double s = 0;
    for (int k = 0; k < 3; ++k) s += (pts[i][k] - pts[j][k]) * (pts[i][k] - pts[j][k]);
    return s;
  };
  for (int i = 1; i <= 12; ++i)
    for (int j = i + 1; j <= 12; ++j)
      for (int k = j + 1; k <= 12; ++k) {
        if (std::abs(d2(i, j) - 4) > 1e-9 || std::abs(d2(j, k) - 4) > 1e-9 ||
            std::abs(d2(i, k) - 4) > 1e-9)
          continue;
        Simplex<3> s = {0, i, j, k};
        const double* c[4] = {pts[0].data(), pts[i].data(), pts[j].data(), pts[k].data()};
        if (pred::orient<3>(c) < 0) std::swap(s[2], s[3]);
        els.push_back(s);
      }
  return fixtures::make<3>(pts, els);
}

template <int D>
double worst(const Mesh<D>& m, const Measure<D>& q) {
  double w = std::numeric_limits<double>::infinity();
  for (EId e = 0; e < m.element_slots(); ++e)
    if (m.element_alive(e)) w = std::min(w, q.goodness(m, e));
  return w;
}
}  // namespace

// ---- 3-2 flip and edge removal ----------------------------------------------------

TEST(EdgeRemoval, ThreeTwoFlipOfALongEdge) {
  // Needles around a long edge; the two tets on the ring triangle are near-regular.
  auto m = ring_mesh(3, 1.5);
  const auto volume = total_measure(m, Space::world);
  Remesher<3> r(m, Measure<3>(), config_full());
  EXPECT_EQ(r.remove_edge(0, 1), Reason::ok);
  EXPECT_EQ(m.num_elements(), 2);
  EXPECT_TRUE(m.elements_around_edge(0, 1).empty());
  const VId face[3] = {2, 3, 4};
  EXPECT_EQ(m.elements_containing(face, 3).size(), 2u);
  EXPECT_TRUE(check_mesh(m).ok()) << check_mesh(m).summary();
  EXPECT_TRUE(total_measure(m, Space::world) == volume);
  EXPECT_EQ(r.stats().of(Op::flip32).applied, 1);
}

// Removes edge 0-1 of ring_mesh(n, h) for a range of heights h; every kept removal must
// give 2n-4 tets, a strictly better worst tet and the same exact volume, every refused
// one (by the strict rule) must leave the mesh as it was. Returns how many were kept.
int removals_kept(int n, RemeshConfig cfg, Mesh<3> (*make)(int, double)) {
  int kept = 0;
  for (double h : {0.3, 0.5, 0.8, 1.0, 1.5, 2.5}) {
    auto m = make(n, h);
    const auto snapshot = m;
    const auto volume = total_measure(m, Space::world);
    const Measure<3> q;
    const double before = worst(m, q);
    Remesher<3> r(m, q, cfg);
    const Reason why = r.remove_edge(0, 1);
    if (why == Reason::ok) {
      ++kept;
      EXPECT_EQ(m.num_elements(), 2 * n - 4) << n << " " << h;
      EXPECT_GT(worst(m, q), before) << n << " " << h;
      EXPECT_TRUE(check_mesh(m).ok()) << n << " " << h << check_mesh(m).summary();
      EXPECT_TRUE(total_measure(m, Space::world) == volume) << n << " " << h;
      // (Four tets whose ring diagonal is coplanar with the edge: a 4-4 flip.)
      const auto& st = r.stats();
      EXPECT_EQ(n == 3 ? st.of(Op::flip32).applied
                       : st.of(Op::edge_removal).applied + st.of(Op::flip44).applied,
                1);
    } else {
      EXPECT_EQ(why, Reason::no_improvement) << n << " " << h;
      EXPECT_EQ(m.first_difference(snapshot), "");
    }
  }
  return kept;
}

TEST(EdgeRemoval, RingsOfThreeToSevenBecomeTwoNMinusFourTets) {
  for (int n = 3; n <= 7; ++n) EXPECT_GT(removals_kept(n, config_full(), ring_mesh), 0) << n;
}

TEST(EdgeRemoval, RefusesRingsBeyondTheMaximum) {
  auto m = ring_mesh(8, 1.0);
  const auto snapshot = m;
  Remesher<3> r(m, Measure<3>(), config_full());
  EXPECT_EQ(r.remove_edge(0, 1), Reason::ring_too_large);
  EXPECT_EQ(m.first_difference(snapshot), "");
  RemeshConfig wide = config_full();
  wide.max_ring = 8;
  EXPECT_GT(removals_kept(8, wide, ring_mesh), 0);
}

TEST(EdgeRemoval, RefusesBoundaryAndMissingEdges) {
  auto m = ring_mesh(4, 0.5);
  const auto snapshot = m;
  Remesher<3> r(m, Measure<3>(), config_full());
  EXPECT_EQ(r.remove_edge(2, 3), Reason::boundary_edge);  // a ring edge: on the boundary
  EXPECT_EQ(r.remove_edge(2, 4), Reason::no_such_edge);
  EXPECT_EQ(m.first_difference(snapshot), "");
}

// A ring r0..r3 with r0 reflex (seen along the edge): of its two triangulations only the
// one with the diagonal r0-r2 has positive tets, and that is the one chosen.
Mesh<3> reflex_ring(int, double h) {
  return fixtures::make<3>({{0, 0, -h}, {0, 0, h}, {0.3, 0, 0}, {1, 1, 0}, {-1, 0, 0}, {1, -1, 0}},
                           {{0, 1, 2, 3}, {0, 1, 3, 4}, {0, 1, 4, 5}, {0, 1, 5, 2}});
}

TEST(EdgeRemoval, ChoosesTheOnlyValidTriangulationOfAReflexRing) {
  ASSERT_TRUE(check_mesh(reflex_ring(4, 1.0)).ok());
  EXPECT_GT(removals_kept(4, config_full(), reflex_ring), 0);
  for (double h : {0.3, 0.5, 0.8, 1.0, 1.5, 2.5}) {
    auto m = reflex_ring(4, h);
    Remesher<3> r(m, Measure<3>(), config_full());
    if (r.remove_edge(0, 1) != Reason::ok) continue;
    EXPECT_FALSE(m.elements_around_edge(2, 4).empty()) << h;
    EXPECT_TRUE(m.elements_around_edge(3, 5).empty()) << h;
  }
}

// The link condition of edge removal: a ring diagonal that its triangulation would
// create must not exist already. For rings of 4 to 7 (regular, and with one vertex pulled
// in towards the edge, which forces the diagonals onto that vertex), with every ring
// vertex in turn listed first, and for every diagonal the removal chooses on its own: the
// same mesh with one more tetrahedron on that diagonal (far off, below the ring) must be
// refused with link_condition and left as it was.
Mesh<3> ring_with(int n, double h, int first, int pulled, const std::vector<Simplex<3>>& extra,
                  std::vector<Point<3>> extra_pts) {
  std::vector<Point<3>> pts = {{0, 0, -h}, {0, 0, h}};
  for (int k = 0; k < n; ++k) {
    const int g = (k + first) % n;  // ring vertex 2 + k sits at angle position g
    const double a = 2 * M_PI * g / n, r = g == pulled ? 0.3 : 1.0;
    pts.push_back({r * std::cos(a), r * std::sin(a), 0});
  }
  pts.insert(pts.end(), extra_pts.begin(), extra_pts.end());
  std::vector<Simplex<3>> els;
  for (int k = 0; k < n; ++k) els.push_back({0, 1, 2 + k, 2 + (k + 1) % n});
  els.insert(els.end(), extra.begin(), extra.end());
  return fixtures::make<3>(pts, els);
}

TEST(EdgeRemoval, RefusesADiagonalThatExistsAtEveryRingPosition) {
  RemeshConfig cfg;
  cfg.verify = VerifyMode::off;  // the witness tet overlaps the ring: only the reason counts
  int witnessed = 0;
  std::set<int> positions;  // ring positions (in the listing) that had a diagonal tested
  for (int n = 4; n <= 7; ++n)
    for (int pulled : {-1, 0})
      for (int first = 0; first < n; ++first)
        for (double h : {0.5, 1.0, 2.5}) {
          auto clean = ring_with(n, h, first, pulled, {}, {});
          Remesher<3> r0(clean, Measure<3>(), cfg);
          if (r0.remove_edge(0, 1) != Reason::ok) continue;
          for (VId p = 2; p < 2 + n; ++p)
            for (VId q = p + 2; q < 2 + n; ++q) {
              if (p == 2 && q == n + 1) continue;                      // ring neighbours
              if (clean.elements_around_edge(p, q).empty()) continue;  // not chosen
              // A positive tet on the diagonal p-q with two new vertices far below.
              const VId x = 2 + n, y = 3 + n;
              Simplex<3> w = {p, q, x, y};
              const std::vector<Point<3>> far = {{0, 0, -20}, {0.5, 0.7, -21}};
              auto m = ring_with(n, h, first, pulled, {w}, far);
              if (pred::orient<3>(m.corners(Space::world, n).data()) < 0) {
                std::swap(w[2], w[3]);
                m = ring_with(n, h, first, pulled, {w}, far);
              }
              ASSERT_GT(pred::orient<3>(m.corners(Space::world, n).data()), 0);
              const auto snapshot = m;
              Remesher<3> r(m, Measure<3>(), cfg);
              EXPECT_EQ(r.remove_edge(0, 1), Reason::link_condition)
                  << "n " << n << " pulled " << pulled << " first " << first << " h " << h
                  << " diagonal " << p << "-" << q;
              EXPECT_EQ(m.first_difference(snapshot), "");
              positions.insert(p - 2);
              positions.insert(q - 2);
              ++witnessed;
            }
        }
  EXPECT_GT(witnessed, 50);
  EXPECT_EQ(positions.size(), 7u) << "a diagonal at every position of the listing";
}

// ---- 2-3 flip ----------------------------------------------------------------------

// Two tets on an equilateral face of circumradius 1 with apexes at height +-h (3 above,
// 4 below); the three tets around the apex edge after a 2-3 flip.
Mesh<3> face_pair(double h) {
  return fixtures::make<3>({{1, 0, 0},
                            {-0.5, 0.8660254037844386, 0},
                            {-0.5, -0.8660254037844386, 0},
                            {0, 0, h},
                            {0, 0, -h}},
                           {{0, 1, 2, 3}, {0, 2, 1, 4}});
}

TEST(Flip23, KeptExactlyWhenItImprovesAndUndoneByThreeTwo) {
  int kept = 0, refused = 0;
  for (double h : {0.05, 0.1, 0.2, 0.3, 0.5, 0.8, 1.5}) {
    auto m = face_pair(h);
    const auto snapshot = m;
    const auto volume = total_measure(m, Space::world);
    const Measure<3> q;
    const double before = worst(m, q);
    Remesher<3> r(m, q, config_full());
    ASSERT_EQ(r.can_flip23(0, 1, 2), Reason::ok);
    const Reason why = r.flip23(0, 1, 2);
    if (why == Reason::ok) {
      ++kept;
      EXPECT_EQ(m.num_elements(), 3);
      EXPECT_EQ(m.elements_around_edge(3, 4).size(), 3u);
      EXPECT_GT(worst(m, q), before) << h;
      EXPECT_TRUE(total_measure(m, Space::world) == volume);
      EXPECT_TRUE(check_mesh(m).ok());
      // Going back is strictly worse: the 3-2 flip of the new edge is refused.
      EXPECT_EQ(r.remove_edge(3, 4), Reason::no_improvement) << h;
      m.undo_to(0);
      EXPECT_EQ(m.first_difference(snapshot), "");
    } else {
      ++refused;
      EXPECT_EQ(why, Reason::no_improvement) << h;
      EXPECT_EQ(m.first_difference(snapshot), "");
    }
  }
  EXPECT_GT(kept, 0);
  EXPECT_GT(refused, 0);  // tall apexes: the pair is already the better one
}

TEST(Flip23, RefusesAFaceWhoseApexEdgeMissesIt) {
  // The segment between the apexes passes outside the shared face: a new tet would be
  // inverted.
  auto m = fixtures::make<3>({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {2, 2, 1}, {0.2, 0.2, -1}},
                             {{0, 1, 2, 3}, {0, 2, 1, 4}});
  ASSERT_TRUE(check_mesh(m).ok()) << check_mesh(m).summary();
  const auto snapshot = m;
  Remesher<3> r(m, Measure<3>(), config_full());
  EXPECT_EQ(r.flip23(0, 1, 2), Reason::inverted_material);  // material = world: first test
  RemeshConfig free = config_full();
  free.control_mesh = false;
  Remesher<3> rf(m, Measure<3>(), free);
  EXPECT_EQ(rf.flip23(0, 1, 2), Reason::inverted_world);
  EXPECT_EQ(m.first_difference(snapshot), "");
}

TEST(Flip23, RefusesBoundaryFacesAndExistingEdges) {
  auto m = fixtures::around_edge(3);  // tets (0,1,2,3) (0,1,3,4) (0,1,4,2)
  Remesher<3> r(m, Measure<3>(), config_full());
  EXPECT_EQ(r.can_flip23(0, 2, 3), Reason::boundary_face);
  EXPECT_EQ(r.can_flip23(0, 1, 3), Reason::link_condition);  // apexes 2 and 4: an edge
  EXPECT_EQ(r.can_flip23(2, 3, 4), Reason::no_such_edge);
}

// ---- contraction -------------------------------------------------------------------

TEST(Contraction3D, CollapsesAStarCentreOntoItsIcosahedron) {
  // The centre sits just below a face: its star has a flat cap tet. Collapsing it onto a
  // vertex of the icosahedron removes the five tets around that edge.
  auto ico = icosahedral_star({0, 0, 0});
  Point<3> near_face{0, 0, 0};
  for (int i = 1; i <= 3; ++i)
    for (int k = 0; k < 3; ++k) near_face[k] += 0.97 * ico.world(ico.element(0)[i])[k] / 3;
  auto m = icosahedral_star(near_face);
  ASSERT_EQ(m.num_elements(), 20);
  ASSERT_TRUE(check_mesh(m).ok()) << check_mesh(m).summary();
  const auto volume = total_measure(m, Space::world);
  const Measure<3> q;
  const double before = worst(m, q);
  Remesher<3> r(m, q, config_full());
  EXPECT_EQ(r.can_contract_edge(0, 1), Reason::boundary_vertex);  // 1 is on the boundary
  // Try every neighbour: at least one collapse must be kept, and each kept one improves.
  bool kept = false;
  for (VId keep = 1; keep <= 12 && !kept; ++keep) {
    ASSERT_EQ(r.can_contract_edge(keep, 0), Reason::ok) << keep;
    kept = r.contract_edge(keep, 0) == Reason::ok;
  }
  ASSERT_TRUE(kept);
  EXPECT_FALSE(m.vertex_alive(0));
  EXPECT_EQ(m.num_elements(), 15);
  EXPECT_GT(worst(m, q), before);
  EXPECT_TRUE(check_mesh(m).ok()) << check_mesh(m).summary();
  EXPECT_TRUE(total_measure(m, Space::world) == volume);
}

TEST(Contraction3D, AnInteriorVertexMayGoABoundaryVertexMayNot) {
  // The centre of the 2x2x2 grid passes the link condition with each of its neighbours
  // (their common neighbours are exactly the edge's ring); a boundary vertex never goes.
  auto m = fixtures::grid3(2, 2, 2);
  VId centre = kNone;
  for (VId v = 0; v < m.vertex_slots(); ++v)
    if (!m.is_boundary_vertex(v)) centre = v;
  ASSERT_NE(centre, kNone);
  Remesher<3> r(m, Measure<3>(), config_full());
  for (VId w : m.vertex_neighbors(centre)) EXPECT_EQ(r.can_contract_edge(w, centre), Reason::ok);
  for (VId w : m.vertex_neighbors(centre))
    EXPECT_EQ(r.can_contract_edge(centre, w), Reason::boundary_vertex);
}

// ---- insertion and smoothing -------------------------------------------------------

// The first interior vertex of a 3x3x3 grid moved by `shift` in world space only.
Mesh<3> grid_with_moved_vertex(const Point<3>& shift) {
  auto m = fixtures::grid3(3, 3, 3);
  VId v = kNone;
  for (VId w = 0; w < m.vertex_slots() && v == kNone; ++w)
    if (!m.is_boundary_vertex(w)) v = w;
  Point<3> p = m.world(v);
  for (int k = 0; k < 3; ++k) p[k] += shift[k];
  m.set_world(v, p);
  m.clear_journal();
  return m;
}

TEST(Insertion3D, FillsAStarFromItsChebyshevCentre) {
  // Insertion into the worst tet of a grid with one vertex displaced, for several
  // displacements: every kept insertion improves the worst tet of its region, keeps the
  // mesh valid with its exact volume, and undoes bit-for-bit.
  int kept = 0;
  for (double a : {0.2, 0.3, 0.45, 0.6, 0.75})
    for (const Point<3>& dir : {Point<3>{0, 0, -1}, Point<3>{1, 1, 0}, Point<3>{0.6, -0.3, 0.7}}) {
      auto m = grid_with_moved_vertex({a * dir[0], a * dir[1], a * dir[2]});
      const auto snapshot = m;
      const auto volume = total_measure(m, Space::material);
      const Measure<3> q;
      EId bad = 0;
      for (EId e = 0; e < m.element_slots(); ++e)
        if (q.goodness(m, e) < q.goodness(m, bad)) bad = e;
      RemeshConfig cfg = config_full();
      Remesher<3> r(m, q, cfg);
      const double before = q.goodness(m, bad);
      const Reason why = r.insert_vertex(bad);
      if (why == Reason::ok) {
        ++kept;
        EXPECT_GE(m.num_vertices(), snapshot.num_vertices());
        double after = std::numeric_limits<double>::infinity();
        for (EId e : r.last_touched()) after = std::min(after, q.goodness(m, e));
        EXPECT_GT(after, before);
      } else {
        EXPECT_EQ(m.first_difference(snapshot), "");
      }
      EXPECT_TRUE(check_mesh(m, CheckOptions{true, true, true, 5}).ok());
      EXPECT_TRUE(total_measure(m, Space::material) == volume);
      m.undo_to(0);
      EXPECT_EQ(m.first_difference(snapshot), "");
    }
  EXPECT_GT(kept, 0);
}

// A vertex of degree four (a tet split into four at a point near one face) is swallowed
// by the insertion into its worst tet: the star grows over all four (their union, the big
// tet, is convex), so the vertex ends up in no element and must be removed (docs/
// decisions.md, "Vertices left in no element die"); the checker (full mode, inside the
// operation) would report it otherwise (vertex_in_no_element).
TEST(Insertion3D, AVertexTheCavitySwallowsIsRemoved) {
  int swallowed = 0;
  for (const Point<3>& v : {Point<3>{0.3, 0.3, 0.02}, Point<3>{0.2, 0.25, 0.05},
                            Point<3>{0.45, 0.1, 0.3}, Point<3>{0.25, 0.25, 0.25}}) {
    auto m = fixtures::make<3>({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, v},
                               {{4, 1, 2, 3}, {0, 4, 2, 3}, {0, 1, 4, 3}, {0, 1, 2, 4}});
    ASSERT_TRUE(check_mesh(m).ok()) << check_mesh(m).summary();
    const auto snapshot = m;
    const Measure<3> q;
    EId bad = 0;
    for (EId e = 0; e < m.element_slots(); ++e)
      if (q.goodness(m, e) < q.goodness(m, bad)) bad = e;
    Remesher<3> r(m, q, config_full());
    const Reason why = r.insert_vertex(bad);
    if (why != Reason::ok) {
      EXPECT_EQ(m.first_difference(snapshot), "");
      continue;
    }
    EXPECT_TRUE(check_mesh(m).ok()) << check_mesh(m).summary();
    for (VId w = 0; w < m.vertex_slots(); ++w)
      EXPECT_TRUE(!m.vertex_alive(w) || !m.incident(w).empty()) << "vertex " << w;
    if (!m.vertex_alive(4) || m.world(4) != v) ++swallowed;
    m.undo_to(0);
    EXPECT_EQ(m.first_difference(snapshot), "");
  }
  EXPECT_GT(swallowed, 0);
}

TEST(Insertion3D, AGalaxyOfTwoStarsIsOneOperationTracedInPieces) {
  // A 7x3x3 grid with two interior vertices displaced, three or more cells apart: the
  // worst tet next to each seeds a star. When both are filled in one operation, each cone
  // is a trace piece of its own, the mesh is valid with its exact volume, and undo
  // restores it.
  int galaxies = 0, tried = 0;
  const auto base = fixtures::grid3(7, 3, 3);
  std::vector<VId> row;  // interior vertices with y = z = 1
  for (VId w = 0; w < base.vertex_slots(); ++w)
    if (!base.is_boundary_vertex(w) && base.world(w)[1] == 1 && base.world(w)[2] == 1)
      row.push_back(w);
  ASSERT_EQ(row.size(), 6u);
  for (std::size_t i = 0; i < row.size(); ++i)
    for (std::size_t j = i + 3; j < row.size(); ++j)
      for (double a : {-0.6, -0.45, 0.45, 0.6})
        for (int axis = 0; axis < 3; ++axis) {
          auto m = base;
          for (VId v : {row[i], row[j]}) {
            Point<3> p = m.world(v);
            p[axis] += a;
            m.set_world(v, p);
          }
          m.clear_journal();
          const auto snapshot = m;
          const auto volume = total_measure(m, Space::material);
          const Measure<3> q;
          std::vector<EId> seeds;
          for (VId v : {row[i], row[j]}) {
            EId worst_tet = m.incident(v)[0];
            for (EId e : m.incident(v))
              if (q.goodness(m, e) < q.goodness(m, worst_tet)) worst_tet = e;
            seeds.push_back(worst_tet);
          }
          std::vector<std::vector<std::string>> commits;  // pieces of each kept operation
          Remesher<3>::Observer obs;
          obs.describe = [](const char* op, std::size_t) { return std::string(op); };
          obs.commit = [&](const std::vector<std::string>& p) { commits.push_back(p); };
          Remesher<3> r(m, q, config_full(), obs);
          ++tried;
          if (r.insert_galaxy(seeds) != Reason::ok) {
            EXPECT_EQ(m.first_difference(snapshot), "");
            continue;
          }
          EXPECT_TRUE(check_mesh(m, CheckOptions{true, true, true, 5}).ok());
          EXPECT_TRUE(total_measure(m, Space::material) == volume);
          // What the galaxy touched (for the working set A) holds every tet of every new
          // vertex, also when its stars were kept one at a time.
          std::vector<EId> touched = r.last_touched();
          std::sort(touched.begin(), touched.end());
          for (VId v = 0; v < m.vertex_slots(); ++v) {
            if (!m.vertex_alive(v) || (v < snapshot.vertex_slots() && snapshot.vertex_alive(v)))
              continue;
            for (EId e : m.incident(v))
              EXPECT_TRUE(std::binary_search(touched.begin(), touched.end(), e))
                  << "tet " << e << " of new vertex " << v << " not in last_touched()";
          }
          for (const auto& c : commits) {
            EXPECT_EQ(c.front(), "insertion");  // a cone first, then smoothings and flips
            if (std::count(c.begin(), c.end(), "insertion") == 2) ++galaxies;
          }
          m.undo_to(0);
          EXPECT_EQ(m.first_difference(snapshot), "");
        }
  RecordProperty("galaxies_kept", galaxies);
  RecordProperty("configurations", tried);
  EXPECT_GT(galaxies, 0);
}

TEST(Smoothing3D, MovesAnOffCentreVertexToTheChebyshevCentre) {
  auto m = icosahedral_star({0.0, 0.3, 0.75});
  const Measure<3> q;
  const double before = worst(m, q);
  RemeshConfig c = config_full();
  c.smoothing_ascent = false;  // the thesis's smoothing: the Chebyshev centre only
  Remesher<3> r(m, q, c);
  EXPECT_EQ(r.smooth_vertex(1), Reason::boundary_vertex);
  ASSERT_EQ(r.smooth_vertex(0), Reason::ok);
  EXPECT_GT(worst(m, q), before);
  // The icosahedron is symmetric: its Chebyshev centre is the origin (to rounding).
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(m.world(0)[k], 0.0, 1e-9);
  // Material follows through the star's map: here material = world at the start, so the
  // material position is the same point.
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(m.material(0)[k], 0.0, 1e-9);
  EXPECT_TRUE(check_mesh(m).ok());
}

// The closing sweep: a tet still bad after its turn in Algorithm 1 gets one more smoothing
// pass over its vertices at the end of the step. With N = 0 iterations Algorithm 9 does
// nothing, so only the sweep can move the off-centre vertex; without it the step changes
// nothing.
TEST(ClosingSweep, SmoothsATetStillBadAfterItsTurn) {
  for (const bool sweep : {false, true}) {
    auto m = icosahedral_star({0.0, 0.3, 0.75});
    const Measure<3> q;
    const double before = worst(m, q);
    RemeshConfig c = config_full();
    c.threshold = before + 1e-3;  // the worst tets are bad
    c.iterations = 0;
    c.closing_sweep = sweep;
    Remesher<3> r(m, q, c);
    ASSERT_GT(r.remesh_step(), 0u);
    if (sweep) {
      EXPECT_GT(worst(m, q), before);
      EXPECT_GE(r.stats().of(Pass::smoothing).applied, 1);
    } else {
      EXPECT_EQ(worst(m, q), before);
      EXPECT_FALSE(r.stats().of(Pass::smoothing).used());
    }
    EXPECT_TRUE(check_mesh(m).ok());
  }
}

// The smoothing ascent: on stars whose link is not symmetric, the Chebyshev centre is not
// where the worst tet is best. The ascent's move is never worse than the line search's
// alone (it only replaces a better position), and on some of these stars it is better.
TEST(Smoothing3D, AscentClimbsTheWorstGoodnessBeyondTheChebyshevCentre) {
  std::mt19937_64 rng(20261217);
  auto uniform = [&] { return static_cast<double>(rng() >> 11) * 0x1.0p-53 * 2 - 1; };  // [-1, 1)
  for (const Measure<3>& q : {Measure<3>(), Measure<3>(MeasureConfig{Metric::dirichlet})}) {
    int tried = 0, better = 0;
    for (int trial = 0; trial < 40; ++trial) {
      Mesh<3> m = icosahedral_star({0.2 * uniform(), 0.2 * uniform(), 0.2 * uniform()});
      for (VId v = 1; v <= 12; ++v) {
        Point<3> p = m.world(v);
        for (int k = 0; k < 3; ++k) p[k] += 0.4 * uniform();
        m.set_world(v, p);
      }
      m.clear_journal();
      bool positive = true;
      for (EId e = 0; e < m.element_slots(); ++e)
        positive = positive && pred::orient<3>(m.corners(Space::world, e).data()) > 0;
      if (!positive) continue;
      ++tried;
      Mesh<3> plain = m, climbed = m;
      RemeshConfig c = config_full();
      c.smoothing_ascent = false;
      Remesher<3>(plain, q, c).smooth_vertex(0);
      c.smoothing_ascent = true;
      Remesher<3>(climbed, q, c).smooth_vertex(0);
      EXPECT_GE(worst(climbed, q), worst(plain, q));
      EXPECT_TRUE(check_mesh(climbed).ok());
      better += worst(climbed, q) > worst(plain, q);
    }
    EXPECT_GT(tried, 20);
    EXPECT_GT(better, tried / 4) << better << " of " << tried;
  }
}

// A star from a run (the 144,000-tet bar twisted with the ascent, step 61 of 100):
// vertex 0 is interior, near an edge of the bar, and its two worst tets (energies 159 and
// 151) have faces on the bar's sides. Their goodness gradients agree, and point across
// the zero-volume planes of two material tets of volume 1e-6: even the ascent's shortest
// step inverts one of them in material space, as does every point of the line search
// towards the Chebyshev centre. Without the bend, only the smallest steps are taken and
// the ascent stops at an energy of 88; bent along those planes, it climbs to 29.
TEST(Smoothing3D, AscentBendsAlongTheMaterialTetsThatBlockIt) {
  const std::vector<Point<3>> world = {
      {-0.03474216318309177, 0.8817956215524335, 0.37972288146459526},
      {0.04334294789766452, 0.8771142651684755, 0.3756453126152844},
      {-0.08732874643410421, 0.8279404574189402, 0.35},
      {-0.0496591473324801, 0.8877819255119184, 0.35},
      {-0.0009036137351789847, 0.8988678600075952, 0.35},
      {-0.09750167687510312, 0.8090173880729687, 0.4},
      {-0.061762273282498115, 0.8700312801865268, 0.4},
      {-0.013385625429416625, 0.8826685244470032, 0.4}};
  const std::vector<Point<3>> material = {
      {0.0405260219843104, 0.9708921783349751, 0.37972288146459526},
      {0.0853524493326338, 0.9158877318288562, 0.37564531261528444},
      {0.0, 0.95, 0.35},
      {0.05, 1.0, 0.35},
      {0.1, 1.0, 0.35},
      {0.0, 0.95, 0.4},
      {0.05, 1.0, 0.4},
      {0.1, 1.0, 0.4}};
  Mesh<3> m = Mesh<3>::from_soup(world, material,
                                 {{5, 4, 2, 0},
                                  {1, 7, 4, 0},
                                  {1, 4, 5, 0},
                                  {5, 6, 1, 0},
                                  {2, 4, 3, 0},
                                  {2, 6, 5, 0},
                                  {7, 1, 6, 0},
                                  {3, 7, 6, 0},
                                  {4, 0, 7, 3},
                                  {6, 2, 3, 0}});
  ASSERT_TRUE(check_mesh(m).ok()) << check_mesh(m).summary();
  ASSERT_FALSE(m.is_boundary_vertex(0));
  const Measure<3> q(MeasureConfig{Metric::dirichlet});
  EXPECT_GT(q.value(m, 7), 150);  // the worst tet, as the run left it
  RemeshConfig c = config_full();
  c.smoothing_ascent = true;
  Remesher<3> r(m, q, c);
  ASSERT_EQ(r.smooth_vertex(0), Reason::ok);
  double worst_energy = 0;
  for (EId e = 0; e < m.element_slots(); ++e) worst_energy = std::max(worst_energy, q.value(m, e));
  EXPECT_LT(worst_energy, 45) << worst_energy;  // below d_max
  EXPECT_TRUE(check_mesh(m).ok());
}

// ---- face removal: 2-3 flip or multi-face removal --------------------------------

namespace {
// The ring of n points around the z axis, fanned from ring point 0 into n - 2 faces, each
// face with a tet to p = (0,0,h) (vertex 0) and one to q = (0,0,-h) (vertex 1): every
// face is sandwiched between p and q. (The inverse of n tets around the edge p-q.)
Mesh<3> sandwich(int n, double h) {
  std::vector<Point<3>> pts = {{0, 0, h}, {0, 0, -h}};
  for (int k = 0; k < n; ++k) {
    const double a = 2 * M_PI * k / n;
    pts.push_back({std::cos(a), std::sin(a), 0});
  }
  std::vector<Simplex<3>> els;
  for (int k = 1; k + 1 < n; ++k) {
    els.push_back({2, 2 + k, 2 + k + 1, 0});
    els.push_back({2, 2 + k + 1, 2 + k, 1});
  }
  return fixtures::make<3>(pts, els);
}
}  // namespace

TEST(FaceRemoval, ChoosesAMultiFaceRemovalAndIsUndoneExactly) {
  int multi = 0, flips = 0, refused = 0;
  for (int n : {4, 5, 6})
    for (double h : {0.1, 0.3, 0.6, 1.0, 2.0}) {
      auto m = sandwich(n, h);
      ASSERT_TRUE(check_mesh(m).ok()) << check_mesh(m).summary();
      const auto snapshot = m;
      const auto volume = total_measure(m, Space::world);
      const Measure<3> q;
      const double before = worst(m, q);
      Remesher<3> r(m, q, config_full());
      const Reason why = r.remove_face(2, 3, 4);
      if (why != Reason::ok) {
        ++refused;
        EXPECT_EQ(m.first_difference(snapshot), "");
        continue;
      }
      EXPECT_GT(worst(m, q), before);
      EXPECT_TRUE(total_measure(m, Space::world) == volume);
      EXPECT_TRUE(check_mesh(m).ok());
      if (r.stats().of(Op::multi_face_removal).applied == 1) {
        ++multi;
        // All n - 2 faces removed: the n tets around the new edge p-q.
        if (m.num_elements() == n) {
          EXPECT_EQ(m.elements_around_edge(0, 1).size(), std::size_t(n));
        }
        EXPECT_GT(m.elements_around_edge(0, 1).size(), 3u);
      } else {
        ++flips;
        EXPECT_EQ(r.stats().of(Op::flip23).applied, 1);
        EXPECT_EQ(m.elements_around_edge(0, 1).size(), 3u);
      }
      m.undo_to(0);
      EXPECT_EQ(m.first_difference(snapshot), "");
    }
  EXPECT_GT(multi, 0);
  EXPECT_GT(refused, 0);
}

TEST(FaceRemoval, RefusesBoundaryFacesAndMissingFaces) {
  auto m = sandwich(4, 1.0);
  const auto snapshot = m;
  Remesher<3> r(m, Measure<3>(), config_full());
  EXPECT_EQ(r.remove_face(2, 3, 0), Reason::boundary_face);  // of (2,3,4,0) only
  EXPECT_EQ(r.remove_face(2, 3, 1), Reason::boundary_face);  // of (2,4,3,1) only
  EXPECT_EQ(r.remove_face(3, 5, 0), Reason::no_such_edge);   // not a face of the mesh
  EXPECT_EQ(m.first_difference(snapshot), "");
}

// ---- boundary smoothing ------------------------------------------------------------

TEST(BoundarySmoothing3D, SlidesAVertexWithinItsFaceAndNeverACorner) {
  // A vertex in the middle of the face z = 0 of a 4x4x2 grid, shifted within the face (in
  // both spaces): smoothing moves it back towards its face neighbours, z stays exactly 0.
  auto m = fixtures::grid3(4, 4, 2);
  VId v = kNone, corner = kNone;
  for (VId w = 0; w < m.vertex_slots(); ++w) {
    const auto& p = m.world(w);
    if (p[0] == 2 && p[1] == 2 && p[2] == 0) v = w;
    if (p[0] == 0 && p[1] == 0 && p[2] == 0) corner = w;
  }
  ASSERT_NE(v, kNone);
  Point<3> p = m.world(v);
  p[0] += 0.45;
  p[1] -= 0.3;
  m.set_world(v, p);
  m.set_material(v, p);
  m.clear_journal();
  ASSERT_TRUE(check_mesh(m).ok());
  const auto snapshot = m;
  const auto volume = total_measure(m, Space::material);
  const Measure<3> q;
  double before = std::numeric_limits<double>::infinity();
  for (EId e : m.incident(v)) before = std::min(before, q.goodness(m, e));
  Remesher<3> r(m, q, config_full());
  ASSERT_EQ(r.smooth_boundary_vertex(v), Reason::ok);
  EXPECT_EQ(r.stats().of(Op::boundary_smoothing).applied, 1);
  EXPECT_EQ(m.world(v)[2], 0.0);
  EXPECT_EQ(m.material(v)[2], 0.0);
  EXPECT_LT(std::abs(m.world(v)[0] - 2), 0.45);
  double after = std::numeric_limits<double>::infinity();
  for (EId e : m.incident(v)) after = std::min(after, q.goodness(m, e));
  EXPECT_GT(after, before);
  EXPECT_TRUE(check_mesh(m).ok());
  EXPECT_TRUE(total_measure(m, Space::material) == volume);
  EXPECT_EQ(r.smooth_boundary_vertex(corner), Reason::boundary_not_flat);
  m.undo_to(0);
  EXPECT_EQ(m.first_difference(snapshot), "");
}

TEST(BoundarySmoothing3D, TheCheckerAllowsAMoveWithinTheFaceOnly) {
  auto m = fixtures::grid3(4, 4, 2);
  VId v = kNone;
  for (VId w = 0; w < m.vertex_slots(); ++w)
    if (m.world(w) == Point<3>{2, 2, 0}) v = w;
  ASSERT_NE(v, kNone);
  for (double dz : {0.0, 1e-9}) {
    Mesh<3> c = m;
    c.clear_journal();
    Point<3> p = c.world(v);
    p[0] += 0.2;
    p[2] += dz;  // off the face: the boundary would change
    c.set_world(v, p);
    c.set_material(v, p);
    const CheckReport rep = check_operation(c, footprint_since(c, 0));
    EXPECT_EQ(rep.has("boundary_vertex_moved"), dz != 0.0) << rep.summary();
  }
}

// ---- boundary contraction ----------------------------------------------------------

TEST(BoundaryContraction3D, AFaceVertexGoesIntoItsNeighbourWithinTheFace) {
  // The vertex (2, 2, 0) on the face z = 0 of a 4x4x2 grid, moved (both spaces) nearly
  // onto its face neighbour (3, 2, 0): its tets are needles, and contracting it into that
  // neighbour, along the boundary edge between them, is kept; the face stays the face.
  auto m = fixtures::grid3(4, 4, 2);
  VId gone = kNone, keep = kNone, top = kNone;
  for (VId w = 0; w < m.vertex_slots(); ++w) {
    if (m.world(w) == Point<3>{2, 2, 0}) gone = w;
    if (m.world(w) == Point<3>{3, 2, 0}) keep = w;
    if (m.world(w) == Point<3>{2, 2, 1}) top = w;
  }
  ASSERT_NE(gone, kNone);
  ASSERT_NE(keep, kNone);
  Point<3> p = m.world(gone);
  p[0] += 0.9;
  m.set_world(gone, p);
  m.set_material(gone, p);
  m.clear_journal();
  ASSERT_TRUE(check_mesh(m).ok());
  const auto snapshot = m;
  const auto volume = total_measure(m, Space::material);
  const Measure<3> q;
  Remesher<3> r(m, q, config_full());
  // Not into a vertex off the face (top is above it: the edge is not on the boundary).
  EXPECT_EQ(r.can_contract_edge(top, gone), Reason::boundary_vertex);
  ASSERT_EQ(r.can_contract_edge(keep, gone), Reason::ok);
  ASSERT_EQ(r.contract_edge(keep, gone), Reason::ok);
  EXPECT_EQ(r.stats().of(Op::boundary_contraction).applied, 1);
  EXPECT_FALSE(m.vertex_alive(gone));
  EXPECT_TRUE(check_mesh(m).ok());
  EXPECT_TRUE(total_measure(m, Space::material) == volume);
  m.undo_to(0);
  EXPECT_EQ(m.first_difference(snapshot), "");
}

TEST(BoundaryContraction3D, RefusesACornerAndABentBoundary) {
  auto m = fixtures::grid3(2, 2, 2);
  VId corner = kNone, along = kNone;
  for (VId w = 0; w < m.vertex_slots(); ++w) {
    if (m.world(w) == Point<3>{0, 0, 0}) corner = w;
    if (m.world(w) == Point<3>{1, 0, 0}) along = w;
  }
  ASSERT_NE(corner, kNone);
  ASSERT_NE(along, kNone);
  Remesher<3> r(m, Measure<3>(), config_full());
  // The corner's boundary is three faces: it never goes. The edge vertex (1,0,0) may go
  // into the corner along the feature edge they share.
  EXPECT_EQ(r.can_contract_edge(along, corner), Reason::boundary_not_flat);
  EXPECT_EQ(r.can_contract_edge(corner, along), Reason::ok);
}

TEST(BoundaryFeatureEdge3D, AVertexSlidesAndGoesAlongTheEdgeOfABox) {
  // The vertex (2, 0, 0) on the edge y = z = 0 of a 4x4x2 grid, moved along it (both
  // spaces): smoothing moves it back along the edge, and moved nearly onto (3, 0, 0) it
  // is contracted into it; y and z stay exactly 0, the boundary stays the same.
  for (double shift : {0.45, 0.9}) {
    auto m = fixtures::grid3(4, 4, 2);
    VId v = kNone, next = kNone, inward = kNone;
    for (VId w = 0; w < m.vertex_slots(); ++w) {
      if (m.world(w) == Point<3>{2, 0, 0}) v = w;
      if (m.world(w) == Point<3>{3, 0, 0}) next = w;
      if (m.world(w) == Point<3>{2, 1, 0}) inward = w;
    }
    ASSERT_NE(v, kNone);
    Point<3> p = m.world(v);
    p[0] += shift;
    m.set_world(v, p);
    m.set_material(v, p);
    m.clear_journal();
    ASSERT_TRUE(check_mesh(m).ok());
    const auto snapshot = m;
    const auto volume = total_measure(m, Space::material);
    Remesher<3> r(m, Measure<3>(), config_full());
    // Off the edge, into the face's interior: the boundary would change.
    EXPECT_EQ(r.can_contract_edge(inward, v), Reason::boundary_not_flat);
    if (shift < 0.5) {
      ASSERT_EQ(r.smooth_boundary_vertex(v), Reason::ok);
      EXPECT_LT(m.world(v)[0], 2 + shift);
      EXPECT_EQ(m.world(v)[1], 0.0);
      EXPECT_EQ(m.world(v)[2], 0.0);
      EXPECT_EQ(m.material(v)[1], 0.0);
      EXPECT_EQ(m.material(v)[2], 0.0);
    } else {
      ASSERT_EQ(r.contract_edge(next, v), Reason::ok);
      EXPECT_EQ(r.stats().of(Op::boundary_contraction).applied, 1);
      EXPECT_FALSE(m.vertex_alive(v));
    }
    EXPECT_TRUE(check_mesh(m).ok());
    EXPECT_TRUE(total_measure(m, Space::material) == volume);
    m.undo_to(0);
    EXPECT_EQ(m.first_difference(snapshot), "");
  }
}

// ---- 2-2 and 4-4 flips ---------------------------------------------------------------

TEST(Flip22, TurnsTheDiagonalOfAFlatBoundaryQuadrilateral) {
  // A thin rhombus a-b-c-d in the plane z = 0 (the boundary), cut along its long diagonal
  // a-c, under the apex p: the 2-2 flip cuts it along b-d instead.
  const VId a = 0, c = 1, b = 2, d = 3, p = 4;
  auto m = fixtures::make<3>({{0, 0, 0}, {2, 0, 0}, {1, -0.3, 0}, {1, 0.3, 0}, {1, 0, 1}},
                             {{a, c, p, b}, {a, c, d, p}});
  ASSERT_TRUE(check_mesh(m).ok()) << check_mesh(m).summary();
  const auto snapshot = m;
  const auto volume = total_measure(m, Space::world);
  const Measure<3> q;
  const double before = worst(m, q);
  Remesher<3> r(m, q, config_full());
  ASSERT_EQ(r.flip22(a, c), Reason::ok);
  EXPECT_EQ(r.stats().of(Op::flip22).applied, 1);
  EXPECT_EQ(m.num_elements(), 2);
  EXPECT_EQ(m.elements_around_edge(b, d).size(), 2u);
  EXPECT_TRUE(m.elements_around_edge(a, c).empty());
  EXPECT_GT(worst(m, q), before);
  EXPECT_TRUE(check_mesh(m).ok());
  EXPECT_TRUE(total_measure(m, Space::world) == volume);
  m.undo_to(0);
  EXPECT_EQ(m.first_difference(snapshot), "");
  // The same quadrilateral bent out of its plane: the boundary would change.
  auto bent = fixtures::make<3>({{0, 0, 0}, {2, 0, 0}, {1, -0.3, 0}, {1, 0.3, 0.01}, {1, 0, 1}},
                                {{a, c, p, b}, {a, c, d, p}});
  ASSERT_TRUE(check_mesh(bent).ok());
  Remesher<3> rb(bent, q, config_full());
  EXPECT_EQ(rb.flip22(a, c), Reason::boundary_not_flat);
  EXPECT_EQ(rb.flip22(a, b), Reason::boundary_edge);  // in one tet only: no 2-2 flip
}

TEST(Flip44, AnEdgeRemovalOfFourTetsWithinOnePlaneIsA44Flip) {
  // Four tets around a long edge 0-1 on the z axis, ring (1,0,0), (0,1,0), (-1,0,0),
  // (0,-1,0) exactly: each ring diagonal is coplanar with the edge.
  auto m = fixtures::make<3>({{0, 0, -2}, {0, 0, 2}, {1, 0, 0}, {0, 1, 0}, {-1, 0, 0}, {0, -1, 0}},
                             {{0, 1, 2, 3}, {0, 1, 3, 4}, {0, 1, 4, 5}, {0, 1, 5, 2}});
  ASSERT_TRUE(check_mesh(m).ok()) << check_mesh(m).summary();
  const auto volume = total_measure(m, Space::world);
  Remesher<3> r(m, Measure<3>(), config_full());
  ASSERT_EQ(r.remove_edge(0, 1), Reason::ok);
  EXPECT_EQ(r.stats().of(Op::flip44).applied, 1);
  EXPECT_EQ(m.num_elements(), 4);
  EXPECT_TRUE(check_mesh(m).ok());
  EXPECT_TRUE(total_measure(m, Space::world) == volume);
}
