// Test helper for scripts/interop_io.sh: exercises the revmesh mesh-file readers and writers.
//   io_tool dump FILE                  prints "dim nv nc", then one line per vertex (world
//                                      coordinates, shortest round-trip), then per cell ids
//   io_tool convert IN OUT [ascii|base64|base64_zlib|msh22|msh41]
//   io_tool sample DIM OUT [encoding]  writes a small mesh with awkward coordinates
//   io_tool grid DIM N OUT [encoding]  writes a valid N^DIM structured mesh
//   io_tool time FILE                  reads FILE and prints the seconds it took
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>

#include "reference/io/io.hpp"

using namespace revmesh::io;

static WriteOptions options(int argc, char** argv, int i) {
  WriteOptions o;
  for (; i < argc; ++i) {
    std::string a = argv[i];
    if (a == "ascii")
      o.vtu = VtuEncoding::ascii;
    else if (a == "base64")
      o.vtu = VtuEncoding::base64;
    else if (a == "base64_zlib")
      o.vtu = VtuEncoding::base64_zlib;
    else if (a == "msh22")
      o.msh = MshVersion::v22;
    else if (a == "msh41")
      o.msh = MshVersion::v41;
    else
      throw IoError("unknown option " + a);
  }
  return o;
}

static RawMesh sample(int dim) {
  // A strip of cells with awkward but valid coordinates.
  const double vals[] = {0.1, 1 / 3., 1e-300, -0.0, 5e-324, 1.7976931348623157e308, -2.5, 7.0};
  RawMesh m;
  m.dim = dim;
  const int n = 12;
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < dim; ++k)
      m.world.push_back(k == 0 && i > 0 ? vals[(i * dim + k) % 8] + i : vals[(i * dim + k) % 8]);
  for (int i = 0; i + dim < n; ++i)
    for (int k = 0; k <= dim; ++k) m.cells.push_back(i + k);
  for (std::size_t i = 0; i < m.world.size(); ++i) m.material.push_back(m.world[i] * 0.5);
  m.cell_fields.push_back({"quality", 1, {}});
  for (std::size_t c = 0; c < m.num_cells(); ++c) m.cell_fields[0].values.push_back(1.0 / (c + 1));
  return m;
}

// A valid structured mesh of [0,n/3]^dim, positively oriented cells (Kuhn subdivision).
static RawMesh grid(int dim, int n) {
  RawMesh m;
  m.dim = dim;
  const int p = n + 1;
  auto id = [&](int i, int j, int k) { return (k * p + j) * p + i; };
  for (int k = 0; k < (dim == 3 ? p : 1); ++k)
    for (int j = 0; j < p; ++j)
      for (int i = 0; i < p; ++i) {
        m.world.push_back(i / 3.);
        m.world.push_back(j / 3. + 0.1);
        if (dim == 3) m.world.push_back(k * 0.1);
        m.material.push_back(i / 3.);
        m.material.push_back(j / 3. + 0.1);
        if (dim == 3) m.material.push_back(k * 0.1);
      }
  auto orient = [&](int* c) {
    const double* w = m.world.data();
    double a[3][3];
    for (int r = 0; r < dim; ++r)
      for (int q = 0; q < dim; ++q) a[r][q] = w[c[r + 1] * dim + q] - w[c[0] * dim + q];
    double det = dim == 2 ? a[0][0] * a[1][1] - a[0][1] * a[1][0]
                          : a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) -
                                a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0]) +
                                a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]);
    if (det < 0) std::swap(c[0], c[1]);
    for (int r = 0; r <= dim; ++r) m.cells.push_back(c[r]);
  };
  for (int k = 0; k < (dim == 3 ? n : 1); ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        if (dim == 2) {
          int a[3] = {id(i, j, 0), id(i + 1, j, 0), id(i + 1, j + 1, 0)};
          int b[3] = {id(i, j, 0), id(i + 1, j + 1, 0), id(i, j + 1, 0)};
          orient(a);
          orient(b);
          continue;
        }
        int perm[3] = {0, 1, 2};
        do {
          int c[4], x[3] = {i, j, k};
          c[0] = id(x[0], x[1], x[2]);
          for (int s = 0; s < 3; ++s) {
            ++x[perm[s]];
            c[s + 1] = id(x[0], x[1], x[2]);
          }
          orient(c);
        } while (std::next_permutation(perm, perm + 3));
      }
  return m;
}

int main(int argc, char** argv) {
  try {
    if (argc < 3) throw IoError("usage: io_tool dump|convert|sample|time ...");
    std::string cmd = argv[1];
    if (cmd == "dump") {
      RawMesh m = read_mesh(argv[2]);
      std::printf("%d %zu %zu %d\n", m.dim, m.num_vertices(), m.num_cells(),
                  m.material.empty() ? 0 : 1);
      for (std::size_t i = 0; i < m.num_vertices(); ++i) {
        for (int k = 0; k < m.dim; ++k)
          std::printf("%s%s", k ? " " : "", format_double(m.world[m.dim * i + k]).c_str());
        std::printf("\n");
      }
      for (std::size_t c = 0; c < m.num_cells(); ++c) {
        for (int k = 0; k <= m.dim; ++k)
          std::printf("%s%d", k ? " " : "", m.cells[(m.dim + 1) * c + k]);
        std::printf("\n");
      }
    } else if (cmd == "convert" && argc >= 4) {
      write_mesh(argv[3], read_mesh(argv[2]), options(argc, argv, 4));
    } else if (cmd == "sample" && argc >= 4) {
      write_mesh(argv[3], sample(std::atoi(argv[2])), options(argc, argv, 4));
    } else if (cmd == "grid" && argc >= 5) {
      write_mesh(argv[4], grid(std::atoi(argv[2]), std::atoi(argv[3])), options(argc, argv, 5));
    } else if (cmd == "time") {
      auto t0 = std::chrono::steady_clock::now();
      RawMesh m = read_mesh(argv[2]);
      double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      std::printf("%zu vertices %zu cells %.3f s\n", m.num_vertices(), m.num_cells(), s);
    } else {
      throw IoError("bad arguments");
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
  return 0;
}
