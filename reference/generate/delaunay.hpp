/// \file
/// Delaunay meshes of point sets (CGAL), for the mesh generators (mesh_generators.hpp) and
/// the property tests.
#pragma once

#include <array>
#include <vector>

namespace revmesh {

/// Triangles of the Delaunay triangulation of the points (CGAL, exact predicates), as
/// indices into `points`, positively oriented. Empty if the points are (nearly) all on
/// one line.
std::vector<std::array<int, 3>> delaunay_2d(const std::vector<std::array<double, 2>>& points);
/// Tetrahedra of the Delaunay triangulation of the points, as indices into `points`,
/// positively oriented. Empty if the points are (nearly) all on one plane.
std::vector<std::array<int, 4>> delaunay_3d(const std::vector<std::array<double, 3>>& points);

}  // namespace revmesh
