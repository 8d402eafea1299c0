// Mesh file reading and writing: round trips, third-party files, malformed input, atomicity.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "reference/generate/generate.hpp"
#include "reference/io/io.hpp"
#include "reference/io/io_common.hpp"  // TextSink::kChunk

#ifndef REVMESH_SOURCE_DIR
#define REVMESH_SOURCE_DIR "."
#endif

namespace fs = std::filesystem;
using namespace revmesh::io;

namespace {

class TmpDir {
 public:
  TmpDir() {
    static int counter = 0;
    path_ = fs::temp_directory_path() /
            ("revmesh_test_io_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TmpDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  std::string file(const std::string& name) const { return (path_ / name).string(); }
  std::string write(const std::string& name, const std::string& content) const {
    std::string p = file(name);
    std::ofstream(p, std::ios::binary) << content;
    return p;
  }
  std::size_t entries() const {
    return static_cast<std::size_t>(std::distance(fs::directory_iterator(path_), {}));
  }

 private:
  fs::path path_;
};

std::string slurp(const std::string& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() &&
         (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
}

// A strip of cells with awkward coordinates; validity does not matter to the files.
RawMesh tricky(int dim, bool with_material = true) {
  const double vals[] = {0.1,  1 / 3.,     1e-300,  -0.0,      5e-324, 1.7976931348623157e308,
                         -2.5, 123456.789, -1e-310, 2.0 / 3.0, 1e22,   0.0};
  RawMesh m;
  m.dim = dim;
  const int n = 14;
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < dim; ++k) m.world.push_back(vals[(i * dim + k) % 12]);
  for (int i = 0; i + dim < n; ++i)
    for (int k = 0; k <= dim; ++k) m.cells.push_back(i + (k * 5 + i) % (dim + 1));
  if (with_material)
    for (std::size_t i = 0; i < m.world.size(); ++i)
      m.material.push_back(vals[(i + 5) % 12] * (i % 2 ? -1 : 1));
  return m;
}

void expect_same(const RawMesh& a, const RawMesh& b, bool material) {
  EXPECT_EQ(a.dim, b.dim);
  EXPECT_TRUE(same_bits(a.world, b.world));
  EXPECT_EQ(a.cells, b.cells);
  if (material) {
    EXPECT_TRUE(same_bits(a.material, b.material));
  }
}

// Expects read_mesh(path) to throw IoError with a one-line message that starts with path
// and contains want.
void expect_error(const std::string& path, const std::string& want) {
  try {
    read_mesh(path);
    ADD_FAILURE() << path << ": no error, expected '" << want << "'";
  } catch (const IoError& e) {
    std::string msg = e.what();
    EXPECT_EQ(msg.rfind(path, 0), 0u) << msg;
    EXPECT_NE(msg.find(want), std::string::npos) << "message: " << msg << "\nwanted: " << want;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
  }
}

const char* kB64 = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
std::string base64(const std::string& s) {
  std::string out;
  std::size_t i = 0;
  auto u = [&](std::size_t k) { return static_cast<unsigned>(static_cast<unsigned char>(s[k])); };
  for (; i + 3 <= s.size(); i += 3) {
    unsigned w = (u(i) << 16) | (u(i + 1) << 8) | u(i + 2);
    for (int k = 3; k >= 0; --k) out += kB64[(w >> (6 * k)) & 63];
  }
  if (s.size() - i == 1) {
    unsigned w = u(i) << 16;
    out += kB64[(w >> 18) & 63];
    out += kB64[(w >> 12) & 63];
    out += "==";
  } else if (s.size() - i == 2) {
    unsigned w = (u(i) << 16) | (u(i + 1) << 8);
    out += kB64[(w >> 18) & 63];
    out += kB64[(w >> 12) & 63];
    out += kB64[(w >> 6) & 63];
    out += '=';
  }
  return out;
}

template <class T>
std::string bytes_of(const std::vector<T>& v) {
  return std::string(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
}

}  // namespace

// ---------------------------------------------------------------------------------------------

TEST(FormatDouble, ShortestRoundTrip) {
  EXPECT_EQ(format_double(1.0), "1");
  EXPECT_EQ(format_double(0.1), "0.1");
  EXPECT_EQ(format_double(-2.5e-300), "-2.5e-300");
  EXPECT_EQ(format_double(-0.0), "-0");
  EXPECT_EQ(format_double(5e-324), "5e-324");
  EXPECT_EQ(format_double(1.7976931348623157e308), "1.7976931348623157e+308");
  std::mt19937_64 rng(42);
  for (int i = 0; i < 20000; ++i) {
    std::uint64_t bits = rng();
    double x;
    std::memcpy(&x, &bits, 8);
    if (!std::isfinite(x)) continue;
    std::string s = format_double(x);
    double y = std::strtod(s.c_str(), nullptr);
    ASSERT_EQ(std::memcmp(&x, &y, 8), 0) << s;
  }
}

struct Case {
  const char* ext;
  WriteOptions opt;
  bool material;
  const char* name;
};

class RoundTrip : public ::testing::TestWithParam<std::tuple<Case, int>> {};

TEST_P(RoundTrip, BitIdentical) {
  const Case& c = std::get<0>(GetParam());
  const int dim = std::get<1>(GetParam());
  TmpDir dir;
  RawMesh m = tricky(dim);
  m.cell_fields.push_back({"quality", 1, std::vector<double>(m.num_cells(), 0.25)});
  std::string p = dir.file(std::string("m.") + c.ext);
  write_mesh(p, m, c.opt);
  RawMesh r = read_mesh(p);
  expect_same(m, r, c.material);
  if (!c.material) {
    EXPECT_TRUE(r.material.empty());
  }
  // Deterministic: the same mesh gives the same bytes; re-writing what was read too.
  std::string first = slurp(p);
  std::string p2 = dir.file(std::string("n.") + c.ext);
  write_mesh(p2, m, c.opt);
  EXPECT_EQ(first, slurp(p2));
  RawMesh again = m;
  if (!c.material) again.material.clear();
  r.cell_fields = m.cell_fields;
  write_mesh(p2, r, c.opt);
  std::string p3 = dir.file(std::string("o.") + c.ext);
  write_mesh(p3, again, c.opt);
  EXPECT_EQ(slurp(p3), slurp(p2));
  EXPECT_EQ(dir.entries(), 3u);  // no temporary files left behind
  // Without material the readers give none.
  RawMesh bare = tricky(dim, false);
  write_mesh(p, bare, c.opt);
  RawMesh rb = read_mesh(p);
  expect_same(bare, rb, true);
}

WriteOptions vtu(VtuEncoding e) {
  WriteOptions o;
  o.vtu = e;
  return o;
}
WriteOptions msh(MshVersion v) {
  WriteOptions o;
  o.msh = v;
  return o;
}

INSTANTIATE_TEST_SUITE_P(
    AllFormats, RoundTrip,
    ::testing::Combine(::testing::Values(Case{"vtu", vtu(VtuEncoding::ascii), true, "vtu_ascii"},
                                         Case{"vtu", vtu(VtuEncoding::base64), true, "vtu_b64"},
                                         Case{"vtu", vtu(VtuEncoding::base64_zlib), true,
                                              "vtu_zlib"},
                                         Case{"msh", msh(MshVersion::v41), true, "msh41"},
                                         Case{"msh", msh(MshVersion::v22), true, "msh22"},
                                         Case{"mesh", {}, false, "medit"}),
                       ::testing::Values(2, 3)),
    [](const auto& info) {
      return std::string(std::get<0>(info.param).name) + "_" +
             std::to_string(std::get<1>(info.param)) + "d";
    });

TEST(RoundTrip, LargerZlibMeshSpansSeveralBlocks) {
  TmpDir dir;
  RawMesh m;
  m.dim = 3;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int i = 0; i < 20001; ++i) m.world.push_back(u(rng));
  for (int i = 0; i + 3 < 6666; ++i)
    for (int k = 0; k < 4; ++k) m.cells.push_back(i + k);
  m.material = m.world;
  for (VtuEncoding e : {VtuEncoding::base64_zlib, VtuEncoding::base64, VtuEncoding::ascii}) {
    write_mesh(dir.file("big.vtu"), m, vtu(e));
    expect_same(m, read_mesh(dir.file("big.vtu")), true);
  }
}

// ---------------------------------------------------------------------------------------------
// Hand-written files

TEST(ReadMsh, V22TwoDimensionalWithSkippedElements) {
  TmpDir dir;
  std::string p = dir.write("a.msh", R"($MeshFormat
2.2 0 8
$EndMeshFormat
$PhysicalNames
1
2 1 "domain"
$EndPhysicalNames
$Nodes
4
10 0 0 0
20 1 0 0
40 1 1 0
30 0 1 0
$EndNodes
$Elements
4
1 15 2 0 1 10
2 1 2 0 1 10 20
3 2 2 1 1 10 20 40
4 2 3 1 1 0 10 40 30
$EndElements
)");
  RawMesh m = read_mesh(p);
  EXPECT_EQ(m.dim, 2);
  EXPECT_EQ(m.world, (std::vector<double>{0, 0, 1, 0, 1, 1, 0, 1}));
  EXPECT_EQ(m.cells, (std::vector<std::int32_t>{0, 1, 2, 0, 2, 3}));
  EXPECT_TRUE(m.material.empty());
}

const char* kMsh41 = R"($MeshFormat
4.1 0 8
$EndMeshFormat
$Entities
0 0 1 1
1 0 0 0 1 1 1 0 0
1 0 0 0 1 1 1 0 1 1
$EndEntities
$Nodes
2 5 3 11
2 1 1 2
3
5
0 0 0 0.1 0.2
1 0 0 0.3 0.4
3 1 0 3
7
9
11
0 1 0
0 0 1
1 1 1
$EndNodes
$Elements
2 3 1 3
2 1 2 1
1 3 5 7
3 1 4 2
2 3 5 7 9
3 5 7 9 11
$EndElements
)";

TEST(ReadMsh, V41BlocksSparseTagsParametricNodes) {
  TmpDir dir;
  RawMesh m = read_mesh(dir.write("b.msh", kMsh41));
  EXPECT_EQ(m.dim, 3);
  EXPECT_EQ(m.world, (std::vector<double>{0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 1, 1, 1}));
  EXPECT_EQ(m.cells, (std::vector<std::int32_t>{0, 1, 2, 3, 1, 2, 3, 4}));
}

TEST(ReadMsh, HugeSparseTags) {
  TmpDir dir;
  RawMesh m = read_mesh(dir.write("c.msh", R"($MeshFormat
2.2 0 8
$EndMeshFormat
$Nodes
3
9000000000000 0 0 0
5 1 0 0
77777777777 0 1 0
$EndNodes
$Elements
1
1 2 0 77777777777 5 9000000000000
$EndElements
)"));
  EXPECT_EQ(m.cells, (std::vector<std::int32_t>{2, 1, 0}));
}

TEST(ReadMedit, ThreeDimensionalCaseInsensitiveWithComments) {
  TmpDir dir;
  RawMesh m = read_mesh(dir.write("a.mesh", R"(# a comment
MeshVersionFormatted 2
dimension
3
# vertices follow
VERTICES
4
0 0 0 1
1 0 0 1   # trailing comment
0 1 0 1
0 0 1 2
Edges
1
1 2 0
Triangles
1
1 2 3 0
Tetrahedra 1
1 2 3 4 7
Corners 1 1
end
)"));
  EXPECT_EQ(m.dim, 3);
  EXPECT_EQ(m.world, (std::vector<double>{0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1}));
  EXPECT_EQ(m.cells, (std::vector<std::int32_t>{0, 1, 2, 3}));
}

TEST(ReadMedit, TwoDimensional) {
  TmpDir dir;
  RawMesh m = read_mesh(dir.write("b.mesh",
                                  "MeshVersionFormatted 1\nDimension 2\nVertices\n3\n0 0 0\n"
                                  "1 0 0\n0 1 0\nTriangles\n1\n1 2 3 0\nEnd\n"));
  EXPECT_EQ(m.dim, 2);
  EXPECT_EQ(m.world, (std::vector<double>{0, 0, 1, 0, 0, 1}));
  EXPECT_EQ(m.cells, (std::vector<std::int32_t>{0, 1, 2}));
}

TEST(ReadTetgen, ZeroBasedWithAttributesAndMarkers) {
  TmpDir dir;
  dir.write("box.node",
            "# node file\n4 3 1 1\n0 0 0 0 5.0 1\n1 1 0 0 5.0 1\n2 0 1 0 5.0 0\n"
            "3 0 0 1 5.0 0   # trailing comment\n");
  dir.write("box.ele", "1 4 1\n0 0 1 2 3 1.0\n# Generated by tetgen\n");
  for (const char* name : {"box.node", "box.ele"}) {
    RawMesh m = read_mesh(dir.file(name));
    EXPECT_EQ(m.dim, 3);
    EXPECT_EQ(m.world, (std::vector<double>{0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1}));
    EXPECT_EQ(m.cells, (std::vector<std::int32_t>{0, 1, 2, 3}));
  }
}

TEST(ReadTetgen, OneBasedTwoDimensionalAndQuadraticTets) {
  TmpDir dir;
  dir.write("t.node", "3 2 0 0\n1 0 0\n2 1 0\n3 0 1\n");
  dir.write("t.ele", "1 3 0\n1 1 2 3\n");
  RawMesh m = read_mesh(dir.file("t.node"));
  EXPECT_EQ(m.dim, 2);
  EXPECT_EQ(m.cells, (std::vector<std::int32_t>{0, 1, 2}));
  std::string node = "10 3\n";
  for (int i = 1; i <= 10; ++i) node += std::to_string(i) + " " + std::to_string(i) + " 0 0\n";
  dir.write("q.node", node);
  dir.write("q.ele", "1 10\n1 4 3 2 1 5 6 7 8 9 10\n");
  EXPECT_THROW(read_mesh(dir.file("q.node")), IoError);  // node header needs 4 values
  node = "10 3 0 0\n";
  for (int i = 1; i <= 10; ++i) node += std::to_string(i) + " " + std::to_string(i) + " 0 0\n";
  dir.write("q.node", node);
  m = read_mesh(dir.file("q.ele"));
  EXPECT_EQ(m.cells, (std::vector<std::int32_t>{3, 2, 1, 0}));
}

const char* kVtuAscii = R"(<?xml version="1.0"?>
<!-- hand written <Piece> -->
<VTKFile type="UnstructuredGrid" version="0.1" byte_order="LittleEndian">
  <UnstructuredGrid>
    <Piece NumberOfPoints="4" NumberOfCells="3">
      <PointData Scalars="material">
        <DataArray type="Float64" Name="material" NumberOfComponents="3" format="ascii">
          0 0 0  2 0 0  0 2 0  0 0 2.5e-1
        </DataArray>
        <DataArray type="Float32" Name="other" format="ascii">1 2 nan 4</DataArray>
      </PointData>
      <Points>
        <DataArray type='Float32' NumberOfComponents="3" format="ascii" RangeMin="0">
          <InformationKey name="L2_NORM_RANGE" location="vtkDataArray" length="2">
            <Value index="0">0</Value>
          </InformationKey>
          0 0 0 1 0 0 0 0.5 0 0 0 1
        </DataArray>
      </Points>
      <Cells>
        <DataArray type="Int32" Name="connectivity" format="ascii">0 0 1 0 1 2 3</DataArray>
        <DataArray type="Int32" Name="offsets" format="ascii">1 3 7</DataArray>
        <DataArray type="UInt8" Name="types" format="ascii">1 3 10</DataArray>
      </Cells>
    </Piece>
  </UnstructuredGrid>
</VTKFile>
)";

// Binary .msh (gmsh -bin and meshio) and legacy .vtk (gmsh, meshio 4.2 and 5.1, ASCII and
// binary) of the same two meshes. gmsh's binary files hold its doubles, which its ASCII
// files print with 16 digits (not always enough to round-trip); meshio wrote what it read
// from the ASCII .msh. So each group agrees bit for bit, and the groups to 1e-15.
TEST(ReadBinaryAndLegacy, AgreeWithTheAsciiMsh) {
  const std::string corpus = std::string(REVMESH_SOURCE_DIR) + "/fuzz/corpus/";
  for (const std::string s : {"box", "rect"}) {
    SCOPED_TRACE(s);
    const RawMesh ascii = read_mesh(corpus + "msh/gmsh_" + s + "_41.msh");
    ASSERT_EQ(ascii.dim, s == "box" ? 3 : 2);
    EXPECT_TRUE(ascii.material.empty());
    const RawMesh binary = read_mesh(corpus + "msh/gmsh_" + s + "_bin41.msh");
    EXPECT_EQ(binary.cells, ascii.cells);
    ASSERT_EQ(binary.world.size(), ascii.world.size());
    for (std::size_t i = 0; i < ascii.world.size(); ++i)
      EXPECT_NEAR(binary.world[i], ascii.world[i], 1e-15);
    for (const std::string& f : {"msh/gmsh_" + s + "_bin22.msh", "vtk/gmsh_" + s + "_bin.vtk"}) {
      SCOPED_TRACE(f);
      expect_same(binary, read_mesh(corpus + f), false);
    }
    for (const std::string& f :
         {"vtk/gmsh_" + s + "_ascii.vtk", "msh/meshio_" + s + "_bin41.msh",
          "msh/meshio_" + s + "_bin22.msh", "vtk/meshio_" + s + "_42_ascii.vtk",
          "vtk/meshio_" + s + "_42_bin.vtk", "vtk/meshio_" + s + "_51_ascii.vtk",
          "vtk/meshio_" + s + "_51_bin.vtk"}) {
      SCOPED_TRACE(f);
      const RawMesh r = read_mesh(corpus + f);
      expect_same(ascii, r, false);
      if (f.find("meshio") == std::string::npos) {
        EXPECT_TRUE(r.material.empty());
        continue;
      }
      // meshio's files carry material = 0.5 x + 0.25 (0 for z in 2D), computed in doubles.
      ASSERT_EQ(r.material.size(), r.world.size());
      for (std::size_t i = 0; i < r.world.size(); ++i)
        EXPECT_EQ(r.material[i], r.world[i] * 0.5 + 0.25);
    }
    // The element names are the files' own: gmsh tags (after the skipped lines and
    // triangles), 0-based cell indices in .vtk.
    const RawMesh gm = read_mesh(corpus + "msh/gmsh_" + s + "_bin41.msh");
    ASSERT_EQ(gm.cell_names.size(), gm.num_cells());
    EXPECT_GT(gm.cell_names.front(), 1);
    EXPECT_EQ(gm.cell_names, ascii.cell_names);
    const RawMesh gv = read_mesh(corpus + "vtk/gmsh_" + s + "_ascii.vtk");
    EXPECT_GT(gv.cell_names.front(), 0);
    const RawMesh mv = read_mesh(corpus + "vtk/meshio_" + s + "_51_bin.vtk");
    EXPECT_EQ(mv.cell_names.front(), 0);
  }
}

TEST(ReadVtu, AsciiHandWritten) {
  TmpDir dir;
  RawMesh m = read_mesh(dir.write("a.vtu", kVtuAscii));
  EXPECT_EQ(m.dim, 3);
  EXPECT_EQ(m.world, (std::vector<double>{0, 0, 0, 1, 0, 0, 0, 0.5, 0, 0, 0, 1}));
  EXPECT_EQ(m.cells, (std::vector<std::int32_t>{0, 1, 2, 3}));
  EXPECT_EQ(m.material, (std::vector<double>{0, 0, 0, 2, 0, 0, 0, 2, 0, 0, 0, 0.25}));
  // The vertex and the line are skipped: the tet keeps its name, cell 2 of the file.
  EXPECT_EQ(m.cell_names, (std::vector<std::int64_t>{2}));
}

// The connectivity is judged as it is decoded, cell by cell: ids only in kept cells (a
// skipped cell's are not looked at), and the error names the cell. Names are stored only
// when cells were skipped (else a cell's name is its place).
TEST(ReadVtu, ConnectivityJudgedPerKeptCell) {
  TmpDir dir;
  auto with_cells = [](const std::string& conn, const std::string& offsets,
                       const std::string& types) {
    std::string s = kVtuAscii;
    auto put = [&](const std::string& name, const std::string& old, const std::string& now) {
      const std::string from = "Name=\"" + name + "\" format=\"ascii\">" + old + "<";
      const std::size_t at = s.find(from);
      EXPECT_NE(at, std::string::npos) << name;
      if (at != std::string::npos)
        s.replace(at, from.size(), "Name=\"" + name + "\" format=\"ascii\">" + now + "<");
    };
    put("connectivity", "0 0 1 0 1 2 3", conn);
    put("offsets", "1 3 7", offsets);
    put("types", "1 3 10", types);
    const std::size_t n = 1 + static_cast<std::size_t>(std::count(types.begin(), types.end(), ' '));
    const std::string cells = "NumberOfCells=\"3\"";
    s.replace(s.find(cells), cells.size(), "NumberOfCells=\"" + std::to_string(n) + "\"");
    return s;
  };
  // Out-of-range ids in the skipped vertex and line: read as before.
  RawMesh m = read_mesh(dir.write("a.vtu", with_cells("9 -1 70 0 1 2 3", "1 3 7", "1 3 10")));
  EXPECT_EQ(m.cells, (std::vector<std::int32_t>{0, 1, 2, 3}));
  EXPECT_EQ(m.cell_names, (std::vector<std::int64_t>{2}));
  // One in the tet: its cell is named.
  expect_error(dir.write("b.vtu", with_cells("0 0 1 0 1 9 3", "1 3 7", "1 3 10")),
               "element 2: vertex id 9 out of range [0, 3]");
  // Two tets and nothing skipped: no names stored; the second tet's bad id names it.
  m = read_mesh(dir.write("c.vtu", with_cells("0 1 2 3 1 0 2 3", "4 8", "10 10")));
  EXPECT_EQ(m.cells, (std::vector<std::int32_t>{0, 1, 2, 3, 1, 0, 2, 3}));
  EXPECT_TRUE(m.cell_names.empty());
  expect_error(dir.write("d.vtu", with_cells("0 1 2 3 1 0 2 -4", "4 8", "10 10")),
               "element 1: vertex id -4 out of range [0, 3]");
}

// Appended data: raw with a UInt32 header, and base64 with header and data encoded apart.
TEST(ReadVtu, AppendedRawAndBase64) {
  std::vector<double> pts = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  std::vector<std::int64_t> conn = {0, 1, 2}, offs = {3};
  std::vector<std::uint8_t> types = {5};
  std::vector<std::string> blobs = {bytes_of(pts), bytes_of(conn), bytes_of(offs), bytes_of(types)};
  for (bool raw : {true, false}) {
    std::string data;
    std::vector<std::size_t> off;
    for (const std::string& b : blobs) {
      off.push_back(data.size());
      std::uint32_t n = static_cast<std::uint32_t>(b.size());
      std::string h(reinterpret_cast<const char*>(&n), 4);
      data += raw ? h + b : base64(h) + base64(b);
    }
    std::string xml =
        "<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
        "<UnstructuredGrid><Piece NumberOfPoints=\"3\" NumberOfCells=\"1\">\n"
        "<Points><DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"appended\" "
        "offset=\"" +
        std::to_string(off[0]) +
        "\"/></Points>\n<Cells>\n"
        "<DataArray type=\"Int64\" Name=\"connectivity\" format=\"appended\" offset=\"" +
        std::to_string(off[1]) +
        "\"/>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"appended\" offset=\"" +
        std::to_string(off[2]) +
        "\"/>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"appended\" offset=\"" +
        std::to_string(off[3]) + "\"/>\n</Cells></Piece></UnstructuredGrid>\n" +
        "<AppendedData encoding=\"" + (raw ? "raw" : "base64") + "\">\n  _" + data +
        "\n</AppendedData>\n</VTKFile>\n";
    TmpDir dir;
    RawMesh m = read_mesh(dir.write("app.vtu", xml));
    EXPECT_EQ(m.dim, 2);
    EXPECT_EQ(m.world, (std::vector<double>{0, 0, 1, 0, 0, 1}));
    EXPECT_EQ(m.cells, (std::vector<std::int32_t>{0, 1, 2}));
  }
}

// A header that claims more values than the file holds fails as truncated before the
// values are allocated (here 51 GB: the allocation itself would fail, not as an IoError).
TEST(ReadVtu, AnArrayLongerThanItsFileFailsBeforeAllocating) {
  const std::uint64_t n = 3ull * 2147483647ull * 8ull;  // Points of the largest count
  const std::string header(reinterpret_cast<const char*>(&n), 8), zeros(100000, '\0');
  for (bool raw : {true, false}) {
    const std::string head =
        "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" "
        "header_type=\"UInt64\">\n<UnstructuredGrid><Piece NumberOfPoints=\"2147483647\" "
        "NumberOfCells=\"0\">\n<Points><DataArray type=\"Float64\" NumberOfComponents=\"3\" ";
    const std::string xml =
        raw ? head +
                  "format=\"appended\" offset=\"0\"/></Points>\n</Piece></UnstructuredGrid>\n"
                  "<AppendedData encoding=\"raw\">_" +
                  header + zeros + "</AppendedData>\n</VTKFile>\n"
            : head + "format=\"binary\">" + base64(header + zeros) +
                  "</DataArray></Points>\n</Piece></UnstructuredGrid>\n</VTKFile>\n";
    TmpDir dir;
    try {
      read_mesh(dir.write("long.vtu", xml));
      ADD_FAILURE() << "read";
    } catch (const IoError& e) {
      EXPECT_NE(std::string(e.what()).find("truncated"), std::string::npos) << e.what();
    }
  }
}

// Files written by meshio 5 (tests/data, see scripts/interop_io.sh): zlib with the UInt32
// multi-block header, uncompressed binary, Float32 points with line cells.
TEST(ReadVtu, MeshioFiles) {
  const std::string d = std::string(REVMESH_SOURCE_DIR) + "/tests/data/";
  RawMesh z = read_mesh(d + "meshio_box_zlib.vtu");
  RawMesh b = read_mesh(d + "meshio_box_binary.vtu");
  EXPECT_EQ(z.dim, 3);
  EXPECT_EQ(z.num_vertices(), 8u);
  EXPECT_EQ(z.num_cells(), 6u);
  expect_same(z, b, true);
  ASSERT_EQ(z.material.size(), z.world.size());
  for (std::size_t i = 0; i < z.world.size(); ++i)
    EXPECT_EQ(z.material[i], z.world[i] * 0.5 + 0.125);
  RawMesh r = read_mesh(d + "meshio_rect_zlib_f32.vtu");
  EXPECT_EQ(r.dim, 2);
  EXPECT_EQ(r.num_vertices(), 80u);
  EXPECT_EQ(r.num_cells(), 128u);
}

// ---------------------------------------------------------------------------------------------
// Malformed input

struct Bad {
  const char* name;     // file name (extension selects the reader)
  std::string content;  // file content
  const char* want;     // expected in the message, after the file name
};

std::string msh22(const std::string& nodes, const std::string& elements) {
  return "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n" + nodes + "$EndNodes\n$Elements\n" +
         elements + "$EndElements\n";
}
const std::string kNodes = "4\n1 0 0 0\n2 1 0 0\n3 0 1 0\n4 0 0 1\n";  // lines 5..9
const std::string kTet = "1\n1 4 0 1 2 3 4\n";                         // line 13

std::string medit(const std::string& verts, const std::string& tets) {
  return "MeshVersionFormatted 2\nDimension 3\nVertices\n" + verts + "Tetrahedra\n" + tets +
         "End\n";
}
const std::string kMVerts =
    "4\n0 0 0 0\n1 0 0 0\n0 1 0 0\n0 0 1 0\n";  // lines 4..8; elements from line 11

std::string vtu_cells(const std::string& pts, const std::string& conn, const std::string& offs,
                      const std::string& types, int np = 4, int nc = 1) {
  return "<VTKFile type=\"UnstructuredGrid\">\n<UnstructuredGrid>\n<Piece NumberOfPoints=\"" +
         std::to_string(np) + "\" NumberOfCells=\"" + std::to_string(nc) +
         "\">\n<Points>\n"
         "<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n" +
         pts +
         "\n</DataArray>\n</Points>\n<Cells>\n"
         "<DataArray type=\"Int32\" Name=\"connectivity\" format=\"ascii\">" +
         conn +
         "</DataArray>\n"
         "<DataArray type=\"Int32\" Name=\"offsets\" format=\"ascii\">" +
         offs +
         "</DataArray>\n"
         "<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">" +
         types + "</DataArray>\n</Cells>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n";
}
const std::string kVPts = "0 0 0 1 0 0 0 1 0 0 0 1";

const char* kVtkHead = "# vtk DataFile Version 3.0\ntitle\nASCII\nDATASET UNSTRUCTURED_GRID\n";

TEST(Malformed, EveryClassGivesIoErrorNamingFileAndLine) {
  const std::vector<Bad> cases = {
      // gmsh
      {"trunc.msh", msh22(kNodes, kTet).substr(0, 70),
       ":9: unexpected end of line, expected coordinate"},
      {"nan.msh", msh22("4\n1 0 0 0\n2 nan 0 0\n3 0 1 0\n4 0 0 1\n", kTet), ":7: NaN"},
      {"inf.msh", msh22("4\n1 0 0 0\n2 1 0 0\n3 0 -inf 0\n4 0 0 1\n", kTet), ":8: NaN or inf"},
      {"big.msh", msh22("4\n1 0 0 0\n2 1e999 0 0\n3 0 1 0\n4 0 0 1\n", kTet), ":7: number out"},
      {"junk.msh", msh22("4\n1 0 0 0\n2 1x 0 0\n3 0 1 0\n4 0 0 1\n", kTet), ":7: invalid num"},
      {"id.msh", msh22(kNodes, "1\n7 4 0 1 2 3 5\n"), ":13: element 7: node tag 5 does not"},
      {"rep.msh", msh22("4\n1 0 0 0\n2 1 0 0\n1 0 1 0\n4 0 0 1\n", kTet),
       ":8: node tag 1 repeated (first on line 6)"},
      {"count.msh", msh22("5\n1 0 0 0\n2 1 0 0\n3 0 1 0\n4 0 0 1\n", kTet), ":10: invalid"},
      {"extra.msh", msh22("4\n1 0 0 0 9\n2 1 0 0\n3 0 1 0\n4 0 0 1\n", kTet), ":6: unexpected"},
      {"few.msh", msh22("4\n1 0 0 0\n2 1 0\n3 0 1 0\n4 0 0 1\n", kTet), ":7: unexpected end of"},
      {"bin.msh", std::string("$MeshFormat\n4.1 1 8\n\x02\0\0\0\n$EndMeshFormat\n", 40),
       ":3: the int after the format line must be 1"},
      {"bin2.msh",
       // Three bytes of a node's 4-byte tag, then the end of the file.
       std::string("$MeshFormat\n2.2 1 8\n\x01\0\0\0\n$EndMeshFormat\n$Nodes\n2\n\1\0\0", 52),
       ":6: binary data truncated"},
      {"bin3.msh", std::string("$MeshFormat\n4.1 1 4\n\x01\0\0\0\n$EndMeshFormat\n", 40),
       ":2: binary msh needs data-size 8"},
      {"bin4.msh", std::string("$MeshFormat\n2.2 1 8\n\x01\0\0\0\n$EndMeshFormat\n$Foo\n", 45),
       ":5: section $Foo has no $EndFoo"},
      // legacy VTK
      {"a.vtk", "# vtk DataFile Version 3.0\nt\nASCII\nDATASET POLYDATA\n",
       ":4: dataset type 'POLYDATA' is not UNSTRUCTURED_GRID"},
      {"b.vtk", "# vtk DataFile Version 3.0\nt\nTEXT\n", ":3: expected ASCII or BINARY"},
      {"c.vtk", "not vtk\n", ":1: not a legacy VTK file"},
      {"d.vtk", std::string(kVtkHead) + "POINTS 3 double\n0 0 0 1 0 0 0 nan 0\n", ":6: NaN"},
      {"e.vtk",
       std::string(kVtkHead) + "POINTS 3 double\n0 0 0 1 0 0 0 1 0\nCELLS 1 4\n3 0 1 5\n"
                               "CELL_TYPES 1\n5\n",
       ": cell 0: vertex id 5 out of range [0, 2]"},
      {"f.vtk",
       std::string(kVtkHead) + "POINTS 3 double\n0 0 0 1 0 0 0 1 0\nCELLS 1 4\n3 0 1 2\n"
                               "CELL_TYPES 1\n9\n",
       ": cell 0: cell type 9 not supported"},
      {"g.vtk",
       std::string(kVtkHead) + "POINTS 3 double\n0 0 0 1 0 0 0 1 0\nCELLS 1 4\n3 0 1 2\n"
                               "CELL_TYPES 2\n5 5\n",
       ": CELL_TYPES has 2 entries, CELLS 1"},
      {"h.vtk", std::string(kVtkHead) + "POINTS 3 double\n0 0 0 1 0 0\n",
       ":7: unexpected end of file"},
      {"i.vtk", std::string(kVtkHead) + "POINTZ 3 double\n", ":5: unknown keyword 'POINTZ'"},
      {"j.vtk",
       "# vtk DataFile Version 3.0\nt\nBINARY\nDATASET UNSTRUCTURED_GRID\nPOINTS 3 double\n\1\2",
       ":6: binary data truncated"},
      {"k.vtk",
       std::string(kVtkHead) + "POINTS 3 double\n0 0 0 1 0 0 0 1 0\nCELLS 1 4\n9 0 1 2\n"
                               "CELL_TYPES 1\n5\n",
       ":8: cell 0 has an invalid vertex count 9"},
      {"v40.msh", "$MeshFormat\n4 0 8\n$EndMeshFormat\n", ":2: msh version 4 not supported"},
      {"quad.msh", msh22(kNodes, "1\n3 3 0 1 2 3 4\n"), ":13: element 3: element type 3 not"},
      {"surf.msh", msh22(kNodes, "1\n1 2 0 1 2 4\n"), ": vertex 3: z = 1: surface meshes in 3D"},
      {"noend.msh", msh22(kNodes, kTet).substr(0, 112), ":13: unexpected end of file"},
      {"hdr.msh", "$Nodes\n", ":1: not a gmsh file"},
      {"none.msh", "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n", ": no $Nodes section"},
      {"c41.msh", std::string(kMsh41).replace(std::string(kMsh41).find("2 5 3 11"), 8, "2 6 3 11"),
       ":10: header says 6 nodes, blocks hold 5"},
      {"r41.msh", std::string(kMsh41).replace(std::string(kMsh41).find("\n9\n"), 3, "\n99\n"),
       ":18: node tag 99 outside the header's range"},
      {"neg.msh", msh22(kNodes, "1\n1 4 0 1 2 3 -4\n"), ":13: node tag -4 out of range"},
      // Medit
      {"nan.mesh", medit("4\n0 0 0 0\n1 0 NaN 0\n0 1 0 0\n0 0 1 0\n", "1\n1 2 3 4 0\n"), ":6: NaN"},
      {"id.mesh", medit(kMVerts, "1\n1 2 3 5 0\n"), ":11: Tetrahedra element 1: vertex id '5'"},
      {"id0.mesh", medit(kMVerts, "2\n1 2 3 4 0\n0 2 3 4 0\n"), ":12: Tetrahedra element 2"},
      {"kw.mesh", "MeshVersionFormatted 2\nDimension 3\nFoo 3\n", ":3: unknown keyword 'Foo'"},
      {"end.mesh", medit(kMVerts, "1\n1 2 3 4 0\n").substr(0, 101),
       ":11: unexpected end of file, expected End"},
      {"hdr.mesh", "Dimension 3\n", ":1: not a Medit file"},
      {"d2.mesh", "MeshVersionFormatted 2\nDimension 2\nVertices 1 0 0 0\nTetrahedra\n",
       ":4: Tetrahedra in a 2D mesh"},
      {"surf.mesh",
       "MeshVersionFormatted 2\nDimension 3\nVertices 3\n0 0 0 0\n1 0 0 0\n"
       "0 1 0.5 0\nTriangles 1 1 2 3 0\nEnd\n",
       ": vertex 2: z = 0.5: surface meshes"},
      // VTK XML
      {"nan.vtu", vtu_cells("0 0 0 1 0 0 0 nan 0 0 0 1", "0 1 2 3", "4", "10"), ":6: NaN"},
      {"id.vtu", vtu_cells(kVPts, "0 1 2 4", "4", "10"), ": element 0: vertex id 4 out of"},
      {"type.vtu", vtu_cells(kVPts, "0 1 2 3", "4", "9"), ": element 0: cell type 9 not"},
      {"off.vtu", vtu_cells(kVPts, "0 1 2", "3", "10"), ": element 0: tetrahedron with 3"},
      {"neg.vtu", vtu_cells(kVPts, "0 1 2 3", "-4", "10"), ": element 0: invalid offset -4"},
      {"dec.vtu", vtu_cells(kVPts, "0 1 2 3", "4 3", "10 10", 4, 2),
       ": element 1: invalid offset 3"},
      {"big.vtu", vtu_cells(kVPts, "0 1 2 3", "4 4294967300", "10 2", 4, 2),
       ": element 1: invalid offset 4294967300"},
      {"type2.vtu", vtu_cells(kVPts, "0 1 2 3", "4 4", "10 300", 4, 2),
       ": element 1: cell type 300 not"},
      {"cnt.vtu", vtu_cells(kVPts, "0 1 2", "4", "10"), ":10: DataArray 'connectivity': holds 3"},
      {"few.vtu", vtu_cells("0 0 0 1 0 0", "0 1 2 3", "4", "10"), ":5: DataArray '?': holds 6"},
      {"trunc.vtu", vtu_cells(kVPts, "0 1 2 3", "4", "10").substr(0, 90),
       ":3: unterminated XML tag"},
      {"tag.vtu", "<VTKFile type=\"UnstructuredGrid\">\n<Piece NumberOfPoints=\"4", ":2: unter"},
      {"xml.vtu", "hello world", ":1: not a VTK XML file"},
      {"poly.vtu", "<VTKFile type=\"PolyData\">", ":1: VTK file type 'PolyData' is not"},
      {"b64.vtu",
       "<VTKFile type=\"UnstructuredGrid\"><UnstructuredGrid>\n<Piece NumberOfPoints=\"1\" "
       "NumberOfCells=\"0\">\n<Points><DataArray type=\"Float64\" NumberOfComponents=\"3\" "
       "format=\"binary\">AAA*AAAA</DataArray></Points>\n</Piece></UnstructuredGrid></VTKFile>",
       ":3: DataArray '?': invalid base64 character '*'"},
      {"comp.vtu", "<VTKFile type=\"UnstructuredGrid\" compressor=\"vtkLZ4DataCompressor\">",
       ":1: compressor 'vtkLZ4DataCompressor' not supported"},
      {"surf.vtu", vtu_cells("0 0 0 1 0 0 0 1 1 0 0 0", "0 1 2", "3", "5"),
       ": vertex 2: z = 1: surface meshes in 3D are not supported"},
      // TetGen
      {"n.node", "3 2 0 0\n1 0 0\n2 nan 0\n3 0 1\n", ":3: NaN"},
      {"k.node", "3 2 0 0\n1 0 0\n3 1 0\n3 0 1\n", ":3: point number 3, expected 2"},
      {"s.node", "3 2 0 0\n2 0 0\n3 1 0\n4 0 1\n", ":2: first point number must be 0 or 1"},
      {"t.node", "3 2 0 0\n1 0 0\n2 1 0\n", ":3: unexpected end of file: expected 3 points"},
      {"m.node", "3 2 0 1\n1 0 0\n2 1 0 1\n3 0 1 1\n", ":2: unexpected end of line"},
      {"nofile.node", "3 2 0 0\n1 0 0\n2 1 0\n3 0 1\n", "nofile.ele: cannot open"},
      // Any reader
      {"empty.msh", "", ":1: empty file"},
      {"empty.vtu", "", ":1: empty file"},
      {"empty.mesh", "", ":1: empty file"},
      {"empty.node", "", ":1: empty file"},
      {"mesh.stl", "solid", ": unknown extension"},
  };
  TmpDir dir;
  for (const Bad& b : cases) {
    SCOPED_TRACE(b.name);
    std::string p = dir.write(b.name, b.content);
    std::string want = b.want;
    // The message names the file that is wrong (for TetGen possibly the .ele).
    if (want.rfind("nofile.ele", 0) == 0) {
      try {
        read_mesh(p);
        ADD_FAILURE() << "no error";
      } catch (const IoError& e) {
        EXPECT_NE(std::string(e.what()).find(dir.file(want)), std::string::npos) << e.what();
      }
      continue;
    }
    expect_error(p, want);
  }
  // TetGen element problems name the .ele file.
  dir.write("e.node", "3 2 0 0\n1 0 0\n2 1 0\n3 0 1\n");
  dir.write("e.ele", "1 3 0\n1 1 2 4\n");
  expect_error(dir.file("e.ele"), ":2: element 1: node '4' out of range [1, 3]");
  // Missing file.
  expect_error(dir.file("missing.vtu"), ": cannot open");
  expect_error(dir.file("missing.msh"), ": cannot open");
}

// Corrupting the compressed payload of a real file is reported, not crashed on.
TEST(Malformed, CorruptZlibVtu) {
  std::string good = slurp(std::string(REVMESH_SOURCE_DIR) + "/tests/data/meshio_box_zlib.vtu");
  ASSERT_FALSE(good.empty());
  std::size_t p = good.find("==eJ");  // header ends, zlib stream begins
  ASSERT_NE(p, std::string::npos);
  TmpDir dir;
  std::string bad = good;
  bad[p + 8] = bad[p + 8] == 'A' ? 'B' : 'A';
  bad[p + 9] = bad[p + 9] == 'A' ? 'B' : 'A';
  std::string f = dir.write("z.vtu", bad);
  EXPECT_THROW(read_mesh(f), IoError);
  std::string hdr = good;
  hdr.replace(good.find("AQAAAACAAADAAAAA"), 16, "AQAAAACAAAD/////");  // absurd size
  EXPECT_THROW(read_mesh(dir.write("h.vtu", hdr)), IoError);
}

// Every prefix of valid files, and random bytes, either read or raise IoError (never crash).
TEST(Malformed, TruncationsAndGarbageNeverCrash) {
  TmpDir dir;
  std::vector<std::pair<std::string, std::string>> files;
  for (int dim : {2, 3}) {
    RawMesh m = tricky(dim);
    m.cells.resize((dim + 1) * 3);
    m.world.resize(dim * 6);
    m.material.resize(dim * 6);
    const std::pair<const char*, WriteOptions> outs[] = {
        {"a.vtu", vtu(VtuEncoding::ascii)},       {"b.vtu", vtu(VtuEncoding::base64)},
        {"c.vtu", vtu(VtuEncoding::base64_zlib)}, {"d.msh", msh(MshVersion::v41)},
        {"e.msh", msh(MshVersion::v22)},          {"f.mesh", {}}};
    for (const auto& [name, opt] : outs) {
      write_mesh(dir.file(name), m, opt);
      files.push_back({name, slurp(dir.file(name))});
    }
  }
  files.push_back({"g.vtu", kVtuAscii});
  files.push_back({"h.msh", kMsh41});
  const std::string corpus = std::string(REVMESH_SOURCE_DIR) + "/fuzz/corpus/";
  for (const char* f :
       {"msh/gmsh_rect_bin41.msh", "msh/gmsh_rect_bin22.msh", "msh/meshio_rect_bin41.msh",
        "vtk/gmsh_rect_bin.vtk", "vtk/meshio_rect_51_bin.vtk", "vtk/meshio_rect_42_bin.vtk",
        "vtk/meshio_rect_42_ascii.vtk"})
    files.push_back({std::string("c") + std::to_string(files.size()) +
                         std::string(f).substr(std::string(f).rfind('.')),
                     slurp(corpus + f)});
  std::size_t errors = 0, reads = 0;
  for (const auto& [name, content] : files) {
    std::string p = dir.file(std::string("t_") + name);
    for (std::size_t n = 0; n < content.size(); n += 1 + n / 64) {
      dir.write(std::string("t_") + name, content.substr(0, n));
      try {
        read_mesh(p);
        ++reads;
      } catch (const IoError& e) {
        ++errors;
        ASSERT_EQ(std::string(e.what()).find('\n'), std::string::npos);
      }
    }
  }
  EXPECT_GT(errors, 100u);
  std::mt19937 rng(3);
  for (const char* ext : {"vtu", "vtk", "msh", "mesh", "node"}) {
    for (int i = 0; i < 50; ++i) {
      std::string junk(1 + rng() % 300, '\0');
      for (char& c : junk) c = static_cast<char>(rng());
      if (i % 2) junk = files[i % files.size()].second.substr(0, 60) + junk;
      std::string p = dir.write(std::string("junk.") + ext, junk);
      if (std::string(ext) == "node") dir.write("junk.ele", junk);
      try {
        read_mesh(p);
      } catch (const IoError&) {
      }
    }
  }
  (void)reads;
}

// ---------------------------------------------------------------------------------------------
// Writing

TEST(Write, AtomicAndValidated) {
  TmpDir dir;
  RawMesh m = tricky(3);
  // Directory missing: error, nothing created.
  std::string p = dir.file("no/such/dir/m.vtu");
  EXPECT_THROW(write_mesh(p, m), IoError);
  EXPECT_FALSE(fs::exists(p));
  // Target is a directory: error, no temporary left behind.
  fs::create_directory(dir.file("isdir.msh"));
  EXPECT_THROW(write_mesh(dir.file("isdir.msh"), m), IoError);
  EXPECT_EQ(dir.entries(), 1u);
  // Overwriting replaces the file.
  write_file_atomic(dir.file("x.txt"), "old");
  write_file_atomic(dir.file("x.txt"), "new content");
  EXPECT_EQ(slurp(dir.file("x.txt")), "new content");
  EXPECT_EQ(dir.entries(), 2u);
  // An invalid mesh is refused before anything is written.
  RawMesh bad = m;
  bad.cells[5] = 99;
  EXPECT_THROW(write_mesh(dir.file("bad.vtu"), bad), IoError);
  bad = m;
  bad.world[4] = std::nan("");
  EXPECT_THROW(write_mesh(dir.file("bad.msh"), bad), IoError);
  bad = m;
  bad.dim = 4;
  EXPECT_THROW(write_mesh(dir.file("bad.mesh"), bad), IoError);
  EXPECT_THROW(write_mesh(dir.file("bad.stl"), m), IoError);
  EXPECT_EQ(dir.entries(), 2u);
  try {
    write_mesh(dir.file("bad.vtu"), RawMesh{});
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find(dir.file("bad.vtu")), std::string::npos);
  }
}

// .vtu files are streamed to disk in chunks (TextSink::kChunk, base64 in pieces) instead of
// built whole in memory: in every encoding, a mesh whose data arrays cross several chunk
// boundaries and whose byte counts are not multiples of 3 must read back bit for bit; and
// a write that fails after streaming (the target is a directory) leaves nothing behind.
TEST(Write, StreamedVtuReadsBackBitForBit) {
  TmpDir dir;
  revmesh::BoxOptions o;
  o.h = 0.05;  // 144,000 tets: 4.6 MB of connectivity alone
  RawMesh m = revmesh::generate_box(o);
  m.cells.resize(m.cells.size() - 4);  // one tet fewer: 8 (4n - 4) bytes, n = 144,000
  m.material = m.world;
  for (std::size_t i = 0; i < m.material.size(); ++i) m.material[i] += 1e-3 * std::sin(double(i));
  m.point_fields.push_back({"flag", 1, std::vector<double>(m.num_vertices(), 7.0), true});
  ASSERT_GT(m.cells.size() * 8, 4 * detail::TextSink::kChunk);
  for (VtuEncoding enc : {VtuEncoding::ascii, VtuEncoding::base64, VtuEncoding::base64_zlib}) {
    WriteOptions w;
    w.vtu = enc;
    const std::string path = dir.file("big" + std::to_string(static_cast<int>(enc)) + ".vtu");
    write_mesh(path, m, w);
    const RawMesh r = read_mesh(path);
    ASSERT_EQ(r.cells, m.cells) << static_cast<int>(enc);
    ASSERT_EQ(r.world.size(), m.world.size());
    ASSERT_EQ(r.material.size(), m.material.size());
    EXPECT_EQ(std::memcmp(r.world.data(), m.world.data(), 8 * m.world.size()), 0);
    EXPECT_EQ(std::memcmp(r.material.data(), m.material.data(), 8 * m.material.size()), 0);
    if (enc != VtuEncoding::base64) continue;
    // Each binary DataArray is one base64 text (byte count and values), padded only at its
    // end, as if encoded at once: no padding where one streamed piece met the next.
    std::istringstream in(slurp(path));
    int texts = 0;
    for (std::string line; std::getline(in, line);) {
      if (line.rfind("          ", 0) != 0) continue;
      const std::size_t pad = std::min(line.find('='), line.size());
      EXPECT_GE(pad + 2, line.size()) << "padding inside a text";
      ++texts;
    }
    EXPECT_EQ(texts, 6);  // material, flag, points, connectivity, offsets, types
  }
  const std::size_t before = dir.entries();
  fs::create_directory(dir.file("isdir.vtu"));
  EXPECT_THROW(write_mesh(dir.file("isdir.vtu"), m), IoError);
  EXPECT_EQ(dir.entries(), before + 1);  // the directory, no temporary file
}

// .msh and .mesh files are streamed the same way: a mesh of several chunks reads back bit
// for bit (the .mesh file holds world positions only), and nothing is left behind by a
// write that fails after streaming.
TEST(Write, StreamedMshAndMeditReadBackBitForBit) {
  TmpDir dir;
  revmesh::BoxOptions o;
  o.h = 0.05;
  RawMesh m = revmesh::generate_box(o);
  m.material = m.world;
  for (std::size_t i = 0; i < m.material.size(); ++i) m.material[i] += 1e-3 * std::sin(double(i));
  ASSERT_GT(m.cells.size() * 4, 2 * detail::TextSink::kChunk);
  for (const std::string name : {"big22.msh", "big41.msh", "big.mesh"}) {
    WriteOptions w;
    w.msh = name == "big22.msh" ? MshVersion::v22 : MshVersion::v41;
    write_mesh(dir.file(name), m, w);
    const RawMesh r = read_mesh(dir.file(name));
    ASSERT_EQ(r.cells, m.cells) << name;
    ASSERT_EQ(r.world.size(), m.world.size()) << name;
    EXPECT_EQ(std::memcmp(r.world.data(), m.world.data(), 8 * m.world.size()), 0) << name;
    if (name == "big.mesh") continue;
    ASSERT_EQ(r.material.size(), m.material.size()) << name;
    EXPECT_EQ(std::memcmp(r.material.data(), m.material.data(), 8 * m.material.size()), 0) << name;
  }
  const std::size_t before = dir.entries();
  fs::create_directory(dir.file("isdir.msh"));
  EXPECT_THROW(write_mesh(dir.file("isdir.msh"), m), IoError);
  EXPECT_EQ(dir.entries(), before + 1);  // the directory, no temporary file
}

// A file that grows as it is written (a run's trace): truncate() drops a tail whether it
// is still in the buffer or already in the file, and writing goes on from there; nothing
// is under the path until commit(), and nothing at all if the file is dropped.
TEST(Write, AtomicFileTruncatesInBufferAndInFile) {
  TmpDir dir;
  const std::string path = dir.file("grow.txt");
  std::string expect;
  {
    detail::AtomicFile f(path);
    auto add = [&](char c, std::size_t n) {
      f.buf.append(n, c);
      expect.append(n, c);
      f.maybe_drain();
    };
    add('a', 3 * detail::TextSink::kChunk / 2);  // drained: in the file
    const std::uint64_t mark = f.size();
    add('b', 100);  // in the buffer
    f.truncate(mark + 40);
    expect.resize(mark + 40);
    EXPECT_EQ(f.size(), mark + 40);
    f.truncate(mark / 2);  // into what the file holds
    expect.resize(mark / 2);
    EXPECT_EQ(f.size(), mark / 2);
    add('c', 2 * detail::TextSink::kChunk);
    EXPECT_FALSE(fs::exists(path));
    f.commit();
  }
  EXPECT_EQ(slurp(path), expect);
  EXPECT_EQ(dir.entries(), 1u);
  {
    detail::AtomicFile dropped(dir.file("dropped.txt"));
    dropped.buf.append(2 * detail::TextSink::kChunk, 'x');
    dropped.drain();
  }
  EXPECT_EQ(dir.entries(), 1u);  // no temporary file left
}

TEST(Write, TwoDimensionalVtuHasZeroZ) {
  TmpDir dir;
  RawMesh m = tricky(2);
  m.cell_fields.push_back({"quality", 1, std::vector<double>(m.num_cells(), 0.5)});
  write_mesh(dir.file("m.vtu"), m, vtu(VtuEncoding::ascii));
  std::string s = slurp(dir.file("m.vtu"));
  EXPECT_NE(s.find("NumberOfComponents=\"3\""), std::string::npos);
  EXPECT_NE(s.find("Name=\"quality\""), std::string::npos);
}
