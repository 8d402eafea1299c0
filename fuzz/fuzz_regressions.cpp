// Replays saved fuzz inputs through the fuzz harness check (read_mesh_check.hpp), built with
// the normal compiler and run by ctest (fuzz_regressions). Arguments: files or directories
// (searched recursively; a directory that does not exist is skipped). The format comes from
// the file extension: .vtu, .vtk, .msh, .mesh, .tetgen (packed .node + "\n#ELE\n" + .ele).
// Exit status 1 if any input shows a bug or has an unknown extension.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "fuzz/read_mesh_check.hpp"

namespace fs = std::filesystem;

int main(int argc, char** argv) {
  std::vector<fs::path> files;
  for (int i = 1; i < argc; ++i) {
    fs::path p(argv[i]);
    std::error_code ec;
    if (fs::is_directory(p, ec)) {
      for (const auto& e : fs::recursive_directory_iterator(p))
        if (e.is_regular_file()) files.push_back(e.path());
    } else if (fs::exists(p, ec)) {
      files.push_back(p);
    } else {
      std::cout << "skip (does not exist): " << p.string() << "\n";
    }
  }
  std::sort(files.begin(), files.end());
  revmesh::fuzz::Checker checker;
  int failures = 0;
  for (const fs::path& p : files) {
    std::string ext = p.extension().string();
    if (!ext.empty()) ext.erase(0, 1);
    if (ext == "jsonl") continue;  // trace inputs: fuzz_trace_regressions runs those
    revmesh::fuzz::Format f{};
    if (!revmesh::fuzz::format_from_name(ext, f)) {
      std::cout << p.string() << ": FAIL: unknown extension (.vtu .vtk .msh .mesh .tetgen)\n";
      ++failures;
      continue;
    }
    std::ifstream in(p, std::ios::binary);
    std::ostringstream ss;
    ss << in.rdbuf();
    std::cout << p.string() << ": " << std::flush;  // names the input if the check crashes
    std::string bug = checker.check(f, ss.str());
    if (bug.empty()) {
      std::cout << (checker.last_accepted() ? "ok, read: " : "ok, rejected: ")
                << checker.last_message() << "\n";
    } else {
      std::cout << "FAIL: " << bug << "\n";
      ++failures;
    }
  }
  const auto& s = checker.stats();
  std::cout << files.size() << " inputs: " << s.accepted << " read (" << s.round_tripped
            << " round-tripped), " << s.rejected << " rejected with IoError, " << failures
            << " failures\n";
  return failures ? 1 : 0;
}
