// The revmesh subcommands. Each returns the process exit code (README, "The command"):
// 0 ok, 1 invalid mesh / failed check, 2 bad usage or unreadable input, 3 an invariant
// violated inside revmesh, 4 a step ended with inverted world elements, 130 interrupted
// (SIGINT / SIGTERM: the run stopped after a whole step and wrote its outputs).
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace revmesh {

enum ExitCode {
  kExitOk = 0,
  kExitInvalid = 1,
  kExitUsage = 2,
  kExitBug = 3,
  kExitInverted = 4,
  kExitInterrupted = 130
};

// The version and the source commit revmesh was built from ("unknown" outside git; with
// "-dirty" when the tree had uncommitted changes), for --version and summary.json.
const char* revmesh_version();
const char* revmesh_commit();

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

// "revmesh: error: <message>" on stderr.
void print_error(const std::string& message);

}  // namespace revmesh
