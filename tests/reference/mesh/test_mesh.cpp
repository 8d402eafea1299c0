// Mesh<D>: adjacency and incidence, facet orientation, and the journal (every primitive
// mutator undoes bit-for-bit; transactions nest).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <random>

#include "fixtures.hpp"
#include "predicates/predicates.hpp"
#include "reference/io/convert.hpp"
#include "reference/mesh/footprint.hpp"
#include "reference/mesh/mesh.hpp"

using namespace revmesh;

TEST(Mesh, QuadAdjacencyAndIncidence) {
  auto m = fixtures::quad();
  EXPECT_EQ(m.num_elements(), 2);
  // (0,1,2) and (0,2,3) share edge 0-2: opposite vertex 1 in the first, 3 in the second.
  EXPECT_EQ(m.neighbor(0, 1), 1);
  EXPECT_EQ(m.neighbor(1, 2), 0);
  EXPECT_EQ(m.neighbor(0, 0), kNone);
  EXPECT_TRUE(std::ranges::equal(m.incident(0), std::vector<EId>{0, 1}));
  EXPECT_TRUE(std::ranges::equal(m.incident(1), std::vector<EId>{0}));
  EXPECT_TRUE(m.is_boundary_vertex(0));
  EXPECT_EQ(m.elements_around_edge(0, 2), (std::vector<EId>{0, 1}));
  EXPECT_EQ(m.vertex_neighbors(0), (std::vector<VId>{1, 2, 3}));
}

TEST(Mesh, FacetFollowedByOppositeVertexKeepsOrientation) {
  auto m = fixtures::one_tet();
  for (int i = 0; i < 4; ++i) {
    const auto f = m.facet(0, i);
    const VId opp = m.element(0)[i];
    EXPECT_EQ(pred::orient3d(m.world(f[0]).data(), m.world(f[1]).data(), m.world(f[2]).data(),
                             m.world(opp).data()),
              1)
        << "facet " << i;
  }
  auto q = fixtures::quad();
  for (int i = 0; i < 3; ++i) {
    const auto f = q.facet(0, i);
    EXPECT_EQ(
        pred::orient2d(q.world(f[0]).data(), q.world(f[1]).data(), q.world(q.element(0)[i]).data()),
        1);
  }
}

TEST(Mesh, EdgeRingAroundSevenTets) {
  auto m = fixtures::around_edge(7);
  EXPECT_EQ(m.elements_around_edge(0, 1).size(), 7u);
  EXPECT_TRUE(m.is_boundary_vertex(0)) << "the ring is one layer: every vertex is on the boundary";
  for (EId e = 0; e < 7; ++e) {
    int interior = 0;
    for (int i = 0; i < 4; ++i) interior += m.neighbor(e, i) != kNone;
    EXPECT_EQ(interior, 2) << "each tet of the ring touches its two ring neighbours";
  }
}

// The end of a run gives the adjacency and incidence back before it copies the final mesh
// out: the copy must be the same as with them (free slots included, which it skips).
TEST(Mesh, ReleaseTopologyKeepsWhatACopyReads) {
  Mesh<3> m = fixtures::grid3(3, 2, 2);
  for (EId e : {1, 7, 8}) m.remove_element(e);
  m.clear_journal();
  const io::RawMesh before = to_raw(m, true);
  m.release_topology();
  const io::RawMesh after = to_raw(m, true);
  EXPECT_EQ(after.cells, before.cells);
  EXPECT_EQ(after.world, before.world);
  EXPECT_EQ(after.material, before.material);
  EXPECT_EQ(m.num_elements(), static_cast<int>(before.cells.size() / 4));
}

TEST(Journal, EachPrimitiveUndoesBitForBit) {
  auto m = fixtures::grid2(3, 2);
  const auto snapshot = m;
  const auto mark = m.mark();
  const EId e = 0;
  const auto s = m.element(e);
  m.remove_element(e);
  EXPECT_FALSE(m.element_alive(e));
  const VId v = m.add_vertex({0.5, 0.25}, {0.5, 0.25});
  m.add_element({s[0], s[1], v});
  m.add_element({s[1], s[2], v});
  m.add_element({s[2], s[0], v});
  m.set_world(s[0], {-1.0, -0.0});
  m.set_material(s[1], {7.0, 8.0});
  EXPECT_FALSE(m.identical(snapshot));
  m.undo_to(mark);
  EXPECT_EQ(m.first_difference(snapshot), "");
}

TEST(Journal, FreeListsAreRestoredExactly) {
  auto m = fixtures::grid2(2, 2);
  // Free two slots, commit that, then reuse and undo: free lists must come back in order.
  m.remove_element(3);
  m.remove_element(1);
  m.clear_journal();
  const auto snapshot = m;
  const auto mark = m.mark();
  const EId a = m.add_element(snapshot.element(0));  // a duplicate, fine for the journal
  EXPECT_EQ(a, 1) << "reuses the most recently freed slot";
  m.remove_element(a);
  m.remove_element(0);
  m.undo_to(mark);
  EXPECT_EQ(m.first_difference(snapshot), "");
}

TEST(Journal, NestedTransactions) {
  auto m = fixtures::grid2(2, 2);
  const auto snapshot = m;
  {
    Transaction outer(m);
    m.set_world(0, {9, 9});
    const auto after_outer_move = m;
    {
      Transaction inner(m);
      m.set_world(1, {8, 8});
      // inner not committed: rolled back here
    }
    EXPECT_TRUE(m.identical(after_outer_move));
    {
      Transaction inner(m);
      m.set_world(2, {7, 7});
      inner.commit();
    }
    EXPECT_EQ(m.world(2), (Point<2>{7, 7}));
    // outer not committed: everything goes
  }
  EXPECT_EQ(m.first_difference(snapshot), "");
}

namespace {
// `steps` random primitive mutations of m: removals of elements, moves in either space
// (to positions that depend on the step, so that a vertex moved twice moves twice), and
// new vertices that split an element or are removed again (no vertex of m's start dies).
void random_primitives(Mesh<3>& m, std::mt19937_64& rng, int steps) {
  for (int step = 0; step < steps; ++step) {
    const int kind = static_cast<int>(rng() % 4);
    const EId e = static_cast<EId>(rng() % m.element_slots());
    const VId v = static_cast<VId>(rng() % m.vertex_slots());
    if (kind == 0 && m.element_alive(e)) m.remove_element(e);
    if (kind == 1 && m.vertex_alive(v)) m.set_world(v, {double(step), 0.5, -0.0});
    if (kind == 2 && m.vertex_alive(v)) m.set_material(v, {1e-300, 2.0, double(step)});
    if (kind == 3) {
      const VId w = m.add_vertex({0.1, 0.2, 0.3}, {0.3, 0.2, 0.1});
      if (m.element_alive(e)) {
        auto s = m.element(e);
        m.remove_element(e);
        for (int i = 0; i < 4; ++i) {
          auto t = s;
          t[i] = w;
          m.add_element(t);
        }
      } else {
        m.remove_vertex(w);
      }
    }
  }
}
}  // namespace

TEST(Journal, RandomPrimitiveSequencesUndo) {
  std::mt19937_64 rng(7);
  for (int round = 0; round < 50; ++round) {
    auto m = fixtures::grid3(2, 2, 2);
    const auto snapshot = m;
    random_primitives(m, rng, 40);
    m.undo_to(0);
    ASSERT_EQ(m.first_difference(snapshot), "") << "round " << round;
  }
}

TEST(Journal, AddVertexAtKeepsTheFreeListOrder) {
  auto m = fixtures::make<2>({{0, 0}, {1, 0}, {0, 1}, {5, 5}, {6, 6}, {7, 7}}, {{0, 1, 2}});
  m.remove_vertex(4);
  m.remove_vertex(3);
  m.remove_vertex(5);
  m.clear_journal();
  const auto snapshot = m;
  EXPECT_EQ(m.add_vertex_at(3, {0.5, 0.5}, {0.5, 0.5}), 3);
  EXPECT_EQ(m.add_vertex_at(6, {2, 2}, {2, 2}), 6) << "the next new slot";
  EXPECT_THROW(m.add_vertex_at(0, {0, 0}, {0, 0}), std::invalid_argument);
  EXPECT_THROW(m.add_vertex_at(9, {0, 0}, {0, 0}), std::invalid_argument);
  m.undo_to(0);
  EXPECT_EQ(m.first_difference(snapshot), "");
}

// footprint_since into a footprint that held another range's: the same as a fresh one, and
// the positions before are the snapshot's, bit for bit (each vertex's oldest record wins).
TEST(Footprint, RebuiltIntoUsedRoomMatchesTheSnapshot) {
  std::mt19937_64 rng(11);
  Footprint<3> reused;
  auto bits = [](const Point<3>& a, const Point<3>& b) {
    return std::memcmp(a.data(), b.data(), sizeof a) == 0;
  };
  for (int round = 0; round < 50; ++round) {
    auto m = fixtures::grid3(2, 2, 2);
    const auto snapshot = m;
    const auto mark = m.mark();
    random_primitives(m, rng, 1 + static_cast<int>(rng() % 40));
    footprint_since(m, mark, reused);
    const Footprint<3> fresh = footprint_since(m, mark);
    EXPECT_EQ(reused.removed, fresh.removed) << "round " << round;
    EXPECT_EQ(reused.added, fresh.added) << "round " << round;
    EXPECT_EQ(reused.removed_ids, fresh.removed_ids) << "round " << round;
    EXPECT_EQ(reused.added_ids, fresh.added_ids) << "round " << round;
    EXPECT_EQ(reused.new_vertices, fresh.new_vertices) << "round " << round;
    EXPECT_EQ(reused.removed_vertices, fresh.removed_vertices) << "round " << round;
    EXPECT_EQ(reused.moved, fresh.moved) << "round " << round;
    ASSERT_EQ(reused.before.size(), fresh.before.size()) << "round " << round;
    // The sequence removes only vertices it created: every vertex of the snapshot is
    // still alive, at its old position before the range, and moved iff its bits changed.
    std::vector<VId> changed;
    for (VId v = 0; v < snapshot.vertex_slots(); ++v) {
      if (!snapshot.vertex_alive(v)) continue;
      for (Space s : {Space::world, Space::material})
        EXPECT_TRUE(bits(reused.position_before(m, s, v), snapshot.position(s, v)))
            << "round " << round << " vertex " << v << " " << space_name(s);
      if (!bits(m.world(v), snapshot.world(v)) || !bits(m.material(v), snapshot.material(v)))
        changed.push_back(v);
    }
    EXPECT_EQ(reused.moved, changed) << "round " << round;
  }
}

TEST(Simplices, CommonVertices) {
  const std::vector<Simplex<3>> ring = {{4, 1, 7, 2}, {7, 9, 4, 3}, {5, 4, 7, 0}};
  const auto edge = common_vertices<3>(ring);
  EXPECT_EQ(std::vector<VId>(edge.begin(), edge.end()), (std::vector<VId>{4, 7}));
  EXPECT_EQ(edge.size(), 2u);
  EXPECT_EQ(edge[1], 7);
  EXPECT_EQ(common_vertices<3>({{4, 1, 7, 2}}).size(), 4u) << "one simplex: all of it, sorted";
  EXPECT_EQ(common_vertices<3>({{4, 1, 7, 2}})[0], 1);
  EXPECT_TRUE(common_vertices<3>({}).empty());
  EXPECT_TRUE(common_vertices<2>({{0, 1, 2}, {3, 4, 5}}).empty());
  EXPECT_TRUE(edge == common_vertices<3>({{7, 4, 8, 6}, {9, 7, 4, 1}}));
}

// The largest mesh a Mesh holds: 32-bit ids, and D + 1 incidences per element in a pool of
// at most 2^32 - 1 (Incidence refuses more). One past each limit is refused, in one line.
TEST(MeshSize, LimitsFollowTheIds) {
  for (int dim : {2, 3}) {
    EXPECT_LE((dim + 1) * max_elements(dim), std::int64_t{0xffffffff});
    EXPECT_GT((dim + 1) * (max_elements(dim) + 1), std::int64_t{0xffffffff});
    EXPECT_EQ(mesh_size_error(dim, kMaxVertices, max_elements(dim)), "");
    EXPECT_NE(mesh_size_error(dim, kMaxVertices + 1, 1), "");
  }
  EXPECT_EQ(mesh_size_error(3, 10, std::int64_t{1} << 30),
            "too many cells: 1073741824 tetrahedra (a mesh holds at most 1073741823)");
  EXPECT_EQ(mesh_size_error(2, std::int64_t{1} << 31, 10),
            "too many vertices: 2147483648 (a mesh holds at most 2147483647)");
}
