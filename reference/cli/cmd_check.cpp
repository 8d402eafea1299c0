// revmesh check MESH [--rest MESH] [--json]: validates any triangle or tetrahedral mesh
// against I1–I3 and reports counts, orientations, violations and quality statistics
// (reference/replay/reports.cpp). Unreadable input is exit 2, with a JSON error object under
// --json.
#include <iostream>

#include "reference/cli/commands.hpp"
#include "reference/replay/reports.hpp"

namespace revmesh {

int cmd_check(const CheckArgs& a) {
  io::RawMesh raw;
  auto refuse = [&](const std::string& message) {
    if (a.json) std::cout << unreadable_json(a.mesh, message);
    print_error(message);
    return kExitUsage;
  };
  try {
    raw = io::read_mesh(a.mesh);
    if (!a.rest.empty()) {
      const io::RawMesh rest = io::read_mesh(a.rest);
      if (rest.dim != raw.dim || rest.cells != raw.cells ||
          rest.num_vertices() != raw.num_vertices())
        return refuse(a.rest + ": rest mesh must have the same vertices and elements as " + a.mesh);
      raw.material = rest.world;
    }
  } catch (const io::IoError& e) {
    return refuse(e.what());
  }
  CheckSettings s;
  s.metric = a.metric;
  s.max_examples = a.max_examples;
  const CheckOutcome out = check_report(raw, a.mesh, s);
  std::cout << (a.json ? out.json : out.text);
  return out.exit_code == 0 ? kExitOk : kExitInvalid;
}

}  // namespace revmesh
