// RapidCheck generators of valid meshes, deformations and settings.
//
// Every random choice is a RapidCheck pick (`*gen`), so shrinking works on the choices
// themselves: smaller grids, zero jitter, fewer steps. A failing case is logged as a
// Medit .mesh text (RC_LOG) that `revmesh check` reads.
//
// Mesh styles:
//   dyadic      unit grid, interior vertices jittered by multiples of 1/64 (|j| <= 1/16:
//               small enough to keep every element positive, see below)
//   coarse      the same with multiples of 1/16: exactly collinear / coplanar /
//               cocircular configurations are common
//   tiny        jitter by multiples of 2^-50: near-degenerate for plain doubles
//   anisotropic one axis scaled by 1e-3 or 1e3: very flat / needle-like elements
//   generated   (one case in five, or more) a Delaunay mesh of revmesh's own generators:
//               lattice, random, cospherical and near-degenerate points, up to about
//               10 cells a side (generated_mesh() below)
// Jitter bound: a grid element has edge vectors of length <= sqrt(D) and |det| >= 1; a
// jitter of 1/16 per coordinate changes each edge vector by at most 2·sqrt(D)/16, which
// keeps the determinant positive in 2D and 3D (checked anyway: a generated mesh that is
// not valid is a generator bug and fails the property).
#pragma once

#include <rapidcheck.h>

#include <cmath>
#include <sstream>
#include <string>

#include "reference/generate/generate.hpp"
#include "reference/generate/mesh_generators.hpp"
#include "reference/io/convert.hpp"
#include "reference/mesh/mesh.hpp"

namespace revmesh::fuzz {

enum class Style { dyadic, coarse, tiny, anisotropic };

inline const char* style_name(Style s) {
  switch (s) {
    case Style::dyadic:
      return "dyadic";
    case Style::coarse:
      return "coarse";
    case Style::tiny:
      return "tiny";
    case Style::anisotropic:
      return "anisotropic";
  }
  return "?";
}

// Medit text of a mesh (world positions; material positions as a comment block).
template <int D>
std::string medit_text(const Mesh<D>& m) {
  const io::RawMesh raw = to_raw(m, false);
  std::ostringstream out;
  out.precision(17);
  out << "MeshVersionFormatted 2\nDimension " << D << "\nVertices\n" << raw.num_vertices() << "\n";
  for (std::size_t v = 0; v < raw.num_vertices(); ++v) {
    for (int k = 0; k < D; ++k) out << raw.world[v * D + k] << " ";
    out << "0\n";
  }
  out << (D == 2 ? "Triangles\n" : "Tetrahedra\n") << raw.num_cells() << "\n";
  for (std::size_t e = 0; e < raw.num_cells(); ++e) {
    for (int i = 0; i <= D; ++i) out << raw.cells[e * (D + 1) + i] + 1 << " ";
    out << "0\n";
  }
  out << "End\n";
  return out.str();
}

template <int D>
Mesh<D> grid_mesh(const std::array<int, 3>& n) {
  if constexpr (D == 2) {
    RectOptions o;
    o.size = {1.0 * n[0], 1.0 * n[1]};
    o.h = 1.0;
    o.alternate = (n[2] % 2) == 0;
    return to_mesh<2>(generate_rect(o));
  } else {
    BoxOptions o;
    o.size = {1.0 * n[0], 1.0 * n[1], 1.0 * n[2]};
    o.h = 1.0;
    return to_mesh<3>(generate_box(o));
  }
}

// A pick in [lo, hi) that does not depend on RapidCheck's size. gen::inRange scales its
// range with the size, which RapidCheck keeps small early in a run, so plain inRange picks
// favour `lo`; this one is uniform at every size and still shrinks toward `lo`.
template <class T>
T pick(T lo, T hi) {
  return *rc::gen::resize(rc::kNominalSize, rc::gen::inRange(lo, hi));
}

// A mesh of revmesh's own generators (reference/generate/mesh_generators.hpp): the
// Delaunay mesh of the unit square / cube's corners and n extra points, of a kind drawn by
// weight:
//   snapped      points on a lattice of 1 to 10 (or 16) cells a side: exactly coplanar and
//                cospherical sets everywhere, and vertices exactly on the flat sides;
//   delaunay     random points;
//   cospherical  points exactly on one circle / sphere, around its centre;
//   sliver, cap, needle   a near-degenerate element (eps = 2^-20 .. 2^-40) among random
//                points.
// n is drawn log-uniformly in [0, max_points], so small and large meshes are both common and
// the mean cost stays low. The mesh is scaled by a power of two (exactly: every predicate
// keeps its sign) to elements of size about 1, the scale of the grids and of the motions.
template <int D>
Mesh<D> generated_mesh(int max_points) {
  gen::MeshSpec spec;
  spec.dim = D;
  spec.kind = *rc::gen::weightedElement<std::string>({{6, "snapped"},
                                                      {3, "delaunay"},
                                                      {1, "cospherical"},
                                                      {D == 3 ? 1 : 0, "sliver"},
                                                      {1, "cap"},
                                                      {1, "needle"}});
  const int steps = static_cast<int>(std::lround(4 * std::log2(1.0 + max_points)));
  spec.n = static_cast<int>(std::lround(std::exp2(pick(0, steps + 1) / 4.0))) - 1;
  spec.seed = pick<std::uint64_t>(0, 1u << 30);
  spec.lattice = *rc::gen::element(1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 16);
  spec.eps = std::ldexp(1.0, -pick(20, 41));
  io::RawMesh raw = gen::generate_mesh(spec);
  const double cells = std::pow(double(raw.num_vertices()), 1.0 / D);
  const double scale =
      spec.kind == "cospherical" ? 1.0 : std::exp2(std::max(0.0, std::round(std::log2(cells))));
  for (double& x : raw.world) x *= scale;
  raw.material.clear();
  RC_LOG() << "mesh style generated: " << spec.kind << " n=" << spec.n << " seed=" << spec.seed
           << " lattice=" << spec.lattice << " eps=" << spec.eps << " scale=" << scale << ", "
           << raw.num_cells() << " elements\n";
  return to_mesh<D>(raw);
}

// A random valid mesh in both spaces (material = world): a jittered grid of up to
// max_cells a side (3D: 5), or, one case in `generated_share` of 5, a generated mesh of up
// to max_points extra points (generated_mesh()).
template <int D>
Mesh<D> random_mesh(int max_cells = 5, int max_points = 0, int generated_share = 1) {
  if (max_points > 0 && pick(0, 5) < generated_share) return generated_mesh<D>(max_points);
  std::array<int, 3> n{1, 1, 1};
  for (int k = 0; k < 3; ++k) n[k] = pick(1, max_cells + 1);
  if (D == 3)
    for (int k = 0; k < 3; ++k) n[k] = std::min(n[k], 5);
  const Style style =
      *rc::gen::element(Style::dyadic, Style::coarse, Style::tiny, Style::anisotropic);
  Mesh<D> m = grid_mesh<D>(n);
  const double unit = style == Style::coarse ? 1.0 / 16
                      : style == Style::tiny ? std::ldexp(1.0, -50)
                                             : 1.0 / 64;
  const int range = style == Style::coarse ? 1 : 4;
  std::array<double, D> scale;
  scale.fill(1.0);
  if (style == Style::anisotropic) scale[pick(0, D)] = *rc::gen::element(1e-3, 1e3);
  for (VId v = 0; v < m.vertex_slots(); ++v) {
    Point<D> p = m.world(v);
    // Interior vertices move freely; boundary vertices within their faces or along their
    // edges only (the coordinates of the box's sides stay exact), so that the boundary
    // stays flat where it was and the boundary operations have something to improve.
    for (int k = 0; k < D; ++k)
      if (p[k] != 0 && p[k] != n[k]) p[k] += unit * pick(-range, range + 1);
    for (int k = 0; k < D; ++k) p[k] *= scale[k];
    m.set_world(v, p);
    m.set_material(v, p);
  }
  m.clear_journal();
  RC_LOG() << "mesh style " << style_name(style) << ", grid " << n[0] << "x" << n[1]
           << (D == 3 ? "x" + std::to_string(n[2]) : "") << "\n";
  return m;
}

// A smooth random displacement field: X + A (sin(k.X + phase)) per axis, scaled to the
// mesh size; `amplitude` in units of the element size.
template <int D>
struct SmoothField {
  std::array<double, D> amp, phase;
  std::array<std::array<double, D>, D> wave;
  Point<D> operator()(const Point<D>& X, double t) const {
    Point<D> Y = X;
    for (int k = 0; k < D; ++k) {
      double arg = phase[k];
      for (int j = 0; j < D; ++j) arg += wave[k][j] * X[j];
      Y[k] += t * amp[k] * std::sin(arg);
    }
    return Y;
  }
};

template <int D>
SmoothField<D> random_field(double max_amplitude) {
  SmoothField<D> f;
  for (int k = 0; k < D; ++k) {
    f.amp[k] = max_amplitude * pick(-8, 9) / 8.0;
    f.phase[k] = pick(0, 8) * 0.785;
    for (int j = 0; j < D; ++j) f.wave[k][j] = pick(-3, 4) * 0.7;
  }
  return f;
}

// Moves world positions (journaled) by a random field and per-vertex jitter, either
// every vertex or the boundary ones only.
template <int D>
void random_world_motion(Mesh<D>& m, double max_amplitude) {
  const SmoothField<D> f = random_field<D>(max_amplitude);
  const bool boundary_only = *rc::gen::arbitrary<bool>();
  const int jitter = pick(0, 3);
  for (VId v = 0; v < m.vertex_slots(); ++v) {
    if (!m.vertex_alive(v) || (boundary_only && !m.is_boundary_vertex(v))) continue;
    Point<D> p = f(m.world(v), 1.0);
    for (int k = 0; k < D; ++k) p[k] += jitter * 0.01 * ((v * 7 + k * 3) % 5 - 2);
    m.set_world(v, p);
  }
}

}  // namespace revmesh::fuzz
