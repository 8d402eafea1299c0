/// \file
/// revmesh as an oracle: the C++ API for other implementations' test suites.
///
/// Three questions, each answered with a structured Report (no exceptions for invalid
/// or unreadable input; only truly exceptional conditions such as running out of memory
/// throw):
///   check_mesh_file  — is this mesh file valid (invariants I1-I3, docs/oracle.md)?
///   check_operation  — is `after` a valid local remeshing of `before` (I1-I4)?
///   replay_trace     — is every line of this trace valid (invariants I1-I5, docs/trace-format.md)?
/// The header uses only the standard library; link the CMake target revmesh::revmesh_remesh
/// (find_package(revmesh)) and include `<revmesh/oracle.hpp>`.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

/// revmesh as an oracle: three questions about other implementations' meshes, operations
/// and traces, answered with a Report.
namespace revmesh::oracle {

/// One violation (or a note).
struct Finding {
  /// "I1".."I5"; "trace" (a trace line does not do what it claims: no such element, wrong
  /// orientation, wrong shape for its op); "unreadable" (files, JSON, ids, numbers).
  std::string invariant;
  std::string kind;                    ///< e.g. "inverted_world", "region_boundary_changed"
  std::vector<std::int64_t> elements;  ///< element indices, where relevant
  std::vector<std::int64_t> vertices;  ///< vertex ids, where relevant
  std::string message;                 ///< one line for people
  std::size_t line = 0;                ///< replay: 1-based trace line; 0 otherwise
};

/// The answer to one question: valid or not, and why.
struct Report {
  bool ok = false;                ///< every check passed
  bool readable = true;           ///< false: the input could not be read (exit code 2)
  int dimension = 0;              ///< 2 or 3 once known
  std::vector<Finding> findings;  ///< the violations (first = the headline); empty iff ok
  std::vector<Finding> notes;     ///< replay: lines with an unknown op name (not failures)
  std::size_t lines = 0;          ///< replay: non-blank lines judged
  bool reversed = false;          ///< replay: reverse requested and done
  bool restored = false;          ///< ... and the start was restored bit-for-bit
  /// The exit code revmesh's command line would give: 0 ok, 1 invalid, 2 unreadable.
  int exit_code() const { return !readable ? 2 : ok ? 0 : 1; }
  /// One line per finding: "[line N: ]I4 region_boundary_changed: message".
  std::string summary() const;
};

/// Validates a mesh file (.vtu .msh .mesh .node .ele) against I1-I3: world orientation,
/// material orientation too if the file carries `material` point data, manifoldness.
/// Exact; a bad or unreadable file gives readable = false, not an exception.
Report check_mesh_file(const std::string& path);

/// A mesh as plain arrays: `dimension` coordinates per vertex, dimension + 1 vertex ids
/// per element (positively oriented; 0-based). `material` empty means "same as world".
struct PlainMesh {
  int dimension = 2;                   ///< 2 (triangles) or 3 (tetrahedra)
  std::vector<double> world;           ///< dimension coordinates per vertex
  std::vector<double> material;        ///< empty, or dimension coordinates per vertex
  std::vector<std::int64_t> elements;  ///< dimension + 1 vertex ids per element
};

/// Judges one local operation that turned `before` into `after`. Vertex ids are shared:
/// vertex v of `after` is vertex v of `before` (possibly moved); ids beyond `before`'s
/// count are new vertices; a vertex of `before` used by no element of `after` (or beyond
/// `after`'s count) has been removed. Elements are matched as oriented vertex sets;
/// those only in `before` were removed, those only in `after` added. The check is
/// revmesh's own per-operation check: new elements positive in both spaces, exact
/// measure and region boundary kept in both spaces, boundary vertices unmoved, local I3.
/// Inconsistent arrays give an unreadable Report, not an exception.
Report check_operation(const PlainMesh& before, const PlainMesh& after);

/// Replays a trace (docs/trace-format.md) against a mesh file; with
/// reverse, also undoes every line and requires the start restored bit-for-bit.
Report replay_trace(const std::string& mesh_path, const std::string& trace_path,
                    bool reverse = false);

}  // namespace revmesh::oracle
