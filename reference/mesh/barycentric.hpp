/// \file
/// Barycentric coordinates of a point in a simplex, with an exact containment test.
///
/// Used wherever a position is carried from one space to the other through the
/// piecewise-affine map of the mesh between its material and world spaces: new and smoothed
/// vertices, and vertices following keyframes.
#pragma once

#include "predicates/predicates.hpp"

namespace revmesh {

/// True iff the simplex with corners c (D+1 points) is positive and p lies in it
/// (closed; decided exactly). Then lambda (D+1 doubles) holds p's barycentric coordinates,
/// as ratios of signed measures in doubles: rounded, and the rounded result is what callers
/// store. On false, lambda may hold partial values. Throws std::domain_error on a
/// non-finite coordinate (from the predicates).
template <int D>
bool barycentric_in(const double* const* c, const double* p, double* lambda) {
  if (pred::orient<D>(c) <= 0) return false;
  double total = 0;
  for (int i = 0; i <= D; ++i) {
    const double* q[D + 1];
    for (int j = 0; j <= D; ++j) q[j] = (i == j) ? p : c[j];
    // Replacing corner i by p keeps the orientation non-negative iff p is on the inner
    // side of the facet opposite i.
    if (pred::orient<D>(q) < 0) return false;
    if constexpr (D == 2)
      lambda[i] = pred::orient2d_double(q[0], q[1], q[2]);
    else
      lambda[i] = pred::orient3d_double(q[0], q[1], q[2], q[3]);
    total += lambda[i];
  }
  if (!(total > 0)) return false;
  for (int i = 0; i <= D; ++i) lambda[i] /= total;
  return true;
}

/// The piecewise-affine map of one simplex between the two spaces: if p lies in the
/// simplex with corners `from` (barycentric_in), out (D doubles) becomes the point with
/// the same barycentric coordinates in the simplex with corners `to`, and true is
/// returned; else false, and out is unchanged.
template <int D>
bool map_through(const double* const* from, const double* const* to, const double* p, double* out) {
  double lambda[D + 1];
  if (!barycentric_in<D>(from, p, lambda)) return false;
  for (int k = 0; k < D; ++k) out[k] = 0;
  for (int i = 0; i <= D; ++i)
    for (int k = 0; k < D; ++k) out[k] += lambda[i] * to[i][k];
  return true;
}

}  // namespace revmesh
