// `revmesh experiment NAME [--out DIR]`: the thesis's chapter 5 experiments, re-run.
//
//   2d-stretch    section 5.1.1: the rectangle stretched to 1.5x, boundary vertices driven
//   2d-compress   section 5.1.2: the rectangle compressed to 0.66x
//   2d-threshold  section 5.1.3: the compress set-up for q_min = 0.1, 0.2, ..., 0.7
//   3d-twist-threshold   5.2.2.1: the bar twisted 180 degrees in 360 steps, surface
//                        driven, for d_max = 30, 35, 40, 45, 50 (figure 5.6)
//   3d-twist-timesteps   5.2.2.2: the same half turn in 9 ... 1800 steps, d_max 45 (5.7)
//   3d-stretch-threshold 5.2.3.1: the bar stretched to 1.7x in 300 steps, d_max = 30,
//                        35, 40 (figure 5.10)
//   3d-control-mesh      5.2.4: the half turn with and without the control mesh (5.13)
//   3d-twist-angles      5.2.2.3: 90, 180, 270, 360 degrees at 0.5 degrees a step,
//                        d_max 50 (figure 5.8)
//   3d-stretch-timesteps 5.2.3.2: the stretch to 1.7x in 10 ... 1000 steps, d_max 35
//                        and 40 (figure 5.11)
//   3d-stretch-factors   5.2.3.3: stretches of 1.5 ... 2.0 in the steps of table 5.1,
//                        d_max 40 (figure 5.12)
//   3d-reverse           5.2.5: the half turn and back in one run (--there-and-back),
//                        with --undo; the start is written as DIR/input.vtu
//   3d-pass-timings      5.2.1: the time of each pass, in the half turn at d_max 45 and
//                        the stretch to 1.7x at d_max 40
// Each run writes what `revmesh run` writes; then plot_experiment.py (2D) or
// plot_experiment3d.py (3D), from scripts/ in the source tree, if /usr/bin/python3 with
// matplotlib is there, draws the PNG figures. The binary finds them relative to itself, in
// ../share/revmesh/scripts (where `cmake --install` puts them, and where the build copies
// them next to the build tree's binary), so an installed revmesh needs no source tree;
// REVMESH_SCRIPTS overrides. With --plan the runs are printed as `revmesh run` commands instead,
// one a line, to run anywhere (GNU parallel, a Slurm job array: scripts/slurm-plan.sh);
// --collect then draws the figures from their outputs.
#include <cstdlib>
#include <filesystem>
#include <iostream>

#include "reference/cli/commands.hpp"
#include "reference/generate/generate.hpp"
#include "reference/io/io.hpp"
#include "reference/run/run.hpp"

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

// The thesis's 3D set-up (section 5.2): the built-in bar, surface vertices driven, the
// symmetric Dirichlet energy against the regular tetrahedron.
RunOptions thesis_3d(const std::string& deform, double amount, int steps, double d_max,
                     const std::string& out) {
  RunOptions o;
  o.mesh = "builtin:bar";
  o.deform = deform;
  o.amount = amount;
  o.steps = steps;
  o.move = "boundary";  // "applied the twist deformation to boundary vertices"
  o.metric = "dirichlet";
  o.threshold = d_max;
  o.iterations = 3;
  o.frames = "none";
  o.out = out;
  o.quiet = true;
  return o;
}

// BIN/../share/revmesh/scripts for the binary BIN/revmesh (Linux: /proc/self/exe).
std::string scripts_dir() {
  if (const char* env = std::getenv("REVMESH_SCRIPTS")) return env;
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) return "share/revmesh/scripts";
  return (exe.parent_path().parent_path() / "share" / "revmesh" / "scripts").string();
}

int plot(const std::string& dir, const std::string& name) {
  const std::string script =
      scripts_dir() + (name.rfind("3d-", 0) == 0 ? "/plot_experiment3d.py" : "/plot_experiment.py");
  if (!std::filesystem::exists(script) || !std::filesystem::exists("/usr/bin/python3")) {
    std::cerr << "revmesh: warning: " << script
              << " or /usr/bin/python3 not found: CSVs written, no plots\n";
    return kExitOk;
  }
  const std::string cmd = "/usr/bin/python3 '" + script + "' '" + dir + "' '" + name + "'";
  return std::system(cmd.c_str()) == 0 ? kExitOk : kExitUsage;
}

// The runs of experiment `name` into `out`; false for an unknown name.
bool experiment_runs(const std::string& name, const std::string& out,
                     std::vector<RunOptions>& runs) {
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
  } else if (name == "3d-twist-threshold") {
    for (int d : {30, 35, 40, 45, 50})
      runs.push_back(thesis_3d("twist", 180, 360, d, out + "/d" + std::to_string(d)));
  } else if (name == "3d-twist-timesteps") {
    for (int n : {9, 18, 45, 90, 180, 360, 900, 1800})
      runs.push_back(thesis_3d("twist", 180, n, 45, out + "/s" + std::to_string(n)));
  } else if (name == "3d-stretch-threshold") {
    for (int d : {30, 35, 40})
      runs.push_back(thesis_3d("stretch", 1.7, 300, d, out + "/d" + std::to_string(d)));
  } else if (name == "3d-control-mesh") {
    runs.push_back(thesis_3d("twist", 180, 360, 45, out + "/control"));
    RunOptions free = thesis_3d("twist", 180, 360, 45, out + "/no-control");
    free.no_control_mesh = true;
    runs.push_back(free);
  } else if (name == "3d-twist-angles") {
    for (int a : {90, 180, 270, 360})
      runs.push_back(thesis_3d("twist", a, 2 * a, 50, out + "/a" + std::to_string(a)));
  } else if (name == "3d-stretch-timesteps") {
    for (int d : {35, 40})
      for (int n : {10, 25, 50, 100, 200, 300, 500, 1000})
        runs.push_back(thesis_3d("stretch", 1.7, n, d,
                                 out + "/d" + std::to_string(d) + "-s" + std::to_string(n)));
  } else if (name == "3d-stretch-factors") {
    // Table 5.1: more steps for a larger stretch, about the same stretch per step.
    const std::pair<int, int> table[] = {{150, 265}, {160, 283}, {170, 300},
                                         {180, 318}, {190, 335}, {200, 353}};
    for (const auto& [f, n] : table)
      runs.push_back(thesis_3d("stretch", f / 100.0, n, 40, out + "/f" + std::to_string(f)));
  } else if (name == "3d-reverse") {
    RunOptions o = thesis_3d("twist", 180, 720, 45, out + "/there-and-back");
    o.there_and_back = true;  // 360 steps forward, 360 back
    o.undo = true;
    runs.push_back(o);
  } else if (name == "3d-pass-timings") {
    // The two jobs of this page (with every vertex driven, the half turn never reaches
    // d_max 45: nothing to time).
    runs.push_back(thesis_3d("twist", 180, 360, 45, out + "/twist"));
    runs.push_back(thesis_3d("stretch", 1.7, 300, 40, out + "/stretch"));
  } else {
    return false;
  }
  return true;
}

// A word for the shell, single-quoted where it needs to be.
std::string shell_word(const std::string& w) {
  if (!w.empty() && w.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                        "0123456789-_./:=+,") == std::string::npos)
    return w;
  std::string q = "'";
  for (char c : w) {
    if (c == '\'')
      q += "'\\''";  // end the quote, an escaped quote, quote again
    else
      q += c;
  }
  q += '\'';
  return q;
}

// The `revmesh run` command line of one run: self-contained (this binary's absolute
// path, an absolute output directory) and giving the same options back, so that the run
// writes what the experiment's own run writes (numbers in shortest round-trip form).
std::string run_command(const RunOptions& o) {
  std::error_code ec;
  std::string self = std::filesystem::canonical("/proc/self/exe", ec).string();
  if (ec) self = "revmesh";
  std::vector<std::string> w = {
      self,           "run",
      "--mesh",       o.mesh,
      "--deform",     o.deform,
      "--amount",     io::format_double(*o.amount),
      "--steps",      std::to_string(o.steps),
      "--move",       o.move,
      "--metric",     o.metric,
      "--threshold",  io::format_double(*o.threshold),
      "--iterations", std::to_string(o.iterations),
      "--frames",     o.frames,
      "--out",        std::filesystem::absolute(o.out).lexically_normal().string()};
  if (o.no_control_mesh) w.push_back("--no-control-mesh");
  if (o.there_and_back) w.push_back("--there-and-back");
  if (o.undo) w.push_back("--undo");
  if (o.quiet) w.push_back("--quiet");
  std::string line;
  for (const auto& x : w) {
    if (!line.empty()) line += ' ';
    line += shell_word(x);
  }
  return line;
}

// What the figures need besides the runs: 3d-reverse compares with its start mesh.
void write_extras(const std::string& name, const std::string& out) {
  if (name == "3d-reverse") {
    std::filesystem::create_directories(out);
    io::write_mesh(out + "/input.vtu", generate_box(BoxOptions{}));
  }
}
}  // namespace

int cmd_experiment(const ExperimentArgs& a) {
  const std::string& name = a.name;
  const std::string out = a.out.empty() ? "out/" + name : a.out;
  std::vector<RunOptions> runs;
  if (!experiment_runs(name, out, runs)) {
    print_error("unknown experiment '" + name +
                "' (2d-stretch, 2d-compress, 2d-threshold, 3d-twist-threshold, "
                "3d-twist-timesteps, 3d-stretch-threshold, 3d-control-mesh, "
                "3d-twist-angles, 3d-stretch-timesteps, 3d-stretch-factors, 3d-reverse, "
                "3d-pass-timings)");
    return kExitUsage;
  }
  if (a.plan && a.collect) {
    print_error("--plan and --collect exclude each other");
    return kExitUsage;
  }
  if (a.plan) {  // one line per run, in any order, on any machine that sees `out`
    for (const auto& o : runs) std::cout << run_command(o) << "\n";
    return kExitOk;
  }
  if (a.collect) {  // the runs of a plan, done elsewhere: check they finished, then plot
    for (const auto& o : runs)
      if (!std::filesystem::exists(o.out + "/summary.json") ||
          !std::filesystem::exists(o.out + "/stats.csv")) {
        print_error(o.out + ": no summary.json / stats.csv: this run of the plan has not run");
        return kExitUsage;
      }
    write_extras(name, out);
    return plot(out, name);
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
  write_extras(name, out);
  return plot(out, name);
}

}  // namespace revmesh
