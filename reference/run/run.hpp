// `revmesh run`: the deformation driver. Per step: deform (journaled world moves),
// remesh (Algorithm 1), check, and, if the step ends with inverted elements, undo it and
// do it again in halves (step recovery); then record stats and write a frame.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "reference/io/io.hpp"

namespace revmesh {

struct RunOptions {
  std::string mesh;    // empty: the built-in bar; also builtin:bar, builtin:rect
  std::string deform;  // empty: twist in 3D, stretch in 2D
  std::optional<double> amount;
  int steps = 100;
  bool there_and_back = false;  // the deformation forward, then back to the start
  std::string move;             // all | boundary (default: boundary)
  std::string metric;           // quality | dirichlet (default: quality in 2D, dirichlet in 3D)
  std::string dirichlet_reference = "regular";
  std::string dirichlet_form = "squared";  // squared | thesis (eq. 3.3 as written)
  std::string tet_harmonic = "inverse-square";
  std::optional<double> threshold;
  int iterations = 3;
  std::string verify = "local";
  bool no_control_mesh = false;
  bool undo = false;
  std::optional<int> undo_to;  // undo back to the end of step K (0: the input) at the end
  // Step recovery: a step that ends with inverted world elements is undone and done again
  // as two halves, recursively, in at most this many pieces (1: no recovery).
  int max_substeps = 8;
  bool substep_above = false;  // recover steps that end above the threshold too
  std::string trace;
  bool view = false;  // then DIR/view.html of the run's trace (cli.cpp, reference/cli/view.hpp)
  std::uint64_t seed = 0;
  std::string frames = "all";  // all | none | K
  std::string format = "vtu";  // vtu | msh | mesh: the frames' and final mesh's file format
  std::string out = "out/run";
  bool quiet = false;
  bool refine_boundary = false;         // the boundary refinement pass before the first step
  bool retry_rejected = false;          // RemeshConfig::remember_rejections off
  bool check_rejection_memory = false;  // tests: RemeshConfig::check_rejection_memory
};

// Returns the exit code (reference/run/exit_codes.hpp).
int cmd_run(RunOptions o);

// The run's outcome, for `experiment` and tests.
struct RunOutcome {
  int exit_code = 0;
  bool restored = false;
  std::int64_t steps_with_inverted = 0;  // steps that still end with inverted elements
  std::int64_t steps_recovered = 0;      // steps that needed substeps and then ended well
  bool interrupted = false;              // SIGINT / SIGTERM: stopped after a whole step
};
RunOutcome run_driver(const RunOptions& o);

// A run step by step, for a program that wants to move back and forth: step() does the
// next step (deformation, remeshing, check, step recovery), undo_to_step(k) goes back to
// the end of step k through the journal, after which step() does step k + 1 again (the
// same way: the run is deterministic). Nothing is written to files. step_mark(k) is the
// journal length at the end of step k. Throws std::invalid_argument for an invalid input
// mesh or a step not done, std::runtime_error when a step breaks an invariant (a bug).
class RunSession {
 public:
  explicit RunSession(const RunOptions& o);
  ~RunSession();
  RunSession(const RunSession&) = delete;
  RunSession& operator=(const RunSession&) = delete;
  int steps() const { return steps_; }
  int steps_done() const;
  bool step();  // false when every step is done
  bool last_step_injective() const { return last_injective_; }
  void undo_to_step(int k);
  std::size_t step_mark(int k) const;
  io::RawMesh mesh() const;  // the current mesh, with a frame's fields

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
  int steps_ = 0;
  bool last_injective_ = true;
};

// The mesh a run starts from: builtin:bar (also for ""), builtin:rect, or a mesh file.
io::RawMesh run_input_mesh(const std::string& mesh);

}  // namespace revmesh
