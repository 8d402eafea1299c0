/// \file
/// Structured starting meshes: the thesis's rectangle (2D) and cuboid bar (3D).
///
/// rect: an nx-by-ny grid of squares, each cut along one diagonal into two right
///   triangles (quality 0.866, close to the thesis's initial ~0.85). With alternate, the
///   diagonal direction alternates like a checkerboard, so the mesh is mirror-symmetric.
/// box: an nx-by-ny-by-nz grid of cubes, each cut into the six Kuhn (Freudenthal)
///   tetrahedra around its main diagonal; the same cut in every cube makes it conforming.
/// n = max(1, round(size / h)) along each axis; vertex coordinates are origin + i * size/n.
#pragma once

#include <array>

#include "reference/io/io.hpp"

namespace revmesh {

/// The rectangle of generate_rect() (the defaults: the thesis's 2 x 1 rectangle).
struct RectOptions {
  std::array<double, 2> size{2.0, 1.0};  ///< side lengths (the origin is 0)
  double h = 0.2;                        ///< target edge length along the axes
  bool alternate = true;                 ///< alternate the diagonals (checkerboard)
};
/// The cuboid of generate_box() (the defaults: the thesis's 1 x 1 x 3 bar).
struct BoxOptions {
  std::array<double, 3> size{1.0, 1.0, 3.0};  ///< side lengths (the origin is 0)
  double h = 0.25;                            ///< target edge length along the axes
};

/// The rectangle as triangles, positively oriented and valid, material = world. Throws
/// std::invalid_argument if a size or h is not positive and finite, if size / h exceeds
/// 1e6, or if the mesh would be larger than a Mesh holds (its ids are 32-bit: 2^31 - 1
/// vertices, and 1,431,655,765 triangles or 1,073,741,823 tetrahedra).
io::RawMesh generate_rect(const RectOptions& o);
/// The cuboid as Kuhn tetrahedra, positively oriented and valid, material = world. Throws
/// as generate_rect does.
io::RawMesh generate_box(const BoxOptions& o);

}  // namespace revmesh
