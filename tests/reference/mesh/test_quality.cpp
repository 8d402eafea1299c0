// Quality measures on regular, degenerate and inverted elements with known values.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

#include "fixtures.hpp"
#include "reference/mesh/quality.hpp"

using namespace revmesh;

namespace {
const double kEquilateral[3][2] = {{0, 0}, {1, 0}, {0.5, std::sqrt(3.0) / 2}};
const double kRegularTet[4][3] = {{0, 0, 0},
                                  {1, 0, 0},
                                  {0.5, std::sqrt(3.0) / 2, 0},
                                  {0.5, std::sqrt(3.0) / 6, std::sqrt(2.0 / 3.0)}};
}  // namespace

TEST(Quality, FreitagTriangle) {
  EXPECT_NEAR(triangle_quality(kEquilateral[0], kEquilateral[1], kEquilateral[2]), 1.0, 1e-15);
  const double a[2] = {0, 0}, b[2] = {1, 0}, c[2] = {0, 1}, d[2] = {2, 0};
  EXPECT_NEAR(triangle_quality(a, b, c), std::sqrt(3.0) / 2, 1e-15);  // right isosceles
  EXPECT_LT(triangle_quality(a, c, b), 0.0);                          // inverted
  EXPECT_EQ(triangle_quality(a, b, d), 0.0);                          // collinear
}

TEST(Quality, WickeTetrahedron) {
  const auto& t = kRegularTet;
  EXPECT_NEAR(tet_quality(t[0], t[1], t[2], t[3]), 1.0, 1e-14);
  EXPECT_NEAR(tet_quality(t[0], t[1], t[2], t[3], TetHarmonic::plain), 1.0, 1e-14);
  EXPECT_LT(tet_quality(t[0], t[2], t[1], t[3]), 0.0);
  const double flat[3] = {0.25, 0.25, 0};
  EXPECT_NEAR(tet_quality(t[0], t[1], t[2], flat), 0.0, 1e-16);
  // Canonical corner tet: edges 1,1,1,sqrt2,sqrt2,sqrt2. V = 1/6, l_rms^2 = 1.5,
  // mean(1/l^2) = (3 + 1.5)/6 = 0.75, so q = 6 sqrt2 (1/6) 0.75^-0.5 / 2.25.
  const double o[3] = {0, 0, 0}, x[3] = {1, 0, 0}, y[3] = {0, 1, 0}, z[3] = {0, 0, 1};
  EXPECT_NEAR(tet_quality(o, x, y, z), std::sqrt(2.0) / std::sqrt(0.75) / 2.25, 1e-15);
  // Plain harmonic mean of lengths: 6 / (3 + 3/sqrt2).
  EXPECT_NEAR(tet_quality(o, x, y, z, TetHarmonic::plain),
              std::sqrt(2.0) * (6.0 / (3 + 3 / std::sqrt(2.0))) / 2.25, 1e-15);
}

TEST(Quality, SymmetricDirichlet) {
  const double* tri[3] = {kEquilateral[0], kEquilateral[1], kEquilateral[2]};
  EXPECT_NEAR(dirichlet_energy_regular<2>(tri), 0.0, 1e-14);
  const double* tet[4] = {kRegularTet[0], kRegularTet[1], kRegularTet[2], kRegularTet[3]};
  EXPECT_NEAR(dirichlet_energy_regular<3>(tet), 0.0, 1e-13);
  // Scale does not matter for the regular reference.
  double big[4][3];
  for (int i = 0; i < 4; ++i)
    for (int k = 0; k < 3; ++k) big[i][k] = 1000 * kRegularTet[i][k];
  const double* btet[4] = {big[0], big[1], big[2], big[3]};
  EXPECT_NEAR(dirichlet_energy_regular<3>(btet), 0.0, 1e-10);
  // Rest reference: J = diag(2, 1) gives 4 + 1 + 1/4 + 1 - 4 = 2.25.
  const double r0[2] = {0, 0}, r1[2] = {1, 0}, r2[2] = {0, 1};
  const double w1[2] = {2, 0};
  const double* rest[3] = {r0, r1, r2};
  const double* world[3] = {r0, w1, r2};
  EXPECT_NEAR(dirichlet_energy<2>(world, rest), 2.25, 1e-15);
  const double* inverted[3] = {r0, r2, r1};
  EXPECT_TRUE(std::isinf(dirichlet_energy<2>(inverted, rest)));
}

// The thesis's eq. 3.3 as written: unsquared Frobenius norms, minus 2D (6 in 3D).
TEST(Quality, SymmetricDirichletThesisForm) {
  const double* tet[4] = {kRegularTet[0], kRegularTet[1], kRegularTet[2], kRegularTet[3]};
  // J = I: ||I|| + ||I^-1|| - 6 = 2 sqrt(3) - 6, below 0 (the squared form gives 0).
  EXPECT_NEAR(dirichlet_energy_regular<3>(tet, DirichletForm::thesis), 2 * std::sqrt(3.0) - 6,
              1e-13);
  // J = diag(2, 1): ||J|| = sqrt(5), ||J^-1|| = sqrt(1.25); minus 4.
  const double r0[2] = {0, 0}, r1[2] = {1, 0}, r2[2] = {0, 1};
  const double w1[2] = {2, 0};
  const double* rest[3] = {r0, r1, r2};
  const double* world[3] = {r0, w1, r2};
  EXPECT_NEAR(dirichlet_energy<2>(world, rest, DirichletForm::thesis),
              std::sqrt(5.0) + std::sqrt(1.25) - 4, 1e-15);
  const double* inverted[3] = {r0, r2, r1};
  EXPECT_TRUE(std::isinf(dirichlet_energy<2>(inverted, rest, DirichletForm::thesis)));
  // The measure names its form (summary.json, stats).
  MeasureConfig c{Metric::dirichlet};
  c.form = DirichletForm::thesis;
  EXPECT_EQ(Measure<3>(c).name(), "dirichlet-thesis");
}

TEST(Quality, Angles) {
  const double a[2] = {0, 0}, b[2] = {1, 0}, c[2] = {0, 1};
  EXPECT_NEAR(min_angle_degrees(a, b, c), 45.0, 1e-12);
  EXPECT_NEAR(min_angle_degrees(kEquilateral[0], kEquilateral[1], kEquilateral[2]), 60.0, 1e-12);
  const auto& t = kRegularTet;
  EXPECT_NEAR(min_dihedral_degrees(t[0], t[1], t[2], t[3]), std::acos(1.0 / 3) * 180 / M_PI, 1e-10);
}

TEST(Quality, MeasureSignIsExact) {
  // A triangle so flat that the double formula may round, but exactly inverted.
  auto m = fixtures::make<2>({{0.5, 0.5}, {12, 12}, {24, 24}}, {{0, 1, 2}});
  Measure<2> q;
  EXPECT_EQ(q.value(m, 0), 0.0) << "exactly collinear";
  Measure<2> e(MeasureConfig{Metric::dirichlet});
  EXPECT_TRUE(std::isinf(e.value(m, 0)));
  auto good = fixtures::quad();
  EXPECT_NEAR(q.value(good, 0), std::sqrt(3.0) / 2, 1e-15);
  EXPECT_TRUE(q.is_bad(0.4, 0.5));
  EXPECT_FALSE(q.is_bad(0.6, 0.5));
  EXPECT_TRUE(e.is_bad(50, 45));
  EXPECT_TRUE(e.is_bad(std::numeric_limits<double>::infinity(), 45));
}

TEST(Quality, ValueOfPositiveIsValueOf) {
  // The smoothing plans skip the exact orientation that value_of() decides again when
  // their caller has decided it: on positive tets the two must agree to the bit, for
  // every measure. Regular, flattened and needle-like tets, and a material twin.
  const double mat[4][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  const double* m[4] = {mat[0], mat[1], mat[2], mat[3]};
  for (const MeasureConfig& c :
       {MeasureConfig{}, MeasureConfig{Metric::quality, TetHarmonic::plain},
        MeasureConfig{Metric::dirichlet},
        MeasureConfig{Metric::dirichlet, TetHarmonic::inverse_square, DirichletReference::rest},
        MeasureConfig{Metric::dirichlet, TetHarmonic::inverse_square, DirichletReference::regular,
                      DirichletForm::thesis}}) {
    const Measure<3> measure(c);
    EXPECT_EQ(measure.needs_material(),
              c.metric == Metric::dirichlet && c.reference == DirichletReference::rest);
    for (double z : {std::sqrt(2.0 / 3.0), 1e-3, 1e-12, 40.0}) {
      double w[4][3];
      for (int i = 0; i < 4; ++i)
        for (int k = 0; k < 3; ++k) w[i][k] = kRegularTet[i][k];
      w[3][2] = z;
      const double* p[4] = {w[0], w[1], w[2], w[3]};
      const double a = measure.value_of(p, m), b = measure.value_of_positive(p, m);
      EXPECT_EQ(std::memcmp(&a, &b, sizeof a), 0) << measure.name() << " z = " << z;
    }
  }
}

// Every measure is invariant under scaling; in doubles they are kept so for edges far
// outside the ordinary range too (about 1e-50 to 1e50 before: beyond, the energies read
// +inf, the quality 0 and the angles nonsense). A random element, its coordinates
// multiples of 2^-20 in [-1, 1] so that every scale 2^k below is exact, measured at
// scales from 2^-960 to 2^960: within 1e-12 of its value at scale 1, and at two scales
// that both take the rescaled path, the same bits.
TEST(Quality, MeasuresDoNotDependOnTheScale) {
  std::mt19937_64 rng(20261224);
  auto coordinate = [&] {
    return static_cast<double>(static_cast<int>(rng() % 2097153) - 1048576) * 0x1p-20;
  };
  const int scales[] = {-960, -700, -400, -200, -151, -100, -20, 0,
                        20,   100,  151,  200,  400,  700,  960};
  int measured = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    double p0[4][3], rest0[4][3];
    for (int i = 0; i < 4; ++i)
      for (int k = 0; k < 3; ++k) p0[i][k] = coordinate(), rest0[i][k] = coordinate();
    // A decent positive tet, whose first three corners' x and y are a decent positive
    // triangle (the 2D measures read them).
    if (!(tet_quality(p0[0], p0[1], p0[2], p0[3]) > 0.05) ||
        !(triangle_quality(p0[0], p0[1], p0[2]) > 0.05))
      continue;
    const double* r0[4] = {rest0[0], rest0[1], rest0[2], rest0[3]};
    if (!(tet_quality(r0[0], r0[1], r0[2], r0[3]) > 0.05)) continue;
    auto measures = [&](int e) {
      double p[4][3], r[4][3];
      for (int i = 0; i < 4; ++i)
        for (int k = 0; k < 3; ++k)
          p[i][k] = std::ldexp(p0[i][k], e), r[i][k] = std::ldexp(rest0[i][k], e);
      const double* t[4] = {p[0], p[1], p[2], p[3]};
      const double* rt[4] = {r[0], r[1], r[2], r[3]};
      return std::array<double, 7>{
          tet_quality(p[0], p[1], p[2], p[3]), dirichlet_energy_regular<3>(t),
          dirichlet_energy<3>(t, rt),          min_dihedral_degrees(p[0], p[1], p[2], p[3]),
          triangle_quality(p[0], p[1], p[2]),  dirichlet_energy_regular<2>(t),
          min_angle_degrees(p[0], p[1], p[2])};
    };
    const auto at_one = measures(0);
    ++measured;
    for (int e : scales) {
      const auto v = measures(e);
      for (std::size_t j = 0; j < v.size(); ++j) {
        ASSERT_TRUE(std::isfinite(v[j])) << "measure " << j << " at 2^" << e;
        EXPECT_NEAR(v[j], at_one[j], 1e-12 * std::max(1.0, std::abs(at_one[j])))
            << "measure " << j << " at 2^" << e;
      }
    }
    EXPECT_EQ(measures(-700), measures(700));
    EXPECT_EQ(measures(-960), measures(400));
  }
  EXPECT_GE(measured, 100);
}
