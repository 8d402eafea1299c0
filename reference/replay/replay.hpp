// Replay of a trace (docs/trace-format.md): validates, line by line, a
// sequence of operations written by revmesh or by any other implementation.
//
// For each line: parse it (anything malformed is "unreadable", exit 2); check that every
// removed element exists as an oriented simplex; apply the line to the mesh through its
// journaled mutators (remove, create new vertices, add, move; then vertices of removed
// elements left in no element die); then judge it: the line's footprint must pass
// check_operation (I1, I2 for new elements, I3 locally, I4: same exact measure and same
// region boundary in both spaces) and the shape its op name promises (a flip23 really is
// 2 -> 3 around the apexes' edge, a contraction really merges one vertex into a
// neighbour, ...). `deform` lines are deformations, not remeshing: they may move any
// vertex in world space and may invert elements, but never change material positions.
// Replay stops at the first failing line, which is undone; with `reverse`, every line
// is undone and the mesh compared bit-for-bit with the start (I5).
#pragma once

#include <cstdint>
#include <functional>
#include <istream>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "reference/io/io.hpp"
#include "reference/mesh/mesh.hpp"

namespace revmesh {

// The judgement of one trace line.
struct ReplayLine {
  std::size_t line = 0;  // 1-based line number in the trace file
  std::string op;        // the line's "op" (empty if unreadable before it was known)
  bool ok = true;
  // Failure: "I1".."I4", "trace" (the line does not describe what it claims, e.g. no such
  // element or the wrong shape for its op) or "unreadable" (malformed JSON or values).
  // Success with a note: "" and kind "unknown_op".
  std::string invariant;
  std::string kind;  // e.g. "no_such_element", "wrong_orientation", "region_boundary_changed"
  std::vector<std::int64_t> elements;  // element slots of the mesh, where relevant
  // The same elements as the trace names them: by their vertex ids, as stored.
  std::vector<std::vector<std::int64_t>> element_vertices;
  std::vector<std::int64_t> vertices;             // vertex ids of the trace, where relevant
  std::vector<std::vector<std::int64_t>> facets;  // facets named, e.g. by boundary_changed
  std::vector<std::pair<std::string, std::string>> exact;  // exact values (Violation::exact)
  std::string message;
  std::string hint;  // a likely cause, e.g. 1-based ids ("" if none)
  // Every violation found on a failing line, as "I4 kind: message" (the first is the
  // headline above).
  std::vector<std::string> all;
};

struct ReplayOptions {
  bool reverse = false;          // undo every line at the end and compare with the start
  std::size_t max_examples = 5;  // violations kept per kind by the checker
  bool check_start = true;       // check the starting mesh (I1, I3) before the first line
  // How the start check names elements (CheckOptions::element_name): as the mesh file does.
  std::function<std::string(EId)> start_element_name = {};
};

struct ReplayReport {
  int dimension = 0;
  std::size_t lines_read = 0;       // trace lines looked at (blank lines included)
  std::vector<ReplayLine> results;  // one per non-blank line judged, in order
  // Index into results of the first failing line; absent if every line is valid.
  std::optional<std::size_t> first_failure;
  bool reversed = false;           // reverse was requested and performed
  bool restored = false;           // ... and the mesh equals the start bit-for-bit
  std::string restore_difference;  // first difference if not restored
  // A failure of the starting mesh itself (line 0): invalid before any line.
  bool start_invalid = false;
  // The trace's header line names another start mesh (kind wrong_start_mesh).
  bool wrong_start = false;
  // The header line, if the trace has one (its start as written; empty sha256 if absent).
  bool has_header = false;
  long long header_vertices = -1, header_elements = -1;
  std::string header_sha256;

  bool ok() const { return !first_failure && !start_invalid && (!reversed || restored); }
  bool unreadable() const {
    return first_failure && results[*first_failure].invariant == "unreadable";
  }
  const ReplayLine* failure() const { return first_failure ? &results[*first_failure] : nullptr; }
  // 0 all valid (and restored with reverse), 1 a line failed or no restore, 2 unreadable
  // input or a trace written for another mesh.
  int exit_code() const { return unreadable() || wrong_start ? 2 : ok() ? 0 : 1; }
};

// Replays trace against m (which it changes: after the call m is the mesh after the
// last valid line, or the start again with reverse). Never throws for bad traces.
template <int D>
ReplayReport replay(Mesh<D>& m, std::istream& trace, const ReplayOptions& opt = {});

// Sees every judged line, valid or not, right after its verdict: `m` is the mesh with the
// line applied (a failing line is shown before it is undone; one that failed before
// anything was applied, e.g. no_such_element or unreadable, leaves m as it was) and
// footprint_since(m, mark) is what the line did. The trace viewer (reference/cli/cmd_view.cpp)
// draws each line from this.
template <int D>
using ReplayObserver =
    std::function<void(const ReplayLine& verdict, const Mesh<D>& m, std::size_t mark)>;
template <int D>
ReplayReport replay(Mesh<D>& m, std::istream& trace, const ReplayOptions& opt,
                    const ReplayObserver<D>& observe);

// The mesh after replay, by vertex slot (the trace's ids): world and material
// coordinates (NaN for dead slots), which slots are alive, and the alive elements in
// slot order.
struct ReplayFinal {
  int dim = 0;
  std::vector<double> world, material;
  std::vector<std::uint8_t> alive;
  std::vector<std::int64_t> cells;
};

// Replays against a mesh read from a file (or given as arrays). The start check names
// elements as the file does (io::cell_name), unless opt says otherwise; `final`, if
// given, receives the mesh at the end.
ReplayReport replay_raw(const io::RawMesh& raw, std::istream& trace, const ReplayOptions& opt,
                        ReplayFinal* final = nullptr);

// Reads the mesh (any format io::read_mesh knows) and the trace file and replays.
// Unreadable files become an unreadable failure at line 0 (exit 2), never an exception.
ReplayReport replay_files(const std::string& mesh_path, const std::string& trace_path,
                          const ReplayOptions& opt = {});

// `revmesh replay --mesh FILE --trace FILE [--reverse] [--json]` (reference/cli/cmd_replay.cpp).
struct ReplayArgs {
  std::string mesh, trace;
  bool reverse = false;
  bool json = false;
};
int cmd_replay(const ReplayArgs& a);

}  // namespace revmesh
