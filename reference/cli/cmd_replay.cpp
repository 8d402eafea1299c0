// revmesh replay --mesh FILE --trace FILE [--reverse] [--json]: validates a trace of
// operations line by line (reference/replay/replay.hpp). Exit 0 every line valid (and, with
// --reverse, the start restored bit-for-bit), 1 a line failed, 2 unreadable input or a
// trace written for another mesh. The reports are in reference/replay/reports.cpp.
#include <iostream>

#include "reference/cli/commands.hpp"
#include "reference/replay/replay.hpp"
#include "reference/replay/reports.hpp"

namespace revmesh {

int cmd_replay(const ReplayArgs& a) {
  ReplayOptions opt;
  opt.reverse = a.reverse;
  opt.keep_valid_lines = false;  // the reports print the failure and the notes only
  const ReplayReport rep = replay_files(a.mesh, a.trace, opt);
  if (a.json) {
    std::cout << replay_json(rep, a.mesh, a.trace);
  } else {
    const ReplayText t = replay_text(rep, a.mesh, a.trace);
    std::cout << t.out;
    if (!t.error.empty()) print_error(t.error);
  }
  return rep.exit_code();
}

}  // namespace revmesh
