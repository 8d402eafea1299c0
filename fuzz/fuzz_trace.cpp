// libFuzzer entry point for the trace reader and replay (trace_check.hpp).
#include <cstdint>
#include <cstdio>
#include <cstdlib>

#include "fuzz/trace_check.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string bug =
      revmesh::fuzz::check_trace(std::string_view(reinterpret_cast<const char*>(data), size));
  if (!bug.empty()) {
    std::fprintf(stderr, "revmesh fuzz (trace): BUG: %s\n", bug.c_str());
    std::abort();
  }
  return 0;
}
