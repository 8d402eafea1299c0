// Basic vocabulary shared by every module: ids, points, simplices, spaces.
#pragma once

#include <array>
#include <cstdint>

namespace revmesh {

using VId = std::int32_t;
using EId = std::int32_t;
inline constexpr std::int32_t kNone = -1;

template <int D>
using Point = std::array<double, D>;
// An element: D+1 vertex ids, positively oriented.
template <int D>
using Simplex = std::array<VId, D + 1>;
// A facet of an element: D vertex ids (an edge in 2D, a triangle in 3D).
template <int D>
using Facet = std::array<VId, D>;

enum class Space { world, material };

// True iff a simplex names one vertex twice (only broken inputs do).
template <int D>
bool has_repeated_vertex(const Simplex<D>& s) {
  for (int i = 0; i <= D; ++i)
    for (int j = i + 1; j <= D; ++j)
      if (s[i] == s[j]) return true;
  return false;
}

inline const char* space_name(Space s) {
  return s == Space::world ? "world" : "material";
}

}  // namespace revmesh
