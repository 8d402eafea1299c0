/// \file
/// The revmesh subcommands not declared by their own layer (cmd_run: reference/run/run.hpp,
/// cmd_replay: reference/replay/replay.hpp, cmd_view: reference/cli/view.hpp). Each returns
/// the process exit code (reference/run/exit_codes.hpp).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "reference/run/exit_codes.hpp"

namespace revmesh {

/// `revmesh check MESH [--rest MESH] [--json]`.
struct CheckArgs {
  std::string mesh;                ///< the mesh file
  std::string rest;                ///< --rest: the material mesh, same connectivity ("": none)
  bool json = false;               ///< --json: print the JSON report
  std::string metric = "quality";  ///< --metric: quality | dirichlet, for the statistics
  std::size_t max_examples = 5;    ///< --examples: offending ids kept per violation kind
};
/// Runs `revmesh check` (check_report()): exit 0 valid, 1 invalid, 2 unreadable.
int cmd_check(const CheckArgs& a);

/// `revmesh generate rect|box [--size X,Y[,Z]] [--h H] -o FILE`.
struct GenerateArgs {
  std::string shape;                    ///< rect | box
  std::vector<double> size;             ///< --size (empty: 2,1 / 1,1,3)
  std::optional<double> h;              ///< --h: the grid's edge length (default 0.2 / 0.25)
  bool uniform_diagonals = false;       ///< rect: every square cut along the same diagonal
  std::string out;                      ///< -o: the output file (.vtu .msh .mesh)
  std::string msh_version = "4.1";      ///< 2.2 | 4.1
  std::string vtu_encoding = "base64";  ///< ascii | base64 | base64-zlib
};
/// Runs `revmesh generate` (generate_rect() / generate_box(), then io::write_mesh()).
int cmd_generate(const GenerateArgs& a);

/// `revmesh experiment NAME [--out DIR] [--plan | --collect]`.
struct ExperimentArgs {
  std::string name;      ///< the experiment (README: the list)
  std::string out;       ///< default out/NAME
  bool plan = false;     ///< print the runs as self-contained `revmesh run` commands
  bool collect = false;  ///< only draw the figures from the runs of a plan
};
/// Runs `revmesh experiment`: the runs of one of the thesis's chapter-5 experiments and
/// its figures (or, with plan, only prints the runs; with collect, only draws).
int cmd_experiment(const ExperimentArgs& a);

}  // namespace revmesh
