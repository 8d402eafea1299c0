/// \file
/// RapidCheck generators of valid but nasty meshes, for other people's C++ property tests.
///
/// \code
///   #include <revmesh/rapidcheck.hpp>      // link revmesh::revmesh_generators
///   RC_GTEST_PROP(MyRemesher, KeepsTheMeshValid, (const revmesh::gen::TetMesh& m)) {...}
/// \endcode
///
/// A mesh is drawn as the small choices behind it -- its kind (mesh_generators.hpp:
/// structured grid, Delaunay of lattice points, cospherical lattice points, sliver, cap,
/// needle), a grid size, lattice points, the exponent k of the near-degenerate distance
/// 2^-k -- and then built by revmesh::gen, which checks it valid. So RapidCheck shrinks a
/// failing mesh to few points, small coordinates and the plainest kinds.
#pragma once

#include <rapidcheck.h>

#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

#include "reference/generate/mesh_generators.hpp"

namespace revmesh::gen {

/// A generated mesh: `dim` coordinates per point, dim + 1 positively oriented 0-based
/// vertex ids per cell, material = world. Valid (I1-I3), checked exactly when generated.
struct GeneratedMesh {
  int dim = 2;                      ///< 2 or 3
  std::string kind;                 ///< the generator's kind (mesh_kinds())
  std::vector<double> points;       ///< dim coordinates per point
  std::vector<std::int64_t> cells;  ///< dim + 1 vertex ids per cell
  /// Number of points.
  std::size_t num_points() const { return points.size() / dim; }
  /// Number of cells.
  std::size_t num_cells() const { return cells.size() / (dim + 1); }
};
/// A generated triangle mesh (dim 2): the type RapidCheck draws for 2D properties.
struct TriangleMesh : GeneratedMesh {};
/// A generated tetrahedral mesh (dim 3): the type RapidCheck draws for 3D properties.
struct TetMesh : GeneratedMesh {};

/// The GeneratedMesh of raw (its world positions and cells), named `kind`.
inline GeneratedMesh from_raw(const io::RawMesh& raw, const std::string& kind) {
  GeneratedMesh m;
  m.dim = raw.dim;
  m.kind = kind;
  m.points = raw.world;
  m.cells.assign(raw.cells.begin(), raw.cells.end());
  return m;
}

/// Meshes of dimension dim with at most about max_points drawn points (on the lattice of
/// spacing 1/16), of every kind; each shrinks towards fewer points, smaller coordinates and
/// plainer kinds.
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

/// How RapidCheck prints a failing mesh: its kind, sizes and points.
inline void showValue(const GeneratedMesh& m, std::ostream& os) {
  os << m.kind << " mesh, " << m.num_points() << " points, " << m.num_cells() << " cells; points:";
  for (std::size_t i = 0; i < m.points.size(); ++i) os << (i % m.dim ? "," : " ") << m.points[i];
}

}  // namespace revmesh::gen

/// RapidCheck's namespace: the Arbitrary instances that let a property take a mesh.
namespace rc {
/// Any valid triangle mesh: revmesh::gen::meshes(2).
template <>
struct Arbitrary<revmesh::gen::TriangleMesh> {
  /// The generator.
  static Gen<revmesh::gen::TriangleMesh> arbitrary() {
    return gen::map(revmesh::gen::meshes(2), [](revmesh::gen::GeneratedMesh m) {
      return revmesh::gen::TriangleMesh{std::move(m)};
    });
  }
};
/// Any valid tetrahedral mesh: revmesh::gen::meshes(3).
template <>
struct Arbitrary<revmesh::gen::TetMesh> {
  /// The generator.
  static Gen<revmesh::gen::TetMesh> arbitrary() {
    return gen::map(revmesh::gen::meshes(3), [](revmesh::gen::GeneratedMesh m) {
      return revmesh::gen::TetMesh{std::move(m)};
    });
  }
};
}  // namespace rc
