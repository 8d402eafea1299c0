// Replays saved trace fuzz inputs (fuzz/corpus/trace, fuzz/regressions/trace) through the
// trace check with the normal compiler; run by ctest (fuzz_trace_regressions).
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <vector>

#include "fuzz/trace_check.hpp"

namespace fs = std::filesystem;

int main(int argc, char** argv) {
  std::vector<fs::path> files;
  for (int i = 1; i < argc; ++i) {
    std::error_code ec;
    if (!fs::is_directory(argv[i], ec)) continue;
    for (const auto& e : fs::recursive_directory_iterator(argv[i]))
      if (e.is_regular_file()) files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  int failures = 0;
  for (const auto& p : files) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream ss;
    ss << in.rdbuf();
    const std::string bug = revmesh::fuzz::check_trace(ss.str());
    std::cout << p.string() << ": " << (bug.empty() ? "ok" : "FAIL: " + bug) << "\n";
    failures += !bug.empty();
  }
  std::cout << files.size() << " trace inputs, " << failures << " failures\n";
  return failures ? 1 : 0;
}
