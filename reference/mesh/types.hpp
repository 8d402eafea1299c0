/// \file
/// Basic vocabulary shared by every module: ids, points, simplices, spaces.
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

/// revmesh: a two-space simplicial mesh with a journal (reference/mesh/), the exact
/// invariant checker (invariants/), the remesher (reference/remesh/), traces and replay
/// (reference/replay/), and the run driver (reference/run/). See docs/api.md.
namespace revmesh {

/// A vertex id: the index of a vertex slot of a Mesh (slots of removed vertices are reused).
using VId = std::int32_t;
/// An element id: the index of an element slot of a Mesh (slots are reused).
using EId = std::int32_t;
/// "No vertex / no element": a missing neighbour, a free slot, an unused entry.
inline constexpr std::int32_t kNone = -1;

/// The most vertex-element incidences a Mesh holds: its incidence lists share one pool
/// with 32-bit offsets (reference/mesh/incidence.hpp).
inline constexpr std::int64_t kMaxIncidences = 0xffffffff;
/// The most vertices a Mesh holds. Its vertex and element ids are 32-bit ints, and its
/// incidence lists keep D + 1 ids per element, at most kMaxIncidences in all:
/// 1,431,655,765 triangles or 1,073,741,823 tetrahedra.
inline constexpr std::int64_t kMaxVertices = INT32_MAX;
/// The most elements a Mesh of dimension dim (2 or 3) holds (see kMaxVertices).
inline constexpr std::int64_t max_elements(int dim) {
  return std::min<std::int64_t>(INT32_MAX, kMaxIncidences / (dim + 1));
}
/// Why a mesh of dimension dim (2 or 3) with this many vertices and elements does not fit
/// in a Mesh, in one line; "" if it fits.
inline std::string mesh_size_error(int dim, std::int64_t vertices, std::int64_t elements) {
  const char* what = dim == 2 ? " triangles" : " tetrahedra";
  if (elements > max_elements(dim))
    return "too many cells: " + std::to_string(elements) + what + " (a mesh holds at most " +
           std::to_string(max_elements(dim)) + ")";
  if (vertices > kMaxVertices)
    return "too many vertices: " + std::to_string(vertices) + " (a mesh holds at most " +
           std::to_string(kMaxVertices) + ")";
  return "";
}

/// A position in R^D (D = 2 or 3), in one space.
template <int D>
using Point = std::array<double, D>;
/// An element: D+1 vertex ids, positively oriented.
template <int D>
using Simplex = std::array<VId, D + 1>;
/// A facet of an element: D vertex ids (an edge in 2D, a triangle in 3D).
template <int D>
using Facet = std::array<VId, D>;

/// The two spaces a mesh lives in: world (deformed) and material (rest).
enum class Space {
  world,    ///< the deformed positions, which the deformation moves
  material  ///< the rest positions (the control mesh)
};

/// True iff a simplex names one vertex twice (only broken inputs do).
template <int D>
bool has_repeated_vertex(const Simplex<D>& s) {
  for (int i = 0; i <= D; ++i)
    for (int j = i + 1; j <= D; ++j)
      if (s[i] == s[j]) return true;
  return false;
}

/// The facet of simplex s opposite its local vertex i (0 <= i <= D), ordered so that
/// (facet..., s[i]) is an even permutation of s: the facet followed by the vertex keeps s's
/// orientation.
template <int D>
Facet<D> facet_of(const Simplex<D>& s, int i) {
  Facet<D> f;
  for (int k = 0, j = 0; k <= D; ++k)
    if (k != i) f[j++] = s[k];
  // Moving vertex i to the end takes D-i transpositions; fix the parity with one swap.
  if ((D - i) % 2 == 1) {
    const VId t = f[0];
    f[0] = f[1];
    f[1] = t;
  }
  return f;
}

/// The vertex ids that every simplex of a list holds, sorted: at most D+1, held in place
/// (the checker and replay ask this of every operation they judge).
template <int D>
struct CommonVertices {
  std::array<VId, D + 1> ids{};                    ///< the first `count` are the common vertices
  std::size_t count = 0;                           ///< how many there are
  const VId* begin() const { return ids.data(); }  ///< The first.
  const VId* end() const { return ids.data() + count; }   ///< Past the last.
  std::size_t size() const { return count; }              ///< How many.
  bool empty() const { return count == 0; }               ///< None.
  VId operator[](std::size_t i) const { return ids[i]; }  ///< The i-th smallest.
  /// The same ids.
  bool operator==(const CommonVertices& o) const {
    return std::equal(begin(), end(), o.begin(), o.end());
  }
};

/// The vertices common to every simplex of ss, sorted (none for an empty list).
template <int D>
CommonVertices<D> common_vertices(const std::vector<Simplex<D>>& ss) {
  CommonVertices<D> out;
  if (ss.empty()) return out;
  Simplex<D> first = ss[0];
  std::sort(first.begin(), first.end());
  for (VId v : first)
    if (std::all_of(ss.begin(), ss.end(), [&](const Simplex<D>& s) {
          return std::find(s.begin(), s.end(), v) != s.end();
        }))
      out.ids[out.count++] = v;
  return out;
}

/// "world" or "material".
inline const char* space_name(Space s) {
  return s == Space::world ? "world" : "material";
}

namespace detail {
/// Room for n entries in v: a vector too small grows to an eighth more than n, not to
/// twice its size. A mesh that gains a few elements or vertices over its input (the first
/// insertions of a run) then does not carry twice its arrays; nor do the arrays that
/// follow its slots (the checker's memos, the incidence lists' table).
template <class T>
void make_room(std::vector<T>& v, std::size_t n) {
  if (v.capacity() < n) v.reserve(n + n / 8 + 16);
}
}  // namespace detail

}  // namespace revmesh
