// Replay of traces (reference/replay.*, docs/trace-format.md): hand-written traces for
// the classic valid and invalid operations, each asserting the classification and the
// line number; every valid one also replayed with reverse (I5). Then revmesh's own runs
// replay cleanly, the command line's exit codes and output, and the oracle API.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "fixtures.hpp"
#include "reference/generate/generate.hpp"
#include "reference/io/convert.hpp"
#include "reference/io/io.hpp"
#include "reference/replay/replay.hpp"
#include "reference/replay/trace.hpp"
#include "reference/run/run.hpp"
#include "revmesh/oracle.hpp"

using namespace revmesh;
namespace fs = std::filesystem;

namespace {

fs::path scratch(const std::string& name) {
  fs::path d = fs::path(REVMESH_BINARY_DIR) / "test_replay" / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// Two unit squares side by side, each cut along its rising diagonal:
//
//   3-----4-----5
//   |   / |   / |      triangles (0 1 4) (0 4 3) (1 2 5) (1 5 4)
//   | /   | /   |
//   0-----1-----2
Mesh<2> two_squares() {
  return fixtures::make<2>({{0, 0}, {1, 0}, {2, 0}, {0, 1}, {1, 1}, {2, 1}},
                           {{0, 1, 4}, {0, 4, 3}, {1, 2, 5}, {1, 5, 4}});
}

// Replays `trace` on a copy of m, and again with reverse (which must restore m).
template <int D>
ReplayReport replay_text(const Mesh<D>& m, const std::string& trace) {
  Mesh<D> forward = m, backward = m;
  std::istringstream in(trace), in2(trace);
  ReplayReport rep = replay(forward, in, {});
  ReplayOptions rev;
  rev.reverse = true;
  const ReplayReport back = replay(backward, in2, rev);
  EXPECT_TRUE(back.reversed);
  EXPECT_TRUE(back.restored) << back.restore_difference;
  EXPECT_TRUE(backward.identical(m)) << backward.first_difference(m);
  EXPECT_EQ(back.exit_code() == 2, rep.exit_code() == 2);
  return rep;
}

// The failing line's classification, for EXPECTs.
std::string headline(const ReplayReport& r) {
  if (!r.failure()) return "(no failure)";
  const ReplayLine& f = *r.failure();
  return std::to_string(f.line) + " " + f.invariant + " " + f.kind;
}

bool mentions(const ReplayReport& r, const std::string& kind) {
  if (!r.failure()) return false;
  if (r.failure()->kind == kind) return true;
  for (const auto& a : r.failure()->all)
    if (a.find(" " + kind + ":") != std::string::npos) return true;
  return false;
}

const char* kFlipSequence = R"({"op":"flip","remove":[[0,1,4],[0,4,3]],"add":[[0,1,3],[1,4,3]]})"
                            "\n"
                            R"({"op":"flip","remove":[[1,2,5],[1,5,4]],"add":[[1,2,4],[2,5,4]]})"
                            "\n"
                            R"({"op":"flip","remove":[[0,1,3],[1,4,3]],"add":[[0,1,4],[0,4,3]]})"
                            "\n";

}  // namespace

// ---- 2D -----------------------------------------------------------------------------

// Replay remembers which world stars wind once (check_operation's world certificate);
// a deformation line, which is not checked, must make it forget. Here the decagon's
// deformation wraps the star of vertex 0 twice around it (every triangle positive), and
// the flip after it must be judged on that star, not certified from before.
TEST(Replay, ADeformationLineForgetsTheWorldWindings) {
  std::vector<Point<2>> pts{{0, 0}};
  const double pi = std::acos(-1.0);
  for (int k = 0; k < 10; ++k)
    pts.push_back({std::cos(2 * pi * k / 10), std::sin(2 * pi * k / 10)});
  std::vector<Simplex<2>> els;
  for (int k = 1; k <= 10; ++k) els.push_back({0, k, k % 10 + 1});
  const Mesh<2> m = fixtures::make<2>(pts, els);
  auto num = [](double x) {
    char b[40];
    std::snprintf(b, sizeof b, "%.17g", x);
    return std::string(b);
  };
  std::string moved;
  for (int k = 0; k < 10; ++k) {
    const double r = k < 5 ? 1.0 : 1.5;
    moved += std::string(k ? "," : "") + "{\"id\":" + std::to_string(k + 1) + ",\"world\":[" +
             num(r * std::cos(2 * pi * k / 5)) + "," + num(r * std::sin(2 * pi * k / 5)) + "]}";
  }
  const std::string first = R"({"op":"flip","remove":[[0,2,3],[0,3,4]],"add":[[2,3,4],[0,2,4]]})";
  const std::string deform = R"({"op":"deform","remove":[],"add":[],"moved":[)" + moved + "]}";
  const std::string second = R"({"op":"flip","remove":[[0,5,6],[0,6,7]],"add":[[5,6,7],[0,5,7]]})";
  EXPECT_TRUE(replay_text(m, first + "\n" + second + "\n").ok());
  const ReplayReport r = replay_text(m, first + "\n" + deform + "\n" + second + "\n");
  ASSERT_TRUE(r.failure());
  EXPECT_EQ(r.failure()->line, 3u);
  EXPECT_EQ(r.failure()->kind, "star_not_injective_world") << r.failure()->message;
}

TEST(Replay2D, ValidFlipSequence) {
  const Mesh<2> m = two_squares();
  const ReplayReport r = replay_text(m, kFlipSequence);
  EXPECT_TRUE(r.ok()) << headline(r);
  EXPECT_EQ(r.exit_code(), 0);
  ASSERT_EQ(r.results.size(), 3u);
  EXPECT_EQ(r.results[2].line, 3u);
  EXPECT_EQ(r.results[0].op, "flip");
}

TEST(Replay2D, FlipIntoNonConvexQuadIsInverted) {
  // Quad 0 1 2 3 is reflex at 0: the diagonal 1-3 passes outside it. The flip keeps the
  // exact signed area (0.5 + 0.25 = -0.25 + 1) and the boundary; only orientation sees it.
  //        2
  //   3   /|
  //    \ / |          (0 1 2) (0 2 3)  ->  (0 1 3) inverted, (1 2 3)
  //     0--1
  const Mesh<2> m = fixtures::make<2>({{0, 0}, {1, 0}, {1, 1}, {-1, -0.5}}, {{0, 1, 2}, {0, 2, 3}});
  const std::string trace =
      R"({"op":"deform","remove":[],"add":[],"moved":[{"id":3,"world":[-1,-0.625],"material":[-1,-0.5]}]})"
      "\n"
      R"({"op":"flip","remove":[[0,1,2],[0,2,3]],"add":[[0,1,3],[1,2,3]]})"
      "\n";
  const ReplayReport r = replay_text(m, trace);
  EXPECT_EQ(headline(r), "2 I1 inverted_material");
  EXPECT_TRUE(mentions(r, "inverted_world"));
  EXPECT_EQ(r.exit_code(), 1);
  EXPECT_EQ(r.results.size(), 2u);
}

TEST(Replay2D, InsertionNotCoveringTheCavity) {
  // New vertex 6 at the centre of the left square; the fan misses triangle (3 0 6).
  const ReplayReport r = replay_text(
      two_squares(),
      std::string(kFlipSequence) +
          R"({"op":"insertion","remove":[[0,1,4],[0,4,3]],"add":[[0,1,6],[1,4,6],[4,3,6]],)"
          R"("new_vertices":[{"id":6,"world":[0.5,0.5],"material":[0.5,0.5]}]})"
          "\n");
  EXPECT_EQ(headline(r), "4 I4 measure_changed_world");
  EXPECT_TRUE(mentions(r, "measure_changed_material"));
}

TEST(Replay2D, ValidInsertionReusesADeadId) {
  // Line 1 contracts 1 into 0 along the bottom (vertex 1 dies); line 2 inserts a new
  // vertex into (0 4 3) and may reuse the dead id 1. An id beyond the next free slot is
  // unreadable, an id in use is not a new vertex.
  const std::string contract =
      R"({"op":"contraction","remove":[[0,1,4],[1,2,5],[1,5,4]],"add":[[0,2,5],[0,5,4]]})"
      "\n";
  const std::string insert =
      R"({"op":"insertion","remove":[[0,4,3]],"add":[[0,4,1],[4,3,1],[3,0,1]],)"
      R"("new_vertices":[{"id":1,"world":[0.3333333333333333,0.6666666666666666],)"
      R"("material":[0.3333333333333333,0.6666666666666666]}]})"
      "\n";
  const ReplayReport ok = replay_text(two_squares(), contract + insert);
  EXPECT_TRUE(ok.ok()) << headline(ok) << " " << (ok.failure() ? ok.failure()->message : "");
  const std::string far = R"({"op":"insertion","remove":[[0,4,3]],"add":[[0,4,9],[4,3,9],[3,0,9]],)"
                          R"("new_vertices":[{"id":9,"world":[0.25,0.5],"material":[0.25,0.5]}]})"
                          "\n";
  const ReplayReport skip = replay_text(two_squares(), contract + far);
  EXPECT_EQ(headline(skip), "2 unreadable unreadable");
  EXPECT_EQ(skip.exit_code(), 2);
  const ReplayReport in_use = replay_text(two_squares(), insert);  // 1 is still alive
  EXPECT_EQ(headline(in_use), "1 trace vertex_in_use");
}

TEST(Replay2D, RemovalOfAMissingElement) {
  const ReplayReport r = replay_text(
      two_squares(), R"({"op":"flip","remove":[[0,1,3],[1,4,3]],"add":[[0,1,4],[0,4,3]]})"
                     "\n");
  EXPECT_EQ(headline(r), "1 trace no_such_element");
  EXPECT_EQ(r.failure()->vertices, (std::vector<std::int64_t>{0, 1, 3}));
}

TEST(Replay2D, RemovalWithTheWrongOrientation) {
  // (1 4 0) is an even permutation of (0 1 4): fine. (0 4 1) is the other orientation.
  const std::string even = R"({"op":"flip","remove":[[1,4,0],[3,0,4]],"add":[[0,1,3],[1,4,3]]})"
                           "\n";
  EXPECT_TRUE(replay_text(two_squares(), even).ok());
  const ReplayReport r = replay_text(
      two_squares(), std::string(kFlipSequence) +
                         R"({"op":"flip","remove":[[0,4,1],[0,4,3]],"add":[[0,1,3],[1,4,3]]})"
                         "\n");
  EXPECT_EQ(headline(r), "4 trace wrong_orientation");
}

TEST(Replay2D, ContractionCollapsingACorner) {
  // Merging corner 0 into 1 cuts the corner off the domain: area and boundary change.
  const ReplayReport r = replay_text(
      two_squares(), R"({"op":"contraction","remove":[[0,1,4],[0,4,3]],"add":[[1,4,3]]})"
                     "\n");
  ASSERT_TRUE(r.failure());
  EXPECT_EQ(r.failure()->line, 1u);
  EXPECT_EQ(r.failure()->invariant, "I4");
  EXPECT_TRUE(mentions(r, "boundary_changed")) << headline(r);
}

TEST(Replay2D, ContractionMovingABoundaryVertexInside) {
  // Merging boundary vertex 1 into 4 (the top) along the interior edge 1-4: the
  // re-attached triangles are positive, but the bottom edge 0-2 is no longer covered.
  const ReplayReport r2 = replay_text(
      two_squares(), R"({"op":"contraction","remove":[[0,1,4],[1,2,5],[1,5,4]],"add":[[4,2,5]]})"
                     "\n");
  ASSERT_TRUE(r2.failure());
  EXPECT_EQ(r2.failure()->invariant, "I4") << headline(r2);
}

TEST(Replay2D, ValidContractionAlongAStraightBoundary) {
  // 1 lies exactly on the straight bottom edge 0-2: merging it into 0 keeps the domain.
  const ReplayReport r = replay_text(
      two_squares(),
      R"({"op":"contraction","remove":[[0,1,4],[1,2,5],[1,5,4]],"add":[[0,2,5],[0,5,4]]})"
      "\n");
  EXPECT_TRUE(r.ok()) << headline(r) << " " << (r.failure() ? r.failure()->message : "");
  // The same elements under the wrong name.
  const ReplayReport named =
      replay_text(two_squares(),
                  R"({"op":"insertion","remove":[[0,1,4],[1,2,5],[1,5,4]],"add":[[0,2,5],[0,5,4]]})"
                  "\n");
  EXPECT_EQ(headline(named), "1 trace op_shape");
}

TEST(Replay2D, SmoothingInteriorAndBoundaryVertices) {
  const Mesh<2> fan = fixtures::fan(6);
  EXPECT_TRUE(replay_text(fan,
                          R"({"op":"smoothing","remove":[],"add":[],)"
                          R"("moved":[{"id":0,"world":[0.125,0.0625],"material":[0.125,0.0625]}]})"
                          "\n")
                  .ok());
  const ReplayReport r =
      replay_text(fan, R"({"op":"smoothing","remove":[],"add":[],)"
                       R"("moved":[{"id":1,"world":[0.75,0],"material":[0.75,0]}]})"
                       "\n");
  ASSERT_TRUE(r.failure());
  EXPECT_EQ(r.failure()->invariant, "I4");
  EXPECT_TRUE(mentions(r, "boundary_vertex_moved")) << headline(r);
}

TEST(Replay2D, DeformLines) {
  // A deformation may move boundary vertices and even invert elements; it never changes
  // material positions.
  const std::string stretch =
      R"({"op":"deform","remove":[],"add":[],"moved":[{"id":5,"world":[2.5,1.25],"material":[2,1]}]})"
      "\n"
      R"({"op":"deform","remove":[],"add":[],"moved":[{"id":4,"world":[3,-1]}]})"
      "\n";
  const ReplayReport ok = replay_text(two_squares(), stretch);
  EXPECT_TRUE(ok.ok()) << headline(ok);
  const ReplayReport bad = replay_text(
      two_squares(),
      stretch +
          R"({"op":"deform","remove":[],"add":[],"moved":[{"id":5,"world":[2,1],"material":[2.5,1]}]})"
          "\n");
  EXPECT_EQ(headline(bad), "3 trace material_changed");
  // A flip under a deform name is not a deformation.
  const ReplayReport named = replay_text(
      two_squares(), R"({"op":"deform","remove":[[0,1,4],[0,4,3]],"add":[[0,1,3],[1,4,3]]})"
                     "\n");
  EXPECT_EQ(headline(named), "1 trace op_shape");
}

TEST(Replay2D, UnknownOpIsANoteNotAFailure) {
  const ReplayReport r = replay_text(
      two_squares(), R"({"op":"my_flip","remove":[[0,1,4],[0,4,3]],"add":[[0,1,3],[1,4,3]]})"
                     "\n");
  EXPECT_TRUE(r.ok());
  ASSERT_EQ(r.results.size(), 1u);
  EXPECT_EQ(r.results[0].kind, "unknown_op");
}

// Without keep_valid_lines, results holds only the notes and the failure, and verdicts
// counts every line judged; first_failure still points at the failure in results.
TEST(Replay2D, WithoutValidLinesOnlyNotesAndTheFailureAreKept) {
  const std::string note = R"({"op":"my_flip","remove":[[0,1,4],[0,4,3]],"add":[[0,1,3],[1,4,3]]})"
                           "\n";
  const std::string bad = R"({"op":"flip","remove":[[9,9,9]],"add":[]})"
                          "\n";
  for (const bool keep : {true, false}) {
    ReplayOptions opt;
    opt.keep_valid_lines = keep;
    Mesh<2> m = two_squares();
    std::istringstream in(std::string(kFlipSequence) + note + bad);
    const ReplayReport r = replay(m, in, opt);
    EXPECT_EQ(r.verdicts, 5u) << "three flips, the note, the failure";
    ASSERT_TRUE(r.failure());
    EXPECT_EQ(r.failure()->line, 5u);
    EXPECT_FALSE(r.ok());
    if (keep) {
      EXPECT_EQ(r.results.size(), 5u);
    } else {
      ASSERT_EQ(r.results.size(), 2u);
      EXPECT_EQ(r.results[0].kind, "unknown_op");
      EXPECT_EQ(r.results[0].line, 4u);
      EXPECT_EQ(*r.first_failure, 1u);
    }
  }
}

TEST(Replay2D, UnreadableLinesNameTheLine) {
  const std::vector<std::string> bad = {
      R"({"op":"flip","remove":[[0,1,4],[0,4,3]],"add":[[0,1,3],[1,4,3]])",     // truncated
      R"({"op":"flip","remove":[[0,1,4.0],[0,4,3]],"add":[[0,1,3],[1,4,3]]})",  // float id
      R"({"op":"flip","remove":[[0,1,4],[0,4,3]],"add":[[0,1,3],[1,4,"3"]]})",  // string id
      R"({"op":"flip","remove":[[0,1,4],[0,4,3]],"add":[[0,1,3],[1,4,-3]]})",   // negative
      R"({"op":"flip","remove":[[0,1,4],[0,4,3]],"add":[[0,1,3],[1,4,99]]})",   // no such id
      R"({"op":"flip","remove":[[0,1,4],[0,4]],"add":[[0,1,3],[1,4,3]]})",      // short
      R"({"op":"smoothing","remove":[],"add":[],"moved":[{"id":4,"world":[1e999,0]}]})",
      R"({"op":"smoothing","remove":[],"add":[],"moved":[{"id":4,"world":[NaN,0]}]})",
      R"({"op":"smoothing","remove":[],"add":[],"moved":[{"id":4,"world":[1,0,0.5]}]})",
      R"({"op":"smoothing","remove":[],"add":[],"moved":[{"id":4,"world":[1,0,0,0]}]})",
      R"({"revmesh_trace":1})",  // a header, but not on the first line
      R"({"op":7,"remove":[],"add":[]})",
      R"(["flip"])",
  };
  for (const auto& line : bad) {
    const ReplayReport r =
        replay_text(two_squares(), std::string(kFlipSequence) + "\n" + line + "\n");
    EXPECT_EQ(headline(r), "5 unreadable unreadable") << line;  // blank line 4 is skipped
    EXPECT_EQ(r.exit_code(), 2) << line;
  }
}

// An element removed twice, or added twice, within one line or across lines: a clear
// verdict naming the element, never a crash (replay checks every lookup, so even without
// its duplicate guard the second removal is a verdict, not a dereference of no element).
TEST(Replay2D, ElementsRemovedOrAddedTwice) {
  const Mesh<2> m = two_squares();
  auto expect = [&](const std::string& trace, const std::string& want,
                    std::vector<std::int64_t> element) {
    const ReplayReport r = replay_text(m, trace);
    EXPECT_EQ(headline(r), want) << trace;
    ASSERT_TRUE(r.failure());
    EXPECT_EQ(r.failure()->element_vertices, (std::vector<std::vector<std::int64_t>>{element}))
        << trace;
    EXPECT_EQ(r.exit_code(), 1);
  };
  // Removed twice in one line, as written and as an even permutation.
  expect(R"({"op":"flip","remove":[[0,1,4],[0,1,4]],"add":[[0,1,3],[1,4,3]]})"
         "\n",
         "1 trace duplicate_element", {0, 1, 4});
  expect(R"({"op":"flip","remove":[[0,1,4],[4,0,1],[0,4,3]],"add":[[0,1,3],[1,4,3]]})"
         "\n",
         "1 trace duplicate_element", {4, 0, 1});
  // Removed again by a later line: no longer there.
  expect(std::string(kFlipSequence).substr(0, std::string(kFlipSequence).find('\n') + 1) +
             R"({"op":"flip","remove":[[0,1,4],[1,2,5]],"add":[[0,1,5],[1,2,4]]})"
             "\n",
         "2 trace no_such_element", {0, 1, 4});
  // Added twice in one line (also with the other orientation), and added again by a
  // later line without being removed.
  expect(R"({"op":"flip","remove":[[0,1,4],[0,4,3]],"add":[[0,1,3],[0,1,3],[1,4,3]]})"
         "\n",
         "1 trace duplicate_element", {0, 1, 3});
  expect(R"({"op":"flip","remove":[[0,1,4],[0,4,3]],"add":[[0,1,3],[1,4,3],[3,1,0]]})"
         "\n",
         "1 trace duplicate_element", {3, 1, 0});
  expect(R"({"op":"flip","remove":[[0,1,4],[0,4,3]],"add":[[0,1,3],[1,4,3]]})"
         "\n"
         R"({"op":"glue","remove":[],"add":[[1,4,3]]})"
         "\n",
         "2 trace duplicate_element", {1, 4, 3});
  // Removed and added again in the same line is no duplicate: a line that changes
  // nothing is valid.
  EXPECT_TRUE(replay_text(m, R"({"op":"x","remove":[[0,1,4]],"add":[[0,1,4]]})"
                             "\n")
                  .ok());
}

TEST(Replay3D, TetrahedraRemovedOrAddedTwice) {
  const Mesh<3> m = fixtures::two_on_face();
  const std::string flip =
      R"({"op":"flip23","remove":[[0,1,2,3],[0,2,1,4]],"add":[[0,1,4,3],[1,2,4,3],[2,0,4,3]]})"
      "\n";
  EXPECT_EQ(headline(replay_text(m, R"({"op":"flip23","remove":[[0,1,2,3],[0,1,2,3],[0,2,1,4]],)"
                                    R"("add":[[0,1,4,3],[1,2,4,3],[2,0,4,3]]})"
                                    "\n")),
            "1 trace duplicate_element");
  EXPECT_EQ(headline(replay_text(m, R"({"op":"flip23","remove":[[0,1,2,3],[0,2,1,4]],)"
                                    R"("add":[[0,1,4,3],[1,2,4,3],[2,0,4,3],[1,2,4,3]]})"
                                    "\n")),
            "1 trace duplicate_element");
  EXPECT_EQ(headline(replay_text(m, flip + flip)), "2 trace no_such_element");
  EXPECT_EQ(headline(replay_text(m, flip + R"({"op":"x","remove":[],"add":[[0,1,4,3]]})"
                                           "\n")),
            "2 trace duplicate_element");
}

// ---- 3D -----------------------------------------------------------------------------

TEST(Replay3D, Flip23Then32RoundTrip) {
  // Two tetrahedra on face (0 1 2), apexes 3 above and 4 below; segment 3-4 crosses the
  // face at (0.25, 0.25, 0), so the pair is convex and 2-3 flips to three tetrahedra
  // around edge 3-4; the 3-2 flip brings the two back.
  const Mesh<3> m = fixtures::two_on_face();
  const std::string trace =
      R"({"op":"flip23","remove":[[0,1,2,3],[0,2,1,4]],"add":[[0,1,4,3],[1,2,4,3],[2,0,4,3]]})"
      "\n"
      R"({"op":"flip32","remove":[[0,1,4,3],[1,2,4,3],[2,0,4,3]],"add":[[0,1,2,3],[0,2,1,4]]})"
      "\n";
  const ReplayReport r = replay_text(m, trace);
  EXPECT_TRUE(r.ok()) << headline(r) << " " << (r.failure() ? r.failure()->message : "");
  EXPECT_EQ(r.results.size(), 2u);
  // The 2-3 flip under the 2D name, and as a 3-2 flip, are the wrong shape.
  const std::string first = trace.substr(0, trace.find('\n') + 1);
  EXPECT_EQ(headline(replay_text(m, "{\"op\":\"flip\"" + first.substr(first.find(',')))),
            "1 trace op_shape");
  EXPECT_EQ(headline(replay_text(m, "{\"op\":\"flip32\"" + first.substr(first.find(',')))),
            "1 trace op_shape");
}

TEST(Replay3D, Flip23WhoseNewEdgeMissesTheFace) {
  // Apex 4 far to the side: segment 3-4 meets the plane z = 0 at (1.1, 1.1, 0), outside
  // triangle (0 1 2). One of the three new tetrahedra is inverted.
  const Mesh<3> m = fixtures::make<3>({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0.2, 0.2, 1}, {2, 2, -1}},
                                      {{0, 1, 2, 3}, {0, 2, 1, 4}});
  const ReplayReport r = replay_text(
      m, R"({"op":"flip23","remove":[[0,1,2,3],[0,2,1,4]],"add":[[0,1,4,3],[1,2,4,3],[2,0,4,3]]})"
         "\n");
  ASSERT_TRUE(r.failure());
  EXPECT_EQ(r.failure()->line, 1u);
  EXPECT_EQ(r.failure()->invariant, "I1") << headline(r);
}

TEST(Replay3D, WrongOrientationAndMissingTetrahedra) {
  const Mesh<3> m = fixtures::two_on_face();
  // (0 1 3 2) is an odd permutation of the stored (0 1 2 3).
  EXPECT_EQ(
      headline(replay_text(
          m,
          R"({"op":"flip23","remove":[[0,1,3,2],[0,2,1,4]],"add":[[0,1,4,3],[1,2,4,3],[2,0,4,3]]})"
          "\n")),
      "1 trace wrong_orientation");
  EXPECT_EQ(
      headline(replay_text(
          m,
          R"({"op":"flip32","remove":[[0,1,4,3],[1,2,4,3],[2,0,4,3]],"add":[[0,1,2,3],[0,2,1,4]]})"
          "\n")),
      "1 trace no_such_element");
}

// ---- revmesh's own traces -----------------------------------------------------------

TEST(ReplayRuns, RevmeshTracesReplayCleanly) {
  const fs::path dir = scratch("run");
  io::write_mesh((dir / "in.vtu").string(), generate_rect(RectOptions{}));
  RunOptions o;
  o.mesh = (dir / "in.vtu").string();
  o.deform = "compress";
  o.amount = 0.66;
  o.steps = 40;
  o.move = "boundary";
  o.trace = (dir / "trace.jsonl").string();
  o.out = (dir / "out").string();
  o.frames = "none";
  o.quiet = true;
  ASSERT_EQ(run_driver(o).exit_code, 0);
  for (bool reverse : {false, true}) {
    ReplayOptions opt;
    opt.reverse = reverse;
    const ReplayReport r = replay_files(o.mesh, o.trace, opt);
    EXPECT_TRUE(r.ok()) << headline(r) << " " << (r.failure() ? r.failure()->message : "");
    EXPECT_GT(r.results.size(), 40u);  // 40 deform lines and the operations
    EXPECT_EQ(r.reversed, reverse);
    if (reverse) {
      EXPECT_TRUE(r.restored) << r.restore_difference;
    }
    for (const auto& l : r.results) EXPECT_TRUE(l.kind.empty()) << l.line << " " << l.kind;
  }
}

// The thesis's bar twisted with its surface driven (section 5.2.2.1): every kind of 3D
// operation the remesher has must appear in the trace, and the trace must replay
// cleanly, forwards and reversed.
TEST(ReplayRuns, RevmeshTracesReplayCleanly3D) {
  const fs::path dir = scratch("run3d");
  io::write_mesh((dir / "in.vtu").string(), generate_box(BoxOptions{}));
  RunOptions o;
  o.mesh = (dir / "in.vtu").string();
  o.deform = "twist";
  o.amount = 180;
  o.steps = 36;
  o.move = "boundary";
  o.trace = (dir / "trace.jsonl").string();
  o.out = (dir / "out").string();
  o.frames = "none";
  o.quiet = true;
  ASSERT_EQ(run_driver(o).exit_code, 0);
  std::map<std::string, int> ops;
  for (bool reverse : {false, true}) {
    ReplayOptions opt;
    opt.reverse = reverse;
    const ReplayReport r = replay_files(o.mesh, o.trace, opt);
    EXPECT_TRUE(r.ok()) << headline(r) << " " << (r.failure() ? r.failure()->message : "");
    EXPECT_EQ(r.reversed, reverse);
    if (reverse) {
      EXPECT_TRUE(r.restored) << r.restore_difference;
    }
    for (const auto& l : r.results) EXPECT_TRUE(l.kind.empty()) << l.line << " " << l.kind;
  }
  // Replayed forward, the trace rebuilds the run's final mesh bit for bit: every number
  // in it reads back as the double that was written.
  {
    Mesh<3> m = to_mesh<3>(io::read_mesh(o.mesh));
    std::ifstream trace(o.trace);
    ASSERT_TRUE(replay(m, trace).ok());
    const io::RawMesh got = to_raw(m, true);
    const io::RawMesh want = io::read_mesh((dir / "out" / "final.vtu").string());
    ASSERT_EQ(got.world.size(), want.world.size());
    for (std::size_t i = 0; i < got.world.size(); ++i) {
      EXPECT_EQ(std::memcmp(&got.world[i], &want.world[i], sizeof(double)), 0) << i;
      EXPECT_EQ(std::memcmp(&got.material[i], &want.material[i], sizeof(double)), 0) << i;
    }
    auto cells = [](const io::RawMesh& r) {
      std::vector<std::array<std::int32_t, 4>> c(r.num_cells());
      for (std::size_t e = 0; e < c.size(); ++e)
        for (int k = 0; k < 4; ++k) c[e][k] = r.cells[4 * e + k];
      std::sort(c.begin(), c.end());
      return c;
    };
    EXPECT_EQ(cells(got), cells(want));
  }
  std::ifstream in(o.trace);
  for (std::string line; std::getline(in, line);) {
    const auto colon = line.find("\"op\":\"") + 6;
    ++ops[line.substr(colon, line.find('"', colon) - colon)];
  }
  EXPECT_EQ(ops["deform"], 36);
  for (const char* op : {"flip32", "edge_removal", "contraction", "insertion", "smoothing"})
    EXPECT_GT(ops[op], 0) << op;
}

// ---- the command line ---------------------------------------------------------------

namespace {
// Runs `revmesh ARGS > out`, returns the exit status and the output.
int revmesh_cli(const std::string& args, const fs::path& out, std::string& text) {
  const std::string cmd = std::string(REVMESH_BINARY_DIR) + "/reference/revmesh " + args + " > " +
                          out.string() + " 2>&1";
  const int status = std::system(cmd.c_str());
  std::ifstream in(out);
  std::stringstream s;
  s << in.rdbuf();
  text = s.str();
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}
void write(const fs::path& p, const std::string& text) {
  std::ofstream(p) << text;
}
}  // namespace

TEST(ReplayCli, ExitCodesAndMessages) {
  const fs::path dir = scratch("cli");
  io::write_mesh((dir / "m.vtu").string(), to_raw(two_squares(), true));
  write(dir / "ok.jsonl", kFlipSequence);
  write(dir / "bad.jsonl", std::string(kFlipSequence) +
                               R"({"op":"contraction","remove":[[0,1,4],[0,4,3]],"add":[[1,4,3]]})"
                               "\n");
  write(dir / "junk.jsonl", "{\"op\":\n");
  const std::string mesh = "--mesh " + (dir / "m.vtu").string() + " --trace ";
  std::string text;
  EXPECT_EQ(revmesh_cli("replay " + mesh + (dir / "ok.jsonl").string() + " --reverse",
                        dir / "o.txt", text),
            0)
      << text;
  EXPECT_NE(text.find("restored bit-for-bit"), std::string::npos) << text;
  EXPECT_EQ(revmesh_cli("replay " + mesh + (dir / "bad.jsonl").string(), dir / "o.txt", text), 1);
  EXPECT_NE(text.find("bad.jsonl:4: I4 "), std::string::npos) << text;
  EXPECT_EQ(revmesh_cli("replay " + mesh + (dir / "junk.jsonl").string(), dir / "o.txt", text), 2);
  EXPECT_NE(text.find("junk.jsonl:1: unreadable"), std::string::npos) << text;
  EXPECT_EQ(revmesh_cli("replay " + mesh + (dir / "missing.jsonl").string(), dir / "o.txt", text),
            2);
  EXPECT_EQ(
      revmesh_cli("replay " + mesh + (dir / "bad.jsonl").string() + " --json", dir / "o.txt", text),
      1);
  EXPECT_NE(text.find("\"kind\": \"measure_changed_world\""), std::string::npos) << text;
}

// ---- headers, 2D z, verdicts ----------------------------------------------------------

// `revmesh check MESH --rest REST`: a triangle degenerate in the rest (material) mesh
// only makes the mesh invalid (exit 1, I1), although the world mesh alone is valid.
TEST(CheckCli, RestMeshDegenerateInMaterialOnlyIsInvalid) {
  const fs::path dir = scratch("check_rest");
  const Mesh<2> world = two_squares();
  io::write_mesh((dir / "world.vtu").string(), to_raw(world, true));
  Mesh<2> rest = two_squares();
  rest.set_world(4, {0.5, 0});  // (0 1 4) flat: 4 on the edge 0-1
  io::write_mesh((dir / "rest.vtu").string(), to_raw(rest, true));
  std::string text;
  EXPECT_EQ(revmesh_cli("check " + (dir / "world.vtu").string(), dir / "out.txt", text), 0) << text;
  EXPECT_EQ(revmesh_cli(
                "check " + (dir / "world.vtu").string() + " --rest " + (dir / "rest.vtu").string(),
                dir / "out.txt", text),
            1)
      << text;
  EXPECT_NE(text.find("degenerate_material"), std::string::npos) << text;
}

TEST(ReplayHeader, TiesATraceToItsStartMesh) {
  const Mesh<2> m = two_squares();
  const std::string header = trace_header(trace_start(m));
  EXPECT_EQ(header.rfind(R"({"revmesh_trace":1,"start":{"vertices":6,"elements":4,"sha256":")", 0),
            0u)
      << header;
  ReplayReport r = replay_text(m, header + "\n" + kFlipSequence);
  EXPECT_TRUE(r.ok()) << headline(r);
  EXPECT_TRUE(r.has_header);
  EXPECT_EQ(r.results.size(), 3u);  // the header is not an operation
  // Another mesh: one vertex moved, same counts.
  Mesh<2> other = two_squares();
  other.set_world(5, {2, 1.5});
  other.set_material(5, {2, 1.5});
  other.clear_journal();
  std::istringstream in(header + "\n" + kFlipSequence);
  Mesh<2> o = other;
  r = replay(o, in, {});
  EXPECT_EQ(headline(r), "1 trace wrong_start_mesh");
  EXPECT_EQ(r.exit_code(), 2);
  EXPECT_NE(r.failure()->message.find("same counts"), std::string::npos) << r.failure()->message;
  // Counts only, and a wrong count.
  EXPECT_TRUE(replay_text(m, "\n{\"revmesh_trace\":1,\"start\":{\"vertices\":6}}\n").ok());
  r = replay_text(m, "{\"revmesh_trace\":1,\"start\":{\"elements\":5}}\n");
  EXPECT_EQ(headline(r), "1 trace wrong_start_mesh");
  // A header of another version, a malformed one, one after the first line.
  for (const char* bad :
       {R"({"revmesh_trace":2})", R"({"revmesh_trace":1,"start":{"sha256":"xyz"}})",
        R"({"revmesh_trace":1,"start":[]})"})
    EXPECT_EQ(headline(replay_text(m, std::string(bad) + "\n")), "1 unreadable unreadable") << bad;
  EXPECT_EQ(headline(replay_text(m, std::string(kFlipSequence) + header + "\n")),
            "4 unreadable unreadable");
}

TEST(ReplayVerdicts, TwoDimensionalZMustBeExactlyZero) {
  const char* ok =
      R"({"op":"deform","moved":[{"id":5,"world":[2.5,1.25,0],"material":[2,1,-0.0]}]})";
  EXPECT_TRUE(replay_text(two_squares(), std::string(ok) + "\n").ok());
  const ReplayReport r =
      replay_text(two_squares(), R"({"op":"deform","moved":[{"id":5,"world":[2.5,1.25,1e-300]}]})"
                                 "\n");
  ASSERT_EQ(headline(r), "1 unreadable unreadable");
  EXPECT_NE(
      r.failure()->message.find("z = 1e-300: a 2D trace's third coordinate must be exactly 0"),
      std::string::npos)
      << r.failure()->message;
}

TEST(ReplayVerdicts, DecimalsInMessagesExactValuesBeside) {
  const ReplayReport r = replay_text(
      two_squares(), R"({"op":"contraction","remove":[[0,1,4],[0,4,3]],"add":[[1,4,3]]})"
                     "\n");
  ASSERT_EQ(headline(r), "1 I4 measure_changed_world");
  const ReplayLine& f = *r.failure();
  EXPECT_NE(f.message.find("from 1 to 0.5 (by -0.5)"), std::string::npos) << f.message;
  EXPECT_EQ(f.message.find('/'), std::string::npos) << f.message;
  const std::vector<std::pair<std::string, std::string>> exact = {
      {"before", "1/1"}, {"after", "1/2"}, {"change", "-1/2"}};
  EXPECT_EQ(f.exact, exact);
  // boundary_changed names the facets it is about.
  bool named = false;
  for (const auto& a : f.all)
    named =
        named || a.find("boundary_changed: boundary facets (0 1), (0 3) were replaced by (1 3)") !=
                     std::string::npos;
  EXPECT_TRUE(named);
}

TEST(ReplayVerdicts, ElementsNamedByTheirVerticesAndOneBasedHints) {
  // A flip into a non-convex quad: the inverted triangle is named (1 4 3), not by a slot.
  Mesh<2> m = fixtures::make<2>({{0, 0}, {1, 0}, {2, 0}, {0, 1}, {0.3, 0.3}, {2, 1}},
                                {{0, 1, 4}, {0, 4, 3}, {1, 2, 5}, {1, 5, 4}});
  ReplayReport r = replay_text(
      m, std::string(kFlipSequence).substr(0, std::string(kFlipSequence).find('\n') + 1));
  ASSERT_TRUE(r.failure());
  EXPECT_NE(r.failure()->message.find("element (1 4 3) is inverted"), std::string::npos)
      << r.failure()->message;
  ASSERT_EQ(r.failure()->element_vertices.size(), 1u);
  EXPECT_EQ(r.failure()->element_vertices[0], (std::vector<std::int64_t>{1, 4, 3}));
  // 1-based: an element of a grid named with every id one too high, where that names no
  // element.
  RectOptions ro;
  ro.h = 0.5;
  const Mesh<2> grid = to_mesh<2>(generate_rect(ro));
  bool hinted = false;
  for (EId e = 0; e < grid.element_slots() && !hinted; ++e) {
    Simplex<2> up = grid.element(e);
    for (VId& v : up) ++v;
    if (*std::max_element(up.begin(), up.end()) >= grid.vertex_slots() ||
        grid.find_element(up) != kNone)
      continue;
    r = replay_text(grid, R"({"op":"flip","remove":[[)" + std::to_string(up[0]) + "," +
                              std::to_string(up[1]) + "," + std::to_string(up[2]) +
                              R"(]],"add":[]})"
                              "\n");
    ASSERT_EQ(headline(r), "1 trace no_such_element");
    EXPECT_NE(r.failure()->hint.find("0-based"), std::string::npos);
    const auto& s = grid.element(e);
    const std::string named = "(" + std::to_string(s[0]) + " " + std::to_string(s[1]) + " " +
                              std::to_string(s[2]) + ") is in the mesh";
    EXPECT_NE(r.failure()->hint.find(named), std::string::npos) << r.failure()->hint;
    hinted = true;
  }
  EXPECT_TRUE(hinted);
  r = replay_text(two_squares(), R"({"op":"smoothing","moved":[{"id":6,"world":[0,0]}]})"
                                 "\n");
  ASSERT_EQ(headline(r), "1 unreadable unreadable");
  EXPECT_NE(r.failure()->hint.find("0-based"), std::string::npos);
  // Not off by one: no hint.
  r = replay_text(two_squares(), R"({"op":"flip","remove":[[0,2,3]],"add":[]})"
                                 "\n");
  ASSERT_EQ(headline(r), "1 trace no_such_element");
  EXPECT_EQ(r.failure()->hint, "");
}

TEST(ReplayCli, JsonErrorObjectsAndTheFirstViolationFirst) {
  const fs::path dir = scratch("cli_json");
  std::string text;
  // Unreadable mesh: check --json and replay --json still print JSON, with an error object.
  write(dir / "bad.msh", "$MeshFormat\n9 0 8\n");
  EXPECT_EQ(revmesh_cli("check --json " + (dir / "bad.msh").string() + " 2>/dev/null",
                        dir / "o.txt", text),
            2);
  EXPECT_EQ(text.rfind("{", 0), 0u) << text;
  EXPECT_NE(text.find("\"error\": {"), std::string::npos) << text;
  EXPECT_NE(text.find("\"exit_code\": 2"), std::string::npos) << text;
  write(dir / "t.jsonl", "{\"op\":\n");
  EXPECT_EQ(revmesh_cli("replay --json --mesh " + (dir / "bad.msh").string() + " --trace " +
                            (dir / "t.jsonl").string(),
                        dir / "o.txt", text),
            2);
  EXPECT_NE(text.find("\"error\": {"), std::string::npos) << text;
  // check names elements as the file does (gmsh tags) and prints the first violation first.
  write(dir / "m.msh",
        "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n4\n1 0 0 0\n2 1 0 0\n3 1 1 0\n4 0 1 0\n"
        "$EndNodes\n$Elements\n3\n7 1 0 1 2\n20 2 0 1 2 3\n21 2 0 1 4 3\n$EndElements\n");
  EXPECT_EQ(revmesh_cli("check " + (dir / "m.msh").string(), dir / "o.txt", text), 1);
  EXPECT_EQ(text.rfind((dir / "m.msh").string() + ": INVALID: I2 inverted_world: element 21 (", 0),
            0u)
      << text;
  EXPECT_EQ(revmesh_cli("check --json " + (dir / "m.msh").string(), dir / "o.txt", text), 1);
  EXPECT_NE(text.find("\"elements\": [\n        21\n      ]"), std::string::npos) << text;
  // replay's first failure comes before its notes.
  write(dir / "sq.vtu", "");
  io::write_mesh((dir / "sq.vtu").string(), to_raw(two_squares(), true));
  write(dir / "n.jsonl", R"({"op":"wiggle","remove":[],"add":[]})"
                         "\n"
                         R"({"op":"contraction","remove":[[0,1,4],[0,4,3]],"add":[[1,4,3]]})"
                         "\n");
  EXPECT_EQ(revmesh_cli("replay --mesh " + (dir / "sq.vtu").string() + " --trace " +
                            (dir / "n.jsonl").string(),
                        dir / "o.txt", text),
            1);
  EXPECT_EQ(text.rfind((dir / "n.jsonl").string() + ":2: I4 measure_changed_world", 0), 0u) << text;
  EXPECT_NE(text.find(":1: note: unknown_op"), std::string::npos) << text;
}

// ---- the oracle API -----------------------------------------------------------------

TEST(Oracle, CheckOperationOnPlainArrays) {
  oracle::PlainMesh before;
  before.dimension = 2;
  before.world = {0, 0, 1, 0, 1, 1, 0, 1};
  before.elements = {0, 1, 2, 0, 2, 3};
  oracle::PlainMesh flipped = before;
  flipped.elements = {0, 1, 3, 1, 2, 3};
  const oracle::Report ok = oracle::check_operation(before, flipped);
  EXPECT_TRUE(ok.ok) << ok.summary();
  // Moving a corner is not a remeshing operation.
  oracle::PlainMesh moved = before;
  moved.world[2] = 1.5;
  const oracle::Report bad = oracle::check_operation(before, moved);
  EXPECT_FALSE(bad.ok);
  EXPECT_EQ(bad.exit_code(), 1);
  EXPECT_EQ(bad.findings.front().invariant, "I4");
  // An insertion at the centre, with a new vertex id 4.
  oracle::PlainMesh inserted = before;
  inserted.world.insert(inserted.world.end(), {0.5, 0.5});
  inserted.elements = {0, 1, 4, 1, 2, 4, 2, 3, 4, 3, 0, 4};
  EXPECT_TRUE(oracle::check_operation(before, inserted).ok);
  oracle::PlainMesh broken = before;
  broken.elements.push_back(7);
  EXPECT_EQ(oracle::check_operation(before, broken).exit_code(), 2);
}

TEST(Oracle, FilesAndTraces) {
  const fs::path dir = scratch("oracle");
  io::write_mesh((dir / "m.vtu").string(), to_raw(two_squares(), true));
  write(dir / "ok.jsonl", kFlipSequence);
  EXPECT_TRUE(oracle::check_mesh_file((dir / "m.vtu").string()).ok);
  EXPECT_EQ(oracle::check_mesh_file((dir / "none.vtu").string()).exit_code(), 2);
  const oracle::Report r =
      oracle::replay_trace((dir / "m.vtu").string(), (dir / "ok.jsonl").string(), true);
  EXPECT_TRUE(r.ok) << r.summary();
  EXPECT_TRUE(r.restored);
  EXPECT_EQ(r.lines, 3u);
}
