/// \file
/// `revmesh run`: the deformation driver. Per step: deform (journaled world moves),
/// remesh (Algorithm 1), check, and, if the step ends with inverted elements, undo it and
/// do it again in halves (step recovery); then record stats and write a frame.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "reference/io/io.hpp"

namespace revmesh {

/// The options of `revmesh run` (one field per flag; the README lists them): what to
/// deform, how, how to remesh and check, and what to write. Empty or absent fields take the
/// defaults of the input's dimension.
struct RunOptions {
  std::string mesh;    ///< empty: the built-in bar; also builtin:bar, builtin:rect
  std::string deform;  ///< empty: twist in 3D, stretch in 2D
  /// --amount: the deformation's factor or angle (absent: the deformation's default).
  std::optional<double> amount;
  int steps = 100;              ///< --steps: deformation steps from t = 0 to t = 1
  bool there_and_back = false;  ///< the deformation forward, then back to the start
  std::string move;             ///< all | boundary (default: boundary)
  std::string metric;           ///< quality | dirichlet (default: quality in 2D, dirichlet in 3D)
  std::string dirichlet_reference = "regular";  ///< regular | rest (DirichletReference)
  std::string dirichlet_form = "squared";       ///< squared | thesis (eq. 3.3 as written)
  std::string tet_harmonic = "inverse-square";  ///< inverse-square | plain (TetHarmonic)
  /// --threshold: q_min or d_max (absent: 0.5 for quality, 45 for energy).
  std::optional<double> threshold;
  int iterations = 3;            ///< RemeshConfig::iterations
  bool smoothing_ascent = true;  ///< RemeshConfig::smoothing_ascent
  bool closing_sweep = true;     ///< RemeshConfig::closing_sweep
  std::string verify = "local";  ///< off | local | full (VerifyMode)
  bool no_control_mesh = false;  ///< RemeshConfig::control_mesh off
  bool undo = false;             ///< undo everything at the end; check the input is back
  std::optional<int> undo_to;    ///< undo back to the end of step K (0: the input) at the end
  /// Step recovery: a step that ends with inverted world elements is undone and done again
  /// as two halves, recursively, in at most this many pieces (1: no recovery).
  int max_substeps = 8;
  bool substep_above = false;  ///< recover steps that end above the threshold too
  std::string trace;           ///< the trace file to write ("" for none)
  bool view = false;  ///< then DIR/view.html of the run's trace (cli.cpp, reference/cli/view.hpp)
  std::uint64_t seed = 0;        ///< recorded in summary.json; nothing draws random numbers
  std::string frames = "all";    ///< all | none | K (every K-th step and the last)
  std::string format = "vtu";    ///< vtu | msh | mesh: the frames' and final mesh's file format
  std::string out = "out/run";   ///< the output directory
  bool quiet = false;            ///< no progress line
  bool refine_boundary = false;  ///< the boundary refinement pass before the first step
  bool retry_rejected = false;   ///< RemeshConfig::remember_rejections off
  bool check_rejection_memory = false;  ///< tests: RemeshConfig::check_rejection_memory
};

/// Runs `revmesh run` with its files (stats.csv, summary.json, frames, final mesh, trace)
/// in o.out. Returns the exit code (reference/run/exit_codes.hpp): 0, 2 for bad options or
/// an unreadable mesh, 1 for an invalid input mesh, 3 if an invariant broke inside revmesh,
/// 4 if a step still ended with inverted elements, 130 if interrupted.
int cmd_run(RunOptions o);

/// The run's outcome, for `experiment` and tests.
struct RunOutcome {
  int exit_code = 0;                     ///< as cmd_run's
  bool restored = false;                 ///< with undo / undo_to: the mesh came back bit-for-bit
  std::int64_t steps_with_inverted = 0;  ///< steps that still end with inverted elements
  std::int64_t steps_recovered = 0;      ///< steps that needed substeps and then ended well
  bool interrupted = false;              ///< SIGINT / SIGTERM: stopped after a whole step
};
/// The run of cmd_run, returning its outcome instead of only the exit code (it writes
/// the same files).
RunOutcome run_driver(const RunOptions& o);

/// A run step by step, for a program that wants to move back and forth: step() does the
/// next step (deformation, remeshing, check, step recovery), undo_to_step(k) goes back to
/// the end of step k through the journal, after which step() does step k + 1 again (the
/// same way: the run is deterministic). Nothing is written to files. step_mark(k) is the
/// journal length at the end of step k. Throws std::invalid_argument for an invalid input
/// mesh or a step not done, std::runtime_error when a step breaks an invariant (a bug).
class RunSession {
 public:
  /// Reads (or builds) o.mesh and checks it; o.trace is ignored. Throws
  /// std::invalid_argument for an invalid input mesh or bad options (io::IoError for an
  /// unreadable file).
  explicit RunSession(const RunOptions& o);
  ~RunSession();
  RunSession(const RunSession&) = delete;
  RunSession& operator=(const RunSession&) = delete;
  int steps() const { return steps_; }  ///< The number of steps of the whole run.
  int steps_done() const;               ///< Steps done so far (after undo: back to k).
  /// Does the next step; false (and nothing done) when every step is done. Throws
  /// std::runtime_error when the step breaks an invariant (a bug).
  bool step();
  /// Whether the last step ended with no inverted world element.
  bool last_step_injective() const { return last_injective_; }
  /// Undoes back to the end of step k (0: the input) through the journal: the mesh is then
  /// bit-for-bit what it was then. Throws std::invalid_argument unless 0 <= k <= steps_done().
  void undo_to_step(int k);
  /// The journal length at the end of step k; throws std::invalid_argument unless
  /// 0 <= k <= steps_done().
  std::size_t step_mark(int k) const;
  io::RawMesh mesh() const;  ///< the current mesh, with a frame's fields

  struct Impl;  ///< The session's state (run.cpp).

 private:
  std::unique_ptr<Impl> impl_;
  int steps_ = 0;
  bool last_injective_ = true;
};

/// The mesh a run starts from: builtin:bar (also for ""), builtin:rect, or a mesh file
/// (read with io::read_mesh, which throws io::IoError if it cannot be read).
io::RawMesh run_input_mesh(const std::string& mesh);

}  // namespace revmesh
