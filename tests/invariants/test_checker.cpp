// The invariant checker on valid meshes and on each classic breakage, asserting the
// kind of violation and the offending ids.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>

#include "fixtures.hpp"
#include "invariants/checker.hpp"
#include "predicates/predicates.hpp"

using namespace revmesh;

TEST(Checker, ValidMeshesPass) {
  EXPECT_TRUE(check_mesh(fixtures::grid2(4, 3)).ok())
      << check_mesh(fixtures::grid2(4, 3)).summary();
  EXPECT_TRUE(check_mesh(fixtures::grid3(2, 2, 3)).ok());
  EXPECT_TRUE(check_mesh(fixtures::fan(7)).ok());
  for (int n = 3; n <= 7; ++n) EXPECT_TRUE(check_mesh(fixtures::around_edge(n)).ok()) << n;
  const auto r = check_mesh(fixtures::grid3(2, 2, 2));
  EXPECT_EQ(r.world.positive, 48);
  EXPECT_EQ(r.material.positive, 48);
}

TEST(Checker, InvertedElementIsNamed) {
  auto m = fixtures::grid2(3, 3);
  auto s = m.element(4);
  m.remove_element(4);
  std::swap(s[1], s[2]);
  m.add_element(s);  // reuses slot 4, now clockwise
  const auto r = check_mesh(m);
  ASSERT_TRUE(r.has("inverted_world"));
  ASSERT_TRUE(r.has("inverted_material"));
  EXPECT_EQ(r.world.negative, 1);
  for (const auto& v : r.violations) {
    if (v.kind == "inverted_world") {
      EXPECT_EQ(v.elements, (std::vector<std::int64_t>{4}));
    }
  }
  EXPECT_TRUE(r.has("facet_orientation")) << "it folds over its neighbours";
}

TEST(Checker, InvertedInWorldOnlyIsI2) {
  auto m = fixtures::quad();
  m.set_world(1, {0.2, 0.8});  // now on the other side of the diagonal 0-2
  const auto r = check_mesh(m);
  EXPECT_TRUE(r.has(Invariant::I2_world));
  EXPECT_FALSE(r.has(Invariant::I1_material));
}

TEST(Checker, FacetInThreeElements) {
  // A third triangle glued on the quad's diagonal.
  auto m = fixtures::make<2>({{0, 0}, {1, 0}, {1, 1}, {0, 1}, {2, -1}},
                             {{0, 1, 2}, {0, 2, 3}, {0, 4, 2}});
  const auto r = check_mesh(m);
  ASSERT_TRUE(r.has("facet_in_3_elements"));
  for (const auto& v : r.violations)
    if (v.kind == "facet_in_3_elements") {
      EXPECT_EQ(v.vertices, (std::vector<std::int64_t>{0, 2}));
      EXPECT_EQ(v.elements, (std::vector<std::int64_t>{0, 1, 2}));
    }
}

TEST(Checker, TwoTetsMeetingOnlyAtAnEdge) {
  auto m = fixtures::make<3>({{0, 0, 0}, {0, 0, 1}, {1, 0, 0}, {0, 1, 0}, {-1, 0, 0}, {0, -1, 0}},
                             {{0, 2, 3, 1}, {0, 4, 5, 1}});
  ASSERT_GT(
      pred::orient3d(m.world(0).data(), m.world(2).data(), m.world(3).data(), m.world(1).data()),
      0);
  const auto r = check_mesh(m);
  EXPECT_TRUE(r.has("star_not_connected"));
  EXPECT_TRUE(r.has("boundary_not_closed")) << "edge 0-1 lies in four boundary triangles";
}

// Two rings of tets around the same edge (a, b) = (0, 1), joined at a by two more tets
// that do not contain b: every facet lies in at most two tets and the star of a is
// connected, yet the tets around (a, b) are two fans meeting only along the edge (the
// shape a 2-3 flip makes when its new edge already exists). The checker must name it.
TEST(Checker, SingularEdgeIsNamed) {
  std::vector<Point<3>> p = {{0, 0, 0}, {0, 0, 1}};
  for (auto [x, y] : {std::pair{1, 0}, {0, 1}, {-1, 0}, {0, -1}})
    p.push_back({1.0 * x, 1.0 * y, 0.5});
  for (auto [x, y] : {std::pair{2, 2}, {-2, 2}, {-2, -2}, {2, -2}})
    p.push_back({1.0 * x, 1.0 * y, 0.5});
  std::vector<Simplex<3>> tets;
  for (int i = 0; i < 4; ++i) {
    tets.push_back({0, 1, 2 + i, 2 + (i + 1) % 4});  // ring 1: x0..x3 = 2..5
    tets.push_back({0, 1, 6 + i, 6 + (i + 1) % 4});  // ring 2: y0..y3 = 6..9
  }
  tets.push_back({0, 2, 3, 6});  // (a, x0, x1, y0)
  tets.push_back({0, 2, 6, 7});  // (a, x0, y0, y1)
  for (auto& s : tets)           // each positive in its own right
    if (pred::orient3d(p[s[0]].data(), p[s[1]].data(), p[s[2]].data(), p[s[3]].data()) < 0)
      std::swap(s[0], s[1]);
  const auto m = fixtures::make<3>(p, tets);
  const auto r = check_mesh(m);
  ASSERT_TRUE(r.has("edge_not_manifold")) << r.summary();
  for (const auto& v : r.violations)
    if (v.kind == "edge_not_manifold") {
      EXPECT_EQ(v.vertices, (std::vector<std::int64_t>{0, 1}));
      EXPECT_EQ(v.elements.size(), 8u);
    }
  EXPECT_FALSE(r.has("facet_in_3_elements"));
}

TEST(Checker, TwoTrianglesMeetingAtAVertex) {
  auto m = fixtures::make<2>({{0, 0}, {1, 0}, {0, 1}, {-1, 0}, {0, -1}}, {{0, 1, 2}, {0, 3, 4}});
  const auto r = check_mesh(m);
  EXPECT_TRUE(r.has("star_not_connected"));
  EXPECT_TRUE(r.has("boundary_not_closed"));
}

TEST(Checker, RepeatedVertex) {
  auto m = fixtures::make<2>({{0, 0}, {1, 0}, {0, 1}}, {{0, 1, 1}});
  const auto r = check_mesh(m);
  EXPECT_TRUE(r.has("repeated_vertex"));
}

TEST(Checker, StarWindingTwiceIsNotInjective) {
  // Six positive triangles around vertex 0, each spanning 120 degrees: the link winds
  // around 0 twice. Every facet and the boundary are fine; only the winding is wrong.
  std::vector<Point<2>> pts = {{0, 0}};
  std::vector<Simplex<2>> els;
  for (int k = 0; k < 6; ++k) {
    const double a = 2 * M_PI * k / 3, r = (k % 2) ? 1.5 : 1.0;
    pts.push_back({r * std::cos(a), r * std::sin(a)});
    els.push_back({0, 1 + k, 1 + (k + 1) % 6});
  }
  auto m = fixtures::make<2>(pts, els);
  const auto r = check_mesh(m);
  EXPECT_EQ(r.world.positive, 6);
  ASSERT_TRUE(r.has("star_not_injective_world")) << r.summary();
  for (const auto& v : r.violations) {
    if (v.kind == "star_not_injective_world") {
      EXPECT_EQ(v.vertices, (std::vector<std::int64_t>{0}));
    }
  }
  int w = 0;
  ASSERT_TRUE(star_winding(m, 0, m.incident(0), Space::world, w));
  EXPECT_EQ(w, 2);
  // The per-step check's variant, for stars already known positive, counts the same.
  int w_positive = 0;
  ASSERT_TRUE(star_winding_of_positive(m, 0, m.incident(0), Space::world, w_positive));
  EXPECT_EQ(w_positive, 2);
  ASSERT_TRUE(star_winding_of_positive(m, 0, m.incident(0), Space::material, w_positive));
  EXPECT_EQ(w_positive, 2);
}

TEST(Checker, InteriorVertexMovedAcrossItsLink) {
  auto m = fixtures::grid2(4, 4);
  // Vertex (2,2) is interior; push it far outside its link in world space.
  const VId v = 2 * 5 + 2;
  m.set_world(v, {3.5, 2.1});
  const auto r = check_mesh(m);
  EXPECT_TRUE(r.has(Invariant::I2_world));
  EXPECT_FALSE(r.has(Invariant::I1_material));
}

TEST(Checker, LocalCheckSeesTheSameBreakage) {
  auto m = fixtures::grid2(3, 3);
  m.set_world(5, {10, 10});
  const auto star = m.incident(5);
  const auto r = check_local(m, std::vector<EId>(star.begin(), star.end()));
  EXPECT_TRUE(r.has(Invariant::I2_world));
  EXPECT_TRUE(check_local(fixtures::grid2(3, 3), {0, 1, 2}).ok());
}

TEST(Checker, OperationFootprintMeasureAndBoundary) {
  auto m = fixtures::quad();
  // A valid flip of the diagonal: (0,1,2),(0,2,3) -> (0,1,3),(1,2,3).
  auto mark = m.mark();
  m.remove_element(0);
  m.remove_element(1);
  m.add_element({0, 1, 3});
  m.add_element({1, 2, 3});
  auto r = check_operation(m, footprint_since(m, mark));
  EXPECT_TRUE(r.ok()) << r.summary();
  // Moving a boundary vertex is an I4 violation even if orientations stay positive.
  mark = m.mark();
  m.set_world(2, {1.1, 1.0});
  r = check_operation(m, footprint_since(m, mark));
  EXPECT_TRUE(r.has("boundary_vertex_moved"));
  EXPECT_TRUE(r.has("measure_changed_world"));
}

TEST(Checker, TotalMeasureIsExact) {
  auto m = fixtures::grid3(2, 3, 4);
  // The 2 x 3 x 4 box has volume 24: six tetrahedra of volume 2 * 3 * 4 / 6 = 4.
  const double o[3] = {0, 0, 0}, x[3] = {2, 0, 0}, y[3] = {0, 3, 0}, z[3] = {0, 0, 4};
  pred::ExactMeasure six;
  for (int i = 0; i < 6; ++i) six.add_tetrahedron(o, x, y, z);
  EXPECT_TRUE(total_measure(m, Space::world) == six);
  pred::ExactMeasure five;
  for (int i = 0; i < 5; ++i) five.add_tetrahedron(o, x, y, z);
  EXPECT_FALSE(total_measure(m, Space::world) == five);
}

namespace revmesh {
// Corrupts a mesh's derived structures, which no mutator would ever do.
template <int D>
struct MeshTestAccess {
  static void drop_from_incidence(Mesh<D>& m, VId v, EId e) { m.incident_.erase(v, e); }
  static void set_neighbor(Mesh<D>& m, EId e, int i, EId g) { m.adjacency_[e][i] = g; }
};
}  // namespace revmesh

// The data-structure checks of check_mesh: a vertex's incidence list missing one of its
// elements, and a stored neighbour that disagrees with the facets.
TEST(CheckMesh, ReportsBrokenIncidenceAndAdjacency) {
  Mesh<2> m = fixtures::grid2(3, 3);
  ASSERT_TRUE(check_mesh(m).ok());
  Mesh<2> a = m;
  MeshTestAccess<2>::drop_from_incidence(a, a.element(0)[0], 0);
  EXPECT_TRUE(check_mesh(a).has("incidence"));
  Mesh<2> b = m;
  const EId other = b.neighbor(0, 0) == kNone ? b.neighbor(0, 1) : b.neighbor(0, 0);
  const int i = b.neighbor(0, 0) == kNone ? 0 : 1;  // a boundary or the other facet
  MeshTestAccess<2>::set_neighbor(b, 0, i, other);
  EXPECT_TRUE(check_mesh(b).has("adjacency"));
}

// The flat pieces a boundary may be re-tessellated on: one line in 2D; in 3D one or two
// exact planes (two bound no volume), never three.
TEST(FlatPieces, OnePlaneTwoPlanesButNotThree) {
  const double o[] = {0, 0, 0}, x[] = {1, 0, 0}, y[] = {0, 1, 0}, z[] = {0, 0, 1}, xy[] = {1, 1, 0};
  const double xz[] = {1, 0, 1}, yz[] = {0, 1, 1}, off[] = {1, 1, 1e-300};
  EXPECT_TRUE(on_flat_pieces<3>({o, x, y, x, xy, y}));           // z = 0
  EXPECT_TRUE(on_flat_pieces<3>({o, x, y, o, x, z, x, xz, z}));  // z = 0 and y = 0
  EXPECT_FALSE(on_flat_pieces<3>({o, x, y, o, x, z, o, y, z}));  // a corner: x, y, z = 0
  EXPECT_FALSE(on_flat_pieces<3>({o, x, y, x, off, y, o, y, yz, o, x, z}));  // a facet a hair off
  const double a[] = {0, 0}, b[] = {1, 0}, c[] = {2, 0}, d[] = {2, 1e-300};
  EXPECT_TRUE(on_flat_pieces<2>({a, b, b, c}));
  EXPECT_FALSE(on_flat_pieces<2>({a, b, b, d}));
}

// The flat-boundary rule applies to each connected piece of an operation's change: three
// 2-2 flips, each of a quadrilateral on its own plane (z = 0, x = 10, y = 10), are one
// valid change although the three pieces span three planes; one quadrilateral bent out of
// its plane is not.
TEST(Checker, EachConnectedPieceOfABoundaryChangeIsFlatOnItsOwn) {
  // A thin rhombus a-c-b-d in z = 0 (a-c its long diagonal) under the apex p, its copies
  // turned by cyclic permutations of the axes (which keep orientations) and moved apart.
  const std::array<std::array<double, 3>, 5> blob = {
      {{0, 0, 0}, {2, 0, 0}, {1, -0.3, 0}, {1, 0.3, 0}, {1, 0, 1}}};
  auto build = [&](double bend) {
    std::vector<std::array<double, 3>> pts;
    std::vector<std::array<VId, 4>> els;
    for (int copy = 0; copy < 3; ++copy) {
      const VId o = static_cast<VId>(pts.size());
      for (auto q : blob) {
        if (copy == 0 && q[1] > 0 && q[2] == 0) q[2] = bend;  // d, lifted or not
        if (copy == 0) pts.push_back(q);
        if (copy == 1) pts.push_back({10 + q[2], q[0], q[1]});
        if (copy == 2) pts.push_back({q[1], 10 + q[2], q[0]});
      }
      els.push_back({o + 0, o + 1, o + 4, o + 2});  // a c p b
      els.push_back({o + 0, o + 1, o + 3, o + 4});  // a c d p
    }
    return fixtures::make<3>(pts, els);
  };
  auto flip_all = [](Mesh<3>& m) {
    const auto mark = m.mark();
    for (int copy = 0; copy < 3; ++copy) {
      const VId a = 5 * copy, c = a + 1, b = a + 2, d = a + 3, p = a + 4;
      m.remove_element(2 * copy);
      m.remove_element(2 * copy + 1);
      for (std::array<VId, 4> t :
           {std::array<VId, 4>{b, d, p, a}, std::array<VId, 4>{b, d, p, c}}) {
        if (pred::orient3d(m.world(t[0]).data(), m.world(t[1]).data(), m.world(t[2]).data(),
                           m.world(t[3]).data()) < 0)
          std::swap(t[0], t[1]);
        m.add_element(t);
      }
    }
    return check_operation(m, footprint_since(m, mark));
  };
  auto flat = build(0.0);
  ASSERT_TRUE(check_mesh(flat).ok()) << check_mesh(flat).summary();
  const auto ok = flip_all(flat);
  EXPECT_TRUE(ok.ok()) << ok.summary();
  EXPECT_TRUE(check_mesh(flat).ok()) << check_mesh(flat).summary();
  auto bent = build(0.01);
  ASSERT_TRUE(check_mesh(bent).ok()) << check_mesh(bent).summary();
  const auto bad = flip_all(bent);
  EXPECT_TRUE(bad.has("boundary_changed")) << bad.summary();
}

// ---- issue 14: the bug classes no test caught -----------------------------------------

// A tet (and a triangle) degenerate in material space only: world positions fine,
// material positions on one plane (line). I1 must report it, in the whole-mesh, the
// local and the per-operation check; the world check must not.
TEST(Checker, DegenerateInMaterialOnlyIsI1) {
  {
    std::vector<Point<3>> world = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    std::vector<Point<3>> material = world;
    material[3] = {0.25, 0.25, 0};  // on the plane of the other three
    auto m = Mesh<3>::from_soup(world, material, {{0, 1, 2, 3}});
    const auto r = check_mesh(m);
    EXPECT_TRUE(r.has("degenerate_material")) << r.summary();
    EXPECT_TRUE(r.has(Invariant::I1_material));
    EXPECT_FALSE(r.has(Invariant::I2_world));
    EXPECT_EQ(r.material.degenerate, 1);
    EXPECT_EQ(r.world.positive, 1);
    EXPECT_TRUE(check_local(m, {0}).has("degenerate_material"));
    // As an operation: the tet added to an empty mesh (its measure changes too).
    auto n = Mesh<3>::from_soup(world, material, {});
    const auto mark = n.mark();
    n.add_element({0, 1, 2, 3});
    EXPECT_TRUE(check_operation(n, footprint_since(n, mark)).has("degenerate_material"));
  }
  {
    // The same in 2D, inside a grid: the centre vertex moved, in material space only, to
    // the midpoint of the opposite edge of one of its triangles. The world stays valid.
    auto m = fixtures::grid2(2, 2);
    const VId c = 4;
    ASSERT_EQ(m.material(c), (Point<2>{1, 1}));
    const auto& s = m.element(m.incident(c)[0]);
    Point<2> mid{};
    int k = 0;
    for (VId w : s)
      if (w != c) {
        for (int i = 0; i < 2; ++i) mid[i] += m.material(w)[i] / 2;
        ++k;
      }
    ASSERT_EQ(k, 2);
    m.set_material(c, mid);
    const auto r = check_mesh(m);
    EXPECT_TRUE(r.has("degenerate_material")) << r.summary();
    EXPECT_FALSE(r.has(Invariant::I2_world)) << r.summary();
  }
}

// The orphan-vertex rule. An operation that leaves a vertex in no element without
// removing it is a bug, reported by check_operation (vertex_in_no_element); a mesh given
// with isolated vertices is information only (check_mesh: valid).
TEST(Checker, AnOperationMayNotLeaveAVertexInNoElement) {
  // A fan of six triangles around vertex 0, re-triangulated without it (as a contraction
  // or an insertion cavity would), but vertex 0 left alive: same area, same boundary,
  // every triangle positive. Only the orphan is wrong.
  auto m = fixtures::fan(6);
  const auto mark = m.mark();
  for (EId e = 0; e < 6; ++e) m.remove_element(e);
  for (const Simplex<2>& s :
       {Simplex<2>{1, 2, 3}, Simplex<2>{1, 3, 4}, Simplex<2>{1, 4, 5}, Simplex<2>{1, 5, 6}})
    m.add_element(s);
  ASSERT_TRUE(m.incident(0).empty());
  const auto r = check_operation(m, footprint_since(m, mark));
  ASSERT_TRUE(r.has("vertex_in_no_element")) << r.summary();
  for (const auto& v : r.violations)
    if (v.kind == "vertex_in_no_element") {
      EXPECT_EQ(v.vertices, (std::vector<std::int64_t>{0}));
      EXPECT_EQ(v.invariant, Invariant::I3_manifold);
    }
  EXPECT_EQ(r.violations.size(), 1u) << r.summary();
  // The same change with the vertex removed, as the operations do it, is valid.
  m.remove_vertex(0);
  const auto ok = check_operation(m, footprint_since(m, mark));
  EXPECT_TRUE(ok.ok()) << ok.summary();
  // A new vertex the operation created and left in no element is one too.
  auto q = fixtures::quad();
  const auto qmark = q.mark();
  q.add_vertex({0.5, 0.25}, {0.5, 0.25});
  EXPECT_TRUE(check_operation(q, footprint_since(q, qmark)).has("vertex_in_no_element"));
}

// The certificate of check_operation trusts `material_valid_before`; the audit does not.
// A star of five triangles around vertex 0 that winds twice around it in material space
// (ring vertices 144 degrees apart) and once in world space (72 degrees apart), every
// triangle positive in both. A vertex inserted into one triangle keeps that triangle's
// boundary: with the (false) claim that material space was valid, the material winding
// of vertex 0 is certified, not computed, and the check passes; with the audit on, the
// computed winding (2) contradicts it and check_operation throws.
TEST(Checker, CertificateAuditComputesWhatWasCertified) {
  std::vector<Point<2>> world{{0, 0}}, material{{0, 0}};
  const double pi = std::acos(-1.0);
  for (int k = 0; k < 5; ++k) {
    world.push_back({std::cos(2 * pi * k / 5), std::sin(2 * pi * k / 5)});
    material.push_back({std::cos(4 * pi * k / 5), std::sin(4 * pi * k / 5)});
  }
  std::vector<Simplex<2>> els;
  for (int k = 1; k <= 5; ++k) els.push_back({0, k, k % 5 + 1});
  auto m = Mesh<2>::from_soup(world, material, els);
  ASSERT_TRUE(check_mesh(m).has("star_not_injective_material")) << check_mesh(m).summary();
  ASSERT_FALSE(check_mesh(m).has("star_not_injective_world")) << check_mesh(m).summary();
  const auto mark = m.mark();
  m.remove_element(0);  // (0, 1, 2)
  Point<2> pw{}, pm{};
  for (VId v : {0, 1, 2})
    for (int k = 0; k < 2; ++k) pw[k] += world[v][k] / 3, pm[k] += material[v][k] / 3;
  const VId p = m.add_vertex(pw, pm);
  for (const Simplex<2>& s : {Simplex<2>{0, 1, p}, Simplex<2>{1, 2, p}, Simplex<2>{2, 0, p}})
    m.add_element(s);
  CheckOptions opt;
  opt.material_valid_before = true;
  EXPECT_TRUE(check_operation(m, footprint_since(m, mark), opt).ok());
  opt.material_valid_before = false;
  EXPECT_TRUE(check_operation(m, footprint_since(m, mark), opt).has("star_not_injective_material"));
  opt.material_valid_before = true;
  set_certificate_audit(true);
  EXPECT_THROW(check_operation(m, footprint_since(m, mark), opt), std::logic_error);
  set_certificate_audit(false);
}

// A ten-gon around vertex 0, regular in material space; in world space the same ten
// triangles, each 72 degrees wide, wrap twice around vertex 0 (all positive).
Mesh<2> twice_wound_decagon() {
  std::vector<Point<2>> world{{0, 0}}, material{{0, 0}};
  const double pi = std::acos(-1.0);
  for (int k = 0; k < 10; ++k) {
    const double r = k < 5 ? 1.0 : 1.5;
    world.push_back({r * std::cos(2 * pi * k / 5), r * std::sin(2 * pi * k / 5)});
    material.push_back({std::cos(2 * pi * k / 10), std::sin(2 * pi * k / 10)});
  }
  std::vector<Simplex<2>> els;
  for (int k = 1; k <= 10; ++k) els.push_back({0, k, k % 10 + 1});
  return Mesh<2>::from_soup(world, material, els);
}

TEST(Checker, WorldWindingMemoCertifiesAndIsAudited) {
  auto m = twice_wound_decagon();
  ASSERT_TRUE(check_mesh(m).has("star_not_injective_world")) << check_mesh(m).summary();
  // Flip the edge 0-3: (0 2 3) (0 3 4) become (2 3 4) (0 2 4), positive in both spaces.
  const auto mark = m.mark();
  m.remove_element(1);
  m.remove_element(2);
  m.add_element({2, 3, 4});
  m.add_element({0, 2, 4});
  const auto fp = footprint_since(m, mark);
  CheckOptions opt;
  opt.material_valid_before = true;
  // Without a memo the world winding is computed: twice.
  EXPECT_TRUE(check_operation(m, fp, opt).has("star_not_injective_world"));
  // With one that knows nothing, the same, and vertex 0 stays unknown.
  WorldWindingMemo memo;
  opt.world_memo = &memo;
  EXPECT_TRUE(check_operation(m, fp, opt).has("star_not_injective_world"));
  EXPECT_FALSE(memo.known(0));
  // A memo that (falsely) says the star of 0 wound once before: the winding is certified,
  // not computed, so the check believes it; the audit computes it and objects.
  memo.set(0, true);
  EXPECT_TRUE(check_operation(m, fp, opt).ok());
  memo.set(0, true);
  set_certificate_audit(true);
  EXPECT_THROW(check_operation(m, fp, opt), std::logic_error);
  set_certificate_audit(false);
}

TEST(Checker, WorldWindingMemoIsKeptForTheMeshAfter) {
  // The decagon regular in both spaces: every star winds once.
  auto m = twice_wound_decagon();
  for (VId v = 0; v < m.vertex_slots(); ++v) m.set_world(v, m.material(v));
  m.clear_journal();
  WorldWindingMemo memo;
  CheckOptions opt;
  opt.material_valid_before = true;
  opt.world_memo = &memo;
  auto flip = [&](const Simplex<2>& a, const Simplex<2>& b, const Simplex<2>& c,
                  const Simplex<2>& d) {
    const auto mark = m.mark();
    m.remove_element(m.find_element(a));
    m.remove_element(m.find_element(b));
    m.add_element(c);
    m.add_element(d);
    return check_operation(m, footprint_since(m, mark), opt);
  };
  // Computed the first time (nothing known): vertex 0 winds once, and the memo says so;
  // the boundary vertices stay unknown.
  EXPECT_TRUE(flip({0, 2, 3}, {0, 3, 4}, {2, 3, 4}, {0, 2, 4}).ok());
  EXPECT_TRUE(memo.known(0));
  EXPECT_FALSE(memo.known(3));
  // The second flip finds vertex 0 marked (so it is certified, and the audit computes it
  // too), and the mark still holds after it.
  set_certificate_audit(true);
  EXPECT_TRUE(flip({0, 5, 6}, {0, 6, 7}, {5, 6, 7}, {0, 5, 7}).ok());
  set_certificate_audit(false);
  EXPECT_TRUE(memo.known(0));
}

// A disc: vertex 0 and three rings of ten vertices around it (ring j = 1..3, spoke k:
// vertex polar(j, k), at radius j), the quads between rings split by a diagonal. In a
// space where it is `twice` wound its spokes are 72 degrees apart (the second five turned
// 5 degrees more, so that no two vertices meet): it wraps twice around vertex 0, whose
// star winds twice, while every other star is fine. Otherwise they are 36 degrees apart.
VId polar(int j, int k) {
  return j == 0 ? 0 : 1 + 10 * (j - 1) + k % 10;
}

Mesh<2> polar_disc(bool world_twice, bool material_twice) {
  const double pi = std::acos(-1.0);
  auto at = [&](int j, int k, bool twice) -> Point<2> {
    const double deg = twice ? 72.0 * k + (k >= 5 ? 5.0 : 0.0) : 36.0 * k;
    return {j * std::cos(deg * pi / 180), j * std::sin(deg * pi / 180)};
  };
  std::vector<Point<2>> world{{0, 0}}, material{{0, 0}};
  for (int j = 1; j <= 3; ++j)
    for (int k = 0; k < 10; ++k) {
      world.push_back(at(j, k, world_twice));
      material.push_back(at(j, k, material_twice));
    }
  std::vector<Simplex<2>> els;
  for (int k = 0; k < 10; ++k) els.push_back({0, polar(1, k), polar(1, k + 1)});
  for (int j = 1; j < 3; ++j)
    for (int k = 0; k < 10; ++k) {
      els.push_back({polar(j, k), polar(j + 1, k), polar(j + 1, k + 1)});
      els.push_back({polar(j, k), polar(j + 1, k + 1), polar(j, k + 1)});
    }
  return Mesh<2>::from_soup(world, material, els);
}

// Contracts vertex b into a, as the contraction does: b's star goes, its elements without
// a come back with a instead of b, a moves to `to` (both spaces), b dies.
Footprint<2> contract(Mesh<2>& m, VId b, VId a, const Point<2>& to) {
  const auto mark = m.mark();
  const auto list = m.incident(b);
  const std::vector<EId> star(list.begin(), list.end());
  std::vector<Simplex<2>> back;
  for (EId e : star) {
    Simplex<2> s = m.element(e);
    if (std::find(s.begin(), s.end(), a) == s.end()) {
      std::replace(s.begin(), s.end(), b, a);
      back.push_back(s);
    }
    m.remove_element(e);
  }
  for (const auto& s : back) m.add_element(s);
  m.set_world(a, to);
  m.set_material(a, to);
  m.remove_vertex(b);
  return footprint_since(m, mark);
}

// Spoke 0 lies at 0 degrees in either space, so a point on it is the same in both.
const Point<2> kMidRing12{1.5, 0.0}, kNearCentre{0.05, 0.0};

// The certificate through the region after: a contraction whose kept vertex moves has a
// region before (the stars of both ends) that lies in no single star, but its region
// after is the kept vertex's star. With material space (falsely) claimed valid, that star
// is wound (once) and the touched stars are certified, so vertex 0, on the region's
// boundary and wound twice, is not looked at; without the claim it is; the audit objects.
TEST(Checker, AContractionWhoseKeptVertexMovesIsCertifiedThroughItsNewStar) {
  auto m = polar_disc(/*world_twice=*/false, /*material_twice=*/true);
  ASSERT_TRUE(check_mesh(m).has("star_not_injective_material")) << check_mesh(m).summary();
  const auto fp = contract(m, polar(2, 0), polar(1, 0), kMidRing12);
  CheckOptions opt;
  opt.material_valid_before = true;
  EXPECT_TRUE(check_operation(m, fp, opt).ok()) << check_operation(m, fp, opt).summary();
  opt.material_valid_before = false;
  const auto full = check_operation(m, fp, opt);
  ASSERT_TRUE(full.has("star_not_injective_material")) << full.summary();
  for (const auto& v : full.violations) EXPECT_EQ(v.vertices, (std::vector<std::int64_t>{0}));
  opt.material_valid_before = true;
  set_certificate_audit(true);
  EXPECT_THROW(check_operation(m, fp, opt), std::logic_error);
  set_certificate_audit(false);
}

// The centre of the region after is wound, not trusted: contracting ring vertex (1, 0)
// into vertex 0 (which moves a little) leaves 0's star wound twice, and that is found
// with material space claimed valid, and in the world with a memo that vouches for every
// other touched star.
TEST(Checker, TheCentreOfTheNewStarIsWoundNotTrusted) {
  {
    auto m = polar_disc(false, true);
    const auto fp = contract(m, polar(1, 0), 0, kNearCentre);
    CheckOptions opt;
    opt.material_valid_before = true;
    EXPECT_TRUE(check_operation(m, fp, opt).has("star_not_injective_material"));
  }
  {
    auto m = polar_disc(true, false);
    WorldWindingMemo memo;
    for (VId v = 1; v < m.vertex_slots(); ++v) memo.set(v, true);
    const auto fp = contract(m, polar(1, 0), 0, kNearCentre);
    CheckOptions opt;
    opt.material_valid_before = true;
    opt.world_memo = &memo;
    EXPECT_TRUE(check_operation(m, fp, opt).has("star_not_injective_world"));
    EXPECT_FALSE(memo.known(0));
  }
}

// World windings certified for operations that move a vertex: a smoothing (its region
// is the star of the moved vertex, which the memo knows) and a contraction whose kept
// vertex moves (through its new star). A memo that (falsely) vouches for vertex 0, wound
// twice in the world and on each region's boundary, is believed; without it the winding
// is computed; the audit computes it too and objects.
TEST(Checker, WorldWindingsAreCertifiedWhenAVertexMoves) {
  for (bool smoothing : {true, false}) {
    SCOPED_TRACE(smoothing ? "smoothing" : "contraction");
    auto m = polar_disc(/*world_twice=*/true, /*material_twice=*/false);
    Footprint<2> fp;
    if (smoothing) {
      const VId v = polar(1, 1);
      const auto mark = m.mark();
      Point<2> w = m.world(v), x = m.material(v);
      for (int k = 0; k < 2; ++k) w[k] *= 1.1, x[k] *= 1.1;  // outward along its spoke
      m.set_world(v, w);
      m.set_material(v, x);
      fp = footprint_since(m, mark);
    } else {
      fp = contract(m, polar(2, 0), polar(1, 0), kMidRing12);
    }
    CheckOptions opt;
    opt.material_valid_before = true;
    ASSERT_TRUE(check_operation(m, fp, opt).has("star_not_injective_world"));
    // A memo that knows nothing vouches for nothing: the winding of 0 is computed.
    WorldWindingMemo nothing;
    opt.world_memo = &nothing;
    EXPECT_TRUE(check_operation(m, fp, opt).has("star_not_injective_world"));
    WorldWindingMemo memo;
    for (VId v = 0; v < m.vertex_slots(); ++v) memo.set(v, true);
    opt.world_memo = &memo;
    EXPECT_TRUE(check_operation(m, fp, opt).ok()) << check_operation(m, fp, opt).summary();
    set_certificate_audit(true);
    EXPECT_THROW(check_operation(m, fp, opt), std::logic_error);
    set_certificate_audit(false);
  }
}

// On a disc that is fine in both spaces the certified checks agree with the audit, and
// the memo is kept right: after the contraction the kept vertex is known to wind once
// (certified through its new star), and the dead vertex is forgotten.
TEST(Checker, CertifiedMovesKeepTheMemoRight) {
  auto m = polar_disc(false, false);
  ASSERT_TRUE(check_mesh(m).ok()) << check_mesh(m).summary();
  WorldWindingMemo memo;
  for (VId v = 0; v < m.vertex_slots(); ++v)
    if (!m.is_boundary_vertex(v)) memo.set(v, true);
  memo.set(polar(1, 0), false);  // unknown: the certificate must establish it
  Mesh<2> audited = m;
  WorldWindingMemo audited_memo = memo;
  CheckOptions opt;
  opt.material_valid_before = true;
  opt.world_memo = &memo;
  const auto r = check_operation(m, contract(m, polar(2, 0), polar(1, 0), kMidRing12), opt);
  EXPECT_TRUE(r.ok()) << r.summary();
  EXPECT_TRUE(memo.known(polar(1, 0)));
  EXPECT_FALSE(memo.known(polar(2, 0)));
  EXPECT_TRUE(check_mesh(m).ok()) << check_mesh(m).summary();
  // The same with the audit (which computes the windings, and marks the memo itself).
  opt.world_memo = &audited_memo;
  set_certificate_audit(true);
  const auto fp = contract(audited, polar(2, 0), polar(1, 0), kMidRing12);
  EXPECT_NO_THROW(EXPECT_TRUE(check_operation(audited, fp, opt).ok()));
  set_certificate_audit(false);
}

TEST(Checker, AnInputMeshWithIsolatedVerticesIsValid) {
  auto m = fixtures::make<3>({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {5, 5, 5}, {-1, 2, 3}},
                             {{0, 1, 2, 3}});
  const auto r = check_mesh(m);
  EXPECT_TRUE(r.ok()) << r.summary();
  auto t = fixtures::make<2>({{0, 0}, {1, 0}, {0, 1}, {0.25, 0.25}}, {{0, 1, 2}});
  EXPECT_TRUE(check_mesh(t).ok()) << check_mesh(t).summary();  // even inside an element
}

// The checker mutants of issue 14.
// (1) Boundary ridges must be seen with opposite orientations by their two boundary
// facets.
TEST(Checker, BoundaryRidgeOfEqualOrientationIsNamed) {
  // The quad's triangle (0 1 2), alone at corner 1, flipped: at vertices 0 and 2 its
  // boundary edges now run the same way as those of (0 2 3).
  auto m = fixtures::quad();
  const EId e = 0;
  auto s = m.element(e);
  m.remove_element(e);
  std::swap(s[1], s[2]);
  m.add_element(s);
  const auto r = check_mesh(m);
  bool equal_orientation = false;
  for (const auto& v : r.violations)
    equal_orientation =
        equal_orientation || (v.kind == "boundary_not_closed" &&
                              v.message.find("equal orientation") != std::string::npos);
  EXPECT_TRUE(equal_orientation) << r.summary();
  // The local check sees it too.
  const auto l = check_local(m, {e});
  bool local_equal = false;
  for (const auto& v : l.violations)
    local_equal = local_equal || (v.kind == "boundary_not_closed" &&
                                  v.message.find("equal orientation") != std::string::npos);
  EXPECT_TRUE(local_equal) << l.summary();
}

// (2) A facet in exactly three elements is named as such by the local and the
// per-operation check too (check_mesh: FacetInThreeElements).
TEST(Checker, FacetInThreeElementsLocallyAndInAnOperation) {
  auto m = fixtures::make<2>({{0, 0}, {1, 0}, {1, 1}, {0, 1}, {2, -1}}, {{0, 1, 2}, {0, 2, 3}});
  const auto mark = m.mark();
  const EId g = m.add_element({0, 4, 2});  // glued on the diagonal 0-2
  const auto l = check_local(m, {g});
  EXPECT_TRUE(l.has("facet_in_3_elements")) << l.summary();
  const auto o = check_operation(m, footprint_since(m, mark));
  EXPECT_TRUE(o.has("facet_in_3_elements")) << o.summary();
  // In 3D: a third tet on the face (0 1 2) of two_on_face.
  auto t = fixtures::two_on_face();
  const auto tmark = t.mark();
  const VId x = t.add_vertex({0.3, 0.3, 2}, {0.3, 0.3, 2});
  const EId h = t.add_element({0, 1, 2, x});
  const auto l3 = check_local(t, {h});
  EXPECT_TRUE(l3.has("facet_in_3_elements")) << l3.summary();
  EXPECT_TRUE(check_operation(t, footprint_since(t, tmark)).has("facet_in_3_elements"));
}
