// The mesh generators (reference/generate/mesh_generators.hpp) and their RapidCheck instances
// (include/revmesh/rapidcheck.hpp): every drawn mesh is valid, and shrinking walks down to
// small meshes that are still valid.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include "invariants/checker.hpp"
#include "reference/generate/generate.hpp"
#include "reference/io/convert.hpp"
#include "revmesh/rapidcheck.hpp"

using namespace revmesh;

namespace {
bool valid(const gen::GeneratedMesh& m) {
  io::RawMesh raw;
  raw.dim = m.dim;
  raw.world = m.points;
  raw.cells.assign(m.cells.begin(), m.cells.end());
  return m.dim == 2 ? check_mesh(to_mesh<2>(raw)).ok() : check_mesh(to_mesh<3>(raw)).ok();
}
}  // namespace

RC_GTEST_PROP(Generators, TriangleMeshesAreValid, (const gen::TriangleMesh& m)) {
  RC_TAG(m.kind);
  RC_ASSERT(m.dim == 2);
  RC_ASSERT(valid(m));
}

RC_GTEST_PROP(Generators, TetMeshesAreValid, (const gen::TetMesh& m)) {
  RC_TAG(m.kind);
  RC_ASSERT(m.dim == 3);
  RC_ASSERT(valid(m));
}

// Following the first shrink again and again (what RapidCheck does while a property keeps
// failing) ends in a small mesh; every mesh on the way is valid.
TEST(Generators, ShrinkingEndsInSmallValidMeshes) {
  for (int dim : {2, 3})
    for (int seed = 0; seed < 20; ++seed) {
      auto s = gen::meshes(dim)(rc::Random(seed), 100);
      ASSERT_TRUE(valid(s.value()));
      for (int steps = 0; steps < 1000; ++steps) {
        auto next = s.shrinks().next();
        if (!next) break;
        s = *next;
        ASSERT_TRUE(valid(s.value())) << dim << "D seed " << seed;
      }
      EXPECT_LE(s.value().num_points(), dim == 2 ? 9u : 27u) << s.value().kind;
    }
}

TEST(Generators, SameSpecSameMesh) {
  gen::MeshSpec s;
  s.kind = "delaunay";
  s.dim = 3;
  s.n = 30;
  s.seed = 5;
  EXPECT_EQ(gen::generate_mesh(s).world, gen::generate_mesh(s).world);
  s.seed = 6;
  const auto a = gen::generate_mesh(s);
  s.seed = 5;
  EXPECT_NE(a.world, gen::generate_mesh(s).world);
  EXPECT_THROW(gen::generate_mesh({"torus", 2}), std::invalid_argument);
}

// `revmesh generate`'s bars and rectangles: a mesh too large for a Mesh's 32-bit ids is
// refused before anything is built (the vertex numbering would overflow), with the count
// in the message, and so is a size whose coordinates would overflow; a mesh well inside
// the limits is built.
TEST(Generators, StructuredMeshTooLargeIsRefused) {
  BoxOptions box;
  box.h = 0.001;  // 1,000 x 1,000 x 3,000 cells: 18 billion tets
  try {
    generate_box(box);
    ADD_FAILURE() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()),
              "too many cells: 18000000000 tetrahedra (a mesh holds at most 1073741823); use a "
              "larger h");
  }
  RectOptions rect;
  rect.size = {1.0, 1.0};
  rect.h = 1.0 / 30000;  // 1.8 billion triangles
  EXPECT_THROW(generate_rect(rect), std::invalid_argument);
  // A size whose coordinates (size * i / n) would overflow: refused, not built with inf.
  box.size = {1.7e308, 1.0, 1.0};
  box.h = 0.5e308;
  EXPECT_THROW(generate_box(box), std::invalid_argument);
  // One well inside the limits is built.
  box.size = {1.0, 1.0, 1.0};
  box.h = 1.0 / 32;
  EXPECT_EQ(generate_box(box).num_cells(), 6u * 32 * 32 * 32);
}
