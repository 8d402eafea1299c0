// Named fixtures for the classic configurations (STYLE.md): one tet, two on a face,
// n around an edge, a sliver, a needle, a cap; in 2D a quad, a fan, a grid.
#pragma once

#include <cmath>
#include <vector>

#include "reference/generate/generate.hpp"
#include "reference/io/convert.hpp"
#include "reference/mesh/mesh.hpp"

namespace revmesh::fixtures {

template <int D>
Mesh<D> make(std::vector<Point<D>> pts, std::vector<Simplex<D>> els) {
  auto mat = pts;
  return Mesh<D>::from_soup(std::move(pts), std::move(mat), std::move(els));
}

// Unit square cut along the diagonal 0-2: triangles (0,1,2) and (0,2,3).
inline Mesh<2> quad() {
  return make<2>({{0, 0}, {1, 0}, {1, 1}, {0, 1}}, {{0, 1, 2}, {0, 2, 3}});
}

// Vertex 0 at the origin surrounded by n triangles to a regular n-gon of radius 1.
inline Mesh<2> fan(int n) {
  std::vector<Point<2>> pts = {{0, 0}};
  std::vector<Simplex<2>> els;
  for (int k = 0; k < n; ++k) {
    const double a = 2 * M_PI * k / n;
    pts.push_back({std::cos(a), std::sin(a)});
    els.push_back({0, 1 + k, 1 + (k + 1) % n});
  }
  return make<2>(pts, els);
}

inline Mesh<2> grid2(int nx, int ny) {
  RectOptions o;
  o.size = {1.0 * nx, 1.0 * ny};
  o.h = 1.0;
  return to_mesh<2>(generate_rect(o));
}

inline Mesh<3> grid3(int nx, int ny, int nz) {
  BoxOptions o;
  o.size = {1.0 * nx, 1.0 * ny, 1.0 * nz};
  o.h = 1.0;
  return to_mesh<3>(generate_box(o));
}

// The canonical tetrahedron (0,0,0),(1,0,0),(0,1,0),(0,0,1).
inline Mesh<3> one_tet() {
  return make<3>({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, {{0, 1, 2, 3}});
}

// Two tetrahedra on the face (0,1,2): apexes 3 above and 4 below.
inline Mesh<3> two_on_face() {
  return make<3>({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0.2, 0.2, 1}, {0.3, 0.3, -1}},
                 {{0, 1, 2, 3}, {0, 2, 1, 4}});
}

// n tetrahedra around the edge (0,1) along z, ring vertices 2..n+1 on a circle.
inline Mesh<3> around_edge(int n) {
  std::vector<Point<3>> pts = {{0, 0, -1}, {0, 0, 1}};
  std::vector<Simplex<3>> els;
  for (int k = 0; k < n; ++k) {
    const double a = 2 * M_PI * k / n;
    pts.push_back({std::cos(a), std::sin(a), 0});
  }
  for (int k = 0; k < n; ++k) els.push_back({0, 1, 2 + k, 2 + (k + 1) % n});
  // Fix orientation with the sign of the first one (the ring is counter-clockwise).
  return make<3>(pts, els);
}

// A sliver: four nearly coplanar points, well spread (tiny volume, no short edge).
inline Mesh<3> sliver() {
  return make<3>({{0, 0, 0}, {1, 1, 0}, {1, 0, 0.01}, {0, 1, 0.01}}, {{0, 2, 1, 3}});
}
// A needle: one very short edge far from the others... here one long thin spike.
inline Mesh<3> needle() {
  return make<3>({{0, 0, 0}, {0.01, 0, 0}, {0, 0.01, 0}, {0, 0, 10}}, {{0, 1, 2, 3}});
}
// A cap: one vertex very close to the opposite face's interior.
inline Mesh<3> cap() {
  return make<3>({{0, 0, 0}, {1, 0, 0}, {0.5, 1, 0}, {0.5, 0.3, 0.01}}, {{0, 1, 2, 3}});
}

}  // namespace revmesh::fixtures
