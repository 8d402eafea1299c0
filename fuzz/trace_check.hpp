// The trace reader's fuzz check, shared by the libFuzzer harness (fuzz_trace.cpp) and
// the regression runner (trace_regressions.cpp).
//
// Input: a first byte selecting the mesh ('3': a unit cube of six Kuhn tetrahedra, else
// a 2 x 1 rectangle of 16 triangles), then trace text (docs/trace-format.md). The input is
// replayed with --reverse. Accepted outcomes: any classification of the lines, as long
// as replay does not throw, and — when it reverses — the starting mesh comes back
// bit-for-bit. Anything else (an exception, a crash, a sanitizer report, a mesh that is
// not restored) is a bug. The checker audits its certificates (set_certificate_audit): a
// certified verdict that the full check contradicts is an exception, hence a bug.
#pragma once

#include <sstream>
#include <string>
#include <string_view>

#include "invariants/checker.hpp"
#include "reference/generate/generate.hpp"
#include "reference/io/convert.hpp"
#include "reference/replay/replay.hpp"

namespace revmesh::fuzz {

template <int D>
std::string replay_and_check(const Mesh<D>& start, std::string_view text) {
  Mesh<D> m = start;
  std::istringstream in{std::string(text)};
  ReplayOptions opt;
  opt.reverse = true;
  ReplayReport r;
  try {
    r = replay<D>(m, in, opt);
  } catch (const std::exception& e) {
    return std::string("replay threw: ") + e.what();
  }
  if (r.reversed && !r.restored) return "reverse did not restore: " + r.restore_difference;
  if (r.reversed && !m.identical(start)) return "reverse reported restored, mesh differs";
  return "";
}

inline std::string check_trace(std::string_view input) {
  set_certificate_audit(true);
  static const Mesh<2> rect = [] {
    RectOptions o;
    o.h = 0.5;
    return to_mesh<2>(generate_rect(o));
  }();
  static const Mesh<3> cube = [] {
    BoxOptions o;
    o.size = {1, 1, 1};
    o.h = 1;
    return to_mesh<3>(generate_box(o));
  }();
  if (input.empty()) return "";
  const std::string_view text = input.substr(1);
  return input[0] == '3' ? replay_and_check(cube, text) : replay_and_check(rect, text);
}

}  // namespace revmesh::fuzz
