/// \file
/// The reports of `revmesh check` and `revmesh replay`, as JSON text and as the text the
/// command prints, in one place so that the command line and the Python module
/// (python/revmesh_module.cpp) give the same content.
///
/// Verdicts name elements as their source does: `check` as the mesh file does
/// (io::cell_name: a gmsh tag, a Medit number, a .vtu cell index, a row of an array),
/// replay by their vertex ids as the trace does. Messages carry decimals; the exact values
/// behind them (rationals "p/q") are only in the JSON, under "exact".
#pragma once

#include <cstddef>
#include <string>

#include "reference/io/io.hpp"
#include "reference/replay/replay.hpp"

namespace revmesh {

/// How check_report() judges and reports a mesh.
struct CheckSettings {
  std::string metric = "quality";  ///< quality | dirichlet, for the statistics
  std::size_t max_examples = 5;    ///< violations kept per kind
};

/// What `revmesh check` returns and prints for one mesh.
struct CheckOutcome {
  int exit_code = 0;  ///< 0 valid, 1 invalid
  std::string json;   ///< the --json report (pretty-printed, 2 spaces)
  std::string text;   ///< what `revmesh check` prints without --json
};

/// Judges raw with check_mesh() (I1-I3 in world space; I1 in material space too if raw
/// carries material positions), exactly, plus quality statistics. `file` names the mesh in
/// the report. raw must be of dimension 2 or 3.
CheckOutcome check_report(const io::RawMesh& raw, const std::string& file,
                          const CheckSettings& s = {});

/// The JSON error object for input that cannot be read: {"file", "valid": false,
/// "exit_code": 2, "error": {"kind": "unreadable", "message"}}.
std::string unreadable_json(const std::string& file, const std::string& message);

/// The --json report of replay (`revmesh replay --json`). `mesh` and `trace` name the
/// inputs.
std::string replay_json(const ReplayReport& rep, const std::string& mesh, const std::string& trace);
/// What `revmesh replay` prints without --json.
struct ReplayText {
  /// The text for stdout, and the error for stderr ("" if none).
  ///@{
  std::string out, error;
  ///@}
};
/// The text (stdout) and error (stderr, "" if none) of `revmesh replay` for rep. `mesh`
/// and `trace` name the inputs.
ReplayText replay_text(const ReplayReport& rep, const std::string& mesh, const std::string& trace);

}  // namespace revmesh
