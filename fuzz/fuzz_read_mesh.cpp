// libFuzzer entry point for the mesh readers; the format comes from the compile definition
// REVMESH_FUZZ_FORMAT ("vtu", "msh", "medit" or "tetgen"), one executable per format
// (fuzz/CMakeLists.txt). Every bug the check reports (see read_mesh_check.hpp) aborts, so
// libFuzzer saves the input as a crash.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>

#include "fuzz/read_mesh_check.hpp"

#ifndef REVMESH_FUZZ_FORMAT
#error "define REVMESH_FUZZ_FORMAT as \"vtu\", \"msh\", \"medit\" or \"tetgen\""
#endif

namespace {

revmesh::fuzz::Format the_format() {
  revmesh::fuzz::Format f{};
  if (!revmesh::fuzz::format_from_name(REVMESH_FUZZ_FORMAT, f)) {
    std::fprintf(stderr, "revmesh fuzz: unknown format %s\n", REVMESH_FUZZ_FORMAT);
    std::abort();
  }
  return f;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const revmesh::fuzz::Format format = the_format();
  static revmesh::fuzz::Checker checker;
  std::string bug =
      checker.check(format, std::string_view(reinterpret_cast<const char*>(data), size));
  if (!bug.empty()) {
    std::fprintf(stderr, "revmesh fuzz (%s): BUG: %s\n", REVMESH_FUZZ_FORMAT, bug.c_str());
    std::abort();
  }
  return 0;
}
