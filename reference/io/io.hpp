/// \file
/// Mesh files: VTK XML .vtu, legacy VTK .vtk (read), gmsh .msh (2.2 and 4.1, ASCII and binary
/// read, ASCII written), Medit .mesh, TetGen .node/.ele (read).
///
/// The readers produce a RawMesh: a plain soup of coordinates and vertex-id tuples with no
/// validity assumed (the invariant checker decides validity). Every malformed input raises
/// IoError whose what() is one line naming the file and, where known, the line or element.
/// The writers never leave a half-written file: they write to a temporary name beside the
/// target and rename it into place.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

/// Mesh files: reading and writing every format revmesh knows, through RawMesh.
namespace revmesh::io {

/// A mesh as a file holds it: a soup of coordinates and vertex-id tuples, with no
/// validity assumed (to_mesh() turns it into a Mesh; the checker judges it).
struct RawMesh {
  int dim = 0;                      ///< 2 (triangles) or 3 (tetrahedra)
  std::vector<double> world;        ///< dim coordinates per vertex
  std::vector<double> material;     ///< empty, or dim coordinates per vertex
  std::vector<std::int32_t> cells;  ///< dim+1 vertex ids per cell, 0-based
  /// What the file calls each cell, for messages (empty: cells are named 0, 1, ...): a
  /// gmsh element tag, a Medit or TetGen element number, a .vtu / .vtk cell index.
  std::vector<std::int64_t> cell_names;
  /// Extra data written with the mesh (not read back): point fields (one tuple per vertex)
  /// and cell fields (one tuple per cell). .vtu and .msh carry them; .mesh does not.
  struct Field {
    std::string name;            ///< the field's name in the file
    int components = 1;          ///< values per tuple
    std::vector<double> values;  ///< components values per vertex (or cell), in order
    bool integer = false;        ///< written as Int64 in .vtu (ids)
  };
  /// The point fields and the cell fields (see Field).
  ///@{
  std::vector<Field> point_fields, cell_fields;
  ///@}

  /// Number of vertices.
  std::size_t num_vertices() const { return dim ? world.size() / dim : 0; }
  /// Number of cells.
  std::size_t num_cells() const { return dim ? cells.size() / (dim + 1) : 0; }
};

/// A mesh file that cannot be read or written; what() is one line naming the file and,
/// where known, the line or element.
class IoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// How .vtu files store their arrays.
enum class VtuEncoding {
  ascii,       ///< decimal text
  base64,      ///< raw binary, base64-encoded (the default: the same bytes everywhere)
  base64_zlib  ///< zlib-compressed, base64-encoded
};
/// The gmsh .msh version written (both ASCII).
enum class MshVersion {
  v22,  ///< MSH 2.2
  v41   ///< MSH 4.1 (the default)
};

/// How write_mesh() writes each format.
struct WriteOptions {
  /// The .vtu encoding (zlib output may differ between zlib builds; base64 does not).
  VtuEncoding vtu = VtuEncoding::base64;
  MshVersion msh = MshVersion::v41;  ///< The .msh version.
};

/// Reads by extension: .vtu, .vtk, .msh, .mesh, .node or .ele (TetGen: the other file is found
/// beside it). Lower-dimensional elements (lines, points, and triangles in a tet mesh) are
/// skipped. A 2D mesh is one with triangles and no tetrahedra; its z coordinates must be 0.
/// Postcondition: ids in range and coordinates finite. Throws IoError for anything
/// malformed or unreadable (validity is not judged: see the checker).
RawMesh read_mesh(const std::string& path);

/// Writes by extension: .vtu, .msh or .mesh. Coordinates in shortest round-trip form
/// (ASCII) or raw IEEE doubles (binary); both read back bit-identical. Atomic (see
/// write_file_atomic). Throws IoError for an unknown extension, an inconsistent mesh (sizes,
/// ids out of range, non-finite coordinates) or a failed write.
void write_mesh(const std::string& path, const RawMesh& mesh, const WriteOptions& opt = {});

/// The name of cell c in messages: raw.cell_names[c], or c.
std::string cell_name(const RawMesh& raw, std::size_t c);

/// Shortest decimal form that parses back to the same double ("1", "0.1", "-2.5e-300").
std::string format_double(double x);

/// Writes content to path via a temporary file in the same directory and rename(): the
/// target is either left as it was or holds all of content. Throws IoError on failure.
void write_file_atomic(const std::string& path, const std::string& content);

}  // namespace revmesh::io
