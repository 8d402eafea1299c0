// Exact geometric predicates: the public entry points and the exact fallback.
//
// Each predicate runs the floating-point filter of filter.hpp (Shewchuk's stage-A
// bound plus an underflow term; see docs/predicates.md). When |det| does not exceed the
// bound, the same determinant is recomputed here with CGAL::Mpzf, an exact binary
// floating-point type (arbitrary mantissa) that represents every double and every sum
// and product of doubles without rounding, and its sign is returned.
#include "predicates/predicates.hpp"

#include <CGAL/Mpzf.h>

#include <cmath>
#include <stdexcept>

#include "predicates/filter.hpp"

namespace revmesh::pred {
namespace {

using Exact = CGAL::Mpzf;
inline int sign_of(const Exact& x) {
  return static_cast<int>(x.sign());
}

// x - y as an exact number. When the double difference is exact (Knuth's TwoSum error
// term is zero: always so for nearby coordinates, by Sterbenz's lemma) one conversion
// suffices, which is about a third of the cost of two conversions and a subtraction.
Exact exact_difference(double x, double y) {
  const double s = x - y;
  const double y_virtual = x - s;  // the part of y that went into s (negated)
  const double x_virtual = s + y_virtual;
  const double error = (x - x_virtual) + (y_virtual - y);
  if (error == 0.0 && std::isfinite(s)) return Exact(s);
  return Exact(x) - Exact(y);
}

// The exact path accepts only finite coordinates: NaN or infinity has no exact sign.
void require_finite(const double* p, int dim) {
  for (int i = 0; i < dim; ++i) {
    if (!std::isfinite(p[i])) {
      throw std::domain_error("revmesh::pred: non-finite coordinate in a predicate");
    }
  }
}

}  // namespace

namespace exact {

// ---- orient2d: det[b-a, c-a] = det[a-c, b-c], twice the signed area of abc. ----

int orient2d(const double* a, const double* b, const double* c) {
  for (const double* p : {a, b, c}) require_finite(p, 2);
  const Exact acx = exact_difference(a[0], c[0]), acy = exact_difference(a[1], c[1]);
  const Exact bcx = exact_difference(b[0], c[0]), bcy = exact_difference(b[1], c[1]);
  return sign_of(acx * bcy - acy * bcx);
}

// ---- orient3d: det[u; v; w] with u = b-a, v = c-a, w = d-a (rows), expanded along the
// z column: uz (vx wy - wx vy) + vz (wx uy - ux wy) + wz (ux vy - vx uy). ----

int orient3d(const double* a, const double* b, const double* c, const double* d) {
  for (const double* p : {a, b, c, d}) require_finite(p, 3);
  const Exact ux = exact_difference(b[0], a[0]), uy = exact_difference(b[1], a[1]),
              uz = exact_difference(b[2], a[2]);
  const Exact vx = exact_difference(c[0], a[0]), vy = exact_difference(c[1], a[1]),
              vz = exact_difference(c[2], a[2]);
  const Exact wx = exact_difference(d[0], a[0]), wy = exact_difference(d[1], a[1]),
              wz = exact_difference(d[2], a[2]);
  return sign_of(uz * (vx * wy - wx * vy) + vz * (wx * uy - ux * wy) + wz * (ux * vy - vx * uy));
}

// ---- incircle: with p' = p - d and lift(p') = |p'|^2, the 3x3 determinant with rows
// (p'x, p'y, lift) for p = a, b, c. Positive when d is inside the circle of ccw a,b,c:
// lifting to the paraboloid, d inside means d's lift lies below the plane of the lifted
// a, b, c. ----

int incircle(const double* a, const double* b, const double* c, const double* d) {
  for (const double* p : {a, b, c, d}) require_finite(p, 2);
  const Exact adx = exact_difference(a[0], d[0]), ady = exact_difference(a[1], d[1]);
  const Exact bdx = exact_difference(b[0], d[0]), bdy = exact_difference(b[1], d[1]);
  const Exact cdx = exact_difference(c[0], d[0]), cdy = exact_difference(c[1], d[1]);
  const Exact alift = adx * adx + ady * ady;
  const Exact blift = bdx * bdx + bdy * bdy;
  const Exact clift = cdx * cdx + cdy * cdy;
  return sign_of(alift * (bdx * cdy - cdx * bdy) + blift * (cdx * ady - adx * cdy) +
                 clift * (adx * bdy - bdx * ady));
}

// ---- insphere: with p' = p - e, the 4x4 determinant with rows (p'x, p'y, p'z, lift)
// for p = a, b, c, d, expanded along the lift column into 3x3 minors (abc, bcd, cda,
// dab), each expanded along z into 2x2 xy-minors. That determinant is negative when e
// is inside the sphere of a positively oriented (revmesh's sense, orient3d > 0) a, b, c, d, so the
// predicate returns its negation. ----

int insphere(const double* a, const double* b, const double* c, const double* d, const double* e) {
  for (const double* p : {a, b, c, d, e}) require_finite(p, 3);
  auto rel = [&](const double* p, Exact* out) {
    for (int k = 0; k < 3; ++k) out[k] = exact_difference(p[k], e[k]);
  };
  Exact ae[3], be[3], ce[3], de[3];
  rel(a, ae);
  rel(b, be);
  rel(c, ce);
  rel(d, de);
  return -sign_of(filtered::InsphereTerms::det(ae, be, ce, de));
}

}  // namespace exact

int orient2d(const double* a, const double* b, const double* c) {
  return filtered::orient2d(a, b, c);
}
int orient3d(const double* a, const double* b, const double* c, const double* d) {
  return filtered::orient3d(a, b, c, d);
}
int incircle(const double* a, const double* b, const double* c, const double* d) {
  return filtered::incircle(a, b, c, d);
}
int insphere(const double* a, const double* b, const double* c, const double* d, const double* e) {
  return filtered::insphere(a, b, c, d, e);
}

// The simplex p[0..D] in revmesh's orientation: orient2d for D = 2, orient3d for D = 3.
template <int D>
int orient(const double* const* p) {
  static_assert(D == 2 || D == 3, "orient<D> is defined for triangles and tetrahedra");
  if constexpr (D == 2) {
    return orient2d(p[0], p[1], p[2]);
  } else {
    return orient3d(p[0], p[1], p[2], p[3]);
  }
}
template int orient<2>(const double* const* p);
template int orient<3>(const double* const* p);

double orient2d_double(const double* a, const double* b, const double* c) {
  return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
}

double orient3d_double(const double* a, const double* b, const double* c, const double* d) {
  const double ux = b[0] - a[0], uy = b[1] - a[1], uz = b[2] - a[2];
  const double vx = c[0] - a[0], vy = c[1] - a[1], vz = c[2] - a[2];
  const double wx = d[0] - a[0], wy = d[1] - a[1], wz = d[2] - a[2];
  return uz * (vx * wy - wx * vy) + vz * (wx * uy - ux * wy) + wz * (ux * vy - vx * uy);
}

}  // namespace revmesh::pred
