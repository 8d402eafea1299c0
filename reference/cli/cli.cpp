// The revmesh command: parses the command line (CLI11) and dispatches to a subcommand.
#include <CLI/CLI.hpp>
#if defined(__GLIBC__)
#include <malloc.h>
#endif
#include <charconv>
#include <cstdint>
#include <iostream>
#include <string>

#include "reference/cli/commands.hpp"
#include "reference/cli/view.hpp"
#include "reference/replay/replay.hpp"
#include "reference/run/run.hpp"

namespace {
// A 64-bit unsigned integer in decimal, nothing else: CLI11 reads "-1" and anything past
// 2^64 - 1 as 2^64 - 1 without a word, so two different seeds would be recorded as one.
const CLI::Validator kUint64(
    [](std::string& text) -> std::string {
      std::uint64_t value = 0;
      const char* end = text.data() + text.size();
      const auto [ptr, ec] = std::from_chars(text.data(), end, value);
      if (text.empty() || ec != std::errc() || ptr != end)
        return "takes an integer from 0 to 18446744073709551615, not '" + text + "'";
      return "";
    },
    "UINT64");
}  // namespace

int main(int argc, char** argv) {
  using namespace revmesh;
#if defined(__GLIBC__)
  // glibc raises its mmap threshold whenever a large block is freed, so that later large
  // arrays come from the heap instead, where the room they leave behind is rarely given
  // back. A fixed threshold keeps every block of 128 KiB or more in a mapping of its own,
  // returned to the system when freed: a run's peak RSS is about 0.9 MB lower
  // (docs/performance.md).
  mallopt(M_MMAP_THRESHOLD, 128 * 1024);
#endif
  CLI::App app{"revmesh: verified local remeshing of triangle and tetrahedral meshes"};
  app.require_subcommand(1);
  const std::string version =
      std::string("revmesh ") + revmesh_version() + " (commit " + revmesh_commit() + ")";
  app.set_version_flag("--version", version);
  // Alone, --version must not need a subcommand (CLI11 checks that first).
  if (argc == 2 && std::string(argv[1]) == "--version") {
    std::cout << version << "\n";
    return kExitOk;
  }

  CheckArgs check;
  auto* c = app.add_subcommand("check", "validate a mesh against invariants I1-I3");
  c->add_option("mesh", check.mesh, "mesh file (.vtu .msh .mesh .node .ele)")->required();
  c->add_option("--rest", check.rest, "rest (material) mesh with the same connectivity");
  c->add_flag("--json", check.json, "machine-readable report");
  c->add_option("--metric", check.metric, "quality measure for the statistics")
      ->check(CLI::IsMember({"quality", "dirichlet"}));
  c->add_option("--examples", check.max_examples, "offending ids kept per violation kind");

  GenerateArgs gen;
  auto* g = app.add_subcommand("generate", "write a structured starting mesh");
  g->add_option("shape", gen.shape, "rect (triangles) or box (tetrahedra)")
      ->required()
      ->check(CLI::IsMember({"rect", "box"}));
  g->add_option("--size", gen.size, "extent X,Y or X,Y,Z (default 2,1 / 1,1,3)")->delimiter(',');
  g->add_option("--h", gen.h, "edge length of the grid (default 0.2 / 0.25)");
  g->add_flag("--uniform-diagonals", gen.uniform_diagonals,
              "rect: cut every square along the same diagonal");
  g->add_option("-o,--out", gen.out, "output file (.vtu .msh .mesh)")->required();
  g->add_option("--msh-version", gen.msh_version, "2.2 or 4.1")
      ->check(CLI::IsMember({"2.2", "4.1"}));
  g->add_option("--vtu-encoding", gen.vtu_encoding, "ascii, base64 or base64-zlib")
      ->check(CLI::IsMember({"ascii", "base64", "base64-zlib"}));

  RunOptions run;
  auto* r = app.add_subcommand("run", "deform a mesh step by step and remesh after each step");
  r->add_option("--mesh", run.mesh,
                "input mesh file, or builtin:bar (the default: the thesis's bar, 1x1x3, "
                "h 0.25) or builtin:rect (the thesis's rectangle, 2x1, h 0.2)");
  r->add_option("--deform", run.deform,
                "stretch | compress | twist | bend | keyframes:FILE (default: twist in 3D, "
                "stretch in 2D)");
  r->add_option("--amount", run.amount,
                "factor (stretch 1.5, compress 0.66) or angle in degrees (twist 180, bend 90)");
  r->add_option("--steps", run.steps, "number of deformation steps (default 100)");
  r->add_flag("--there-and-back", run.there_and_back,
              "deform forward over the first half of the steps and back to the start over "
              "the second (thesis 5.2.5)");
  r->add_option("--move", run.move,
                "vertices the deformation drives: boundary (default; the thesis's set-up, "
                "interior vertices move only by smoothing) or all")
      ->check(CLI::IsMember({"all", "boundary"}));
  r->add_option("--metric", run.metric, "quality (2D default) or dirichlet (3D default)")
      ->check(CLI::IsMember({"quality", "dirichlet"}));
  r->add_option("--dirichlet-reference", run.dirichlet_reference, "regular (default) or rest")
      ->check(CLI::IsMember({"regular", "rest"}));
  r->add_option("--dirichlet-form", run.dirichlet_form,
                "squared (default: ||J||^2 + ||J^-1||^2 - 2d, 0 for a perfect element) or thesis "
                "(its eq. 3.3 as written: unsquared norms, minus 2d)")
      ->check(CLI::IsMember({"squared", "thesis"}));
  r->add_option("--tet-harmonic", run.tet_harmonic,
                "inverse-square (Stellar, default) or plain (the thesis's code)")
      ->check(CLI::IsMember({"inverse-square", "plain"}));
  r->add_option("--threshold", run.threshold, "q_min (default 0.5) or d_max (default 45)");
  r->add_option("--iterations", run.iterations, "N of Algorithm 9 (default 3)")
      ->check(CLI::Range(1, 1000));
  r->add_flag("--smoothing-ascent,!--no-smoothing-ascent", run.smoothing_ascent,
              "3D: smoothing also climbs the worst goodness of the star, steepest ascent "
              "after the line search towards the Chebyshev centre (the default); "
              "--no-smoothing-ascent: the thesis's smoothing, the Chebyshev centre only");
  r->add_flag("--closing-sweep,!--no-closing-sweep", run.closing_sweep,
              "3D: after Algorithm 1, improve the elements made bad during the step and "
              "smooth those still bad after their turn (the default); --no-closing-sweep: "
              "the thesis's Algorithm 1");
  r->add_option("--verify", run.verify, "off | local (default) | full")
      ->check(CLI::IsMember({"off", "local", "full"}));
  r->add_flag("--no-control-mesh", run.no_control_mesh,
              "do not require material validity (thesis 5.2.4)");
  r->add_flag("--undo", run.undo, "undo everything at the end and compare with the input");
  r->add_option("--undo-to", run.undo_to,
                "undo the journal back to the end of step K at the end (0: the input) and write "
                "it as DIR/restored.*, byte-identical to the frame of step K");
  r->add_option("--max-substeps", run.max_substeps,
                "step recovery: a step that ends with inverted elements is undone and done "
                "again in halves, in at most this many pieces (default 8; 1: off)");
  r->add_flag("--substep-above", run.substep_above,
              "step recovery also for steps that end above the threshold");
  r->add_option("--trace", run.trace, "write every operation as JSON Lines (docs/trace-format.md)");
  r->add_flag("--view", run.view,
              "also write DIR/view.html, the trace viewer of the run (trace: --trace, else "
              "DIR/trace.jsonl)");
  r->add_option("--seed", run.seed, "recorded in summary.json; the passes draw no random numbers")
      ->check(kUint64);
  r->add_option("--frames", run.frames, "all (default), none, or every K-th step");
  r->add_option("--format", run.format,
                "file format of the frames and the final mesh: vtu (default), msh (gmsh 4.1) "
                "or mesh (Medit; world positions only)")
      ->check(CLI::IsMember({"vtu", "msh", "mesh"}));
  r->add_option("--out", run.out, "output directory (default out/run)");
  r->add_flag("--quiet", run.quiet, "no progress lines");
  r->add_flag("--refine-boundary", run.refine_boundary,
              "3D: split every boundary edge once before the first step (the thesis's "
              "boundary refinement pass, fig. 5.5c)");
  r->add_flag("--retry-rejected", run.retry_rejected,
              "try again operations rejected before on an unchanged neighbourhood (slower; "
              "the result is the same, which this flag lets you check)");

  ExperimentArgs experiment;
  auto* x = app.add_subcommand("experiment", "re-run one of the thesis's experiments");
  x->add_option("name", experiment.name,
                "2d-stretch | 2d-compress | 2d-threshold | 3d-twist-threshold | "
                "3d-twist-timesteps | 3d-stretch-threshold | 3d-control-mesh | "
                "3d-twist-angles | 3d-stretch-timesteps | 3d-stretch-factors | 3d-reverse | "
                "3d-pass-timings")
      ->required();
  x->add_option("--out", experiment.out, "output directory (default out/NAME)");
  x->add_flag("--plan", experiment.plan,
              "print each run as a self-contained `revmesh run` command, one a line (for GNU "
              "parallel or a Slurm job array), instead of running them");
  x->add_flag("--collect", experiment.collect,
              "draw the figures and tables from the outputs of a plan's runs in --out");

  ReplayArgs replay;
  auto* p = app.add_subcommand("replay", "validate a trace of operations line by line (I1-I5)");
  p->add_option("--mesh", replay.mesh, "the mesh the trace starts from")->required();
  p->add_option("--trace", replay.trace, "JSON Lines trace (docs/trace-format.md)")->required();
  p->add_flag("--reverse", replay.reverse,
              "undo every line at the end and compare with the start bit-for-bit");
  p->add_flag("--json", replay.json, "machine-readable report");

  ViewArgs view;
  auto* v = app.add_subcommand("view", "write a trace viewer: one self-contained HTML page");
  v->add_option("--mesh", view.mesh, "the mesh the trace starts from")->required();
  v->add_option("--trace", view.trace, "JSON Lines trace (docs/trace-format.md)")->required();
  v->add_option("-o,--out", view.out, "the page to write (.html)")->required();
  v->add_option("--metric", view.metric,
                "colouring it opens with: quality (2D default) or dirichlet")
      ->check(CLI::IsMember({"quality", "dirichlet"}));
  v->add_option("--threshold", view.threshold, "marked on the legend (default 0.5 / 45)");
  v->add_option("--dirichlet-reference", view.dirichlet_reference, "regular (default) or rest")
      ->check(CLI::IsMember({"regular", "rest"}));
  v->add_option("--tet-harmonic", view.tet_harmonic, "inverse-square (default) or plain")
      ->check(CLI::IsMember({"inverse-square", "plain"}));

  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    print_error(e.what());
    return kExitUsage;
  }
  auto dispatch = [&]() -> int {
    if (c->parsed()) return cmd_check(check);
    if (g->parsed()) return cmd_generate(gen);
    if (r->parsed()) {
      if (run.view && run.trace.empty()) run.trace = run.out + "/trace.jsonl";
      return run.view ? view_after_run(run, cmd_run(run)) : cmd_run(run);
    }
    if (v->parsed()) return cmd_view(view);
    if (x->parsed()) return cmd_experiment(experiment);
    if (p->parsed()) return cmd_replay(replay);
    return kExitUsage;
  };
  try {
    return dispatch();
  } catch (const std::exception& e) {
    // Anything not turned into a one-line error by a subcommand is revmesh's fault.
    print_error(std::string("internal error: ") + e.what());
    return kExitBug;
  }
}
