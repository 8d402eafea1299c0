// Trace lines (SPEC section 8): one JSON object per operation, written from the
// operation's footprint. Reading and validating traces is in replay (reference/replay.*).
#pragma once

#include <string>

#include "reference/footprint.hpp"

namespace revmesh {

// One line (without the newline) for an operation named op with footprint fp, on mesh m
// as it is right after the operation.
template <int D>
std::string trace_line(const char* op, const Footprint<D>& fp, const Mesh<D>& m);

}  // namespace revmesh
