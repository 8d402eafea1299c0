// The exit codes of revmesh's commands, its one-line error message, and the version it was
// built from. Shared by the run (reference/run/run.cpp, whose cmd_run is the `run` command)
// and the command line on top (reference/cli/).
//   0 ok, 1 invalid mesh / failed check, 2 bad usage or unreadable input, 3 an invariant
//   violated inside revmesh, 4 a step ended with inverted world elements, 130 interrupted
//   (SIGINT / SIGTERM: the run stopped after a whole step and wrote its outputs).
#pragma once

#include <string>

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

// "revmesh: error: <message>" on stderr.
void print_error(const std::string& message);

}  // namespace revmesh
