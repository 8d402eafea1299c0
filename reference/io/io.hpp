// Mesh files: VTK XML .vtu, legacy VTK .vtk (read), gmsh .msh (2.2 and 4.1, ASCII and binary
// read, ASCII written), Medit .mesh, TetGen .node/.ele (read).
//
// The readers produce a RawMesh: a plain soup of coordinates and vertex-id tuples with no
// validity assumed (the invariant checker decides validity). Every malformed input raises
// IoError whose what() is one line naming the file and, where known, the line or element.
// The writers never leave a half-written file: they write to a temporary name beside the
// target and rename it into place.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace revmesh::io {

struct RawMesh {
  int dim = 0;                      // 2 (triangles) or 3 (tetrahedra)
  std::vector<double> world;        // dim coordinates per vertex
  std::vector<double> material;     // empty, or dim coordinates per vertex
  std::vector<std::int32_t> cells;  // dim+1 vertex ids per cell, 0-based
  // What the file calls each cell, for messages (empty: cells are named 0, 1, ...): a
  // gmsh element tag, a Medit or TetGen element number, a .vtu / .vtk cell index.
  std::vector<std::int64_t> cell_names;
  // Extra data written with the mesh (not read back): point fields (one tuple per vertex)
  // and cell fields (one tuple per cell). .vtu and .msh carry them; .mesh does not.
  struct Field {
    std::string name;
    int components = 1;
    std::vector<double> values;
    bool integer = false;  // written as Int64 in .vtu (ids)
  };
  std::vector<Field> point_fields, cell_fields;

  std::size_t num_vertices() const { return dim ? world.size() / dim : 0; }
  std::size_t num_cells() const { return dim ? cells.size() / (dim + 1) : 0; }
};

class IoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class VtuEncoding { ascii, base64, base64_zlib };
enum class MshVersion { v22, v41 };

struct WriteOptions {
  VtuEncoding vtu = VtuEncoding::base64;  // zlib output may differ between zlib builds
  MshVersion msh = MshVersion::v41;
};

// Reads by extension: .vtu, .vtk, .msh, .mesh, .node or .ele (TetGen: the other file is found
// beside it). Lower-dimensional elements (lines, points, and triangles in a tet mesh) are
// skipped. A 2D mesh is one with triangles and no tetrahedra; its z coordinates must be 0.
RawMesh read_mesh(const std::string& path);

// Writes by extension: .vtu, .msh or .mesh. Coordinates in shortest round-trip form
// (ASCII) or raw IEEE doubles (binary); both read back bit-identical.
void write_mesh(const std::string& path, const RawMesh& mesh, const WriteOptions& opt = {});

// The name of cell c in messages: raw.cell_names[c], or c.
std::string cell_name(const RawMesh& raw, std::size_t c);

// Shortest decimal form that parses back to the same double ("1", "0.1", "-2.5e-300").
std::string format_double(double x);

// Writes content to path via a temporary file in the same directory and rename().
void write_file_atomic(const std::string& path, const std::string& content);

}  // namespace revmesh::io
