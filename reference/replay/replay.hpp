/// \file
/// Replay of a trace (docs/trace-format.md): validates, line by line, a
/// sequence of operations written by revmesh or by any other implementation.
///
/// For each line: parse it (anything malformed is "unreadable", exit 2); check that every
/// removed element exists as an oriented simplex; apply the line to the mesh through its
/// journaled mutators (remove, create new vertices, add, move; then vertices of removed
/// elements left in no element die); then judge it: the line's footprint must pass
/// check_operation (I1, I2 for new elements, I3 locally, I4: same exact measure and same
/// region boundary in both spaces) and the shape its op name promises (a flip23 really is
/// 2 -> 3 around the apexes' edge, a contraction really merges one vertex into a
/// neighbour, ...). `deform` lines are deformations, not remeshing: they may move any
/// vertex in world space and may invert elements, but never change material positions.
/// Replay stops at the first failing line, which is undone; with `reverse`, every line
/// is undone and the mesh compared bit-for-bit with the start (I5).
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

/// The judgement of one trace line.
struct ReplayLine {
  /// 1-based line number in the trace file.
  std::size_t line = 0;  // 1-based line number in the trace file
  std::string op;        // the line's "op" (empty if unreadable before it was known)
  /// True iff the line is valid (a note, such as unknown_op, leaves it valid).
  bool ok = true;
  /// Failure: "I1".."I4", "trace" (the line does not describe what it claims, e.g. no such
  /// element or the wrong shape for its op) or "unreadable" (malformed JSON or values).
  /// Success with a note: "" and kind "unknown_op".
  std::string invariant;
  /// What exactly is wrong, as a stable identifier.
  std::string kind;  // e.g. "no_such_element", "wrong_orientation", "region_boundary_changed"
  /// Element slots of the mesh, where relevant.
  std::vector<std::int64_t> elements;  // element slots of the mesh, where relevant
  /// The same elements as the trace names them: by their vertex ids, as stored.
  std::vector<std::vector<std::int64_t>> element_vertices;
  /// Vertex ids of the trace, where relevant.
  std::vector<std::int64_t> vertices;             // vertex ids of the trace, where relevant
  std::vector<std::vector<std::int64_t>> facets;  // facets named, e.g. by boundary_changed
  std::vector<std::pair<std::string, std::string>> exact;  // exact values (Violation::exact)
  /// One line for people (decimals; the exact values are in `exact`).
  std::string message;
  /// A likely cause, e.g. 1-based ids ("" if none).
  std::string hint;  // a likely cause, e.g. 1-based ids ("" if none)
  /// Every violation found on a failing line, as "I4 kind: message" (the first is the
  /// headline above).
  std::vector<std::string> all;
};
/// \var ReplayLine::op
/// The line's "op" (empty if unreadable before it was known).

/// \var ReplayLine::facets
/// Facets named, as vertex ids, e.g. by boundary_changed.

/// \var ReplayLine::exact
/// Exact values behind the message, as rationals "p/q" (as Violation::exact).

/// How replay() judges a trace.
struct ReplayOptions {
  /// Undo every line at the end and compare with the start bit-for-bit (I5).
  bool reverse = false;          // undo every line at the end and compare with the start
  std::size_t max_examples = 5;  // violations kept per kind by the checker
  bool check_start = true;       // check the starting mesh (I1, I3) before the first line
  /// Keep the verdict of every valid line in ReplayReport::results. False: only the lines
  /// with a note and the failure are kept (ReplayReport::verdicts still counts them all),
  /// so that a long trace's replay does not hold a verdict of some 300 bytes per line.
  bool keep_valid_lines = true;
  /// How the start check names elements (CheckOptions::element_name): as the mesh file does.
  std::function<std::string(EId)> start_element_name = {};
};
/// \var ReplayOptions::max_examples
/// Violations kept per kind by the checker.

/// \var ReplayOptions::check_start
/// Check the starting mesh (I1, I3) before the first line.

/// The outcome of a replay: one verdict per line, the first failure, and, with reverse,
/// whether the start came back.
struct ReplayReport {
  /// 2 or 3 once known (0 if the mesh could not be read).
  int dimension = 0;
  /// Trace lines looked at (blank lines included).
  std::size_t lines_read = 0;       // trace lines looked at (blank lines included)
  std::vector<ReplayLine> results;  // the verdicts kept, in order (see below)
  /// How many verdicts were reached: results.size() when every valid line is kept
  /// (ReplayOptions::keep_valid_lines).
  std::size_t verdicts = 0;
  /// Index into results of the first failing line; absent if every line is valid.
  std::optional<std::size_t> first_failure;
  /// Reverse was requested and performed.
  bool reversed = false;           // reverse was requested and performed
  bool restored = false;           // ... and the mesh equals the start bit-for-bit
  std::string restore_difference;  // first difference if not restored
  /// A failure of the starting mesh itself (line 0): invalid before any line.
  bool start_invalid = false;
  /// The trace's header line names another start mesh (kind wrong_start_mesh).
  bool wrong_start = false;
  /// The header line, if the trace has one (its start as written; empty sha256 if absent).
  bool has_header = false;
  /// The header's vertex and element counts (-1 without a header).
  ///@{
  long long header_vertices = -1, header_elements = -1;
  ///@}
  /// The header's SHA-256 of the start mesh (see trace_start()).
  std::string header_sha256;

  /// True iff every line is valid, the start was valid and, with reverse, restored.
  bool ok() const { return !first_failure && !start_invalid && (!reversed || restored); }
  /// True iff the first failure is an unreadable line or file.
  bool unreadable() const {
    return first_failure && results[*first_failure].invariant == "unreadable";
  }
  /// The first failing line's verdict, or null.
  const ReplayLine* failure() const { return first_failure ? &results[*first_failure] : nullptr; }
  /// 0 all valid (and restored with reverse), 1 a line failed or no restore, 2 unreadable
  /// input or a trace written for another mesh.
  int exit_code() const { return unreadable() || wrong_start ? 2 : ok() ? 0 : 1; }
};
/// \var ReplayReport::results
/// One verdict per non-blank line judged, in order (judging stops at the first failure);
/// without ReplayOptions::keep_valid_lines, only those with a note and the failure.

/// \var ReplayReport::restored
/// With reverse: the mesh equals the start bit-for-bit after undoing every line.

/// \var ReplayReport::restore_difference
/// The first difference (Mesh::first_difference) if not restored.

/// Replays trace against m (which it changes: after the call m is the mesh after the
/// last valid line, or the start again with reverse). Never throws for bad traces.
/// Each line is applied through m's journaled mutators and judged by check_operation()
/// (I1, I2, I3 locally, I4) and by the shape its op name promises; the first failing line
/// is undone and ends the replay. Replay uses no remesher code: it judges a trace
/// without the code that wrote it. The lines stay in m's journal with reverse, or if the
/// journal was not empty at the start; otherwise it is emptied after each valid line
/// (a long trace would otherwise keep its whole history).
template <int D>
ReplayReport replay(Mesh<D>& m, std::istream& trace, const ReplayOptions& opt = {});

/// Sees every judged line, valid or not, right after its verdict: `m` is the mesh with the
/// line applied (a failing line is shown before it is undone; one that failed before
/// anything was applied, e.g. no_such_element or unreadable, leaves m as it was) and
/// footprint_since(m, mark) is what the line did. The trace viewer (reference/cli/cmd_view.cpp)
/// draws each line from this.
template <int D>
using ReplayObserver =
    std::function<void(const ReplayLine& verdict, const Mesh<D>& m, std::size_t mark)>;
/// replay(), calling observe after every judged line.
template <int D>
ReplayReport replay(Mesh<D>& m, std::istream& trace, const ReplayOptions& opt,
                    const ReplayObserver<D>& observe);

/// The mesh after replay, by vertex slot (the trace's ids): world and material
/// coordinates (NaN for dead slots), which slots are alive, and the alive elements in
/// slot order.
struct ReplayFinal {
  /// 2 or 3.
  int dim = 0;
  /// dim coordinates per vertex slot, in world and material space (NaN for dead slots).
  ///@{
  std::vector<double> world, material;
  ///@}
  /// 1 for an alive vertex slot.
  std::vector<std::uint8_t> alive;
  /// dim + 1 vertex ids per alive element, in slot order.
  std::vector<std::int64_t> cells;
};

/// Replays against a mesh read from a file (or given as arrays). The start check names
/// elements as the file does (io::cell_name), unless opt says otherwise; `final`, if
/// given, receives the mesh at the end.
ReplayReport replay_raw(const io::RawMesh& raw, std::istream& trace, const ReplayOptions& opt,
                        ReplayFinal* final = nullptr);

/// Reads the mesh (any format io::read_mesh knows) and the trace file and replays.
/// Unreadable files become an unreadable failure at line 0 (exit 2), never an exception.
ReplayReport replay_files(const std::string& mesh_path, const std::string& trace_path,
                          const ReplayOptions& opt = {});

/// `revmesh replay --mesh FILE --trace FILE [--reverse] [--json]` (reference/cli/cmd_replay.cpp).
struct ReplayArgs {
  /// The mesh file and the trace file.
  ///@{
  std::string mesh, trace;
  ///@}
  /// --reverse: undo every line and require the start back (I5).
  bool reverse = false;
  /// --json: print the report as JSON (replay_json()).
  bool json = false;
};
/// Runs `revmesh replay`: prints the verdict and returns the exit code
/// (ReplayReport::exit_code()).
int cmd_replay(const ReplayArgs& a);

}  // namespace revmesh
