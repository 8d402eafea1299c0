/// \file
/// Trace lines (docs/trace-format.md): one JSON object per operation, written from the
/// operation's footprint, and the optional header line that ties a trace to the mesh it
/// starts from. Reading and validating traces is in replay (reference/replay/replay.hpp).
#pragma once

#include <string>

#include "reference/mesh/footprint.hpp"

namespace revmesh {

/// One line (without the newline) for an operation named op (a trace name, op_trace_name())
/// with footprint fp, on mesh m as it is right after the operation. The line lists the
/// removed and added elements by vertex ids and the new and moved vertices with their
/// positions in both spaces, as doubles that read back bit-identical (docs/trace-format.md).
template <int D>
std::string trace_line(const char* op, const Footprint<D>& fp, const Mesh<D>& m);

/// The start of a trace: the mesh's vertex and element counts and the SHA-256 of its
/// canonical form (docs/trace-format.md, "The header line"): the ASCII text
/// "revmesh-start 1 D n m\n", then the n x D world coordinates, the n x D material
/// coordinates (IEEE-754 binary64, little-endian, -0 written as +0) and the m x (D+1)
/// vertex ids (int64, little-endian), vertices and elements in slot order. Only meshes
/// without dead slots (as read from a file) have a start identity.
struct TraceStart {
  /// The numbers of vertices and elements.
  ///@{
  long long vertices = 0, elements = 0;
  ///@}
  std::string sha256;  ///< 64 lower-case hex digits
};
/// The TraceStart of m (m should have no dead slots: see TraceStart).
template <int D>
TraceStart trace_start(const Mesh<D>& m);

/// The header line `{"revmesh_trace":1,"start":{"vertices":n,"elements":m,"sha256":"..."}}`.
std::string trace_header(const TraceStart& s);

}  // namespace revmesh
