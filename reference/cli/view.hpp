/// \file
/// The trace viewer (docs/viewer.md): `revmesh view --mesh FILE --trace FILE -o view.html`
/// and `revmesh run --view`. revmesh replays the trace (reference/replay/replay.hpp) and writes one
/// self-contained HTML page: the viewer's script (built from viewer/ with three.js and
/// esbuild, embedded in the binary) and, as JSON, everything the page shows: the start
/// mesh in both spaces, every judged line's removed and added elements, new and moved
/// vertices, the adjacency and the quality and energy of the elements it changed, and
/// replay's verdict. The page computes no geometry and no verdict of its own.
#pragma once

#include <istream>
#include <optional>
#include <string>
#include <string_view>

#include "reference/io/io.hpp"
#include "reference/run/run.hpp"

namespace revmesh {

/// `revmesh view --mesh FILE --trace FILE -o view.html` (and the view of `run --view`).
struct ViewArgs {
  /// The mesh file, the trace file and the page to write.
  ///@{
  std::string mesh, trace, out;
  ///@}
  std::string metric;               ///< quality | dirichlet: the colouring the page opens with
  std::optional<double> threshold;  ///< marked on the legend (default 0.5 / 45)
  std::string dirichlet_reference = "regular";  ///< regular | rest (DirichletReference)
  std::string tet_harmonic = "inverse-square";  ///< inverse-square | plain (TetHarmonic)
};

/// Runs `revmesh view`. Exit 0 when the page was written, whatever the verdict (the page shows it;
/// one line on stdout says it); 2 for bad usage or unreadable input (mesh, trace file or a trace
/// line), with nothing written.
int cmd_view(const ViewArgs& a);

/// What the page is made of, for cmd_view and the tests.
struct ViewPage {
  std::string html;     ///< the whole page (empty if there is none: see error)
  std::string verdict;  ///< one line, as `revmesh replay` would print it
  int replay_exit = 0;  ///< replay's exit code (0 valid, 1 a line failed, 2 unreadable)
  std::string error;    ///< why there is no page (unreadable input), else empty
};
/// The page for mesh and trace (replayed here, with replay()). `mesh_name` and
/// `trace_name` are only shown. `steps` > 0 tells the page that the trace is a run's (the
/// page then counts its deformation steps). An unreadable trace line gives no page, only
/// `error`.
ViewPage make_view(const io::RawMesh& mesh, std::istream& trace, const ViewArgs& a,
                   const std::string& mesh_name, const std::string& trace_name, int steps = 0);

/// `run --view`: after the run (o.trace set, DIR/trace.jsonl by default), the view of its
/// own trace as DIR/view.html. Returns the run's exit code, or 2 if the view could not be
/// written after a successful run; writes nothing after a run that did not start (exit 1, 2).
int view_after_run(const RunOptions& o, int run_exit_code);

/// The page around the data, generated at build time (viewer/build.mjs); available() is
/// false in a build configured with -DREVMESH_VIEWER=OFF.
namespace viewer_page {
std::string_view head();  ///< The HTML before the data (the viewer's script included).
std::string_view tail();  ///< The HTML after the data.
bool available();         ///< False in a build without the viewer (then head and tail are empty).
}  // namespace viewer_page

}  // namespace revmesh
