// The double-precision Chebyshev-centre LP (predicates/chebyshev.cpp) against the exact
// LP on CGAL's solver (predicates/chebyshev_exact.cpp), on random and near-degenerate
// polytopes:
//   - the radii agree to a relative 1e-9 (relative to the exact radius, or to the
//     polytope's size where the exact radius is tiny or the polytope empty);
//   - whenever the exact radius is clearly positive, the double centre lies strictly
//     inside every half-space, decided exactly (GMP rationals on the doubles).
// The families: balls cut by random planes, the jittered star of a vertex (what
// smoothing solves), thin slabs, repeated and one-ulp-perturbed planes, tiny polytopes
// far from the origin (mixed magnitudes), and cones of planes through one point (a
// degenerate vertex, where a simplex method may cycle).
#include <gmpxx.h>
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <array>
#include <cmath>
#include <vector>

#include "predicates/chebyshev.hpp"

namespace {

using revmesh::pred::chebyshev_centre;
using revmesh::pred::chebyshev_centre_exact;
using revmesh::pred::HalfSpace;
using P = std::array<double, 3>;

struct Polytope {
  std::vector<HalfSpace<3>> h;
  P lo, hi;
  double size;  // the box's largest side: the scale of absolute tolerances
};

// An integer in [lo, hi), uniform: RapidCheck's inRange scales its range with the size,
// which would make the later families and the extreme exponents rare.
int pick(int lo, int hi) {
  return *rc::gen::resize(rc::kNominalSize, rc::gen::inRange(lo, hi));
}

// A number in [-1, 1] on a 2^-20 lattice.
rc::Gen<double> unit() {
  return rc::gen::resize(rc::kNominalSize, rc::gen::map(rc::gen::inRange(-(1 << 20), (1 << 20) + 1),
                                                        [](int k) { return std::ldexp(k, -20); }));
}

rc::Gen<P> direction() {
  return rc::gen::suchThat(
      rc::gen::apply(
          [](double a, double b, double c) {
            return P{a, b, c};
          },
          unit(), unit(), unit()),
      [](const P& p) { return p[0] * p[0] + p[1] * p[1] + p[2] * p[2] > 1e-4; });
}

double norm(const P& n) {
  return std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
}

HalfSpace<3> plane_at(const P& n, const P& c, double depth) {
  // n·x >= n·c - |n| depth: the ball of radius depth about c is inside.
  HalfSpace<3> h;
  h.n = n;
  h.b = n[0] * c[0] + n[1] * c[1] + n[2] * c[2] - norm(n) * depth;
  return h;
}

void box_around(Polytope& p, const P& c, double half) {
  for (int k = 0; k < 3; ++k) {
    p.lo[k] = c[k] - half;
    p.hi[k] = c[k] + half;
  }
  p.size = 2 * half;
}

// Random planes around a ball of radius R about c, each scaled by 2^e.
Polytope ball(const P& c, double R, int planes) {
  Polytope p;
  for (int i = 0; i < planes; ++i) {
    P n = *direction();
    const double scale = std::ldexp(1.0, pick(-10, 11));
    for (double& x : n) x *= scale;
    const double depth = R * (1 + 0.5 * (1 + *unit()));
    p.h.push_back(plane_at(n, c, depth));
  }
  box_around(p, c, 4 * R);
  return p;
}

// The star of a vertex at the origin: the faces of a jittered octahedron subdivided once
// (32 triangles), each face's half-space computed from its corners as smoothing does.
// Large jitter makes stars that are not star-shaped (empty kernel).
Polytope star() {
  std::vector<P> v = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  std::vector<std::array<int, 3>> f = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4},
                                       {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
  // Subdivide: midpoints pushed to the unit sphere.
  std::vector<std::array<int, 3>> g;
  auto mid = [&](int a, int b) {
    P m{};
    for (int k = 0; k < 3; ++k) m[k] = 0.5 * (v[a][k] + v[b][k]);
    const double l = norm(m);
    for (double& x : m) x /= l;
    v.push_back(m);
    return static_cast<int>(v.size()) - 1;
  };
  for (const auto& t : f) {
    const int ab = mid(t[0], t[1]), bc = mid(t[1], t[2]), ca = mid(t[2], t[0]);
    g.push_back({t[0], ab, ca});
    g.push_back({ab, t[1], bc});
    g.push_back({ca, bc, t[2]});
    g.push_back({ab, bc, ca});
  }
  const double jitter = std::ldexp(1.0, -pick(0, 12));
  for (auto& p : v) {
    const double r = 1 + jitter * *unit();
    for (int k = 0; k < 3; ++k) p[k] = p[k] * r + jitter * 0.25 * *unit();
  }
  Polytope p;
  for (const auto& t : g) {
    // Counter-clockwise seen from outside: the inward normal is (b - a) x (c - a) reversed.
    const P &a = v[t[0]], &b = v[t[1]], &c = v[t[2]];
    const P u{b[0] - a[0], b[1] - a[1], b[2] - a[2]}, w{c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    HalfSpace<3> h;
    h.n = {-(u[1] * w[2] - u[2] * w[1]), -(u[2] * w[0] - u[0] * w[2]),
           -(u[0] * w[1] - u[1] * w[0])};
    h.b = h.n[0] * a[0] + h.n[1] * a[1] + h.n[2] * a[2];
    p.h.push_back(h);
  }
  box_around(p, {0, 0, 0}, 2);
  return p;
}

Polytope generate(int family) {
  const P c = *direction();
  const double R = std::ldexp(1.0, -pick(0, 8));
  const int planes = pick(4, 41);
  switch (family) {
    case 0:
      return ball(c, R, planes);
    case 1:
      return star();
    case 2: {  // a thin slab through the ball: n·x >= β and n·x <= β + ε; empty if ε < 0
      Polytope p = ball(c, R, planes);
      const P n = *direction();
      const double eps = (pick(0, 3) == 0 ? -1 : 1) * R * std::ldexp(1.0, -pick(8, 46));
      const HalfSpace<3> low = plane_at(n, c, 0);
      p.h.push_back(low);
      p.h.push_back({{-n[0], -n[1], -n[2]}, -(low.b + eps)});
      return p;
    }
    case 3: {  // every plane repeated, some moved by one ulp of b
      Polytope p = ball(c, R, planes / 2 + 2);
      const std::size_t m = p.h.size();
      for (std::size_t i = 0; i < m; ++i) {
        HalfSpace<3> q = p.h[i];
        const int ulps = pick(-1, 2);
        if (ulps != 0) q.b = std::nextafter(q.b, ulps * INFINITY);
        p.h.push_back(q);
      }
      return p;
    }
    case 4: {  // a tiny polytope far from the origin
      P far = c;
      const double offset = std::ldexp(1.0, pick(5, 21));
      for (double& x : far) x *= offset;
      return ball(far, R * std::ldexp(1.0, -pick(0, 12)), planes);
    }
    default: {  // a cone of planes through the origin, closed by one cap: the apex is a
                // vertex of many planes
      Polytope p;
      const P axis = *direction();
      for (int i = 0; i < planes; ++i) {
        P n = *direction();
        // Lean every normal towards the axis so the cone opens along it.
        for (int k = 0; k < 3; ++k) n[k] = n[k] * 0.25 + axis[k];
        p.h.push_back({n, 0.0});
      }
      const double len = 1;
      HalfSpace<3> cap;
      cap.n = {-axis[0], -axis[1], -axis[2]};
      cap.b = -len * norm(axis) * norm(axis);  // -axis·x >= -|axis|^2 len
      p.h.push_back(cap);
      box_around(p, {0, 0, 0}, 4);
      return p;
    }
  }
}

// Exact sign of n·x - b on the doubles.
int side(const HalfSpace<3>& h, const P& x) {
  mpq_class s = -mpq_class(h.b);
  for (int k = 0; k < 3; ++k) s += mpq_class(h.n[k]) * mpq_class(x[k]);
  return sgn(s);
}

}  // namespace

RC_GTEST_PROP(Chebyshev, DoubleAgreesWithExactLP, ()) {
  const int family = pick(0, 6);
  const Polytope p = generate(family);
  const auto exact = chebyshev_centre_exact<3>(p.h, p.lo, p.hi);
  const auto fast = chebyshev_centre<3>(p.h, p.lo, p.hi);
  RC_TAG(family);
  RC_TAG(exact.found);
  const double tol = 1e-9 * std::max(std::fabs(exact.radius), 1e-3 * p.size);
  if (exact.found) {
    RC_ASSERT(std::fabs(fast.radius - exact.radius) <= tol);
  } else {
    // No interior (or no optimum r > 0): the double LP may see a ball only as large as
    // rounding allows.
    RC_ASSERT(!fast.found || fast.radius <= tol);
  }
  // Clearly positive: the double centre is strictly inside, decided exactly.
  if (exact.found && exact.radius > 1e-9 * p.size) {
    RC_ASSERT(fast.found);
    for (const auto& h : p.h) RC_ASSERT(side(h, fast.centre) > 0);
  }
}

TEST(Chebyshev, CubeAndEmpty) {
  // The cube [0, 2]^3: centre (1, 1, 1), radius 1, exactly.
  std::vector<HalfSpace<3>> cube;
  for (int k = 0; k < 3; ++k) {
    HalfSpace<3> lo{}, hi{};
    lo.n[k] = 1;
    lo.b = 0;
    hi.n[k] = -1;
    hi.b = -2;
    cube.push_back(lo);
    cube.push_back(hi);
  }
  for (const auto& c : {chebyshev_centre<3>(cube, {-10, -10, -10}, {10, 10, 10}),
                        chebyshev_centre_exact<3>(cube, {-10, -10, -10}, {10, 10, 10})}) {
    ASSERT_TRUE(c.found);
    for (int k = 0; k < 3; ++k) EXPECT_EQ(c.centre[k], 1.0);
    EXPECT_EQ(c.radius, 1.0);
  }
  // x >= 1 and x <= 0: empty.
  const std::vector<HalfSpace<3>> empty = {{{1, 0, 0}, 1}, {{-1, 0, 0}, 0}};
  EXPECT_FALSE((chebyshev_centre<3>(empty, {-10, -10, -10}, {10, 10, 10}).found));
  EXPECT_FALSE((chebyshev_centre_exact<3>(empty, {-10, -10, -10}, {10, 10, 10}).found));
  // No half-space, or one with a zero normal: nothing to solve.
  EXPECT_FALSE((chebyshev_centre<3>({}, {-1, -1, -1}, {1, 1, 1}).found));
  const std::vector<HalfSpace<3>> zero = {{{0, 0, 0}, -1}};
  EXPECT_FALSE((chebyshev_centre<3>(zero, {-1, -1, -1}, {1, 1, 1}).found));
}

TEST(Chebyshev, TwoDimensions) {
  // The triangle x >= 0, y >= 0, x + y <= 1: incircle radius 1 - 1/sqrt(2) ... = (2 - sqrt 2)/2.
  const std::vector<HalfSpace<2>> tri = {{{1, 0}, 0}, {{0, 1}, 0}, {{-1, -1}, -1}};
  const auto c = chebyshev_centre<2>(tri, {-5, -5}, {5, 5});
  const auto e = chebyshev_centre_exact<2>(tri, {-5, -5}, {5, 5});
  ASSERT_TRUE(c.found);
  ASSERT_TRUE(e.found);
  EXPECT_NEAR(c.radius, (2 - std::sqrt(2.0)) / 2, 1e-15);
  EXPECT_NEAR(c.radius, e.radius, 1e-15);
  EXPECT_NEAR(c.centre[0], c.radius, 1e-15);
  EXPECT_NEAR(c.centre[1], c.radius, 1e-15);
}
