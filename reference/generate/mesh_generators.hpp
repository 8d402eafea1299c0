/// \file
/// Random valid meshes for other people's property tests: structured grids, Delaunay
/// meshes of random and of lattice points, and meshes built around near-degenerate
/// configurations. Every mesh returned is valid (I1-I3, checked exactly; a generator that
/// made an invalid one throws std::logic_error), has material = world, and depends only on
/// its arguments (the random numbers are revmesh's own, the same on every machine).
///
/// The Python module's `revmesh.generate` and `revmesh.strategies` (Hypothesis) and the
/// RapidCheck instances of <revmesh/rapidcheck.hpp> are built on these two functions.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "reference/io/io.hpp"

/// Random valid meshes for property tests (the C++ side of `revmesh.generate` and of
/// `<revmesh/rapidcheck.hpp>`).
namespace revmesh::gen {

/// The names of the kinds generate_mesh() knows, in a fixed order.
///
/// The kinds, with what each adds to the unit square / cube's corners:
///
///     grid         an n x n (x n) structured grid (no extra points; n >= 1)
///     delaunay     n random points
///     snapped      n random points on the lattice of spacing 1/lattice: exactly collinear,
///                  coplanar, cocircular and cospherical points are common
///     cospherical  n integer points exactly on one circle (x^2 + y^2 = 1105) / sphere
///                  (x^2 + y^2 + z^2 = 81), each with its antipode, around the centre (the
///                  corners are left out)
///     sliver       (3D) four points a distance eps from one plane, on one circle: a tet of
///                  volume ~eps between them; plus n random points (those within 0.3 of its
///                  centre are left out: they would break it up)
///     cap          a point eps inside the middle of a boundary edge / face: an element
///                  with an angle near 180 degrees; plus n random points
///     needle       two points eps apart: elements with one very short edge; plus n points
const std::vector<std::string>& mesh_kinds();

/// What generate_mesh() builds: a kind and its parameters.
struct MeshSpec {
  std::string kind = "delaunay";  ///< one of mesh_kinds()
  int dim = 2;                    ///< 2 or 3
  int n = 8;                      ///< grid cells per side, or number of extra random points
  std::uint64_t seed = 0;         ///< the random points
  double eps = 0x1p-20;           ///< the near-degenerate distance (sliver, cap, needle)
  int lattice = 8;                ///< snapped: points are multiples of 1 / lattice
};

/// The mesh spec describes: valid (I1-I3, checked exactly), material = world, the same
/// on every machine for the same spec.
/// Throws std::invalid_argument for an unknown kind, a dimension other than 2 or 3, n < 0
/// (grid: n < 1 or n too large), eps not in (0, 1/8] or lattice < 1; std::logic_error if
/// the generated mesh is not valid (a bug).
io::RawMesh generate_mesh(const MeshSpec& spec);

/// The same configurations with the extra points given instead of drawn (`points`: dim
/// coordinates each, in the unit square / cube; for "cospherical" one value per point,
/// the index, modulo their number, of a lattice point on the circle / sphere in
/// lexicographic order, which comes with its antipode). Hypothesis and RapidCheck draw these, so
/// that shrinking removes and simplifies points. Not for "grid". Throws as generate_mesh()
/// does, and std::invalid_argument for a partial point or a non-finite coordinate.
io::RawMesh generate_mesh_from(const std::string& kind, int dim, const std::vector<double>& points,
                               double eps = 0x1p-20);

/// The Delaunay mesh of the points (dim coordinates each), positively oriented; throws
/// std::invalid_argument if they do not span the plane / space (or hold a NaN or
/// infinity). Repeated points are used once.
io::RawMesh delaunay_mesh(int dim, const std::vector<double>& points);

}  // namespace revmesh::gen
