#include "reference/generate/generate.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "predicates/predicates.hpp"
#include "reference/mesh/types.hpp"

namespace revmesh {

namespace {
int cells_along(double size, double h) {
  if (!(size > 0) || !(h > 0) || !std::isfinite(size) || !std::isfinite(h))
    throw std::invalid_argument("size and h must be positive and finite");
  const double n = std::round(size / h);
  if (n > 1e6) throw std::invalid_argument("too many cells: size / h exceeds 1e6");
  // The coordinates are size * i / n, i up to n: size * n must be a double.
  if (!std::isfinite(size * std::max(1.0, n)))
    throw std::invalid_argument("size too large: its coordinates would overflow");
  return std::max(1, static_cast<int>(n));
}

// A mesh larger than a Mesh holds is refused before anything is built: beyond it the
// vertex numbering below would overflow.
void check_size(int dim, std::int64_t vertices, std::int64_t elements) {
  const std::string why = mesh_size_error(dim, vertices, elements);
  if (!why.empty()) throw std::invalid_argument(why + "; use a larger h");
}
}  // namespace

io::RawMesh generate_rect(const RectOptions& o) {
  const int nx = cells_along(o.size[0], o.h), ny = cells_along(o.size[1], o.h);
  check_size(2, std::int64_t{nx + 1} * (ny + 1), std::int64_t{2} * nx * ny);
  io::RawMesh raw;
  raw.dim = 2;
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) {
      raw.world.push_back(o.size[0] * i / nx);
      raw.world.push_back(o.size[1] * j / ny);
    }
  auto id = [&](int i, int j) { return j * (nx + 1) + i; };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const int a = id(i, j), b = id(i + 1, j), c = id(i + 1, j + 1), d = id(i, j + 1);
      const bool up = !o.alternate || (i + j) % 2 == 0;  // diagonal a-c, else b-d
      const int t[2][3] = {{a, b, c}, {a, c, d}};
      const int u[2][3] = {{a, b, d}, {b, c, d}};
      for (const auto& tri : (up ? t : u)) raw.cells.insert(raw.cells.end(), tri, tri + 3);
    }
  return raw;
}

io::RawMesh generate_box(const BoxOptions& o) {
  const int n[3] = {cells_along(o.size[0], o.h), cells_along(o.size[1], o.h),
                    cells_along(o.size[2], o.h)};
  check_size(3, std::int64_t{n[0] + 1} * (n[1] + 1) * (n[2] + 1),
             std::int64_t{6} * n[0] * n[1] * n[2]);
  io::RawMesh raw;
  raw.dim = 3;
  for (int k = 0; k <= n[2]; ++k)
    for (int j = 0; j <= n[1]; ++j)
      for (int i = 0; i <= n[0]; ++i) {
        raw.world.push_back(o.size[0] * i / n[0]);
        raw.world.push_back(o.size[1] * j / n[1]);
        raw.world.push_back(o.size[2] * k / n[2]);
      }
  auto id = [&](int i, int j, int k) { return (k * (n[1] + 1) + j) * (n[0] + 1) + i; };
  // The six Kuhn tetrahedra: walk from corner (0,0,0) to (1,1,1) one axis at a time,
  // in each of the 3! orders.
  const int orders[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  for (int k = 0; k < n[2]; ++k)
    for (int j = 0; j < n[1]; ++j)
      for (int i = 0; i < n[0]; ++i)
        for (const auto& ord : orders) {
          int c[3] = {i, j, k};
          int tet[4];
          tet[0] = id(c[0], c[1], c[2]);
          for (int s = 0; s < 3; ++s) {
            ++c[ord[s]];
            tet[s + 1] = id(c[0], c[1], c[2]);
          }
          const double* p[4];
          for (int s = 0; s < 4; ++s) p[s] = &raw.world[3 * tet[s]];
          if (pred::orient3d(p[0], p[1], p[2], p[3]) < 0) std::swap(tet[2], tet[3]);
          raw.cells.insert(raw.cells.end(), tet, tet + 4);
        }
  return raw;
}

}  // namespace revmesh
