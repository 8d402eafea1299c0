// `revmesh experiment NAME [--out DIR]`: the thesis's chapter 5 experiments, re-run.
//
//   2d-stretch    section 5.1.1: the rectangle stretched to 1.5x, boundary vertices driven
//   2d-compress   section 5.1.2: the rectangle compressed to 0.66x
//   2d-threshold  section 5.1.3: the compress set-up for q_min = 0.1, 0.2, ..., 0.7
// Each run writes what `revmesh run` writes; then scripts/plot_experiment.py (if
// /usr/bin/python3 with matplotlib is there) draws the PNG figures.
#include <cstdlib>
#include <filesystem>
#include <iostream>

#include "reference/commands.hpp"
#include "reference/io.hpp"
#include "reference/run.hpp"

#ifndef REVMESH_SOURCE_DIR
#define REVMESH_SOURCE_DIR "."
#endif

namespace revmesh {

namespace {
RunOptions thesis_2d(const std::string& deform, double amount, const std::string& out) {
  RunOptions o;
  o.mesh = "builtin:rect";
  o.deform = deform;
  o.amount = amount;
  o.steps = 100;
  o.move = "boundary";  // "only the boundary vertices are moved by the deformation"
  o.metric = "quality";
  o.threshold = 0.5;
  o.iterations = 3;
  o.out = out;
  o.quiet = true;
  return o;
}

std::string scripts_dir() {
  if (const char* env = std::getenv("REVMESH_SCRIPTS")) return env;
  return std::string(REVMESH_SOURCE_DIR) + "/scripts";
}

int plot(const std::string& dir, const std::string& name) {
  const std::string script = scripts_dir() + "/plot_experiment.py";
  if (!std::filesystem::exists(script) || !std::filesystem::exists("/usr/bin/python3")) {
    std::cerr << "revmesh: warning: " << script
              << " or /usr/bin/python3 not found: CSVs written, no plots\n";
    return kExitOk;
  }
  const std::string cmd = "/usr/bin/python3 '" + script + "' '" + dir + "' '" + name + "'";
  return std::system(cmd.c_str()) == 0 ? kExitOk : kExitUsage;
}
}  // namespace

int cmd_experiment(const std::string& name, const std::string& out_arg) {
  const std::string out = out_arg.empty() ? "out/" + name : out_arg;
  std::vector<RunOptions> runs;
  if (name == "2d-stretch") {
    runs.push_back(thesis_2d("stretch", 1.5, out));
  } else if (name == "2d-compress") {
    runs.push_back(thesis_2d("compress", 0.66, out));
  } else if (name == "2d-threshold") {
    for (int q = 1; q <= 7; ++q) {
      char sub[16];
      std::snprintf(sub, sizeof sub, "/q0.%d0", q);
      RunOptions o = thesis_2d("compress", 0.66, out + sub);
      o.threshold = q / 10.0;
      o.frames = "none";
      runs.push_back(o);
    }
  } else {
    print_error("unknown experiment '" + name + "' (2d-stretch, 2d-compress, 2d-threshold)");
    return kExitUsage;
  }
  for (const auto& o : runs) {
    std::cerr << "experiment " << name << ": running into " << o.out << "\n";
    RunOutcome r;
    try {
      r = run_driver(o);
    } catch (const std::filesystem::filesystem_error& e) {
      print_error(o.out + ": cannot write the output directory: " + e.code().message());
      return kExitUsage;
    } catch (const io::IoError& e) {
      print_error(e.what());
      return kExitUsage;
    }
    // Inverted elements at the end of a step are a result here, not a failure.
    if (r.exit_code != kExitOk && r.exit_code != kExitInverted) return r.exit_code;
  }
  return plot(out, name);
}

}  // namespace revmesh
