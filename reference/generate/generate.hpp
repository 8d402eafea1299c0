// Structured starting meshes: the thesis's rectangle (2D) and cuboid bar (3D).
//
// rect: an nx-by-ny grid of squares, each cut along one diagonal into two right
//   triangles (quality 0.866, close to the thesis's initial ~0.85). With alternate, the
//   diagonal direction alternates like a checkerboard, so the mesh is mirror-symmetric.
// box: an nx-by-ny-by-nz grid of cubes, each cut into the six Kuhn (Freudenthal)
//   tetrahedra around its main diagonal; the same cut in every cube makes it conforming.
// n = max(1, round(size / h)) along each axis; vertex coordinates are origin + i * size/n.
#pragma once

#include <array>

#include "reference/io/io.hpp"

namespace revmesh {

struct RectOptions {
  std::array<double, 2> size{2.0, 1.0};
  double h = 0.2;
  bool alternate = true;
};
struct BoxOptions {
  std::array<double, 3> size{1.0, 1.0, 3.0};
  double h = 0.25;
};

io::RawMesh generate_rect(const RectOptions& o);
io::RawMesh generate_box(const BoxOptions& o);

}  // namespace revmesh
