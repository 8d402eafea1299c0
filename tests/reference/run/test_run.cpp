// End-to-end `revmesh run` on small meshes with --verify full --undo: every step ends
// injective, the final mesh is valid in both spaces with the input's exact area, and
// the full undo restores the input bit-for-bit. Same flags twice: same bytes.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "invariants/checker.hpp"
#include "reference/generate/generate.hpp"
#include "reference/io/convert.hpp"
#include "reference/io/io.hpp"
#include "reference/remesh/remesher.hpp"
#include "reference/replay/replay.hpp"
#include "reference/run/deform.hpp"
#include "reference/run/run.hpp"

using namespace revmesh;
namespace fs = std::filesystem;

namespace {
std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The rows of a run's stats.csv after its header, each split at its commas.
std::vector<std::vector<std::string>> stats_rows(const fs::path& csv) {
  std::istringstream stats(slurp(csv));
  std::vector<std::vector<std::string>> rows;
  std::string line;
  std::getline(stats, line);
  while (std::getline(stats, line)) {
    std::stringstream ls(line);
    rows.emplace_back();
    for (std::string x; std::getline(ls, x, ',');) rows.back().push_back(x);
  }
  return rows;
}

// The bar of `generate box --h h`, written into dir; returns its path.
std::string box_file(const fs::path& dir, double h) {
  BoxOptions b;
  b.h = h;
  io::write_mesh((dir / "bar.vtu").string(), generate_box(b));
  return (dir / "bar.vtu").string();
}

fs::path scratch(const std::string& name) {
  fs::path d = fs::path(REVMESH_BINARY_DIR) / "test_run" / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

struct Case {
  std::string deform;
  double amount;
  std::string move;
};

class RunEndToEnd : public ::testing::TestWithParam<Case> {};
}  // namespace

TEST_P(RunEndToEnd, VerifyFullUndoRestores) {
  const Case c = GetParam();
  const fs::path dir = scratch(c.deform + "_" + c.move);
  RectOptions ro;
  ro.h = 0.25;
  io::write_mesh((dir / "in.vtu").string(), generate_rect(ro));
  RunOptions o;
  o.mesh = (dir / "in.vtu").string();
  o.deform = c.deform;
  o.amount = c.amount;
  o.steps = 40;
  o.move = c.move;
  o.verify = "full";
  o.undo = true;
  o.trace = (dir / "trace.jsonl").string();
  o.out = (dir / "out").string();
  o.quiet = true;
  const RunOutcome r = run_driver(o);
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_TRUE(r.restored);
  EXPECT_EQ(r.steps_with_inverted, 0);
  // Every remeshed row ends with no inverted element.
  std::istringstream stats(slurp(dir / "out" / "stats.csv"));
  std::string line;
  std::getline(stats, line);
  int remeshed_rows = 0;
  while (std::getline(stats, line)) {
    std::vector<std::string> f;
    std::stringstream ls(line);
    for (std::string x; std::getline(ls, x, ',');) f.push_back(x);
    ASSERT_EQ(f.size(), 11u) << line;
    if (f[1] == "remeshed") {
      ++remeshed_rows;
      EXPECT_EQ(f[6], "0") << line;
    }
  }
  EXPECT_EQ(remeshed_rows, 40);
  // final.vtu: valid in world, and its material positions a valid mesh of the same area.
  const io::RawMesh fin = io::read_mesh((dir / "out" / "final.vtu").string());
  const io::RawMesh in = io::read_mesh((dir / "in.vtu").string());
  const Mesh<2> fm = to_mesh<2>(fin);
  EXPECT_TRUE(check_mesh(fm).ok()) << check_mesh(fm).summary();
  EXPECT_TRUE(total_measure(fm, Space::material) == total_measure(to_mesh<2>(in), Space::world));
  // restored.vtu equals the input bit-for-bit.
  const io::RawMesh back = io::read_mesh((dir / "out" / "restored.vtu").string());
  EXPECT_EQ(back.cells, in.cells);
  EXPECT_EQ(back.world, in.world);
}

INSTANTIATE_TEST_SUITE_P(Thesis2D, RunEndToEnd,
                         ::testing::Values(Case{"stretch", 1.5, "boundary"},
                                           Case{"stretch", 1.5, "all"},
                                           Case{"compress", 0.66, "boundary"},
                                           Case{"compress", 0.66, "all"}, Case{"bend", 60, "all"}));

// The built-in bar (thesis section 5.2), twisted and stretched with its surface driven,
// under --verify full --undo: operations are kept, no step ends with an inverted tet, the
// final mesh is valid in both spaces with the input's exact volume, and the input comes
// back bit-for-bit. The same with --no-smoothing-ascent (the thesis's smoothing).
TEST(RunEndToEnd3D, BarVerifyFullUndoRestores) {
  for (const bool ascent : {false, true})
    for (const auto& [deform, amount] : {std::pair<std::string, double>{"twist", 180.0},
                                         std::pair<std::string, double>{"stretch", 1.7}}) {
      const fs::path dir = scratch("bar_" + deform + (ascent ? "_ascent" : ""));
      RunOptions o;
      o.deform = deform;  // no --mesh: the built-in bar
      o.amount = amount;
      o.smoothing_ascent = ascent;
      o.steps = 30;
      o.verify = "full";
      o.undo = true;
      o.frames = "none";
      o.trace = (dir / "trace.jsonl").string();
      o.out = (dir / "out").string();
      o.quiet = true;
      const RunOutcome r = run_driver(o);
      EXPECT_EQ(r.exit_code, 0) << deform;
      EXPECT_TRUE(r.restored) << deform;
      EXPECT_EQ(r.steps_with_inverted, 0) << deform;
      EXPECT_NE(slurp(dir / "out" / "summary.json").find("\"input\": \"builtin:bar\""),
                std::string::npos);
      EXPECT_NE(slurp(dir / "out" / "summary.json")
                    .find(std::string("\"smoothing_ascent\": ") + (ascent ? "true" : "false")),
                std::string::npos);
      // --frames none: no frames directory and no ParaView collection of no frames.
      EXPECT_FALSE(fs::exists(dir / "out" / "frames")) << deform;
      EXPECT_FALSE(fs::exists(dir / "out" / "run.pvd")) << deform;
      int operations = 0;
      std::istringstream trace(slurp(o.trace));
      for (std::string line; std::getline(trace, line);)
        operations += line.rfind("{\"op\":\"deform\"", 0) != 0;
      EXPECT_GT(operations, 0) << deform;
      const io::RawMesh fin = io::read_mesh((dir / "out" / "final.vtu").string());
      const io::RawMesh in = generate_box(BoxOptions{});
      const Mesh<3> fm = to_mesh<3>(fin);
      EXPECT_TRUE(check_mesh(fm).ok()) << deform << check_mesh(fm).summary();
      EXPECT_TRUE(total_measure(fm, Space::material) ==
                  total_measure(to_mesh<3>(in), Space::world));
      const io::RawMesh back = io::read_mesh((dir / "out" / "restored.vtu").string());
      EXPECT_EQ(back.cells, in.cells);
      EXPECT_EQ(back.world, in.world);
    }
}

// The rejection memory only saves work. With it, without it (--retry-rejected), and
// checked (every remembered rejection tried again and its verdict compared, which throws
// on a difference), a run writes the same final mesh and the same trace.
TEST(RunEndToEnd, RejectionMemoryChangesNothing) {
  for (const std::string mesh : {"builtin:bar", "builtin:rect"}) {
    std::string final_bytes, trace_bytes;
    for (int variant = 0; variant < 3; ++variant) {
      const fs::path dir = scratch("memory_" + mesh.substr(8) + std::to_string(variant));
      RunOptions o;
      o.mesh = mesh;
      o.steps = 30;
      o.frames = "none";
      o.retry_rejected = variant == 1;
      o.check_rejection_memory = variant == 2;
      o.trace = (dir / "trace.jsonl").string();
      o.out = dir.string();
      o.quiet = true;
      ASSERT_EQ(run_driver(o).exit_code, 0) << mesh << " " << variant;
      const std::string summary = slurp(dir / "summary.json");
      const bool skipped = summary.find("\"ops_skipped\": 0") == std::string::npos;
      EXPECT_EQ(skipped, variant == 0) << mesh << " " << variant;  // not vacuous
      if (variant == 0) {
        final_bytes = slurp(dir / "final.vtu");
        trace_bytes = slurp(dir / "trace.jsonl");
        EXPECT_FALSE(trace_bytes.empty());
      } else {
        EXPECT_EQ(slurp(dir / "final.vtu"), final_bytes) << mesh << " " << variant;
        EXPECT_EQ(slurp(dir / "trace.jsonl"), trace_bytes) << mesh << " " << variant;
      }
    }
  }
}

// The same claim checked on a finer bar, where near-ties in the goodness of candidate
// tets are common: every rejection recalled is tried again and must get the same
// verdict. (It caught a key that ignored the order of an edge's ends: the ring's
// orientation follows it, and with it the rounding of the new tets' goodness.)
TEST(RunEndToEnd3D, RejectionMemoryCheckedOnAFinerBar) {
  const fs::path dir = scratch("memory_fine");
  RunOptions o;
  o.mesh = box_file(dir, 0.125);
  o.frames = "none";
  o.verify = "off";
  o.check_rejection_memory = true;
  o.out = (dir / "out").string();
  o.quiet = true;
  EXPECT_NO_THROW(run_driver(o));
}

// The memory is bounded: past its cap it keeps the newest rejections and forgets the
// oldest (which are then only tried again).
TEST(RejectionMemory, StaysWithinItsCapAndKeepsTheNewest) {
  RejectionMemory mem;
  const int n = 3 * static_cast<int>(RejectionMemory::kMaxSlots);
  auto key = [](int i) { return RejectionMemory::Key{Op::smoothing, {i, kNone, kNone}}; };
  for (int i = 0; i < n; ++i) {
    mem.remember(key(i), Reason::no_improvement);
    mem.tick();
    ASSERT_LE(mem.slots(), RejectionMemory::kMaxSlots);
  }
  EXPECT_EQ(mem.recall(key(n - 1)), Reason::no_improvement);
  EXPECT_EQ(mem.recall(key(0)), Reason::ok);  // forgotten
  // What a changed star made stale is dropped first, and never recalled.
  mem.touch(n - 1);
  mem.tick();
  EXPECT_EQ(mem.recall(key(n - 1)), Reason::ok);
}

// The memory's clock is 32 bits. At its end it stops: nothing more is remembered (a star
// touched later could not be told from one touched before), and what was remembered is
// still recalled only while its stars stay unchanged.
TEST(RejectionMemory, AtTheEndOfItsClockItStopsRemembering) {
  RejectionMemory mem;
  const RejectionMemory::Key k{Op::smoothing, {7, kNone, kNone}};
  const RejectionMemory::Key later{Op::smoothing, {8, kNone, kNone}};
  mem.remember(k, Reason::no_improvement);
  mem.tick();
  ASSERT_EQ(mem.recall(k), Reason::no_improvement);
  for (std::uint64_t i = 0; i < (std::uint64_t{1} << 32); ++i) mem.tick();  // to the end, and on
  EXPECT_EQ(mem.recall(k), Reason::no_improvement);
  mem.remember(later, Reason::no_improvement);
  EXPECT_EQ(mem.recall(later), Reason::ok);
  mem.touch(7);
  EXPECT_EQ(mem.recall(k), Reason::ok);
}

TEST(RunEndToEnd, CompressRemovesElements) {
  const fs::path dir = scratch("compress_count");
  RunOptions o;
  o.mesh = "builtin:rect";
  o.deform = "compress";
  o.amount = 0.66;
  o.steps = 50;
  o.move = "boundary";
  o.frames = "none";
  o.out = dir.string();
  o.quiet = true;
  EXPECT_EQ(run_driver(o).exit_code, 0);
  const io::RawMesh fin = io::read_mesh((dir / "final.vtu").string());
  EXPECT_LT(fin.num_cells(), generate_rect(RectOptions{}).num_cells());
}

TEST(RunEndToEnd, SameFlagsSameBytes) {
  std::string final_vtu[2], trace[2], stats_without_seconds[2];
  for (int k = 0; k < 2; ++k) {
    const fs::path dir = scratch("determinism" + std::to_string(k));
    RunOptions o;
    o.mesh = "builtin:rect";
    o.deform = "compress";
    o.amount = 0.7;
    o.steps = 30;
    o.out = dir.string();
    o.trace = (dir / "trace.jsonl").string();
    o.quiet = true;
    ASSERT_EQ(run_driver(o).exit_code, 0);
    final_vtu[k] = slurp(dir / "final.vtu");
    trace[k] = slurp(dir / "trace.jsonl");
    std::istringstream s(slurp(dir / "stats.csv"));
    for (std::string line; std::getline(s, line);)
      stats_without_seconds[k] += line.substr(0, line.rfind(',')) + "\n";
  }
  EXPECT_EQ(final_vtu[0], final_vtu[1]);
  EXPECT_EQ(trace[0], trace[1]);
  EXPECT_EQ(stats_without_seconds[0], stats_without_seconds[1]);
  EXPECT_FALSE(trace[0].empty());
}

TEST(RunEndToEnd, KeyframesDriveTheInputVertices) {
  const fs::path dir = scratch("keyframes");
  const io::RawMesh in = generate_rect(RectOptions{});
  io::write_mesh((dir / "in.vtu").string(), in);
  // Three frames: rest, sheared, sheared more. The last frame is reached at t = 1.
  std::ostringstream frames;
  const std::size_t n = in.num_vertices();
  frames << "frames 3 vertices " << n << " dim 2\n";
  for (int f = 0; f < 3; ++f)
    for (std::size_t v = 0; v < n; ++v)
      frames << io::format_double(in.world[2 * v] + 0.3 * f * in.world[2 * v + 1]) << " "
             << io::format_double(in.world[2 * v + 1]) << "\n";
  io::write_file_atomic((dir / "frames.txt").string(), frames.str());
  RunOptions o;
  o.mesh = (dir / "in.vtu").string();
  o.deform = "keyframes:" + (dir / "frames.txt").string();
  o.steps = 10;
  o.move = "all";
  o.verify = "full";
  o.undo = true;
  o.out = (dir / "out").string();
  o.quiet = true;
  const RunOutcome r = run_driver(o);
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_TRUE(r.restored);
  // A boundary vertex never moves in remeshing: it ends exactly on its last frame.
  const io::RawMesh fin = io::read_mesh((dir / "out" / "final.vtu").string());
  bool found_corner = false;
  for (std::size_t v = 0; v < fin.num_vertices(); ++v)
    if (fin.material[2 * v] == 2.0 && fin.material[2 * v + 1] == 1.0) {
      found_corner = true;
      EXPECT_EQ(fin.world[2 * v], 2.0 + 0.3 * 2 * 1.0);
      EXPECT_EQ(fin.world[2 * v + 1], 1.0);
    }
  EXPECT_TRUE(found_corner);
}

TEST(RunEndToEnd, BadKeyframeFileIsAUsageError) {
  const fs::path dir = scratch("keyframes_bad");
  io::write_file_atomic((dir / "frames.txt").string(), "frames 2 vertices 3 dim 2\n0 0\n");
  RunOptions o;
  o.deform = "keyframes:" + (dir / "frames.txt").string();
  o.out = (dir / "out").string();
  o.quiet = true;
  EXPECT_EQ(cmd_run(o), 2);
  EXPECT_FALSE(fs::exists(dir / "out" / "stats.csv"));
}

TEST(RunEndToEnd, BadUsageIsExitTwoWithoutOutput) {
  RunOptions o;
  o.quiet = true;
  o.out = "/proc/revmesh-cannot-write-here";
  EXPECT_EQ(cmd_run(o), 2);
  o.out = (scratch("bad_usage") / "out").string();
  o.steps = 0;
  EXPECT_EQ(cmd_run(o), 2);
  o.steps = 5;
  o.amount = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(cmd_run(o), 2);
  o.amount.reset();
  o.threshold = std::numeric_limits<double>::quiet_NaN();  // every element bad, forever
  EXPECT_EQ(cmd_run(o), 2);
  o.threshold.reset();
  o.deform = "wobble";
  EXPECT_EQ(cmd_run(o), 2);
  o.deform = "stretch";
  o.mesh = "/nonexistent.msh";
  EXPECT_EQ(cmd_run(o), 2);
  EXPECT_FALSE(fs::exists(fs::path(o.out) / "stats.csv"));
  // An unwritable trace fails before any step is run and any file is written.
  o.mesh.clear();
  o.trace = "/nonexistent/dir/trace.jsonl";
  EXPECT_EQ(cmd_run(o), 2);
  EXPECT_FALSE(fs::exists(fs::path(o.out) / "stats.csv"));
  EXPECT_FALSE(fs::exists(fs::path(o.out) / "summary.json"));
  // So does a trace that names a directory (here the run's own): it used to show only at
  // the end, when the finished trace could not be renamed onto it.
  o.trace = o.out;
  EXPECT_EQ(cmd_run(o), 2);
  EXPECT_FALSE(fs::exists(fs::path(o.out) / "stats.csv"));
}

// Step recovery: the built-in bar twisted 180° in 90 steps has a step that ends with an
// inverted tet unless it is redone in halves (found by the thesis experiments). With
// recovery it is redone, the run exits 0, stats.csv says in how many pieces, and the
// history still undoes to the input bit-for-bit.
TEST(RunEndToEnd3D, StepRecoveryRedoesAFailingStepInHalves) {
  for (int max_substeps : {1, 8}) {
    const fs::path dir = scratch("recovery" + std::to_string(max_substeps));
    RunOptions o;
    o.steps = 90;
    o.smoothing_ascent = false;  // the thesis's smoothing: this run fails a step without recovery
    o.frames = "none";
    o.max_substeps = max_substeps;
    o.undo = true;
    o.trace = (dir / "trace.jsonl").string();
    o.out = dir.string();
    o.quiet = true;
    const RunOutcome r = run_driver(o);
    const std::string summary = slurp(dir / "summary.json");
    if (max_substeps == 1) {
      EXPECT_EQ(r.exit_code, 4);
      EXPECT_GE(r.steps_with_inverted, 1);
      EXPECT_NE(summary.find("\"status\": \"failed_steps\""), std::string::npos) << summary;
      continue;
    }
    EXPECT_EQ(r.exit_code, 0);
    EXPECT_TRUE(r.restored);
    EXPECT_EQ(r.steps_with_inverted, 0);
    EXPECT_GE(r.steps_recovered, 1);
    EXPECT_NE(summary.find("\"status\": \"done\""), std::string::npos) << summary;
    // The redone pieces' trace lines were dropped from the trace file as it was written:
    // what is left replays, forwards and back to the bar.
    ReplayOptions ro;
    ro.reverse = true;
    std::ifstream trace(o.trace);
    const ReplayReport rep = replay_raw(generate_box(BoxOptions{}), trace, ro);
    EXPECT_TRUE(rep.ok()) << rep.results.size();
    EXPECT_TRUE(rep.restored);
    // The recovered step's rows say how many pieces it took.
    std::istringstream stats(slurp(dir / "stats.csv"));
    std::string line;
    std::getline(stats, line);
    EXPECT_EQ(line.substr(line.find("substeps")), "substeps,seconds");
    int split_rows = 0;
    while (std::getline(stats, line)) {
      std::vector<std::string> f;
      std::stringstream ls(line);
      for (std::string x; std::getline(ls, x, ',');) f.push_back(x);
      ASSERT_EQ(f.size(), 11u);
      if (f[1] == "remeshed" && std::stoi(f[9]) > 1) {
        ++split_rows;
        EXPECT_EQ(f[6], "0") << line;  // the step ends with no inverted tet
      }
    }
    EXPECT_EQ(split_rows, r.steps_recovered);
  }
}

// --undo-to K: the mesh at the end of step K, byte-identical to the frame of step K.
TEST(RunEndToEnd, UndoToStepKIsTheFrameOfStepK) {
  for (int k : {0, 3, 6}) {
    const fs::path dir = scratch("undo_to" + std::to_string(k));
    RunOptions o;
    o.mesh = "builtin:rect";
    o.steps = 6;
    o.amount = 1.6;
    o.undo_to = k;
    o.out = dir.string();
    o.quiet = true;
    ASSERT_EQ(run_driver(o).exit_code, 0);
    char frame[64];
    std::snprintf(frame, sizeof frame, "frames/step_%05d.vtu", k);
    const std::string restored = slurp(dir / "restored.vtu");
    EXPECT_FALSE(restored.empty());
    EXPECT_EQ(restored, slurp(dir / frame)) << "K = " << k;
    if (k > 0) {
      EXPECT_NE(restored, slurp(dir / "frames/step_00000.vtu"));
    }
  }
  RunOptions bad;
  bad.mesh = "builtin:rect";
  bad.steps = 6;
  bad.quiet = true;
  bad.out = (scratch("undo_to_bad") / "out").string();
  bad.undo_to = 7;
  EXPECT_EQ(cmd_run(bad), 2);
  bad.undo_to = -1;
  EXPECT_EQ(cmd_run(bad), 2);
  bad.undo_to = 2;
  bad.undo = true;
  EXPECT_EQ(cmd_run(bad), 2);
  bad.undo = false;
  bad.max_substeps = 3;
  EXPECT_EQ(cmd_run(bad), 2);
  EXPECT_FALSE(fs::exists(fs::path(bad.out) / "stats.csv"));
}

// summary.json names the version and commit and says the run is done.
TEST(RunEndToEnd, SummaryHasStatusVersionAndCommit) {
  const fs::path dir = scratch("status");
  RunOptions o;
  o.mesh = "builtin:rect";
  o.steps = 2;
  o.out = dir.string();
  o.quiet = true;
  ASSERT_EQ(run_driver(o).exit_code, 0);
  const std::string summary = slurp(dir / "summary.json");
  EXPECT_EQ(summary.find("{\n  \"status\": \"done\",\n  \"version\": \""), 0u) << summary;
  EXPECT_NE(summary.find("\"commit\": \""), std::string::npos);
  EXPECT_NE(summary.find("\"steps_recovered\": 0"), std::string::npos);
}

// Found by Runs.UndoToStepKGivesTheFrameOfStepK: on the bar stretched (sides bowed) in
// one step, an insertion's topological pass made three 2-2 flips along a side, each on
// its own exact plane but joined into one connected piece of boundary change. The
// checker took that for a bug (exit 3) until it also accepted a change that is closed
// plane by plane.
TEST(RunEndToEnd3D, SeveralTwoTwoFlipsInOneInsertionKeepTheBoundary) {
  const fs::path dir = scratch("flips22_in_insertion");
  RunOptions o;
  o.deform = "stretch";
  o.amount = 1.5;
  o.steps = 1;
  o.threshold = 20.0;
  o.frames = "none";
  o.verify = "full";
  o.undo = true;
  o.out = dir.string();
  o.quiet = true;
  const RunOutcome r = run_driver(o);
  EXPECT_EQ(r.exit_code, 0) << slurp(dir / "summary.json");
  EXPECT_TRUE(r.restored);
}

// A program moves back and forth through a run: RunSession's undo_to_step(k) gives the
// mesh at the end of step k again, bit for bit, and stepping on from there redoes the
// same steps; the meshes are those of the frames `revmesh run` writes.
TEST(RunSession, BackAndForthGivesTheFramesOfARun) {
  for (const std::string mesh : {"builtin:rect", "builtin:bar"}) {
    SCOPED_TRACE(mesh);
    const fs::path dir = scratch("session_" + mesh.substr(8));
    RunOptions o;
    o.mesh = mesh;
    o.steps = 8;
    o.out = (dir / "run").string();
    o.quiet = true;
    ASSERT_EQ(run_driver(o).exit_code, 0);
    auto frame = [&](int k) {
      char name[64];
      std::snprintf(name, sizeof name, "step_%05d.vtu", k);
      return slurp(dir / "run" / "frames" / name);
    };
    auto written = [&](const io::RawMesh& m) {
      io::write_mesh((dir / "now.vtu").string(), m);
      return slurp(dir / "now.vtu");
    };
    RunSession s(o);
    EXPECT_EQ(written(s.mesh()), frame(0));
    for (int k = 1; k <= 5; ++k) ASSERT_TRUE(s.step());
    EXPECT_EQ(written(s.mesh()), frame(5));
    EXPECT_GE(s.step_mark(5), s.step_mark(4));
    s.undo_to_step(2);  // back
    EXPECT_EQ(s.steps_done(), 2);
    EXPECT_EQ(written(s.mesh()), frame(2));
    while (s.step()) {  // and forth, to the end
    }
    EXPECT_EQ(s.steps_done(), 8);
    EXPECT_EQ(written(s.mesh()), frame(8));
    s.undo_to_step(0);
    EXPECT_EQ(written(s.mesh()), frame(0));
    EXPECT_THROW(s.undo_to_step(1), std::invalid_argument);
  }
}

// --substep-above: steps that end above the threshold are redone in halves too. The bar
// twisted 180° in 360 steps at d_max 50 has such steps and no inverted ones.
TEST(RunEndToEnd3D, SubstepAboveRedoesStepsThatEndAboveTheThreshold) {
  int split_rows[2] = {0, 0};
  for (int above = 0; above < 2; ++above) {
    const fs::path dir = scratch("substep_above" + std::to_string(above));
    RunOptions o;
    o.steps = 360;
    o.threshold = 50.0;
    o.smoothing_ascent = false;  // the thesis's smoothing: 3 steps end above 50
    o.frames = "none";
    o.substep_above = above == 1;
    o.out = dir.string();
    o.quiet = true;
    ASSERT_EQ(run_driver(o).exit_code, 0);
    for (const auto& f : stats_rows(dir / "stats.csv"))
      if (f[1] == "remeshed" && std::stoi(f[9]) > 1) ++split_rows[above];
  }
  EXPECT_EQ(split_rows[0], 0);  // nothing inverted: no recovery without the option
  EXPECT_GT(split_rows[1], 0);
}

// The integer after "key": in a summary.json's text (-1 if the key is absent).
static long long json_count(const std::string& summary, const std::string& key) {
  const auto at = summary.find("\"" + key + "\": ");
  return at == std::string::npos ? -1 : std::stoll(summary.substr(at + key.size() + 4));
}

// The closing sweep (the default) looks again at the elements still bad at the end of a
// step. On the built-in bar stretched 1.7x in 300 steps at d_max 40 it smooths tets still
// bad after their turn, repairing some, and leaves fewer steps above d_max than the
// thesis's Algorithm 1 (--no-closing-sweep); the summary says which ran and counts what
// the sweep took.
TEST(RunEndToEnd3D, ClosingSweepLeavesFewerStepsAboveTheThreshold) {
  int above[2] = {0, 0};
  for (const bool sweep : {false, true}) {
    const fs::path dir = scratch(std::string("closing_sweep") + (sweep ? "_on" : "_off"));
    RunOptions o;
    o.deform = "stretch";
    o.amount = 1.7;
    o.steps = 300;
    o.threshold = 40.0;
    o.closing_sweep = sweep;
    o.frames = "none";
    o.out = dir.string();
    o.quiet = true;
    ASSERT_EQ(run_driver(o).exit_code, 0);
    const std::string summary = slurp(dir / "summary.json");
    EXPECT_NE(summary.find(std::string("\"closing_sweep\": ") + (sweep ? "true" : "false")),
              std::string::npos);
    if (sweep) {
      EXPECT_GT(json_count(summary, "still_bad_repaired"), 0);
    } else {
      EXPECT_EQ(json_count(summary, "still_bad"), -1);  // not counted: the sweep did not run
    }
    for (const auto& f : stats_rows(dir / "stats.csv"))
      if (f[1] == "remeshed" && !(std::stod(f[2]) <= 40.0)) ++above[sweep];
  }
  EXPECT_GT(above[0], 0);  // the case has steps above d_max without the sweep
  EXPECT_LT(above[1], above[0]);
}

// The closing sweep's other half: the h = 0.125 bar twisted a full turn in 40 steps has
// tets made bad during a step, which the sweep gives Algorithm 9, and it repairs some of
// them (summary.json counts them).
TEST(RunEndToEnd3D, ClosingSweepImprovesTetsMadeBadDuringTheirStep) {
  const fs::path dir = scratch("closing_sweep_counts");
  RunOptions o;
  o.mesh = box_file(dir, 0.125);
  o.amount = 360;
  o.steps = 40;
  o.frames = "none";
  o.out = (dir / "out").string();
  o.quiet = true;
  ASSERT_EQ(run_driver(o).exit_code, 0);
  EXPECT_GT(json_count(slurp(dir / "out" / "summary.json"), "newly_bad_repaired"), 0);
}

// A run that stops on an error after it started (here: frame 3 cannot be written, a
// directory is in its place) exits 2 and says "error" in summary.json, not "running".
TEST(RunEndToEnd, AnErrorAfterTheStartIsInTheSummary) {
  const fs::path dir = scratch("error_status");
  fs::create_directories(dir / "frames" / "step_00003.vtu");
  RunOptions o;
  o.mesh = "builtin:rect";
  o.steps = 5;
  o.out = dir.string();
  o.quiet = true;
  EXPECT_EQ(cmd_run(o), 2);
  const std::string summary = slurp(dir / "summary.json");
  EXPECT_NE(summary.find("\"status\": \"error\""), std::string::npos) << summary;
  EXPECT_NE(summary.find("\"steps_completed\": 2"), std::string::npos) << summary;
}

// An amount that would move a vertex to a non-finite position is refused before any step,
// as bad usage: a stretch by 1e-20 (its factor rounds to 0 at the last step), by 1e308
// (the long axis overflows), a twist or bend by 1e308 degrees (the angle overflows).
// Without the check the first two reached the predicates' "non-finite coordinate" (exit
// 3, a bug) and the others ran steps of inverted garbage.
TEST(RunEndToEnd3D, AmountThatLeavesTheDoublesIsAUsageError) {
  const fs::path dir = scratch("non_finite_amount");
  const std::string bar = box_file(dir, 0.5);
  for (const auto& [deform, amount] : {std::pair<std::string, double>{"stretch", 1e-20},
                                       {"stretch", 1e308},
                                       {"twist", 1.7e308},
                                       {"bend", 1.7e308}}) {
    RunOptions o;
    o.mesh = bar;
    o.deform = deform;
    o.amount = amount;
    o.steps = 2;
    o.quiet = true;
    o.frames = "none";
    o.out = (dir / "out").string();
    EXPECT_EQ(cmd_run(o), 2) << deform << " " << amount;
    EXPECT_FALSE(fs::exists(dir / "out" / "stats.csv")) << deform << " " << amount;
    o.amount = deform == "stretch" ? 1e-6 : 1e6;  // extreme, but finite everywhere
    EXPECT_NO_THROW(Deformation<3>(deform, *o.amount, to_mesh<3>(io::read_mesh(bar))));
  }
}

// An invalid input is refused with one line (exit 1), however many kinds of violation it
// has: the first, and how many more `revmesh check` lists. Two copies of one tet have
// three kinds (a facet in two elements of the same orientation, and stars that cover
// their neighbourhoods twice in each space).
TEST(RunEndToEnd3D, InvalidInputIsOneLine) {
  const fs::path dir = scratch("invalid_input");
  io::RawMesh raw;
  raw.dim = 3;
  raw.world = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
  raw.cells = {0, 1, 2, 3, 0, 1, 2, 3};
  io::write_mesh((dir / "twice.vtu").string(), raw);
  RunOptions o;
  o.mesh = (dir / "twice.vtu").string();
  o.out = (dir / "out").string();
  o.quiet = true;
  testing::internal::CaptureStderr();
  EXPECT_EQ(cmd_run(o), 1);
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
  EXPECT_EQ(err.rfind("revmesh: error: " + o.mesh + ": input mesh is not valid: I3 ", 0), 0u)
      << err;
  EXPECT_NE(err.find(" more kinds of violation: revmesh check " + o.mesh + ")"), std::string::npos)
      << err;
}
