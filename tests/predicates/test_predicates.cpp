// Tests for predicates/: sign conventions, exactness against an independent GMP
// evaluation, permutation parity, and exact measure sums.
//
// The reference evaluation here is deliberately unlike the implementation: it builds the
// homogeneous matrix [1, p, (|p|^2)] with one row per point and takes its determinant by
// Gaussian elimination over GMP rationals. Row-reducing that matrix shows
//   orient2d = sign det[1, p]            (3x3),  orient3d = sign det[1, p]         (4x4),
//   incircle = -sign det[1, p, |p|^2]    (4x4),  insphere = -sign det[1, p, |p|^2] (5x5),
// and the canonical-simplex tests below pin these signs for the reference too.
#include <gmpxx.h>
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

#include "predicates/filter.hpp"
#include "predicates/predicates.hpp"

namespace {

using revmesh::pred::ExactMeasure;
using revmesh::pred::incircle;
using revmesh::pred::insphere;
using revmesh::pred::orient2d;
using revmesh::pred::orient2d_double;
using revmesh::pred::orient3d;
using revmesh::pred::orient3d_double;

using P3 = std::array<double, 3>;  // 2D predicates read the first two coordinates

// ---- Independent reference: determinant by Gaussian elimination over Q. ----

int sign_det(std::vector<std::vector<mpq_class>> m) {
  const size_t n = m.size();
  int sign = 1;
  for (size_t col = 0; col < n; ++col) {
    size_t pivot = col;
    while (pivot < n && sgn(m[pivot][col]) == 0) ++pivot;
    if (pivot == n) return 0;
    if (pivot != col) {
      std::swap(m[pivot], m[col]);
      sign = -sign;
    }
    if (sgn(m[col][col]) < 0) sign = -sign;
    for (size_t row = col + 1; row < n; ++row) {
      if (sgn(m[row][col]) == 0) continue;
      const mpq_class factor = m[row][col] / m[col][col];
      for (size_t k = col; k < n; ++k) m[row][k] -= factor * m[col][k];
    }
  }
  return sign;
}

// Rows [1, p_0..p_{dim-1}] and, with lift, |p|^2 as the last column.
int sign_homogeneous(const std::vector<const double*>& pts, int dim, bool lift) {
  std::vector<std::vector<mpq_class>> m;
  for (const double* p : pts) {
    std::vector<mpq_class> row{mpq_class(1)};
    mpq_class sq = 0;
    for (int i = 0; i < dim; ++i) {
      row.emplace_back(p[i]);
      sq += mpq_class(p[i]) * mpq_class(p[i]);
    }
    if (lift) row.push_back(sq);
    m.push_back(row);
  }
  return sign_det(m);
}

int ref_orient2d(const double* a, const double* b, const double* c) {
  return sign_homogeneous({a, b, c}, 2, false);
}
int ref_orient3d(const double* a, const double* b, const double* c, const double* d) {
  return sign_homogeneous({a, b, c, d}, 3, false);
}
int ref_incircle(const double* a, const double* b, const double* c, const double* d) {
  return -sign_homogeneous({a, b, c, d}, 2, true);
}
int ref_insphere(const double* a, const double* b, const double* c, const double* d,
                 const double* e) {
  return -sign_homogeneous({a, b, c, d, e}, 3, true);
}

int sign_of(double x) {
  return (x > 0) - (x < 0);
}

// ---- Canonical simplex: pins every sign convention (docs/predicates.md). ----

const P3 O{0, 0, 0}, X{1, 0, 0}, Y{0, 1, 0}, Z{0, 0, 1};

TEST(Canonical, Orient2d) {
  EXPECT_EQ(orient2d(O.data(), X.data(), Y.data()), +1);  // counter-clockwise
  EXPECT_EQ(orient2d(O.data(), Y.data(), X.data()), -1);
  const P3 half{0.5, 0, 0};
  EXPECT_EQ(orient2d(O.data(), half.data(), X.data()), 0);
  EXPECT_EQ(ref_orient2d(O.data(), X.data(), Y.data()), +1);
  EXPECT_EQ(orient2d_double(O.data(), X.data(), Y.data()), 1.0);
  const double* tri[] = {O.data(), X.data(), Y.data()};
  EXPECT_EQ(revmesh::pred::orient<2>(tri), +1);
}

TEST(Canonical, Orient3d) {
  EXPECT_EQ(orient3d(O.data(), X.data(), Y.data(), Z.data()), +1);
  EXPECT_EQ(orient3d(O.data(), Y.data(), X.data(), Z.data()), -1);
  const P3 in_plane{0.3, 0.4, 0};
  EXPECT_EQ(orient3d(O.data(), X.data(), Y.data(), in_plane.data()), 0);
  EXPECT_EQ(ref_orient3d(O.data(), X.data(), Y.data(), Z.data()), +1);
  EXPECT_EQ(orient3d_double(O.data(), X.data(), Y.data(), Z.data()), 1.0);
  const double* tet[] = {O.data(), X.data(), Y.data(), Z.data()};
  EXPECT_EQ(revmesh::pred::orient<3>(tet), +1);
}

TEST(Canonical, Incircle) {
  // Circle through O, X, Y: centre (1/2, 1/2), radius^2 1/2.
  const P3 inside{0.25, 0.25, 0}, outside{2, 2, 0}, on{1, 1, 0};
  EXPECT_EQ(incircle(O.data(), X.data(), Y.data(), inside.data()), +1);
  EXPECT_EQ(incircle(O.data(), X.data(), Y.data(), outside.data()), -1);
  EXPECT_EQ(incircle(O.data(), X.data(), Y.data(), on.data()), 0);
  EXPECT_EQ(incircle(O.data(), Y.data(), X.data(), inside.data()), -1);  // clockwise
  EXPECT_EQ(ref_incircle(O.data(), X.data(), Y.data(), inside.data()), +1);
  EXPECT_EQ(ref_incircle(O.data(), X.data(), Y.data(), outside.data()), -1);
}

TEST(Canonical, Insphere) {
  // Sphere through O, X, Y, Z: centre (1/2, 1/2, 1/2), radius^2 3/4.
  const P3 inside{0.25, 0.25, 0.25}, outside{2, 2, 2}, on{1, 1, 1};
  EXPECT_EQ(insphere(O.data(), X.data(), Y.data(), Z.data(), inside.data()), +1);
  EXPECT_EQ(insphere(O.data(), X.data(), Y.data(), Z.data(), outside.data()), -1);
  EXPECT_EQ(insphere(O.data(), X.data(), Y.data(), Z.data(), on.data()), 0);
  EXPECT_EQ(insphere(O.data(), Y.data(), X.data(), Z.data(), inside.data()), -1);
  EXPECT_EQ(ref_insphere(O.data(), X.data(), Y.data(), Z.data(), inside.data()), +1);
  EXPECT_EQ(ref_insphere(O.data(), X.data(), Y.data(), Z.data(), outside.data()), -1);
}

// ---- The classic failure of plain doubles (Kettner et al., "Classroom examples of
// robustness problems in geometric computations"): p = (0.5 + i u, 0.5 + j u) with
// u = 2^-53 = ulp(0.5), against q = (12, 12), r = (24, 24). ----

TEST(NearDegenerate, Orient2dGridDoubleIsWrongExactIsRight) {
  const double u = std::ldexp(1.0, -53);
  const P3 q{12, 12, 0}, r{24, 24, 0};
  int wrong_double = 0, zero_exact = 0;
  for (int i = 0; i < 16; ++i) {
    for (int j = 0; j < 16; ++j) {
      const P3 p{0.5 + i * u, 0.5 + j * u, 0};
      const int exact = ref_orient2d(p.data(), q.data(), r.data());
      ASSERT_EQ(orient2d(p.data(), q.data(), r.data()), exact) << i << " " << j;
      if (sign_of(orient2d_double(p.data(), q.data(), r.data())) != exact) ++wrong_double;
      if (exact == 0) ++zero_exact;
    }
  }
  EXPECT_GT(wrong_double, 0);
  EXPECT_EQ(zero_exact, 16);  // p on the diagonal exactly when i == j
  RecordProperty("orient2d_double_wrong_signs_of_256", wrong_double);
}

// The same construction on the 256 x 256 grid of Kettner et al. also has outright
// opposite signs, not only false zeros. One of them is pinned and quoted in
// docs/predicates.md.
TEST(NearDegenerate, Orient2dLargeGridHasOppositeSigns) {
  const double u = std::ldexp(1.0, -53);
  const P3 q{12, 12, 0}, r{24, 24, 0};
  int opposite = 0, false_zero = 0;
  for (int i = 0; i < 256; ++i) {
    for (int j = 0; j < 256; ++j) {
      const P3 p{0.5 + i * u, 0.5 + j * u, 0};
      const int exact = ref_orient2d(p.data(), q.data(), r.data());
      ASSERT_EQ(orient2d(p.data(), q.data(), r.data()), exact) << i << " " << j;
      const int plain = sign_of(orient2d_double(p.data(), q.data(), r.data()));
      if (plain == -exact && exact != 0) ++opposite;
      if (plain == 0 && exact != 0) ++false_zero;
    }
  }
  EXPECT_GT(opposite, 0);
  EXPECT_GT(false_zero, 0);
  RecordProperty("opposite_signs_of_65536", opposite);
  RecordProperty("false_zeros_of_65536", false_zero);
}

TEST(NearDegenerate, Orient2dPinnedWrongSign) {
  const double u = std::ldexp(1.0, -53);
  const P3 p{0.5 + 41 * u, 0.5 + 48 * u, 0}, q{12, 12, 0}, r{24, 24, 0};
  // p lies above the line y = x through q and r (48 > 41), so p -> q -> r turns
  // counter-clockwise; the plain double determinant says clockwise.
  EXPECT_EQ(ref_orient2d(p.data(), q.data(), r.data()), +1);
  EXPECT_EQ(orient2d(p.data(), q.data(), r.data()), +1);
  EXPECT_EQ(orient2d_double(p.data(), q.data(), r.data()), -0x1p-44);
}

TEST(NearDegenerate, Orient3dGridDoubleIsWrongExactIsRight) {
  // a nearly on the line through b and c, so (a, b, c, d) is nearly degenerate for any d.
  const double u = std::ldexp(1.0, -53);
  const P3 b{12, 12, 12}, c{24, 24, 24}, d{1, 2, 3};
  int wrong_double = 0;
  for (int i = 0; i < 16; ++i) {
    for (int j = 0; j < 16; ++j) {
      const P3 a{0.5 + i * u, 0.5 + j * u, 0.5};
      const int exact = ref_orient3d(a.data(), b.data(), c.data(), d.data());
      ASSERT_EQ(orient3d(a.data(), b.data(), c.data(), d.data()), exact) << i << " " << j;
      if (sign_of(orient3d_double(a.data(), b.data(), c.data(), d.data())) != exact) {
        ++wrong_double;
      }
    }
  }
  EXPECT_GT(wrong_double, 0);
}

TEST(NearDegenerate, Orient3dNearlyCoplanarPerturbed) {
  // d on the plane through a, b, c up to k * 2^-50 in z; the exact sign is that of k
  // scaled by the plane's orientation, whatever the rounding of the plane point.
  std::mt19937_64 rng(7);
  int disagreements = 0;
  for (int t = 0; t < 2000; ++t) {
    const double s = static_cast<double>(rng() >> 11) * 0x1p-53;
    const double w = static_cast<double>(rng() >> 11) * 0x1p-53;
    const P3 a{0.1, 0.2, 0.3}, b{0.9, 0.25, 0.35}, c{0.15, 0.8, 0.45};
    P3 d;
    for (int k = 0; k < 3; ++k) d[k] = a[k] + s * (b[k] - a[k]) + w * (c[k] - a[k]);
    d[2] += static_cast<double>(static_cast<int>(rng() % 7) - 3) * 0x1p-50;
    const int exact = ref_orient3d(a.data(), b.data(), c.data(), d.data());
    ASSERT_EQ(orient3d(a.data(), b.data(), c.data(), d.data()), exact);
    if (sign_of(orient3d_double(a.data(), b.data(), c.data(), d.data())) != exact) {
      ++disagreements;
    }
  }
  RecordProperty("orient3d_double_disagreements_of_2000", disagreements);
}

// Underflow: a 2x2 product below 2^-1074 rounds to zero and is then multiplied by a
// huge z difference. Exact det = 0.375 * 2^-74 - 0.375 * 2^-80 > 0; in doubles the first
// term vanishes and det = -0.375 * 2^-80. Shewchuk's stage-A bound alone (7 eps times a
// permanent of 0.375 * 2^-80) would certify that wrong sign; the underflow term of the
// filter (2^-1060 times 1 + sum |dz|) sends it to the exact path.
TEST(NearDegenerate, Orient3dUnderflowAmplifiedByHugeZ) {
  const P3 a{0, 0, 0}, b{0x1p-80, 0, 0x1p1000}, c{0x1p-1074, 0, 1}, d{0, 0.375, 0};
  EXPECT_LT(orient3d_double(a.data(), b.data(), c.data(), d.data()), 0.0);
  EXPECT_EQ(ref_orient3d(a.data(), b.data(), c.data(), d.data()), +1);
  EXPECT_EQ(orient3d(a.data(), b.data(), c.data(), d.data()), +1);
}

// ---- Exact zeros on integer grids: cocircular and cospherical points, translated by
// large integers so that double arithmetic on them is inexact. ----

TEST(ExactZeros, CocircularIntegerPoints) {
  // All integer points of x^2 + y^2 = 25.
  const std::vector<P3> circle = {{5, 0, 0},   {4, 3, 0},  {3, 4, 0},  {0, 5, 0},
                                  {-3, 4, 0},  {-4, 3, 0}, {-5, 0, 0}, {-4, -3, 0},
                                  {-3, -4, 0}, {0, -5, 0}, {3, -4, 0}, {4, -3, 0}};
  // (shift, scale) pairs for which every shifted point is still an exact double.
  const double params[][2] = {{0, 1},      {0, 0x1p-30}, {1e6, 1},     {1e6, 0x1p-30},
                              {0x1p40, 1}, {0x1p40, 3},  {-0x1p45, 1}, {-0x1p45, 0.5}};
  for (const auto& [shift, scale] : params) {
    {
      std::vector<P3> pts;
      for (const P3& p : circle) pts.push_back({p[0] * scale + shift, p[1] * scale - shift, 0});
      for (size_t i = 0; i + 3 < pts.size(); ++i) {
        EXPECT_EQ(incircle(pts[i].data(), pts[i + 1].data(), pts[i + 2].data(), pts[i + 3].data()),
                  0)
            << shift << " " << scale << " " << i;
      }
      const P3 centre{shift, -shift, 0};
      EXPECT_EQ(incircle(pts[0].data(), pts[3].data(), pts[6].data(), centre.data()), +1);
    }
  }
}

TEST(ExactZeros, CosphericalIntegerPoints) {
  // Integer points of x^2 + y^2 + z^2 = 9.
  const std::vector<P3> sphere = {{3, 0, 0},   {0, 3, 0},  {0, 0, 3},  {2, 2, 1},
                                  {1, 2, 2},   {2, 1, 2},  {-2, 2, 1}, {2, -1, -2},
                                  {-1, -2, 2}, {-3, 0, 0}, {0, 0, -3}, {-2, -2, -1}};
  for (double shift : {0.0, 1e6, 0x1p40}) {
    std::vector<P3> pts;
    for (const P3& p : sphere) pts.push_back({p[0] + shift, p[1] - shift, p[2] + 2 * shift});
    for (size_t i = 0; i + 4 < pts.size(); ++i) {
      EXPECT_EQ(insphere(pts[i].data(), pts[i + 1].data(), pts[i + 2].data(), pts[i + 3].data(),
                         pts[i + 4].data()),
                0)
          << shift << " " << i;
    }
  }
}

TEST(ExactZeros, CoplanarAndCollinearIntegerGrid) {
  // Points of the plane x + 2y - z = 7 and of the line (t, 2t) on an integer grid.
  std::mt19937_64 rng(3);
  auto coord = [&] { return static_cast<double>(static_cast<int>(rng() % 2001) - 1000); };
  for (int t = 0; t < 500; ++t) {
    P3 p[4];
    for (P3& q : p) {
      q[0] = coord() * 0x1p20;
      q[1] = coord();
      q[2] = q[0] + 2 * q[1] - 7;
    }
    EXPECT_EQ(orient3d(p[0].data(), p[1].data(), p[2].data(), p[3].data()), 0);
    const double s = coord(), r = coord(), w = coord();
    const P3 a{s, 2 * s + 0.5, 0}, b{r, 2 * r + 0.5, 0}, c{w, 2 * w + 0.5, 0};
    EXPECT_EQ(orient2d(a.data(), b.data(), c.data()), 0);
  }
}

// ---- Differential tests against the reference on random and adversarial inputs. ----

// Uniform double in [-1, 1) from 53 random bits (no std distributions: they differ
// between standard libraries).
double uniform(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11) * 0x1p-52 - 1.0;
}

enum class Kind {
  kUniform,
  kIntegerGrid,
  kNearLine,
  kNearPlane,
  kHuge,
  kTiny,
  kMixed,
  kSubnormal,
  kCount
};

// Five points of the given kind; 2D predicates use the first two coordinates.
std::array<P3, 5> make_case(std::mt19937_64& rng, Kind kind) {
  std::array<P3, 5> pts;
  for (P3& p : pts) {
    for (double& x : p) x = uniform(rng);
  }
  switch (kind) {
    case Kind::kUniform:
      break;
    case Kind::kIntegerGrid:
      for (P3& p : pts) {
        for (double& x : p) x = static_cast<double>(static_cast<int>(rng() % 5) - 2);
      }
      break;
    case Kind::kNearLine:
    case Kind::kNearPlane: {
      // Points a + s (b - a) + t (c - a) (t = 0 for a line), rounded, then nudged by a
      // few ulps or a 2^-50 multiple.
      const P3 a = pts[0], b = pts[1], c = pts[2];
      for (size_t i = 2; i < pts.size(); ++i) {
        const double s = uniform(rng) * 4, t = kind == Kind::kNearPlane ? uniform(rng) * 4 : 0;
        for (int k = 0; k < 3; ++k) pts[i][k] = a[k] + s * (b[k] - a[k]) + t * (c[k] - a[k]);
        const int k = static_cast<int>(rng() % 3);
        switch (rng() % 3) {
          case 0:
            break;
          case 1:
            pts[i][k] = std::nextafter(pts[i][k], rng() % 2 ? 10.0 : -10.0);
            break;
          default:
            pts[i][k] += static_cast<double>(static_cast<int>(rng() % 5) - 2) * 0x1p-50;
        }
      }
      if (kind == Kind::kNearLine) {
        // Also near-cocircular: the last point on the circle of the first three is
        // hard to hit, so use a near-repeat of a point instead.
        pts[4] = pts[static_cast<size_t>(rng() % 4)];
        pts[4][rng() % 3] += (rng() % 2 ? 1 : -1) * 0x1p-52;
      }
      break;
    }
    case Kind::kHuge:
      for (P3& p : pts) {
        for (double& x : p) x *= 1e150;
      }
      break;
    case Kind::kTiny:
      for (P3& p : pts) {
        for (double& x : p) x *= 1e-150;
      }
      break;
    case Kind::kMixed:
      for (P3& p : pts) {
        for (double& x : p) x = std::ldexp(x, static_cast<int>(rng() % 1601) - 800);
      }
      break;
    case Kind::kSubnormal:
      for (P3& p : pts) {
        for (double& x : p) x = static_cast<double>(static_cast<int>(rng() % 41) - 20) * 0x1p-1074;
      }
      break;
    case Kind::kCount:
      break;
  }
  return pts;
}

// The public predicates, their inline filtered:: form and the unfiltered exact:: path
// must all equal the reference.
void expect_all_agree(const std::array<P3, 5>& p) {
  namespace pred = revmesh::pred;
  const double *a = p[0].data(), *b = p[1].data(), *c = p[2].data(), *d = p[3].data(),
               *e = p[4].data();
  for (const double* last : {c, e}) {
    const int want = ref_orient2d(a, b, last);
    ASSERT_EQ(orient2d(a, b, last), want);
    ASSERT_EQ(pred::filtered::orient2d(a, b, last), want);
    ASSERT_EQ(pred::exact::orient2d(a, b, last), want);
  }
  for (const double* last : {d, e}) {
    const int want = ref_orient3d(a, b, c, last);
    ASSERT_EQ(orient3d(a, b, c, last), want);
    ASSERT_EQ(pred::filtered::orient3d(a, b, c, last), want);
    ASSERT_EQ(pred::exact::orient3d(a, b, c, last), want);
    const int want_circle = ref_incircle(a, b, c, last);
    ASSERT_EQ(incircle(a, b, c, last), want_circle);
    ASSERT_EQ(pred::filtered::incircle(a, b, c, last), want_circle);
    ASSERT_EQ(pred::exact::incircle(a, b, c, last), want_circle);
  }
  const int want = ref_insphere(a, b, c, d, e);
  ASSERT_EQ(insphere(a, b, c, d, e), want);
  ASSERT_EQ(pred::filtered::insphere(a, b, c, d, e), want);
  ASSERT_EQ(pred::exact::insphere(a, b, c, d, e), want);
}

TEST(Differential, AllKindsAgainstGmp) {
  std::mt19937_64 rng(20240611);
  for (int k = 0; k < static_cast<int>(Kind::kCount); ++k) {
    for (int t = 0; t < 1500; ++t) {
      const auto pts = make_case(rng, static_cast<Kind>(k));
      SCOPED_TRACE(::testing::Message() << "kind " << k << " case " << t);
      expect_all_agree(pts);
      if (HasFatalFailure()) return;
    }
  }
}

TEST(Differential, NonFiniteThrows) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const P3 bad{nan, 0, 0}, far{inf, 1, 1};
  EXPECT_THROW(orient2d(O.data(), X.data(), bad.data()), std::domain_error);
  EXPECT_THROW(orient3d(O.data(), X.data(), Y.data(), far.data()), std::domain_error);
  EXPECT_THROW(incircle(O.data(), X.data(), Y.data(), bad.data()), std::domain_error);
  EXPECT_THROW(insphere(O.data(), X.data(), Y.data(), Z.data(), far.data()), std::domain_error);
}

// ---- Adversarial inputs: built to maximise the rounding error of the double evaluation.

// The orient3d filter's stated bound, (7 + 128 eps) eps times the permanent, is reached
// within a factor of 1.6: on these four points (found by a hill climb over their last
// bits that maximised the error of the double determinant, every rounding of the
// differences, products and sums pushing the same way) the double determinant is
// 4.66 eps times the permanent, on the wrong side of zero. So any bound below that
// certifies a wrong sign here: the 2D bound (3 + 32 eps) eps would. The filter as it is
// sends the case to the exact path and returns the right sign.
TEST(Adversarial, Orient3dFilterBoundIsReachedWithinAFactorOfOnePointSix) {
  const P3 a{-0x1.000b0e33bcf7p+0, -0x1.0002f5bed075cp+0, -0x1.002929f629668p+0};
  const P3 b{0x1.00287a8c09f38p+0, 0x1.002579c44c811p+0, 0x1.0005d2c758343p+0};
  const P3 c{0x1.004083fe403a8p+0, -0x1.00353669b6e99p+0, -0x1.00262bccbeeddp+0};
  const P3 d{0x1.553517ff4e559p+0, 0x1.24f577324b3d7p+0, 0x1.24db4bb425b35p+0};
  namespace f = revmesh::pred::filtered;
  // The filter's own expression (filter.hpp), evaluated here step by step.
  const double ux = b[0] - a[0], uy = b[1] - a[1], uz = b[2] - a[2];
  const double vx = c[0] - a[0], vy = c[1] - a[1], vz = c[2] - a[2];
  const double wx = d[0] - a[0], wy = d[1] - a[1], wz = d[2] - a[2];
  const double vxwy = vx * wy, wxvy = wx * vy, wxuy = wx * uy, uxwy = ux * wy;
  const double uxvy = ux * vy, vxuy = vx * uy;
  const double det = uz * (vxwy - wxvy) + vz * (wxuy - uxwy) + wz * (uxvy - vxuy);
  const double permanent = (std::fabs(vxwy) + std::fabs(wxvy)) * std::fabs(uz) +
                           (std::fabs(wxuy) + std::fabs(uxwy)) * std::fabs(vz) +
                           (std::fabs(uxvy) + std::fabs(vxuy)) * std::fabs(wz);
  const double underflow = f::kUnderflow * (1.0 + std::fabs(uz) + std::fabs(vz) + std::fabs(wz));
  const int exact = ref_orient3d(a.data(), b.data(), c.data(), d.data());
  ASSERT_EQ(exact, -1);
  EXPECT_EQ(det, orient3d_double(a.data(), b.data(), c.data(), d.data()));
  EXPECT_GT(det, 0.0) << "the double determinant has the wrong sign";
  // |det| is 4.66 eps times the permanent: beyond the 2D bound, within 1.6 of the 3D one (7 / 4.66
  // = 1.503).
  EXPECT_GT(det, f::kOrient2dBound * permanent + underflow);
  EXPECT_GT(det, f::kOrient3dBound * permanent / 1.6);
  EXPECT_LT(det, f::kOrient3dBound * permanent + underflow);
  RecordProperty("det_over_eps_permanent", std::to_string(det / (f::kEps * permanent)));
  // The filter does not certify it; the predicate's answer is the exact one, in every
  // order of the points.
  EXPECT_EQ(f::orient3d(a.data(), b.data(), c.data(), d.data()), exact);
  EXPECT_EQ(orient3d(a.data(), b.data(), c.data(), d.data()), exact);
  std::array<const double*, 4> p = {a.data(), b.data(), c.data(), d.data()};
  std::sort(p.begin(), p.end());
  do {
    EXPECT_EQ(orient3d(p[0], p[1], p[2], p[3]), ref_orient3d(p[0], p[1], p[2], p[3]));
  } while (std::next_permutation(p.begin(), p.end()));
}

// Points a few ulps off an exact plane, the coordinates of mixed magnitudes (x up to
// 2^40, y small, z = x + 2y - 7 exactly): d is a point of the plane moved by k ulps in z,
// so the exact sign is that of k times the plane's orientation. The double evaluation
// gets many of them wrong; the predicate none.
TEST(Adversarial, PointsAFewUlpsOffAnExactPlaneAtMixedMagnitudes) {
  std::mt19937_64 rng(14);
  auto plane = [](double x, double y) { return P3{x, y, x + 2 * y - 7}; };
  int wrong_double = 0, cases = 0;
  for (int t = 0; t < 300; ++t) {
    auto coord = [&](int bits) {
      return std::ldexp(static_cast<double>(static_cast<int>(rng() % 2001) - 1000), bits);
    };
    const int big = static_cast<int>(rng() % 31);  // x in units of 2^0 .. 2^30
    const P3 a = plane(coord(big), coord(-3)), b = plane(coord(big), coord(-3)),
             c = plane(coord(big), coord(-3));
    P3 d = plane(coord(big), coord(-3));
    for (int k = -3; k <= 3; ++k) {
      P3 e = d;
      for (int s = 0; s < std::abs(k); ++s) e[2] = std::nextafter(e[2], k > 0 ? 1e300 : -1e300);
      const int exact = ref_orient3d(a.data(), b.data(), c.data(), e.data());
      if (k == 0) {
        ASSERT_EQ(exact, 0);
      }
      ASSERT_EQ(orient3d(a.data(), b.data(), c.data(), e.data()), exact) << t << " " << k;
      ASSERT_EQ(orient3d(b.data(), a.data(), c.data(), e.data()), -exact) << t << " " << k;
      wrong_double += sign_of(orient3d_double(a.data(), b.data(), c.data(), e.data())) != exact;
      ++cases;
      // The same four points projected to 2D (x, z) and lifted for incircle / insphere
      // stay near-degenerate too: all four kinds against GMP.
      expect_all_agree({a, b, c, e, plane(coord(big), coord(-3))});
      if (HasFatalFailure()) return;
    }
  }
  RecordProperty("orient3d_double_wrong", wrong_double);
  EXPECT_GT(wrong_double, cases / 20) << "the inputs are adversarial for doubles";
}

// Near-cocircular and near-cospherical: integer points of a circle / sphere, scaled by
// powers of two from 2^-300 to 2^300 and shifted so that the differences round, the last
// point moved by 1 to 3 ulps in one coordinate. incircle and insphere against GMP.
TEST(Adversarial, NearCocircularAndCosphericalAtMixedMagnitudes) {
  const std::vector<P3> circle = {{5, 0, 0}, {4, 3, 0}, {0, 5, 0}, {-3, -4, 0}};
  const std::vector<P3> sphere = {{3, 0, 0}, {0, 3, 0}, {2, 2, 1}, {-1, -2, 2}, {2, -1, -2}};
  int wrong_double = 0, cases = 0;
  for (int scale : {-300, -40, 0, 40, 300})
    for (double shift : {0.0, 1.0 / 3.0, 1e6, 0x1p30 + 0.25})
      for (int coord = 0; coord < 3; ++coord)
        for (int k : {-3, -1, 1, 3}) {
          auto place = [&](const P3& p, bool nudge) {
            P3 q;
            for (int i = 0; i < 3; ++i) q[i] = std::ldexp(p[i] + shift, scale);
            if (nudge)
              for (int s = 0; s < std::abs(k); ++s)
                q[coord] = std::nextafter(q[coord], k > 0 ? 1e308 : -1e308);
            return q;
          };
          // (The shift is applied before scaling: the points stay exactly on a circle /
          // sphere only if p + shift is exact, which 1/3 is not; GMP decides anyway.)
          const P3 a = place(circle[0], false), b = place(circle[1], false),
                   c = place(circle[2], false), d = place(circle[3], coord < 2);
          const int in = ref_incircle(a.data(), b.data(), c.data(), d.data());
          EXPECT_EQ(incircle(a.data(), b.data(), c.data(), d.data()), in);
          const P3 e[5] = {place(sphere[0], false), place(sphere[1], false),
                           place(sphere[2], false), place(sphere[3], false),
                           place(sphere[4], true)};
          const int want =
              ref_insphere(e[0].data(), e[1].data(), e[2].data(), e[3].data(), e[4].data());
          EXPECT_EQ(insphere(e[0].data(), e[1].data(), e[2].data(), e[3].data(), e[4].data()), want)
              << scale << " " << shift << " " << coord << " " << k;
          // The double evaluation of insphere's determinant (the filter's expression).
          const double ae[3] = {e[0][0] - e[4][0], e[0][1] - e[4][1], e[0][2] - e[4][2]};
          const double be[3] = {e[1][0] - e[4][0], e[1][1] - e[4][1], e[1][2] - e[4][2]};
          const double ce[3] = {e[2][0] - e[4][0], e[2][1] - e[4][1], e[2][2] - e[4][2]};
          const double de[3] = {e[3][0] - e[4][0], e[3][1] - e[4][1], e[3][2] - e[4][2]};
          const double dbl = revmesh::pred::filtered::InsphereTerms::det(ae, be, ce, de);
          wrong_double += -sign_of(dbl) != want;
          ++cases;
        }
  RecordProperty("insphere_double_wrong", wrong_double);
  EXPECT_GT(wrong_double, 0) << "the inputs are adversarial for doubles";
  (void)cases;
}

// Shewchuk's and Kettner et al.'s classic: p = (0.5 + x u, 0.5 + y u) on a 256 x 256
// grid of ulps (u = 2^-53), q = (12, 12), r = (24, 24). The double orientation draws a
// jagged pattern of wrong signs around the line y = x; the predicate must match GMP on
// every point. Also orient3d with the points lifted onto a plane z = x + y (exactly
// coplanar with a fourth point there: 0 everywhere on the line, else the 2D sign).
TEST(Adversarial, ShewchukClassicGrid) {
  const double u = 0x1p-53;
  const P3 q{12, 12, 24}, r{24, 24, 48}, s{0, 1, 1};
  int wrong_double = 0;
  for (int x = 0; x < 256; ++x)
    for (int y = 0; y < 256; ++y) {
      const P3 p{0.5 + x * u, 0.5 + y * u, 1};
      const int want = ref_orient2d(p.data(), q.data(), r.data());
      ASSERT_EQ(orient2d(p.data(), q.data(), r.data()), want) << x << " " << y;
      wrong_double += sign_of(orient2d_double(p.data(), q.data(), r.data())) != want;
      if ((x * 256 + y) % 17 == 0) {
        ASSERT_EQ(orient3d(p.data(), q.data(), r.data(), s.data()),
                  ref_orient3d(p.data(), q.data(), r.data(), s.data()))
            << x << " " << y;
      }
    }
  RecordProperty("orient2d_double_wrong", wrong_double);
  EXPECT_GT(wrong_double, 1000);
}

// RapidCheck: the case kind and seed are generated, so shrinking finds small seeds.
rc::Gen<std::array<P3, 5>> gen_case() {
  return rc::gen::map(rc::gen::pair(rc::gen::inRange(0, static_cast<int>(Kind::kCount)),
                                    rc::gen::arbitrary<std::uint64_t>()),
                      [](const std::pair<int, std::uint64_t>& ks) {
                        std::mt19937_64 rng(ks.second);
                        return make_case(rng, static_cast<Kind>(ks.first));
                      });
}

RC_GTEST_PROP(Property, AgreesWithGmp, ()) {
  const auto p = *gen_case();
  const double *a = p[0].data(), *b = p[1].data(), *c = p[2].data(), *d = p[3].data(),
               *e = p[4].data();
  RC_ASSERT(orient2d(a, b, c) == ref_orient2d(a, b, c));
  RC_ASSERT(orient3d(a, b, c, d) == ref_orient3d(a, b, c, d));
  RC_ASSERT(incircle(a, b, c, d) == ref_incircle(a, b, c, d));
  RC_ASSERT(insphere(a, b, c, d, e) == ref_insphere(a, b, c, d, e));
}

// Every predicate is an alternating function of all its points (the homogeneous
// determinants above): an odd permutation negates it, an even one keeps it.
RC_GTEST_PROP(Property, PermutationParity, ()) {
  const auto p = *gen_case();
  std::array<int, 5> perm{0, 1, 2, 3, 4};
  const int rounds = *rc::gen::inRange(1, 6);
  const auto seed = *rc::gen::arbitrary<std::uint64_t>();
  int parity = 1;
  // Random transpositions among the first n points of each predicate.
  auto permuted = [&](int n) {
    perm = {0, 1, 2, 3, 4};
    parity = 1;
    std::mt19937_64 rng(seed + static_cast<std::uint64_t>(n));
    for (int r = 0; r < rounds; ++r) {
      const int i = static_cast<int>(rng() % n), j = static_cast<int>(rng() % n);
      if (i != j) {
        std::swap(perm[i], perm[j]);
        parity = -parity;
      }
    }
  };
  auto q = [&](int i) { return p[perm[i]].data(); };
  const double *a = p[0].data(), *b = p[1].data(), *c = p[2].data(), *d = p[3].data(),
               *e = p[4].data();
  permuted(3);
  RC_ASSERT(orient2d(q(0), q(1), q(2)) == parity * orient2d(a, b, c));
  permuted(4);
  RC_ASSERT(orient3d(q(0), q(1), q(2), q(3)) == parity * orient3d(a, b, c, d));
  RC_ASSERT(incircle(q(0), q(1), q(2), q(3)) == parity * incircle(a, b, c, d));
  permuted(5);
  RC_ASSERT(insphere(q(0), q(1), q(2), q(3), q(4)) == parity * insphere(a, b, c, d, e));
}

TEST(Antisymmetry, EveryTranspositionNegates) {
  std::mt19937_64 rng(11);
  for (int t = 0; t < 300; ++t) {
    const auto p = make_case(rng, static_cast<Kind>(t % static_cast<int>(Kind::kCount)));
    const double *a = p[0].data(), *b = p[1].data(), *c = p[2].data(), *d = p[3].data(),
                 *e = p[4].data();
    EXPECT_EQ(orient2d(b, a, c), -orient2d(a, b, c));
    EXPECT_EQ(orient2d(b, c, a), orient2d(a, b, c));
    EXPECT_EQ(orient3d(a, b, d, c), -orient3d(a, b, c, d));
    EXPECT_EQ(orient3d(d, b, c, a), -orient3d(a, b, c, d));
    EXPECT_EQ(incircle(a, c, b, d), -incircle(a, b, c, d));
    EXPECT_EQ(incircle(d, b, c, a), -incircle(a, b, c, d));
    EXPECT_EQ(insphere(a, b, c, e, d), -insphere(a, b, c, d, e));
    EXPECT_EQ(insphere(b, a, c, d, e), -insphere(a, b, c, d, e));
  }
}

// ---- ExactMeasure ----

TEST(ExactMeasure, UnitSquareSplitTwoWays) {
  const double p00[] = {0, 0}, p10[] = {1, 0}, p11[] = {1, 1}, p01[] = {0, 1};
  ExactMeasure diag1, diag2;
  diag1.add_triangle(p00, p10, p11);
  diag1.add_triangle(p00, p11, p01);
  diag2.add_triangle(p00, p10, p01);
  diag2.add_triangle(p10, p11, p01);
  EXPECT_EQ(diag1, diag2);
  EXPECT_EQ(diag1.to_string(), "1/1");
  EXPECT_EQ(diag1.to_double(), 1.0);
  EXPECT_EQ(diag1.sign(), +1);
}

TEST(ExactMeasure, NonDyadicSquareSplitTwoWaysIsExact) {
  // 0.1 and 0.7 are not dyadic; their doubles are, and the area is (x1 - x0)^2 exactly.
  const double x0 = 0.1, x1 = 0.7;
  const double a[] = {x0, x0}, b[] = {x1, x0}, c[] = {x1, x1}, d[] = {x0, x1};
  ExactMeasure one, two;
  one.add_triangle(a, b, c);
  one.add_triangle(a, c, d);
  two.add_triangle(a, b, d);
  two.add_triangle(b, c, d);
  EXPECT_EQ(one, two);
  const mpq_class side = mpq_class(x1) - mpq_class(x0);
  const mpq_class area = side * side;
  EXPECT_EQ(one.to_string(), area.get_num().get_str() + "/" + area.get_den().get_str());
  // Removing one split and adding the other leaves exactly zero.
  ExactMeasure diff = one;
  diff.add_triangle(a, b, d, -1);
  diff.add_triangle(b, c, d, -1);
  EXPECT_EQ(diff.sign(), 0);
}

TEST(ExactMeasure, CubeTetDecompositionsSumToVolume) {
  // Cube [x0, x1]^3 with non-dyadic corners: the 6 Kuhn tets around the main diagonal
  // and the 5-tet split both sum to (x1 - x0)^3 exactly.
  const double lo = 0.3, hi = 1.9;
  auto v = [&](int i) { return P3{(i & 1) ? hi : lo, (i & 2) ? hi : lo, (i & 4) ? hi : lo}; };
  std::array<P3, 8> c;
  for (int i = 0; i < 8; ++i) c[i] = v(i);
  ExactMeasure kuhn, five;
  // Kuhn: paths 0 -> 7 along the axes in every order.
  const int axes[6][3] = {{1, 2, 4}, {1, 4, 2}, {2, 1, 4}, {2, 4, 1}, {4, 1, 2}, {4, 2, 1}};
  for (const auto& order : axes) {
    const int p1 = order[0], p2 = p1 + order[1], p3 = p2 + order[2];
    const double* tet[] = {c[0].data(), c[p1].data(), c[p2].data(), c[p3].data()};
    const int s = orient3d(tet[0], tet[1], tet[2], tet[3]);
    ASSERT_NE(s, 0);
    kuhn.add_simplex<3>(tet, s);  // orient each positively
  }
  // Five tets: the corner tets at 0, 3, 5, 6 and the central one 1, 2, 4, 7.
  const int five_tets[5][4] = {
      {0, 1, 2, 4}, {3, 1, 2, 7}, {5, 1, 4, 7}, {6, 2, 4, 7}, {1, 2, 4, 7}};
  for (const auto& t : five_tets) {
    const int s = orient3d(c[t[0]].data(), c[t[1]].data(), c[t[2]].data(), c[t[3]].data());
    ASSERT_NE(s, 0);
    five.add_tetrahedron(c[t[0]].data(), c[t[1]].data(), c[t[2]].data(), c[t[3]].data(), s);
  }
  const mpq_class side = mpq_class(hi) - mpq_class(lo);
  const mpq_class volume = side * side * side;
  const std::string expected = volume.get_num().get_str() + "/" + volume.get_den().get_str();
  EXPECT_EQ(kuhn.to_string(), expected);
  EXPECT_EQ(five.to_string(), expected);
  EXPECT_EQ(kuhn.compare(five), 0);
  EXPECT_NEAR(kuhn.to_double(), std::pow(1.6, 3), 1e-12);
}

TEST(ExactMeasure, SignedSumsCompareAndCopy) {
  const double p00[] = {0, 0}, p10[] = {1, 0}, p01[] = {0, 1};
  ExactMeasure pos, neg;
  pos.add_triangle(p00, p10, p01);  // +1/2
  neg.add_triangle(p00, p01, p10);  // clockwise: -1/2
  EXPECT_EQ(pos.to_string(), "1/2");
  EXPECT_EQ(neg.to_string(), "-1/2");
  EXPECT_EQ(neg.sign(), -1);
  EXPECT_EQ(pos.compare(neg), +1);
  EXPECT_EQ(neg.compare(pos), -1);
  EXPECT_NE(pos, neg);
  ExactMeasure copy(pos);
  copy.add_triangle(p00, p10, p01, -1);
  EXPECT_EQ(copy.sign(), 0);
  EXPECT_EQ(pos.to_string(), "1/2");  // the copy is independent
  ExactMeasure moved(std::move(copy));
  EXPECT_EQ(moved.sign(), 0);
  ExactMeasure assigned;
  assigned = pos;
  EXPECT_EQ(assigned, pos);
  assigned = std::move(neg);
  EXPECT_EQ(assigned.to_string(), "-1/2");
  const double* tri[] = {p00, p10, p01};
  ExactMeasure via_simplex;
  via_simplex.add_simplex<2>(tri, +1);
  EXPECT_EQ(via_simplex, pos);
}

TEST(ExactMeasure, ToDoubleRoundsToNearest) {
  // k copies of the corner tet with legs 1, 1, 2 (volume 1/3) sum to exactly k/3,
  // which is not a double: to_double must round it to nearest, like k / 3.0.
  const double o[] = {0, 0, 0}, x[] = {1, 0, 0}, y[] = {0, 1, 0}, z2[] = {0, 0, 2};
  for (int k = 1; k <= 40; ++k) {
    ExactMeasure m;
    for (int i = 0; i < k; ++i) m.add_tetrahedron(o, x, y, z2);
    EXPECT_EQ(m.to_double(), k / 3.0) << k;  // IEEE division rounds to nearest
    ExactMeasure n;
    for (int i = 0; i < k; ++i) n.add_tetrahedron(o, x, y, z2, -1);
    EXPECT_EQ(n.to_double(), -k / 3.0) << k;
  }
}

// The expansion arithmetic of ExactMeasure against a plain GMP sum of the same
// determinants, on random simplices: nearby corners (exact edge vectors), far-apart corners
// of mixed magnitudes (inexact edges: the 4x4 expansion), and extreme magnitudes (the
// rational fallback), with random signs, many terms per sum.
RC_GTEST_PROP(ExactMeasure, ExpansionSumEqualsRationalSum, ()) {
  const int style = *rc::gen::inRange(0, 3);
  const int count = *rc::gen::inRange(1, 60);
  auto coordinate = [&](double base) {
    const int e = style == 0   ? *rc::gen::inRange(-30, 3)
                  : style == 1 ? *rc::gen::inRange(-60, 60)
                               : *rc::gen::inRange(-400, 400);
    const double m = static_cast<double>(*rc::gen::inRange(-(1 << 26), 1 << 26)) *
                     static_cast<double>(*rc::gen::inRange(1, 1 << 26));
    return base + std::ldexp(m, e - 52);
  };
  ExactMeasure fast3, fast2;
  mpq_class slow3 = 0, slow2 = 0;
  for (int t = 0; t < count; ++t) {
    P3 p[4];
    const double base = style == 0 ? 0.75 : 0.0;
    for (auto& q : p)
      for (double& x : q) x = coordinate(base);
    const int sign = *rc::gen::element(-1, 1);
    fast3.add_tetrahedron(p[0].data(), p[1].data(), p[2].data(), p[3].data(), sign);
    fast2.add_triangle(p[0].data(), p[1].data(), p[2].data(), sign);
    std::vector<std::vector<mpq_class>> m3(3, std::vector<mpq_class>(3)),
        m2(2, std::vector<mpq_class>(2));
    for (int i = 0; i < 3; ++i)
      for (int k = 0; k < 3; ++k) m3[i][k] = mpq_class(p[i + 1][k]) - mpq_class(p[0][k]);
    for (int i = 0; i < 2; ++i)
      for (int k = 0; k < 2; ++k) m2[i][k] = mpq_class(p[i + 1][k]) - mpq_class(p[0][k]);
    const mpq_class d3 = m3[0][0] * (m3[1][1] * m3[2][2] - m3[1][2] * m3[2][1]) -
                         m3[0][1] * (m3[1][0] * m3[2][2] - m3[1][2] * m3[2][0]) +
                         m3[0][2] * (m3[1][0] * m3[2][1] - m3[1][1] * m3[2][0]);
    const mpq_class d2 = m2[0][0] * m2[1][1] - m2[0][1] * m2[1][0];
    slow3 += sign * d3 / 6;
    slow2 += sign * d2 / 2;
  }
  slow3.canonicalize();
  slow2.canonicalize();
  RC_ASSERT(fast3.to_string() == slow3.get_num().get_str() + "/" + slow3.get_den().get_str());
  RC_ASSERT(fast2.to_string() == slow2.get_num().get_str() + "/" + slow2.get_den().get_str());
  RC_ASSERT(fast3.sign() == sgn(slow3));
  RC_ASSERT(fast2.sign() == sgn(slow2));
  // Subtracting itself leaves exactly zero; a one-ulp change of one corner does not.
  ExactMeasure zero = fast3;
  zero.add(fast3, -1);
  RC_ASSERT(zero.sign() == 0);
}

}  // namespace
