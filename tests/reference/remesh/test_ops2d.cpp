// The 2D operations on hand-made configurations: each refusal asserts its typed reason,
// each application asserts the result and the invariants, each rejection asserts that
// the mesh equals its snapshot bit-for-bit.
#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include "fixtures.hpp"
#include "invariants/checker.hpp"
#include "predicates/predicates.hpp"
#include "reference/mesh/barycentric.hpp"
#include "reference/remesh/remesher.hpp"

using namespace revmesh;

namespace {
RemeshConfig config_full() {
  RemeshConfig c;
  c.verify = VerifyMode::full;
  return c;
}

// Quad a=0, b=1, c=2, d=3 with triangles (a,b,c) and (b,a,d).
Mesh<2> quad_on(Point<2> a, Point<2> b, Point<2> c, Point<2> d) {
  return fixtures::make<2>({a, b, c, d}, {{0, 1, 2}, {1, 0, 3}});
}
}  // namespace

TEST(Flip, ImprovesAFlatPair) {
  auto m = quad_on({0, 0}, {2, 0}, {1, 0.5}, {1, -0.5});
  Remesher<2> r(m, Measure<2>(), config_full());
  ASSERT_EQ(r.can_flip_edge(0, 1), Reason::ok);
  EXPECT_EQ(r.flip_edge(0, 1), Reason::ok);
  EXPECT_TRUE(m.elements_around_edge(0, 1).empty());
  EXPECT_EQ(m.elements_around_edge(2, 3).size(), 2u);
  EXPECT_TRUE(check_mesh(m).ok());
}

TEST(Flip, RefusesANonConvexQuad) {
  auto m = quad_on({0, 0}, {1, 0}, {0.5, 1}, {2, -0.1});
  const auto snapshot = m;
  Remesher<2> r(m, Measure<2>(), config_full());
  EXPECT_EQ(r.can_flip_edge(0, 1), Reason::not_convex);
  EXPECT_EQ(r.flip_edge(0, 1), Reason::not_convex);
  EXPECT_EQ(m.first_difference(snapshot), "");
}

TEST(Flip, RefusesAnExactlyCollinearResult) {
  // d, b, c exactly collinear: the flipped triangle (d,b,c) would be degenerate.
  auto m = quad_on({0, 0}, {2, 0}, {2, 1}, {2, -1});
  Remesher<2> r(m, Measure<2>(), config_full());
  EXPECT_EQ(r.can_flip_edge(0, 1), Reason::not_convex);
}

TEST(Flip, RefusesWhenOnlyTheMaterialQuadIsNonConvex) {
  auto m = quad_on({0, 0}, {2, 0}, {1, 0.5}, {1, -0.5});
  m.set_material(3, {2.5, -0.1});  // the material quad is not convex at b
  m.clear_journal();
  ASSERT_TRUE(check_mesh(m).ok()) << check_mesh(m).summary();
  Remesher<2> r(m, Measure<2>(), config_full());
  EXPECT_EQ(r.can_flip_edge(0, 1), Reason::inverted_material);
  RemeshConfig no_control = config_full();
  no_control.control_mesh = false;
  no_control.verify = VerifyMode::off;
  Remesher<2> free(m, Measure<2>(), no_control);
  EXPECT_EQ(free.can_flip_edge(0, 1), Reason::ok) << "without the control mesh it is allowed";
}

TEST(Flip, RefusesBoundaryEdgesAndMissingEdges) {
  auto m = fixtures::quad();
  Remesher<2> r(m, Measure<2>(), config_full());
  EXPECT_EQ(r.can_flip_edge(0, 1), Reason::boundary_edge);
  EXPECT_EQ(r.can_flip_edge(1, 3), Reason::no_such_edge);
  EXPECT_EQ(r.can_flip_edge(0, 2), Reason::ok);
  EXPECT_EQ(r.flip_edge(0, 2), Reason::no_improvement) << "both diagonals give 0.866";
}

TEST(Contraction, AlongAnExactlyStraightBoundary) {
  // A sliver (0,1,3) on the bottom boundary: merging 1 into 0 leaves one good triangle.
  auto m = fixtures::make<2>({{0, 0}, {0.05, 0}, {1, 0}, {0.5, 1}}, {{0, 1, 3}, {1, 2, 3}});
  Remesher<2> r(m, Measure<2>(), config_full());
  EXPECT_EQ(r.can_contract_edge(0, 1), Reason::ok);
  EXPECT_EQ(r.can_contract_edge(1, 0), Reason::boundary_not_straight) << "0 is a corner";
  EXPECT_EQ(r.contract_edge(0, 1), Reason::ok);
  EXPECT_FALSE(m.vertex_alive(1));
  EXPECT_EQ(m.num_elements(), 1);
  EXPECT_TRUE(check_mesh(m).ok());
}

// Boundary smoothing on a boundary that is exactly straight but slanted in world space
// (world = a linear map of the material rect, dyadic, so the world boundary is exactly
// the line y = x / 3). Vertex 1 moves in material along y = 0 towards its neighbours'
// midpoint; its world position, interpolated in the star, is rounded off the line. The
// flatness test of the new position must refuse that (or find a step that lands on the
// line exactly): whatever is kept leaves the world boundary exactly straight.
TEST(BoundarySmoothing, KeepsASlantedStraightBoundaryExact) {
  const std::vector<Point<2>> mat{{0, 0}, {1.375, 0}, {3, 0}, {0, 2}, {1.5, 2}, {3, 2}};
  std::vector<Point<2>> world;
  for (const auto& p : mat) world.push_back({(3 * p[0] + p[1]) / 8, (p[0] + 2 * p[1]) / 8});
  auto m = Mesh<2>::from_soup(world, mat, {{0, 1, 4}, {0, 4, 3}, {1, 2, 4}, {2, 5, 4}});
  ASSERT_TRUE(check_mesh(m).ok()) << check_mesh(m).summary();
  ASSERT_EQ(pred::orient2d(world[0].data(), world[1].data(), world[2].data()), 0);
  // The full step's world position (material (1.5, 0), in element (1, 2, 4)) is off the
  // line: without the flatness test of the new position, it would be kept.
  const double* c[3] = {mat[1].data(), mat[2].data(), mat[4].data()};
  const Point<2> target{1.5, 0};
  double lambda[3];
  ASSERT_TRUE(barycentric_in<2>(c, target.data(), lambda));
  Point<2> w{};
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 2; ++k) w[k] += lambda[i] * world[std::array<int, 3>{1, 2, 4}[i]][k];
  ASSERT_NE(pred::orient2d(world[0].data(), w.data(), world[2].data()), 0);
  Remesher<2> r(m, Measure<2>(), config_full());
  EXPECT_NO_THROW(r.smooth_boundary_vertex(1));
  EXPECT_EQ(pred::orient2d(m.world(0).data(), m.world(1).data(), m.world(2).data()), 0);
  EXPECT_TRUE(check_mesh(m).ok()) << check_mesh(m).summary();
}

TEST(Contraction, RefusesToPullABoundaryVertexInside) {
  auto m = fixtures::grid2(2, 2);  // vertex 4 = (1,1) is interior, 1 = (1,0) boundary
  Remesher<2> r(m, Measure<2>(), config_full());
  ASSERT_FALSE(m.elements_around_edge(1, 4).empty());
  EXPECT_EQ(r.can_contract_edge(4, 1), Reason::boundary_vertex);
  EXPECT_EQ(r.can_contract_edge(1, 4), Reason::ok) << "the interior vertex may go";
}

TEST(Contraction, InvertsInMaterialOnly) {
  // A regular hexagon fan in world; in material, vertex 2 sits close to the centre, so
  // the fan from vertex 1 that the contraction 0 -> 1 creates folds in material only.
  auto m = fixtures::fan(6);
  m.set_material(2, {0.3 * 0.5, 0.3 * std::sqrt(3.0) / 2});
  m.clear_journal();
  ASSERT_TRUE(check_mesh(m).ok());
  const auto snapshot = m;
  Remesher<2> r(m, Measure<2>(), config_full());
  EXPECT_EQ(r.can_contract_edge(1, 0), Reason::ok);
  EXPECT_EQ(r.contract_edge(1, 0), Reason::inverted_material);
  EXPECT_EQ(m.first_difference(snapshot), "") << "rolled back bit-for-bit";
}

TEST(Smoothing, MovesToTheNeighbourAverage) {
  auto m = fixtures::grid2(2, 2);
  const VId v = 4;
  m.set_world(v, {0.7, 0.65});
  m.set_material(v, {0.7, 0.65});
  m.clear_journal();
  Remesher<2> r(m, Measure<2>(), config_full());
  Point<2> avg{0, 0};
  const auto nb = m.vertex_neighbors(v);
  for (VId w : nb)
    for (int k = 0; k < 2; ++k) avg[k] += m.world(w)[k] / nb.size();
  EXPECT_EQ(r.smooth_vertex(v), Reason::ok);
  EXPECT_EQ(m.world(v), avg);
  // Material follows through the rest map, which is the identity here.
  EXPECT_NEAR(m.material(v)[0], avg[0], 1e-15);
  EXPECT_NEAR(m.material(v)[1], avg[1], 1e-15);
  EXPECT_EQ(r.smooth_vertex(0), Reason::boundary_vertex);
}

TEST(Insertion, IntoABadTriangleKeepsTheDomain) {
  // A grid whose interior vertex is pushed (in both spaces) so its triangles are bad.
  auto m = fixtures::grid2(3, 3);
  const VId v = 5;  // (1,1)
  m.set_world(v, {1.9, 1.05});
  m.set_material(v, {1.9, 1.05});
  m.clear_journal();
  ASSERT_TRUE(check_mesh(m).ok());
  const auto before = total_measure(m, Space::world);
  Remesher<2> r(m, Measure<2>(), config_full());
  EId worst = 0;
  for (EId e = 0; e < m.element_slots(); ++e)
    if (r.measure().goodness(m, e) < r.measure().goodness(m, worst)) worst = e;
  const int vertices = m.num_vertices();
  const auto snapshot = m;
  const Reason why = r.insert_vertex(worst);
  if (why == Reason::ok) {
    EXPECT_EQ(m.num_vertices(), vertices + 1);
    EXPECT_TRUE(check_mesh(m).ok());
    EXPECT_TRUE(total_measure(m, Space::world) == before);
  } else {
    EXPECT_EQ(m.first_difference(snapshot), "");
  }
  EXPECT_NE(why, Reason::degenerate);
}

TEST(Passes, ImproveElementNeverMakesTheWorstWorse) {
  auto m = fixtures::grid2(4, 4);
  m.set_world(6, {1.95, 1.9});
  m.set_world(12, {2.1, 2.05});
  m.clear_journal();
  ASSERT_TRUE(check_mesh(m).ok()) << check_mesh(m).summary();
  Remesher<2> r(m, Measure<2>(), config_full());
  double before = std::numeric_limits<double>::infinity();
  for (EId e = 0; e < m.element_slots(); ++e)
    if (m.element_alive(e)) before = std::min(before, r.measure().goodness(m, e));
  r.remesh_step();
  double after = std::numeric_limits<double>::infinity();
  for (EId e = 0; e < m.element_slots(); ++e)
    if (m.element_alive(e)) after = std::min(after, r.measure().goodness(m, e));
  EXPECT_GE(after, before);
  EXPECT_GT(r.stats().applied(), 0);
  EXPECT_TRUE(check_mesh(m).ok());
  m.undo_to(0);
  auto fresh = fixtures::grid2(4, 4);
  fresh.set_world(6, {1.95, 1.9});
  fresh.set_world(12, {2.1, 2.05});
  fresh.clear_journal();
  EXPECT_EQ(m.first_difference(fresh), "") << "the whole history undoes";
}
