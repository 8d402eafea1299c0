/// \file
/// The floating-point filter of the predicates, inline, for hot loops.
///
/// filtered::orient3d(a, b, c, d) returns exactly what orient3d(a, b, c, d) of
/// predicates.hpp returns (that function is this one behind a call); including this
/// header lets the compiler inline the filter into a loop over a mesh. Only when the
/// filter cannot certify the sign does it call the out-of-line exact evaluation
/// (exact::orient3d, CGAL::Mpzf in predicates.cpp). No CGAL header is included here.
///
/// Each filter evaluates its determinant in doubles with exactly the expression shape of
/// Shewchuk's analysis (same differences, products and order of sums; relabelled so the
/// sign is revmesh's), computes the permanent (the same expression with every product
/// replaced by its absolute value and every difference of products by a sum), and
/// certifies the sign when |det| > bound. Why the bounds are valid: docs/predicates.md.
///   * The build uses -ffp-contract=off and no fast-math: every + - * is one IEEE
///     round-to-nearest operation, as the analysis requires. (Do not include this header
///     in a translation unit compiled otherwise.)
///   * Overflow makes the permanent inf or NaN; no |det| exceeds that, so it goes exact.
///   * Underflow adds at most 2^-1075 absolute error per product; the kUnderflow term
///     bounds its amplified effect. Its price: determinants below about 2^-1000 always
///     take the exact path.
#pragma once

#include <cmath>

namespace revmesh::pred {

/// Exact evaluation without a filter (CGAL::Mpzf), defined in predicates.cpp. Same sign
/// conventions as predicates.hpp. Throw std::domain_error on a non-finite coordinate.
/// Cold and never inlined, so that the filter's fast path stays small.
namespace exact {
/// pred::orient2d evaluated exactly, always (no filter).
[[gnu::cold, gnu::noinline]] int orient2d(const double* a, const double* b, const double* c);
/// pred::orient3d evaluated exactly, always (no filter).
[[gnu::cold, gnu::noinline]] int orient3d(const double* a, const double* b, const double* c,
                                          const double* d);
/// pred::incircle evaluated exactly, always (no filter).
[[gnu::cold, gnu::noinline]] int incircle(const double* a, const double* b, const double* c,
                                          const double* d);
/// pred::insphere evaluated exactly, always (no filter).
[[gnu::cold, gnu::noinline]] int insphere(const double* a, const double* b, const double* c,
                                          const double* d, const double* e);
}  // namespace exact

/// The inline filtered predicates: each returns exactly what its namespace-pred namesake
/// returns (the same exact sign, the same std::domain_error on a non-finite coordinate).
namespace filtered {

/// Unit roundoff for binary64 round-to-nearest: |fl(x op y) - x op y| <= kEps |x op y|
/// when the result is normal. Shewchuk calls this epsilon.
constexpr double kEps = 0x1p-53;

// Stage-A relative bounds of Shewchuk (1997), "Adaptive Precision Floating-Point
// Arithmetic and Fast Robust Geometric Predicates", section 4 / predicates.c:
//   orient2d (3 + 16 eps) eps, orient3d (7 + 56 eps) eps,
//   incircle (10 + 96 eps) eps, insphere (16 + 224 eps) eps.
// We enlarge the second-order slack (16 -> 32, 56 -> 128, 96 -> 192, 224 -> 448) so that
// the bound still holds after the one extra rounding of adding the underflow term:
// A (1 + 4 eps) is below each constant below. All four are exact doubles.
/// Relative error bound of orient2d's filter (Shewchuk's stage A, slack enlarged).
constexpr double kOrient2dBound = (3.0 + 32.0 * kEps) * kEps;
/// Relative error bound of orient3d's filter (Shewchuk's stage A, slack enlarged).
constexpr double kOrient3dBound = (7.0 + 128.0 * kEps) * kEps;
/// Relative error bound of incircle's filter (Shewchuk's stage A, slack enlarged).
constexpr double kIncircleBound = (10.0 + 192.0 * kEps) * kEps;
/// Relative error bound of insphere's filter (Shewchuk's stage A, slack enlarged).
constexpr double kInsphereBound = (16.0 + 448.0 * kEps) * kEps;

/// The absolute term added to every bound for underflow. A product whose exact value is
/// below 2^-1022 is rounded with absolute error up to 2^-1075 instead of relatively.
/// kUnderflow times the amplification factor of each predicate dominates all such errors
/// with a wide margin (2^75 times 2^-1075). It is a normal double on purpose: arithmetic on
/// subnormals costs ~100 cycles on x86, and the term is computed on every call.
constexpr double kUnderflow = 0x1p-1000;

/// True iff the filter certifies the sign of det: |det| > bound. A NaN or infinite bound
/// (from overflow) certifies nothing, since every comparison with NaN is false.
inline bool certified(double det, double bound) {
  return det > bound || -det > bound;
}
/// -1, 0 or +1 as x is negative, zero or positive (0 for NaN).
inline int sign_of(double x) {
  return (x > 0) - (x < 0);
}

/// The 4x4 insphere determinant of the rows (p'x, p'y, p'z, |p'|^2), p' = p - e, for
/// p = a, b, c, d, expanded along the lift column into 3x3 xyz-minors (abc, bcd, cda,
/// dab), each expanded along z into 2x2 xy-minors. T = double (filter) or an exact type:
/// the filter and the exact path evaluate the same expression.
struct InsphereTerms {
  /// The determinant for the translated points a, b, c, d (each already p - e), in T's
  /// arithmetic. Its sign is the opposite of insphere's.
  // 2x2 xy-minors of the pairs, e.g. ab = a'x b'y - b'x a'y.
  template <class T>
  static T det(const T* a, const T* b, const T* c, const T* d) {
    const T ab = a[0] * b[1] - b[0] * a[1], bc = b[0] * c[1] - c[0] * b[1];
    const T cd = c[0] * d[1] - d[0] * c[1], da = d[0] * a[1] - a[0] * d[1];
    const T ac = a[0] * c[1] - c[0] * a[1], bd = b[0] * d[1] - d[0] * b[1];
    const T abc = a[2] * bc - b[2] * ac + c[2] * ab;
    const T bcd = b[2] * cd - c[2] * bd + d[2] * bc;
    const T cda = c[2] * da + d[2] * ac + a[2] * cd;
    const T dab = d[2] * ab + a[2] * bd + b[2] * da;
    const T alift = a[0] * a[0] + a[1] * a[1] + a[2] * a[2];
    const T blift = b[0] * b[0] + b[1] * b[1] + b[2] * b[2];
    const T clift = c[0] * c[0] + c[1] * c[1] + c[2] * c[2];
    const T dlift = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
    return (dlift * abc - clift * dab) + (blift * cda - alift * bcd);
  }
};

/// pred::orient2d with its filter inline: the exact sign, the exact path only when the
/// filter cannot certify it.
inline int orient2d(const double* a, const double* b, const double* c) {
  const double acx = a[0] - c[0], acy = a[1] - c[1];
  const double bcx = b[0] - c[0], bcy = b[1] - c[1];
  const double left = acx * bcy, right = acy * bcx;
  const double det = left - right;
  const double bound = kOrient2dBound * (std::fabs(left) + std::fabs(right)) + kUnderflow;
  if (certified(det, bound)) [[likely]]
    return sign_of(det);
  return exact::orient2d(a, b, c);
}

/// pred::orient3d with its filter inline (exact sign).
inline int orient3d(const double* a, const double* b, const double* c, const double* d) {
  const double ux = b[0] - a[0], uy = b[1] - a[1], uz = b[2] - a[2];
  const double vx = c[0] - a[0], vy = c[1] - a[1], vz = c[2] - a[2];
  const double wx = d[0] - a[0], wy = d[1] - a[1], wz = d[2] - a[2];
  const double vxwy = vx * wy, wxvy = wx * vy;  // minor of (v, w): multiplies uz
  const double wxuy = wx * uy, uxwy = ux * wy;  // minor of (w, u): multiplies vz
  const double uxvy = ux * vy, vxuy = vx * uy;  // minor of (u, v): multiplies wz
  const double det = uz * (vxwy - wxvy) + vz * (wxuy - uxwy) + wz * (uxvy - vxuy);
  const double auz = std::fabs(uz), avz = std::fabs(vz), awz = std::fabs(wz);
  const double permanent = (std::fabs(vxwy) + std::fabs(wxvy)) * auz +
                           (std::fabs(wxuy) + std::fabs(uxwy)) * avz +
                           (std::fabs(uxvy) + std::fabs(vxuy)) * awz;
  // An underflowed 2x2 product is multiplied once more by a z difference.
  const double bound = kOrient3dBound * permanent + kUnderflow * (1.0 + (auz + avz + awz));
  if (certified(det, bound)) [[likely]]
    return sign_of(det);
  return exact::orient3d(a, b, c, d);
}

/// pred::incircle with its filter inline (exact sign).
inline int incircle(const double* a, const double* b, const double* c, const double* d) {
  const double adx = a[0] - d[0], ady = a[1] - d[1];
  const double bdx = b[0] - d[0], bdy = b[1] - d[1];
  const double cdx = c[0] - d[0], cdy = c[1] - d[1];
  const double bdxcdy = bdx * cdy, cdxbdy = cdx * bdy;
  const double cdxady = cdx * ady, adxcdy = adx * cdy;
  const double adxbdy = adx * bdy, bdxady = bdx * ady;
  const double alift = adx * adx + ady * ady;
  const double blift = bdx * bdx + bdy * bdy;
  const double clift = cdx * cdx + cdy * cdy;
  const double det =
      alift * (bdxcdy - cdxbdy) + blift * (cdxady - adxcdy) + clift * (adxbdy - bdxady);
  const double permanent = (std::fabs(bdxcdy) + std::fabs(cdxbdy)) * alift +
                           (std::fabs(cdxady) + std::fabs(adxcdy)) * blift +
                           (std::fabs(adxbdy) + std::fabs(bdxady)) * clift;
  // Underflow in a lift is amplified by a 2x2 minor, in a minor by a lift; both are
  // bounded by the sum of the lifts.
  const double bound = kIncircleBound * permanent + kUnderflow * (1.0 + (alift + blift + clift));
  if (certified(det, bound)) [[likely]]
    return sign_of(det);
  return exact::incircle(a, b, c, d);
}

/// pred::insphere with its filter inline (exact sign).
inline int insphere(const double* a, const double* b, const double* c, const double* d,
                    const double* e) {
  const double ae[3] = {a[0] - e[0], a[1] - e[1], a[2] - e[2]};
  const double be[3] = {b[0] - e[0], b[1] - e[1], b[2] - e[2]};
  const double ce[3] = {c[0] - e[0], c[1] - e[1], c[2] - e[2]};
  const double de[3] = {d[0] - e[0], d[1] - e[1], d[2] - e[2]};
  const double det = InsphereTerms::det(ae, be, ce, de);
  // Absolute values of the twelve xy products, named as in InsphereTerms (p_q = pxqy).
  const double ab_ = std::fabs(ae[0] * be[1]), ba_ = std::fabs(be[0] * ae[1]);
  const double bc_ = std::fabs(be[0] * ce[1]), cb_ = std::fabs(ce[0] * be[1]);
  const double cd_ = std::fabs(ce[0] * de[1]), dc_ = std::fabs(de[0] * ce[1]);
  const double da_ = std::fabs(de[0] * ae[1]), ad_ = std::fabs(ae[0] * de[1]);
  const double ac_ = std::fabs(ae[0] * ce[1]), ca_ = std::fabs(ce[0] * ae[1]);
  const double bd_ = std::fabs(be[0] * de[1]), db_ = std::fabs(de[0] * be[1]);
  const double az = std::fabs(ae[2]), bz = std::fabs(be[2]);
  const double cz = std::fabs(ce[2]), dz = std::fabs(de[2]);
  const double alift = ae[0] * ae[0] + ae[1] * ae[1] + ae[2] * ae[2];
  const double blift = be[0] * be[0] + be[1] * be[1] + be[2] * be[2];
  const double clift = ce[0] * ce[0] + ce[1] * ce[1] + ce[2] * ce[2];
  const double dlift = de[0] * de[0] + de[1] * de[1] + de[2] * de[2];
  // Permanents of the four 3x3 minors (bcd pairs with alift, and so on).
  const double pbcd = (cd_ + dc_) * bz + (bd_ + db_) * cz + (bc_ + cb_) * dz;
  const double pcda = (da_ + ad_) * cz + (ac_ + ca_) * dz + (cd_ + dc_) * az;
  const double pdab = (ab_ + ba_) * dz + (bd_ + db_) * az + (da_ + ad_) * bz;
  const double pabc = (bc_ + cb_) * az + (ac_ + ca_) * bz + (ab_ + ba_) * cz;
  const double permanent = pbcd * alift + pcda * blift + pdab * clift + pabc * dlift;
  // Underflow in a 2x2 product is amplified by a z difference and a lift; in a lift, by
  // a 3x3 minor. (1 + sum of lifts)(1 + sum of |z|) dominates both.
  const double bound = kInsphereBound * permanent + kUnderflow *
                                                        (1.0 + (alift + blift + clift + dlift)) *
                                                        (1.0 + (az + bz + cz + dz));
  if (certified(det, bound)) [[likely]]
    return -sign_of(det);
  return exact::insphere(a, b, c, d, e);
}

}  // namespace filtered
}  // namespace revmesh::pred
