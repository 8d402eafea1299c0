// The revmesh subcommands not declared by their own layer (cmd_run: reference/run/run.hpp,
// cmd_replay: reference/replay/replay.hpp, cmd_view: reference/cli/view.hpp). Each returns
// the process exit code (reference/run/exit_codes.hpp).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "reference/run/exit_codes.hpp"

namespace revmesh {

struct CheckArgs {
  std::string mesh;
  std::string rest;
  bool json = false;
  std::string metric = "quality";
  std::size_t max_examples = 5;
};
int cmd_check(const CheckArgs& a);

struct GenerateArgs {
  std::string shape;  // rect | box
  std::vector<double> size;
  std::optional<double> h;
  bool uniform_diagonals = false;
  std::string out;
  std::string msh_version = "4.1";
  std::string vtu_encoding = "base64";
};
int cmd_generate(const GenerateArgs& a);

struct ExperimentArgs {
  std::string name;
  std::string out;       // default out/NAME
  bool plan = false;     // print the runs as self-contained `revmesh run` commands
  bool collect = false;  // only draw the figures from the runs of a plan
};
int cmd_experiment(const ExperimentArgs& a);

}  // namespace revmesh
