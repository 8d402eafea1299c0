// `revmesh run`: the deformation driver. Per step: deform (journaled world moves),
// record stats, remesh (Algorithm 1), check the whole mesh, record stats, write a frame.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "reference/io.hpp"

namespace revmesh {

struct RunOptions {
  std::string mesh;    // empty: the built-in bar; also builtin:bar, builtin:rect
  std::string deform;  // empty: twist in 3D, stretch in 2D
  std::optional<double> amount;
  int steps = 100;
  std::string move;    // all | boundary (default: boundary)
  std::string metric;  // quality | dirichlet (default: quality in 2D, dirichlet in 3D)
  std::string dirichlet_reference = "regular";
  std::string tet_harmonic = "inverse-square";
  std::optional<double> threshold;
  int iterations = 3;
  std::string verify = "local";
  bool no_control_mesh = false;
  bool undo = false;
  std::string trace;
  bool view = false;  // then DIR/view.html of the run's trace (cli.cpp, reference/view.hpp)
  std::uint64_t seed = 0;
  std::string frames = "all";  // all | none | K
  std::string format = "vtu";  // vtu | msh | mesh: the frames' and final mesh's file format
  std::string out = "out/run";
  bool quiet = false;
  bool refine_boundary = false;         // the boundary refinement pass before the first step
  bool retry_rejected = false;          // RemeshConfig::remember_rejections off
  bool check_rejection_memory = false;  // tests: RemeshConfig::check_rejection_memory
};

// Returns the exit code (see commands.hpp).
int cmd_run(RunOptions o);

// The run's outcome, for `experiment` and tests.
struct RunOutcome {
  int exit_code = 0;
  bool restored = false;
  std::int64_t steps_with_inverted = 0;
};
RunOutcome run_driver(const RunOptions& o);

// The mesh a run starts from: builtin:bar (also for ""), builtin:rect, or a mesh file.
io::RawMesh run_input_mesh(const std::string& mesh);

}  // namespace revmesh
