// Medit .mesh files (ASCII): MeshVersionFormatted, Dimension, Vertices, Triangles,
// Tetrahedra, End. Keywords are case-insensitive, '#' starts a comment, other element
// kinds are skipped.
#include <algorithm>
#include <limits>

#include "reference/io/io_common.hpp"

namespace revmesh::io::detail {

namespace {

constexpr std::int64_t kMaxCount = std::numeric_limits<std::int32_t>::max();

// Values per entry of the sections we skip; -1 means "dim values", 0 unknown.
int skip_width(std::string_view kw, int dim) {
  struct Entry {
    const char* name;
    int width;
  };
  static const Entry table[] = {
      {"Edges", 3},
      {"Quadrilaterals", 5},
      {"Prisms", 7},
      {"Pyramids", 6},
      {"Hexahedra", 9},
      {"Corners", 1},
      {"Ridges", 1},
      {"RequiredVertices", 1},
      {"RequiredEdges", 1},
      {"RequiredTriangles", 1},
      {"RequiredQuadrilaterals", 1},
      {"RequiredTetrahedra", 1},
      {"Normals", -1},
      {"Tangents", -1},
      {"NormalAtVertices", 2},
      {"NormalAtTriangleVertices", 3},
      {"NormalAtQuadrilateralVertices", 3},
      {"TangentAtEdges", 3},
      {"TangentAtVertices", 2},
      {"EdgesP2", 4},
      {"TrianglesP2", 7},
      {"TetrahedraP2", 11},
  };
  for (const Entry& e : table)
    if (iequals(kw, e.name)) return e.width < 0 ? dim : e.width;
  return 0;
}

}  // namespace

RawMesh read_medit(const std::string& file, const std::string& buf) {
  Scanner sc(buf, file, '#');
  if (!sc.next_line()) fail_line(file, 1, "empty file");
  std::string_view first = sc.token();
  if (!iequals(first, "MeshVersionFormatted"))
    sc.fail("not a Medit file: expected MeshVersionFormatted, found '" + printable(first) + "'");
  sc.any_integer(1, 4, "version");
  int dim = 0;
  bool have_vertices = false, ended = false;
  std::vector<double> xyz;
  std::vector<std::int32_t> tris, tets;
  CellNames names;  // Medit numbers each kind of element from 1, in file order
  std::int64_t nv = 0;
  while (!ended) {
    if (!sc.has_token() && !sc.next_line()) sc.fail("unexpected end of file, expected End");
    std::string_view kw = sc.token();
    if (iequals(kw, "End")) {
      ended = true;
    } else if (iequals(kw, "Dimension")) {
      if (dim) sc.fail("repeated Dimension");
      dim = static_cast<int>(sc.any_integer(2, 3, "dimension"));
    } else if (iequals(kw, "Vertices")) {
      if (!dim) sc.fail("Vertices before Dimension");
      if (have_vertices) sc.fail("repeated Vertices section");
      nv = sc.any_integer(0, kMaxCount, "vertex count");
      xyz.reserve(3 * reserve_cap(nv, sc.remaining_bytes() / 8));
      for (std::int64_t i = 0; i < nv; ++i) {
        for (int k = 0; k < dim; ++k) xyz.push_back(sc.any_real());
        if (dim == 2) xyz.push_back(0.0);
        sc.any_integer(std::numeric_limits<std::int64_t>::min(),
                       std::numeric_limits<std::int64_t>::max(), "vertex reference");
      }
      have_vertices = true;
    } else if (iequals(kw, "Triangles") || iequals(kw, "Tetrahedra")) {
      const bool tet = iequals(kw, "Tetrahedra");
      const int k = tet ? 4 : 3;
      if (!have_vertices) sc.fail(std::string(kw) + " before Vertices");
      if (tet && dim == 2) sc.fail("Tetrahedra in a 2D mesh");
      std::vector<std::int32_t>& out = tet ? tets : tris;
      std::int64_t n = sc.any_integer(0, kMaxCount, "element count");
      out.reserve(out.size() + k * reserve_cap(n, sc.remaining_bytes() / 8));
      for (std::int64_t i = 0; i < n; ++i) {
        for (int j = 0; j < k; ++j) {
          std::string_view t = sc.any_token("vertex id");
          std::int64_t id = 0;
          if (parse_int64(t, id) != NumStatus::ok || id < 1 || id > nv)
            sc.fail(std::string(kw) + " element " + std::to_string(i + 1) + ": vertex id '" +
                    printable(t) + "' out of range [1, " + std::to_string(nv) + "]");
          out.push_back(static_cast<std::int32_t>(id - 1));
        }
        (tet ? names.tets : names.tris).push_back(static_cast<std::int64_t>(out.size() / k));
        sc.any_integer(std::numeric_limits<std::int64_t>::min(),
                       std::numeric_limits<std::int64_t>::max(), "element reference");
      }
      if (tris.size() / 3 + tets.size() / 4 > static_cast<std::size_t>(kMaxCount))
        sc.fail("too many elements");
    } else {
      int w = skip_width(kw, dim ? dim : 3);
      if (w == 0) sc.fail("unknown keyword '" + printable(kw) + "'");
      std::int64_t n = sc.any_integer(0, kMaxCount, "entry count");
      for (std::int64_t i = 0; i < n * w; ++i) sc.any_token();
    }
  }
  if (!have_vertices) fail_file(file, "no Vertices section");
  return finish_mesh(file, std::move(xyz), {}, std::move(tris), std::move(tets), std::move(names));
}

// Streamed into `out`: a file sink writes each chunk out as it fills.
void write_medit(const RawMesh& m, TextSink& out) {
  const std::size_t nv = m.num_vertices(), nc = m.num_cells();
  const int d = m.dim, k = m.dim + 1;
  std::string& s = out.buf;
  s.reserve(std::min<std::size_t>(64 + nv * 70 + nc * 40, 2 * TextSink::kChunk));
  s += "MeshVersionFormatted 2\n\nDimension ";
  append_int(s, d);
  s += "\n\nVertices\n";
  append_int(s, static_cast<std::int64_t>(nv));
  s += '\n';
  for (std::size_t i = 0; i < nv; ++i) {
    for (int j = 0; j < d; ++j) {
      append_double(s, m.world[d * i + j]);
      s += ' ';
    }
    s += "0\n";
    out.maybe_drain();
  }
  s += d == 3 ? "\nTetrahedra\n" : "\nTriangles\n";
  append_int(s, static_cast<std::int64_t>(nc));
  s += '\n';
  for (std::size_t c = 0; c < nc; ++c) {
    for (int j = 0; j < k; ++j) {
      append_int(s, m.cells[k * c + j] + 1);
      s += ' ';
    }
    s += "1\n";
    out.maybe_drain();
  }
  s += "\nEnd\n";
}

}  // namespace revmesh::io::detail
