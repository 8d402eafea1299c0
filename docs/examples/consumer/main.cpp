// Using revmesh as an oracle from another project (include/revmesh/oracle.hpp):
// check a mesh file, replay a small trace of one's own operations, and judge one
// operation given as plain arrays. Usage: revmesh_consumer [WORK_DIR]
// Exits 0 iff every answer is the expected one.
#include <filesystem>
#include <fstream>
#include <iostream>
#include <revmesh/oracle.hpp>

namespace {

int failures = 0;

void expect(bool ok, const std::string& what, const revmesh::oracle::Report& r) {
  std::cout << (ok ? "ok:   " : "FAIL: ") << what << " (exit code " << r.exit_code() << ")\n";
  if (!r.findings.empty()) std::cout << "      " << r.summary();
  failures += !ok;
}

}  // namespace

int main(int argc, char** argv) {
  namespace oracle = revmesh::oracle;
  const std::filesystem::path dir = argc > 1 ? argv[1] : ".";
  std::filesystem::create_directories(dir);

  // The unit square cut along 0-2, as a Medit file (1-based ids there).
  const auto mesh = (dir / "square.mesh").string();
  std::ofstream(mesh) << "MeshVersionFormatted 2\nDimension 2\nVertices\n4\n"
                         "0 0 0\n1 0 0\n1 1 0\n0 1 0\n"
                         "Triangles\n2\n1 2 3 0\n1 3 4 0\nEnd\n";
  expect(oracle::check_mesh_file(mesh).ok, "the square is a valid mesh",
         oracle::check_mesh_file(mesh));

  // A trace with 0-based ids: flip the diagonal 0-2 to 1-3, then back.
  const auto good = (dir / "flips.jsonl").string();
  std::ofstream(good) << R"({"op":"flip","remove":[[0,1,2],[0,2,3]],"add":[[0,1,3],[1,2,3]]})"
                      << "\n"
                      << R"({"op":"flip","remove":[[0,1,3],[1,2,3]],"add":[[0,1,2],[0,2,3]]})"
                      << "\n";
  const oracle::Report flips = oracle::replay_trace(mesh, good, /*reverse=*/true);
  expect(flips.ok && flips.restored && flips.lines == 2, "two flips replay and reverse", flips);

  // An "insertion" that forgets one triangle of the fan: the domain shrinks.
  const auto bad = (dir / "bad.jsonl").string();
  std::ofstream(bad) << R"({"op":"insertion","remove":[[0,1,2],[0,2,3]],)"
                     << R"("add":[[0,1,4],[1,2,4],[2,3,4]],)"
                     << R"("new_vertices":[{"id":4,"world":[0.5,0.5],"material":[0.5,0.5]}]})"
                     << "\n";
  const oracle::Report ins = oracle::replay_trace(mesh, bad);
  expect(!ins.ok && ins.exit_code() == 1 && ins.findings.at(0).line == 1 &&
             ins.findings.at(0).invariant == "I4",
         "an incomplete insertion is caught at line 1 as I4", ins);

  // One operation as plain arrays: the same flip, judged directly.
  oracle::PlainMesh before;
  before.dimension = 2;
  before.world = {0, 0, 1, 0, 1, 1, 0, 1};
  before.elements = {0, 1, 2, 0, 2, 3};
  oracle::PlainMesh after = before;
  after.elements = {0, 1, 3, 1, 2, 3};
  expect(oracle::check_operation(before, after).ok, "the flip as plain arrays",
         oracle::check_operation(before, after));
  return failures == 0 ? 0 : 1;
}
