// Benchmarks for predicates/: nanoseconds per call of orient2d, orient3d and insphere,
// comparing
//   double  the plain double determinant (no filter, sometimes wrong),
//   ours    revmesh::pred::orient3d etc. (filter, then exact CGAL::Mpzf evaluation), a
//           call into the library,
//   inline  revmesh::pred::filtered::orient3d etc. from filter.hpp: the same filter
//           inlined into the loop (the exact path stays a call),
//   epick   CGAL's Exact_predicates_inexact_constructions_kernel through its Point
//           objects (CGAL's own static + interval filters, then exact),
//   gmp     the determinant in GMP rationals, converting the doubles on every call,
// on two input sets of 4096 cases each:
//   random  well-separated, all positively oriented (every filter answers),
//   degen   nearly degenerate: the last point on the plane / line / sphere of the others
//           up to k * 2^-50, k in {-1, 0, 1} (most filters fail, about a third are 0).
// And a throughput benchmark: orient3d of every tet of a structured grid of cubes, in
// material and world space, reported as tets per second.
//
// Inputs come from std::mt19937_64 with our own mapping to doubles, so every standard
// library generates the same cases. Counter time_per_call = wall time / calls (printed
// with an SI prefix: "4.1n" is 4.1 ns).
//
// Run: build-pred/bench/bench_predicates --benchmark_min_time=0.5
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <benchmark/benchmark.h>
#include <gmpxx.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>
#include <vector>

#include "predicates/filter.hpp"
#include "predicates/predicates.hpp"

namespace {

namespace pred = revmesh::pred;
using Epick = CGAL::Exact_predicates_inexact_constructions_kernel;
using P3 = std::array<double, 3>;

constexpr int kCases = 4096;

// Uniform double in [0, 1) from the top 53 bits.
double uniform01(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11) * 0x1p-53;
}

P3 random_point(std::mt19937_64& rng) {
  return {uniform01(rng), uniform01(rng), uniform01(rng)};
}

// 5 points per case (orient2d uses 3 and the first two coordinates, orient3d 4).
struct Cases {
  std::vector<std::array<P3, 5>> pts;
  std::vector<std::array<Epick::Point_3, 5>> epick3;
  std::vector<std::array<Epick::Point_2, 3>> epick2;
};

void fill_epick(Cases& c) {
  for (const auto& q : c.pts) {
    std::array<Epick::Point_3, 5> p3;
    for (int i = 0; i < 5; ++i) p3[i] = Epick::Point_3(q[i][0], q[i][1], q[i][2]);
    c.epick3.push_back(p3);
    c.epick2.push_back({Epick::Point_2(q[0][0], q[0][1]), Epick::Point_2(q[1][0], q[1][1]),
                        Epick::Point_2(q[2][0], q[2][1])});
  }
}

// Random well-separated positive cases: a positively oriented tet and triangle with
// |det| not tiny, and e strictly inside the circumsphere (near the centroid).
Cases make_random() {
  std::mt19937_64 rng(1);
  Cases c;
  while (static_cast<int>(c.pts.size()) < kCases) {
    std::array<P3, 5> q;
    for (int i = 0; i < 4; ++i) q[i] = random_point(rng);
    if (pred::orient3d_double(q[0].data(), q[1].data(), q[2].data(), q[3].data()) < 0) {
      std::swap(q[2], q[3]);
    }
    if (pred::orient3d_double(q[0].data(), q[1].data(), q[2].data(), q[3].data()) < 1e-3) {
      continue;
    }
    if (pred::orient2d_double(q[0].data(), q[1].data(), q[2].data()) < 1e-3) continue;
    for (int k = 0; k < 3; ++k) q[4][k] = (q[0][k] + q[1][k] + q[2][k] + q[3][k]) / 4;
    c.pts.push_back(q);
  }
  fill_epick(c);
  return c;
}

// Nearly degenerate cases for orient2d and orient3d (insphere: make_cospherical).
Cases make_degenerate() {
  std::mt19937_64 rng(2);
  Cases c;
  auto nudge = [&] { return static_cast<double>(static_cast<int>(rng() % 3) - 1) * 0x1p-50; };
  while (static_cast<int>(c.pts.size()) < kCases) {
    std::array<P3, 5> q;
    for (int i = 0; i < 3; ++i) q[i] = random_point(rng);
    // c: in the xy plane, nearly on the line ab (for orient2d); its z stays random.
    const double r = uniform01(rng);
    q[2][0] = q[0][0] + r * (q[1][0] - q[0][0]);
    q[2][1] = q[0][1] + r * (q[1][1] - q[0][1]) + nudge();
    // d: nearly on the plane of a, b, c (for orient3d).
    const double s = uniform01(rng), t = uniform01(rng);
    for (int k = 0; k < 3; ++k) {
      q[3][k] = q[0][k] + s * (q[1][k] - q[0][k]) + t * (q[2][k] - q[0][k]);
    }
    q[3][2] += nudge();
    q[4] = q[3];
    c.pts.push_back(q);
  }
  fill_epick(c);
  return c;
}

// For insphere on degenerate input: a, b, c, d on the sphere |x - m| = r up to rounding,
// e the antipode of a, also on it up to rounding.
std::vector<std::array<P3, 5>> make_cospherical() {
  std::mt19937_64 rng(3);
  std::vector<std::array<P3, 5>> out;
  const P3 m{0.5, 0.5, 0.5};
  while (static_cast<int>(out.size()) < kCases) {
    std::array<P3, 5> q;
    for (int i = 0; i < 4; ++i) {
      P3 dir{uniform01(rng) - 0.5, uniform01(rng) - 0.5, uniform01(rng) - 0.5};
      const double n = std::sqrt(dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]);
      for (int k = 0; k < 3; ++k) q[i][k] = m[k] + 0.5 * dir[k] / n;
    }
    if (pred::orient3d(q[0].data(), q[1].data(), q[2].data(), q[3].data()) < 0) {
      std::swap(q[2], q[3]);
    }
    for (int k = 0; k < 3; ++k) q[4][k] = 2 * m[k] - q[0][k];
    out.push_back(q);
  }
  return out;
}

const Cases& random_cases() {
  static const Cases c = make_random();
  return c;
}
const Cases& degenerate_cases() {
  static const Cases c = make_degenerate();
  return c;
}
const Cases& cospherical_cases() {
  static const Cases c = [] {
    Cases x;
    x.pts = make_cospherical();
    fill_epick(x);
    return x;
  }();
  return c;
}

const Cases& cases_for(int which) {
  return which == 0 ? random_cases() : degenerate_cases();
}

void set_counters(benchmark::State& state) {
  state.SetItemsProcessed(state.iterations() * kCases);
  state.counters["time_per_call"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * kCases,
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

// ---- GMP rational baselines: convert, subtract, multiply, take the sign. ----

int gmp_orient2d(const double* a, const double* b, const double* c) {
  const mpq_class ax(a[0]), ay(a[1]);
  const mpq_class ux = mpq_class(b[0]) - ax, uy = mpq_class(b[1]) - ay;
  const mpq_class vx = mpq_class(c[0]) - ax, vy = mpq_class(c[1]) - ay;
  return sgn(mpq_class(ux * vy - uy * vx));
}

int gmp_orient3d(const double* a, const double* b, const double* c, const double* d) {
  const mpq_class ax(a[0]), ay(a[1]), az(a[2]);
  const mpq_class ux = mpq_class(b[0]) - ax, uy = mpq_class(b[1]) - ay, uz = mpq_class(b[2]) - az;
  const mpq_class vx = mpq_class(c[0]) - ax, vy = mpq_class(c[1]) - ay, vz = mpq_class(c[2]) - az;
  const mpq_class wx = mpq_class(d[0]) - ax, wy = mpq_class(d[1]) - ay, wz = mpq_class(d[2]) - az;
  return sgn(
      mpq_class(uz * (vx * wy - wx * vy) + vz * (wx * uy - ux * wy) + wz * (ux * vy - vx * uy)));
}

int gmp_insphere(const double* a, const double* b, const double* c, const double* d,
                 const double* e) {
  mpq_class m[4][4];
  const double* p[4] = {a, b, c, d};
  for (int i = 0; i < 4; ++i) {
    m[i][3] = 0;
    for (int k = 0; k < 3; ++k) {
      m[i][k] = mpq_class(p[i][k]) - mpq_class(e[k]);
      m[i][3] += m[i][k] * m[i][k];
    }
  }
  auto minor3 = [&](int r0, int r1, int r2) {
    return mpq_class(m[r0][0] * (m[r1][1] * m[r2][2] - m[r2][1] * m[r1][2]) -
                     m[r1][0] * (m[r0][1] * m[r2][2] - m[r2][1] * m[r0][2]) +
                     m[r2][0] * (m[r0][1] * m[r1][2] - m[r1][1] * m[r0][2]));
  };
  const mpq_class det = -m[0][3] * minor3(1, 2, 3) + m[1][3] * minor3(0, 2, 3) -
                        m[2][3] * minor3(0, 1, 3) + m[3][3] * minor3(0, 1, 2);
  return -sgn(det);
}

// Plain double insphere (no filter): the same 4x4 determinant, for the baseline.
double insphere_double(const double* a, const double* b, const double* c, const double* d,
                       const double* e) {
  double m[4][4];
  const double* p[4] = {a, b, c, d};
  for (int i = 0; i < 4; ++i) {
    for (int k = 0; k < 3; ++k) m[i][k] = p[i][k] - e[k];
    m[i][3] = m[i][0] * m[i][0] + m[i][1] * m[i][1] + m[i][2] * m[i][2];
  }
  auto minor3 = [&](int r0, int r1, int r2) {
    return m[r0][0] * (m[r1][1] * m[r2][2] - m[r2][1] * m[r1][2]) -
           m[r1][0] * (m[r0][1] * m[r2][2] - m[r2][1] * m[r0][2]) +
           m[r2][0] * (m[r0][1] * m[r1][2] - m[r1][1] * m[r0][2]);
  };
  return -(-m[0][3] * minor3(1, 2, 3) + m[1][3] * minor3(0, 2, 3) - m[2][3] * minor3(0, 1, 3) +
           m[3][3] * minor3(0, 1, 2));
}

// ---- per-call benchmarks; state.range(0): 0 random, 1 near-degenerate ----

void BM_orient3d_double(benchmark::State& state) {
  const auto& c = cases_for(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    for (const auto& q : c.pts) {
      benchmark::DoNotOptimize(
          pred::orient3d_double(q[0].data(), q[1].data(), q[2].data(), q[3].data()));
    }
  }
  set_counters(state);
}

void BM_orient3d_ours(benchmark::State& state) {
  const auto& c = cases_for(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    for (const auto& q : c.pts) {
      benchmark::DoNotOptimize(pred::orient3d(q[0].data(), q[1].data(), q[2].data(), q[3].data()));
    }
  }
  set_counters(state);
}

void BM_orient3d_inline(benchmark::State& state) {
  const auto& c = cases_for(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    for (const auto& q : c.pts) {
      benchmark::DoNotOptimize(
          pred::filtered::orient3d(q[0].data(), q[1].data(), q[2].data(), q[3].data()));
    }
  }
  set_counters(state);
}

void BM_orient3d_epick(benchmark::State& state) {
  const auto& c = cases_for(static_cast<int>(state.range(0)));
  const Epick::Orientation_3 orientation = Epick().orientation_3_object();
  for (auto _ : state) {
    for (const auto& q : c.epick3) benchmark::DoNotOptimize(orientation(q[0], q[1], q[2], q[3]));
  }
  set_counters(state);
}

void BM_orient3d_gmp(benchmark::State& state) {
  const auto& c = cases_for(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    for (const auto& q : c.pts) {
      benchmark::DoNotOptimize(gmp_orient3d(q[0].data(), q[1].data(), q[2].data(), q[3].data()));
    }
  }
  set_counters(state);
}

void BM_orient2d_double(benchmark::State& state) {
  const auto& c = cases_for(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    for (const auto& q : c.pts) {
      benchmark::DoNotOptimize(pred::orient2d_double(q[0].data(), q[1].data(), q[2].data()));
    }
  }
  set_counters(state);
}

void BM_orient2d_ours(benchmark::State& state) {
  const auto& c = cases_for(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    for (const auto& q : c.pts) {
      benchmark::DoNotOptimize(pred::orient2d(q[0].data(), q[1].data(), q[2].data()));
    }
  }
  set_counters(state);
}

void BM_orient2d_inline(benchmark::State& state) {
  const auto& c = cases_for(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    for (const auto& q : c.pts) {
      benchmark::DoNotOptimize(pred::filtered::orient2d(q[0].data(), q[1].data(), q[2].data()));
    }
  }
  set_counters(state);
}

void BM_orient2d_epick(benchmark::State& state) {
  const auto& c = cases_for(static_cast<int>(state.range(0)));
  const Epick::Orientation_2 orientation = Epick().orientation_2_object();
  for (auto _ : state) {
    for (const auto& q : c.epick2) benchmark::DoNotOptimize(orientation(q[0], q[1], q[2]));
  }
  set_counters(state);
}

void BM_orient2d_gmp(benchmark::State& state) {
  const auto& c = cases_for(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    for (const auto& q : c.pts) {
      benchmark::DoNotOptimize(gmp_orient2d(q[0].data(), q[1].data(), q[2].data()));
    }
  }
  set_counters(state);
}

// insphere: random = e near the centroid (inside); degenerate = e the rounded antipode
// of a on the rounded sphere.
const Cases& insphere_cases(int which) {
  return which == 0 ? random_cases() : cospherical_cases();
}

void BM_insphere_double(benchmark::State& state) {
  const auto& c = insphere_cases(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    for (const auto& q : c.pts) {
      benchmark::DoNotOptimize(
          insphere_double(q[0].data(), q[1].data(), q[2].data(), q[3].data(), q[4].data()));
    }
  }
  set_counters(state);
}

void BM_insphere_ours(benchmark::State& state) {
  const auto& c = insphere_cases(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    for (const auto& q : c.pts) {
      benchmark::DoNotOptimize(
          pred::insphere(q[0].data(), q[1].data(), q[2].data(), q[3].data(), q[4].data()));
    }
  }
  set_counters(state);
}

void BM_insphere_inline(benchmark::State& state) {
  const auto& c = insphere_cases(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    for (const auto& q : c.pts) {
      benchmark::DoNotOptimize(pred::filtered::insphere(q[0].data(), q[1].data(), q[2].data(),
                                                        q[3].data(), q[4].data()));
    }
  }
  set_counters(state);
}

void BM_insphere_epick(benchmark::State& state) {
  const auto& c = insphere_cases(static_cast<int>(state.range(0)));
  const Epick::Side_of_oriented_sphere_3 side = Epick().side_of_oriented_sphere_3_object();
  for (auto _ : state) {
    for (const auto& q : c.epick3) benchmark::DoNotOptimize(side(q[0], q[1], q[2], q[3], q[4]));
  }
  set_counters(state);
}

void BM_insphere_gmp(benchmark::State& state) {
  const auto& c = insphere_cases(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    for (const auto& q : c.pts) {
      benchmark::DoNotOptimize(
          gmp_insphere(q[0].data(), q[1].data(), q[2].data(), q[3].data(), q[4].data()));
    }
  }
  set_counters(state);
}

// ---- throughput: orient3d over a tet mesh array, both spaces ----

// A structured grid of n^3 unit cubes, each split into the 6 Kuhn tets around its main
// diagonal, all positively oriented. World = material under a twist about the z axis
// (up to 60 degrees) and a 20% stretch in z: every tet stays positive.
struct TetMesh {
  std::vector<double> material, world;  // 3 doubles per vertex
  std::vector<std::array<std::int32_t, 4>> tets;
};

TetMesh make_grid(int n) {
  TetMesh m;
  const int v = n + 1;
  auto id = [v](int i, int j, int k) { return (k * v + j) * v + i; };
  for (int k = 0; k < v; ++k) {
    for (int j = 0; j < v; ++j) {
      for (int i = 0; i < v; ++i) {
        const double x = static_cast<double>(i) / n, y = static_cast<double>(j) / n,
                     z = static_cast<double>(k) / n;
        m.material.insert(m.material.end(), {x, y, z});
        const double angle = (std::numbers::pi / 3) * z, cx = x - 0.5, cy = y - 0.5;
        m.world.insert(m.world.end(), {0.5 + std::cos(angle) * cx - std::sin(angle) * cy,
                                       0.5 + std::sin(angle) * cx + std::cos(angle) * cy, 1.2 * z});
      }
    }
  }
  const int axes[6][3] = {{1, 2, 4}, {1, 4, 2}, {2, 1, 4}, {2, 4, 1}, {4, 1, 2}, {4, 2, 1}};
  for (int k = 0; k < n; ++k) {
    for (int j = 0; j < n; ++j) {
      for (int i = 0; i < n; ++i) {
        auto corner = [&](int bits) {
          return id(i + (bits & 1), j + ((bits >> 1) & 1), k + ((bits >> 2) & 1));
        };
        for (const auto& order : axes) {
          const int b1 = order[0], b2 = b1 | order[1], b3 = b2 | order[2];
          std::array<std::int32_t, 4> t{corner(0), corner(b1), corner(b2), corner(b3)};
          const double* p = m.material.data();
          if (pred::orient3d(p + 3 * t[0], p + 3 * t[1], p + 3 * t[2], p + 3 * t[3]) < 0) {
            std::swap(t[2], t[3]);
          }
          m.tets.push_back(t);
        }
      }
    }
  }
  return m;
}

const TetMesh& grid() {
  static const TetMesh m = make_grid(40);  // 384000 tets, 68921 vertices
  return m;
}

template <class Orient>
void mesh_loop(benchmark::State& state, Orient orient) {
  const TetMesh& m = grid();
  const double* mat = m.material.data();
  const double* wld = m.world.data();
  std::int64_t positive = 0;
  for (auto _ : state) {
    for (const auto& t : m.tets) {
      positive += orient(mat + 3 * t[0], mat + 3 * t[1], mat + 3 * t[2], mat + 3 * t[3]) > 0;
      positive += orient(wld + 3 * t[0], wld + 3 * t[1], wld + 3 * t[2], wld + 3 * t[3]) > 0;
    }
    benchmark::DoNotOptimize(positive);
  }
  if (positive != 2 * static_cast<std::int64_t>(m.tets.size()) * state.iterations()) {
    state.SkipWithError("a grid tet is not positive in both spaces");
  }
  state.counters["tets_per_second"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * static_cast<double>(m.tets.size()),
      benchmark::Counter::kIsRate);
}

void BM_mesh_orient3d_ours(benchmark::State& state) {
  mesh_loop(state, [](const double* a, const double* b, const double* c, const double* d) {
    return pred::orient3d(a, b, c, d);
  });
}

void BM_mesh_orient3d_inline(benchmark::State& state) {
  mesh_loop(state, [](const double* a, const double* b, const double* c, const double* d) {
    return pred::filtered::orient3d(a, b, c, d);
  });
}

void BM_mesh_orient3d_double(benchmark::State& state) {
  mesh_loop(state, [](const double* a, const double* b, const double* c, const double* d) {
    return pred::orient3d_double(a, b, c, d);
  });
}

}  // namespace

BENCHMARK(BM_orient3d_double)->ArgName("degen")->Arg(0)->Arg(1);
BENCHMARK(BM_orient3d_ours)->ArgName("degen")->Arg(0)->Arg(1);
BENCHMARK(BM_orient3d_inline)->ArgName("degen")->Arg(0)->Arg(1);
BENCHMARK(BM_orient3d_epick)->ArgName("degen")->Arg(0)->Arg(1);
BENCHMARK(BM_orient3d_gmp)->ArgName("degen")->Arg(0)->Arg(1);
BENCHMARK(BM_orient2d_double)->ArgName("degen")->Arg(0)->Arg(1);
BENCHMARK(BM_orient2d_ours)->ArgName("degen")->Arg(0)->Arg(1);
BENCHMARK(BM_orient2d_inline)->ArgName("degen")->Arg(0)->Arg(1);
BENCHMARK(BM_orient2d_epick)->ArgName("degen")->Arg(0)->Arg(1);
BENCHMARK(BM_orient2d_gmp)->ArgName("degen")->Arg(0)->Arg(1);
BENCHMARK(BM_insphere_double)->ArgName("degen")->Arg(0)->Arg(1);
BENCHMARK(BM_insphere_ours)->ArgName("degen")->Arg(0)->Arg(1);
BENCHMARK(BM_insphere_inline)->ArgName("degen")->Arg(0)->Arg(1);
BENCHMARK(BM_insphere_epick)->ArgName("degen")->Arg(0)->Arg(1);
BENCHMARK(BM_insphere_gmp)->ArgName("degen")->Arg(0)->Arg(1);
BENCHMARK(BM_mesh_orient3d_double)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_mesh_orient3d_ours)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_mesh_orient3d_inline)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
