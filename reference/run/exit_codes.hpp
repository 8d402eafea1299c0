/// \file
/// The exit codes of revmesh's commands, its one-line error message, and the version it was
/// built from. Shared by the run (reference/run/run.cpp, whose cmd_run is the `run` command)
/// and the command line on top (reference/cli/).
///   0 ok, 1 invalid mesh / failed check, 2 bad usage or unreadable input, 3 an invariant
///   violated inside revmesh, 4 a step ended with inverted world elements, 130 interrupted
///   (SIGINT / SIGTERM: the run stopped after a whole step and wrote its outputs).
#pragma once

#include <string>

namespace revmesh {

/// The process exit codes of every revmesh command (see the file comment).
enum ExitCode {
  kExitOk = 0,            ///< ok
  kExitInvalid = 1,       ///< invalid mesh / failed check
  kExitUsage = 2,         ///< bad usage or unreadable input
  kExitBug = 3,           ///< an invariant violated inside revmesh (a bug)
  kExitInverted = 4,      ///< a step ended with inverted world elements
  kExitInterrupted = 130  ///< interrupted by SIGINT / SIGTERM after a whole step
};

/// The version revmesh was built from, for --version and summary.json.
const char* revmesh_version();
/// The source commit revmesh was built from ("unknown" outside git; with "-dirty" when the
/// tree had uncommitted changes), for --version and summary.json.
const char* revmesh_commit();

/// Prints `revmesh: error: MESSAGE` (one line) on stderr.
void print_error(const std::string& message);

}  // namespace revmesh
