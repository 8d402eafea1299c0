// RapidCheck generators of valid but nasty meshes, for other people's C++ property tests.
//
//   #include <revmesh/rapidcheck.hpp>      // link revmesh::revmesh_generators
//   RC_GTEST_PROP(MyRemesher, KeepsTheMeshValid, (const revmesh::gen::TetMesh& m)) {...}
//
// A mesh is drawn as the small choices behind it -- its kind (mesh_generators.hpp:
// structured grid, Delaunay of lattice points, cospherical lattice points, sliver, cap,
// needle), a grid size, lattice points, the exponent k of the near-degenerate distance
// 2^-k -- and then built by revmesh::gen, which checks it valid. So RapidCheck shrinks a
// failing mesh to few points, small coordinates and the plainest kinds.
#pragma once

#include <rapidcheck.h>

#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

#include "reference/generate/mesh_generators.hpp"

namespace revmesh::gen {

// A generated mesh: `dim` coordinates per point, dim + 1 positively oriented 0-based
// vertex ids per cell, material = world.
struct GeneratedMesh {
  int dim = 2;
  std::string kind;
  std::vector<double> points;
  std::vector<std::int64_t> cells;
  std::size_t num_points() const { return points.size() / dim; }
  std::size_t num_cells() const { return cells.size() / (dim + 1); }
};
struct TriangleMesh : GeneratedMesh {};
struct TetMesh : GeneratedMesh {};

inline GeneratedMesh from_raw(const io::RawMesh& raw, const std::string& kind) {
  GeneratedMesh m;
  m.dim = raw.dim;
  m.kind = kind;
  m.points = raw.world;
  m.cells.assign(raw.cells.begin(), raw.cells.end());
  return m;
}

// Meshes of dimension dim with at most about max_points drawn points (on the lattice of
// spacing 1/16).
inline rc::Gen<GeneratedMesh> meshes(int dim, int max_points = 24) {
  return rc::gen::exec([dim, max_points] {
    std::vector<std::string> kinds = {"grid", "snapped", "delaunay", "cap", "needle"};
    if (dim == 3) kinds.push_back("sliver");
    kinds.push_back("cospherical");
    const std::string kind = *rc::gen::elementOf(kinds);
    if (kind == "grid") {
      MeshSpec s;
      s.kind = kind;
      s.dim = dim;
      s.n = *rc::gen::inRange(1, dim == 2 ? 6 : 4);
      return from_raw(generate_mesh(s), kind);
    }
    const double eps = std::ldexp(1.0, -*rc::gen::inRange(3, 51));
    std::vector<double> points;
    if (kind == "cospherical") {
      const auto picks = *rc::gen::container<std::vector<int>>(rc::gen::inRange(0, 102));
      for (std::size_t i = 0; i < picks.size() && static_cast<int>(i) < max_points / 2; ++i)
        points.push_back(picks[i]);
      while (static_cast<int>(points.size()) < dim)
        points.push_back(static_cast<double>(points.size()));
    } else {
      const auto coords = *rc::gen::container<std::vector<int>>(rc::gen::inRange(0, 17));
      const std::size_t n = std::min<std::size_t>(coords.size() / dim, max_points);
      for (std::size_t i = 0; i < n * dim; ++i) points.push_back(coords[i] / 16.0);
    }
    return from_raw(generate_mesh_from(kind, dim, points, eps), kind);
  });
}

inline void showValue(const GeneratedMesh& m, std::ostream& os) {
  os << m.kind << " mesh, " << m.num_points() << " points, " << m.num_cells() << " cells; points:";
  for (std::size_t i = 0; i < m.points.size(); ++i) os << (i % m.dim ? "," : " ") << m.points[i];
}

}  // namespace revmesh::gen

namespace rc {
template <>
struct Arbitrary<revmesh::gen::TriangleMesh> {
  static Gen<revmesh::gen::TriangleMesh> arbitrary() {
    return gen::map(revmesh::gen::meshes(2), [](revmesh::gen::GeneratedMesh m) {
      return revmesh::gen::TriangleMesh{std::move(m)};
    });
  }
};
template <>
struct Arbitrary<revmesh::gen::TetMesh> {
  static Gen<revmesh::gen::TetMesh> arbitrary() {
    return gen::map(revmesh::gen::meshes(3), [](revmesh::gen::GeneratedMesh m) {
      return revmesh::gen::TetMesh{std::move(m)};
    });
  }
};
}  // namespace rc
