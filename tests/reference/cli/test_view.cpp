// The trace viewer's C++ side (reference/cli/cmd_view.cpp, docs/viewer.md): the replay
// observer it is built on, the element slots of a footprint, the data embedded in the
// page, and `revmesh view` / `run --view` on the command line. The page itself is tested
// in a browser (tests/viewer/browser_test.mjs, label `browser`).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "fixtures.hpp"
#include "reference/cli/view.hpp"
#include "reference/io/convert.hpp"
#include "reference/io/io.hpp"
#include "reference/mesh/footprint.hpp"
#include "reference/replay/replay.hpp"

using namespace revmesh;
namespace fs = std::filesystem;

namespace {

fs::path scratch(const std::string& name) {
  fs::path d = fs::path(REVMESH_BINARY_DIR) / "test_view" / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

//   3-----4-----5
//   |   / |   / |      triangles (0 1 4) (0 4 3) (1 2 5) (1 5 4)
//   | /   | /   |
//   0-----1-----2
Mesh<2> two_squares() {
  return fixtures::make<2>({{0, 0}, {1, 0}, {2, 0}, {0, 1}, {1, 1}, {2, 1}},
                           {{0, 1, 4}, {0, 4, 3}, {1, 2, 5}, {1, 5, 4}});
}

// Two valid flips, then a contraction that merges corner 0 into 1 (I4), then a line
// replay never reaches.
const char* kTrace = R"({"op":"flip","remove":[[0,1,4],[0,4,3]],"add":[[0,1,3],[1,4,3]]})"
                     "\n\n"
                     R"({"op":"flip","remove":[[1,2,5],[1,5,4]],"add":[[1,2,4],[2,5,4]]})"
                     "\n"
                     R"({"op":"contraction","remove":[[0,1,3],[1,4,3]],"add":[[1,4,3]]})"
                     "\n"
                     R"({"op":"flip","remove":[[1,2,4],[2,5,4]],"add":[[1,2,5],[1,5,4]]})"
                     "\n";

// The JSON between the page's head and tail.
nlohmann::json page_data(const std::string& html) {
  const auto head = viewer_page::head();
  const auto tail = viewer_page::tail();
  EXPECT_EQ(html.compare(0, head.size(), head), 0);
  EXPECT_EQ(html.compare(html.size() - tail.size(), tail.size(), tail), 0);
  return nlohmann::json::parse(html.substr(head.size(), html.size() - head.size() - tail.size()));
}

int revmesh_cli(const std::string& args, std::string& text) {
  // One file per process: ctest runs the tests of this file in parallel.
  const fs::path out = fs::path(REVMESH_BINARY_DIR) / "test_view" /
                       ("cli." + std::to_string(static_cast<long>(::getpid())) + ".txt");
  const std::string cmd = std::string(REVMESH_BINARY_DIR) + "/reference/revmesh " + args + " > " +
                          out.string() + " 2>&1";
  const int status = std::system(cmd.c_str());
  std::ifstream in(out);
  std::stringstream s;
  s << in.rdbuf();
  text = s.str();
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}
std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

// ---- the replay observer and footprint slots ---------------------------------------------

TEST(ViewReplayObserver, SeesEveryLineTheFailingOneStillApplied) {
  Mesh<2> m = two_squares();
  std::istringstream in(kTrace);
  std::vector<std::size_t> lines;
  std::vector<std::size_t> removed, added;
  std::vector<int> elements_seen;
  const ReplayReport r =
      replay<2>(m, in, {}, [&](const ReplayLine& v, const Mesh<2>& mm, std::size_t mark) {
        lines.push_back(v.line);
        const Footprint<2> fp = footprint_since(mm, mark);
        removed.push_back(fp.removed_ids.size());
        added.push_back(fp.added_ids.size());
        elements_seen.push_back(mm.num_elements());
        for (std::size_t i = 0; i < fp.added_ids.size(); ++i)
          EXPECT_EQ(mm.element(fp.added_ids[i]), fp.added[i]);
      });
  EXPECT_EQ(lines, (std::vector<std::size_t>{1, 3, 4}));  // the blank line 2 is counted
  EXPECT_EQ(removed, (std::vector<std::size_t>{2, 2, 2}));
  EXPECT_EQ(added, (std::vector<std::size_t>{2, 2, 1}));
  // Line 4 is seen applied (3 elements), then undone: the mesh has 4 again.
  EXPECT_EQ(elements_seen, (std::vector<int>{4, 4, 3}));
  EXPECT_EQ(m.num_elements(), 4);
  ASSERT_TRUE(r.failure());
  EXPECT_EQ(r.failure()->line, 4u);
}

TEST(ViewReplayObserver, FlipReusesTheFreedSlots) {
  Mesh<2> m = two_squares();
  const std::size_t mark = m.mark();
  m.remove_element(0);
  m.remove_element(1);
  m.add_element({0, 1, 3});
  m.add_element({1, 4, 3});
  const Footprint<2> fp = footprint_since(m, mark);
  EXPECT_EQ(fp.removed_ids, (std::vector<EId>{0, 1}));
  EXPECT_EQ(fp.added_ids, (std::vector<EId>{1, 0}));  // LIFO free list
  EXPECT_EQ(m.element(fp.added_ids[0]), fp.added[0]);
}

// ---- the page's data ---------------------------------------------------------------------

TEST(ViewPage, DataDescribesEveryJudgedLine) {
  if (!viewer_page::available()) GTEST_SKIP() << "built with -DREVMESH_VIEWER=OFF";
  const io::RawMesh raw = to_raw(two_squares(), true);
  std::istringstream in(kTrace);
  const ViewPage page = make_view(raw, in, {}, "m.vtu", "t.jsonl");
  EXPECT_EQ(page.replay_exit, 1);
  EXPECT_EQ(page.verdict.rfind("t.jsonl:4: I4 measure_changed_world: ", 0), 0u) << page.verdict;
  const nlohmann::json d = page_data(page.html);
  EXPECT_EQ(d["dimension"], 2);
  EXPECT_EQ(d["trace_lines"], 4);      // non-blank lines, including the one never reached
  EXPECT_EQ(d["initial_measure"], 0);  // quality in 2D
  EXPECT_EQ(d["start"]["elements"].size(), 12u);
  EXPECT_EQ(d["start"]["adjacency"].size(), 12u);
  EXPECT_EQ(d["start"]["values"][0].size(), 4u);
  const auto& lines = d["lines"];
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[0]["line"], 1);
  EXPECT_EQ(lines[1]["line"], 3);
  EXPECT_EQ(lines[0]["removed"], nlohmann::json::array({0, 1}));
  // Slot, then vertices: (0 1 3) in slot 1, (1 4 3) in slot 0.
  EXPECT_EQ(lines[0]["added"], nlohmann::json::array({1, 0, 1, 3, 0, 1, 4, 3}));
  EXPECT_EQ(lines[0]["ok"], true);
  EXPECT_EQ(lines[2]["ok"], false);
  EXPECT_EQ(lines[2]["invariant"], "I4");
  EXPECT_EQ(lines[2]["kind"], "measure_changed_world");
  EXPECT_FALSE(lines[2]["violations"].empty());
  // The contraction killed vertex 0.
  EXPECT_EQ(lines[2]["died"], nlohmann::json::array({0}));
  // The first flip: values and adjacency rows of its two triangles (slot, 3 neighbours):
  // (0 1 3) in slot 1 has (1 4 3) across edge 1-3 and nothing else; (1 4 3) in slot 0
  // has (1 5 4) (slot 3) across 1-4 and (0 1 3) across 1-3. The entry of (1 5 4) across
  // 1-4 (local index 1, opposite vertex 5) is relinked to slot 0.
  EXPECT_EQ(lines[0]["values"].size(), 2u * 3u);
  EXPECT_EQ(lines[0]["adjacency"], nlohmann::json::array({1, 0, -1, -1, 0, -1, 1, 3}));
  EXPECT_EQ(lines[0]["links"], nlohmann::json::array({3, 1, 0}));
  EXPECT_EQ(d["summary"]["first_failure"], 2);
  EXPECT_EQ(d["summary"]["valid"], false);
}

// A deformation may move a vertex beyond the float range the page draws in: its data is
// still JSON (no "inf"), the position the largest float of its sign.
TEST(ViewPage, PositionsBeyondTheFloatRangeStayJson) {
  if (!viewer_page::available()) GTEST_SKIP() << "built with -DREVMESH_VIEWER=OFF";
  const io::RawMesh raw = to_raw(two_squares(), true);
  std::istringstream in(
      R"({"op":"deform","remove":[],"add":[],"moved":[{"id":5,"world":[1e300,-1e300],"material":[2,1]}]})"
      "\n");
  const ViewPage page = make_view(raw, in, {}, "m.vtu", "t.jsonl");
  const nlohmann::json d = page_data(page.html);  // (parsing fails on "inf")
  const auto& moved = d["lines"][0]["moved"];
  ASSERT_EQ(moved.size(), 5u) << moved;  // id, world x y, material x y
  // (Written as the shortest form of the float, read back here as a double.)
  EXPECT_EQ(static_cast<float>(moved[1].get<double>()), std::numeric_limits<float>::max());
  EXPECT_EQ(static_cast<float>(moved[2].get<double>()), -std::numeric_limits<float>::max());
}

TEST(ViewPage, DataCannotCloseItsScriptElement) {
  if (!viewer_page::available()) GTEST_SKIP() << "built with -DREVMESH_VIEWER=OFF";
  const io::RawMesh raw = to_raw(two_squares(), true);
  std::istringstream in(R"({"op":"flip","remove":[[0,1,4],[0,4,3]],"add":[[0,1,3],[1,4,3]]})");
  const ViewPage page = make_view(raw, in, {}, "</script><b>x.vtu", "t.jsonl");
  const std::string data =
      page.html.substr(viewer_page::head().size(),
                       page.html.size() - viewer_page::head().size() - viewer_page::tail().size());
  EXPECT_EQ(data.find('<'), std::string::npos);
  EXPECT_EQ(page_data(page.html)["mesh"], "</script><b>x.vtu");
}

TEST(ViewPage, ThreeDimensionalDataAndTheEnergyColouring) {
  if (!viewer_page::available()) GTEST_SKIP() << "built with -DREVMESH_VIEWER=OFF";
  // The 2-3 flip of docs/trace-format.md.
  const Mesh<3> m =
      fixtures::make<3>({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0.2, 0.2, 1}, {0.3, 0.3, -1}},
                        {{0, 1, 2, 3}, {0, 2, 1, 4}});
  std::istringstream in(
      R"({"op":"flip23","remove":[[0,1,2,3],[0,2,1,4]],"add":[[0,1,4,3],[1,2,4,3],[2,0,4,3]]})");
  const ViewPage page = make_view(to_raw(m, true), in, {}, "m.vtu", "t.jsonl");
  EXPECT_EQ(page.replay_exit, 0);
  const nlohmann::json d = page_data(page.html);
  EXPECT_EQ(d["initial_measure"], 1);  // energy in 3D
  EXPECT_EQ(d["element_slots"], 3);
  EXPECT_EQ(d["lines"][0]["added"].size(), 3u * 5u);
  EXPECT_EQ(d["lines"][0]["values"].size(), 3u * 3u);
  EXPECT_EQ(d["bounds"]["world"], nlohmann::json::array({0, 0, -1, 1, 1, 1}));
}

// ---- the command line -----------------------------------------------------------------------

TEST(ViewCli, WritesAPageOrNothing) {
  if (!viewer_page::available()) GTEST_SKIP() << "built with -DREVMESH_VIEWER=OFF";
  const fs::path dir = scratch("cli");
  io::write_mesh((dir / "m.vtu").string(), to_raw(two_squares(), true));
  std::ofstream(dir / "t.jsonl") << kTrace;
  std::ofstream(dir / "junk.jsonl")
      << R"({"op":"flip","remove":[[0,1,4],[0,4,3]],"add":[[0,1,3],[1,4,3]]})"
      << "\n{\"op\":\n";
  const std::string mesh = "view --mesh " + (dir / "m.vtu").string();
  std::string text;
  // A failing trace is what the viewer is for: the page is written, exit 0.
  EXPECT_EQ(revmesh_cli(mesh + " --trace " + (dir / "t.jsonl").string() + " -o " +
                            (dir / "a.html").string(),
                        text),
            0)
      << text;
  EXPECT_NE(text.find("t.jsonl:4: I4 measure_changed_world"), std::string::npos) << text;
  // Same input, byte-identical page.
  EXPECT_EQ(revmesh_cli(mesh + " --trace " + (dir / "t.jsonl").string() + " -o " +
                            (dir / "b.html").string(),
                        text),
            0);
  EXPECT_EQ(slurp(dir / "a.html"), slurp(dir / "b.html"));
  // Unreadable input: one line, exit 2, no file.
  EXPECT_EQ(revmesh_cli(mesh + " --trace " + (dir / "junk.jsonl").string() + " -o " +
                            (dir / "c.html").string(),
                        text),
            2);
  EXPECT_NE(text.find("revmesh: error: " + (dir / "junk.jsonl").string() + ":2: unreadable"),
            std::string::npos)
      << text;
  EXPECT_FALSE(fs::exists(dir / "c.html"));
  EXPECT_EQ(revmesh_cli(mesh + " --trace " + (dir / "missing.jsonl").string() + " -o " +
                            (dir / "c.html").string(),
                        text),
            2);
  EXPECT_NE(text.find("cannot open the trace"), std::string::npos) << text;
  EXPECT_EQ(revmesh_cli("view --mesh " + (dir / "missing.vtu").string() + " --trace " +
                            (dir / "t.jsonl").string() + " -o " + (dir / "c.html").string(),
                        text),
            2);
  EXPECT_FALSE(fs::exists(dir / "c.html"));
  EXPECT_EQ(revmesh_cli(mesh + " --trace " + (dir / "t.jsonl").string() + " -o " +
                            (dir / "no" / "such" / "c.html").string(),
                        text),
            2);
  EXPECT_NE(text.find("cannot write"), std::string::npos) << text;
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 1) << text;
  EXPECT_EQ(revmesh_cli("view --mesh " + (dir / "m.vtu").string(), text), 2);  // no --trace
  // A threshold that JSON cannot hold (the page would not load): one line, exit 2, no file.
  EXPECT_EQ(revmesh_cli(mesh + " --trace " + (dir / "t.jsonl").string() + " --threshold nan -o " +
                            (dir / "c.html").string(),
                        text),
            2);
  EXPECT_EQ(text, "revmesh: error: --threshold must be finite\n");
  EXPECT_FALSE(fs::exists(dir / "c.html"));
}

TEST(ViewCli, RunWritesTheViewOfItsOwnTrace) {
  if (!viewer_page::available()) GTEST_SKIP() << "built with -DREVMESH_VIEWER=OFF";
  const fs::path dir = scratch("run");
  std::string text;
  ASSERT_EQ(revmesh_cli("run --mesh builtin:rect --steps 3 --frames none --quiet --view --out " +
                            (dir / "out").string(),
                        text),
            0)
      << text;
  ASSERT_TRUE(fs::exists(dir / "out" / "view.html"));
  const nlohmann::json d = page_data(slurp(dir / "out" / "view.html"));
  EXPECT_EQ(d["steps"], 3);
  EXPECT_EQ(d["mesh"], "builtin:rect");
  EXPECT_EQ(d["summary"]["valid"], true);
  std::size_t deforms = 0;
  for (const auto& l : d["lines"]) deforms += l["op"] == "deform";
  EXPECT_EQ(deforms, 3u);
  EXPECT_EQ(d["lines"].back()["step"], 3);
  // An invalid input mesh: no run, no trace, no view.
  std::ofstream(dir / "bad.mesh") << "MeshVersionFormatted 2\n";
  EXPECT_NE(revmesh_cli("run --mesh " + (dir / "bad.mesh").string() +
                            " --steps 1 --quiet --view --out " + (dir / "out2").string(),
                        text),
            0);
  EXPECT_FALSE(fs::exists(dir / "out2" / "view.html"));
}

// (The command line's own parsing.) A seed is a 64-bit unsigned integer: "-1" and values
// past 2^64 - 1 are bad usage, one line, exit 2 (CLI11 alone read both as 2^64 - 1).
TEST(Cli, SeedOutOfRangeIsBadUsage) {
  const fs::path dir = scratch("seed");
  const std::string run =
      "run --mesh builtin:rect --steps 1 --frames none --quiet --out " + (dir / "out").string();
  std::string text;
  for (const char* seed : {"-1", "18446744073709551616", "1e3", "+5"}) {
    EXPECT_EQ(revmesh_cli(run + " --seed " + seed, text), 2) << seed;
    EXPECT_EQ(text.rfind("revmesh: error: --seed: takes an integer from 0 to ", 0), 0u) << text;
    EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 1) << text;
  }
  EXPECT_EQ(revmesh_cli(run + " --seed 18446744073709551615", text), 0) << text;
  EXPECT_NE(slurp(dir / "out" / "summary.json").find("\"seed\": 18446744073709551615"),
            std::string::npos);
}
