// The Chebyshev-centre LP in double precision: a primal simplex method that walks from
// vertex to vertex of the feasible region of (x, r) (Dantzig's rule, Bland's rule once a
// step makes no progress, so it cannot cycle). No CGAL here: see chebyshev.hpp for why
// doubles are enough, and chebyshev_exact.cpp for the exact oracle the tests compare with.
//
// The LP, with N = D + 1 unknowns z = (x, r), written as rows g·z <= h:
//   half-space i   -n_i·x + |n_i| r <= -b_i      (rows 0 .. m-1)
//   upper box k     x_k <= hi_k                   (rows m .. m+D-1)
//   lower box k    -x_k <= -lo_k                  (rows m+D .. m+2D-1)
// maximize c·z = r.
//
// A vertex is N rows held with equality (the basis W, matrix B whose rows are those g's):
// z = B^-1 h_W. Its multipliers solve B^T λ = c; if every λ >= 0 the vertex is optimal
// (c is a non-negative combination of the tight rows' normals). Otherwise dropping the
// row with a negative λ_k lets z move along d = -B^-1 e_k, the edge on which every other
// basic row stays tight and row k becomes slack, and r grows (c·d = -λ_k > 0). The first
// row to become tight along that edge (the ratio test) enters the basis. The start is
// x = lo (the D lower-box rows) with r as large as the half-spaces allow there.
#include "predicates/chebyshev.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace revmesh::pred {

namespace {

constexpr int kMaxIterations = 500;

// Inverse of the N x N matrix a by Gauss-Jordan elimination with partial pivoting.
// False if a is singular in double precision.
template <int N>
bool invert(const double (&a)[N][N], double (&inv)[N][N]) {
  double m[N][2 * N];
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < N; ++j) {
      m[i][j] = a[i][j];
      m[i][N + j] = i == j ? 1.0 : 0.0;
    }
  for (int col = 0; col < N; ++col) {
    int piv = col;
    for (int i = col + 1; i < N; ++i)
      if (std::fabs(m[i][col]) > std::fabs(m[piv][col])) piv = i;
    if (!(std::fabs(m[piv][col]) > 0)) return false;
    if (piv != col)
      for (int j = 0; j < 2 * N; ++j) std::swap(m[piv][j], m[col][j]);
    const double p = m[col][col];
    for (int j = 0; j < 2 * N; ++j) m[col][j] /= p;
    for (int i = 0; i < N; ++i) {
      if (i == col || m[i][col] == 0) continue;
      const double f = m[i][col];
      for (int j = 0; j < 2 * N; ++j) m[i][j] -= f * m[col][j];
    }
  }
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < N; ++j) inv[i][j] = m[i][N + j];
  return true;
}

// The LP's rows, built once per solve into a buffer that is reused (no allocation once it
// has grown to the largest polytope seen).
template <int D>
struct Rows {
  static constexpr int N = D + 1;
  std::vector<std::array<double, N>> g;
  std::vector<double> h;
  std::vector<double> norm;  // |g_i|, for scale-aware tolerances
};

// h - g·z evaluated as if in twice the working precision (Ogita, Rump and Oishi's Dot2:
// every product split exactly by an FMA, every sum by TwoSum), then rounded once. A
// tiny polytope far from the origin makes h and g·z large and nearly equal; the plain
// difference would lose most of its digits.
template <int N>
double residual(const std::array<double, N>& g, double h, const double* z) {
  double sum = h, err = 0;
  for (int k = 0; k < N; ++k) {
    const double p = -g[k] * z[k];
    const double pe = std::fma(-g[k], z[k], -p);  // exact: -g[k] z[k] = p + pe
    const double s = sum + p;
    const double bv = s - sum;
    err += (sum - (s - bv)) + (p - bv) + pe;  // TwoSum's error, plus the product's
    sum = s;
  }
  return sum + err;
}

template <int D>
Rows<D>& scratch_rows() {
  thread_local Rows<D> rows;
  return rows;
}

}  // namespace

template <int D>
ChebyshevResult<D> chebyshev_centre(const std::vector<HalfSpace<D>>& hs,
                                    const std::array<double, D>& lo,
                                    const std::array<double, D>& hi) {
  constexpr int N = D + 1;
  ChebyshevResult<D> out;
  const int m = static_cast<int>(hs.size());
  if (m == 0) return out;
  Rows<D>& rows = scratch_rows<D>();
  const int total = m + 2 * D;
  rows.g.resize(total);
  rows.h.resize(total);
  rows.norm.resize(total);
  for (int i = 0; i < m; ++i) {
    double norm2 = 0;
    for (int k = 0; k < D; ++k) norm2 += hs[i].n[k] * hs[i].n[k];
    const double norm = std::sqrt(norm2);
    if (!(norm > 0) || !std::isfinite(norm)) return out;  // a degenerate facet: no ball fits
    for (int k = 0; k < D; ++k) rows.g[i][k] = -hs[i].n[k];
    rows.g[i][D] = norm;
    rows.h[i] = -hs[i].b;
    rows.norm[i] = norm * std::sqrt(2.0);
  }
  for (int k = 0; k < D; ++k) {
    auto& up = rows.g[m + k];
    auto& down = rows.g[m + D + k];
    up.fill(0.0);
    down.fill(0.0);
    up[k] = 1.0;
    down[k] = -1.0;
    rows.h[m + k] = hi[k];
    rows.h[m + D + k] = -lo[k];
    rows.norm[m + k] = rows.norm[m + D + k] = 1.0;
  }
  auto dot = [&](int i, const double* z) {
    double s = 0;
    for (int k = 0; k < N; ++k) s += rows.g[i][k] * z[k];
    return s;
  };

  // Start: x = lo, r as large as the half-spaces allow; the row that limits r is tight.
  int basis[N];
  for (int k = 0; k < D; ++k) basis[k] = m + D + k;
  {
    int limiting = 0;
    double r = std::numeric_limits<double>::infinity();
    for (int i = 0; i < m; ++i) {
      double gx = 0;
      for (int k = 0; k < D; ++k) gx += rows.g[i][k] * lo[k];
      const double ri = (rows.h[i] - gx) / rows.g[i][D];
      if (ri < r) r = ri, limiting = i;
    }
    basis[D] = limiting;
  }

  double z[N];
  bool bland = false;
  for (int iteration = 0; iteration < kMaxIterations; ++iteration) {
    double B[N][N], Binv[N][N];
    for (int k = 0; k < N; ++k)
      for (int j = 0; j < N; ++j) B[k][j] = rows.g[basis[k]][j];
    if (!invert<N>(B, Binv)) return out;  // cannot happen for a basis reached by pivoting
    for (int j = 0; j < N; ++j) {
      z[j] = 0;
      for (int k = 0; k < N; ++k) z[j] += Binv[j][k] * rows.h[basis[k]];
    }
    // Multipliers: λ_k = (B^-T c)_k = Binv[D][k] since c = e_D. Pick the row to drop.
    int leave = -1;
    for (int k = 0; k < N; ++k) {
      const double lambda = Binv[D][k];
      if (!(lambda < -1e-13)) continue;
      if (leave < 0) {
        leave = k;
      } else if (bland ? basis[k] < basis[leave] : lambda < Binv[D][leave]) {
        leave = k;
      }
    }
    if (leave < 0) break;  // optimal
    double d[N], dnorm = 0;
    for (int j = 0; j < N; ++j) {
      d[j] = -Binv[j][leave];
      dnorm = std::max(dnorm, std::fabs(d[j]));
    }
    // Ratio test: the first row that d walks into.
    int enter = -1;
    double step = std::numeric_limits<double>::infinity();
    for (int i = 0; i < total; ++i) {
      if (std::find(basis, basis + N, i) != basis + N) continue;
      const double gd = dot(i, d);
      if (!(gd > 1e-12 * rows.norm[i] * dnorm)) continue;
      const double slack = std::max(0.0, rows.h[i] - dot(i, z));
      const double t = slack / gd;
      if (t < step || (t == step && i < enter)) step = t, enter = i;
    }
    if (enter < 0) return out;      // unbounded: impossible with the box, kept for safety
    if (!(step > 0)) bland = true;  // a degenerate vertex: from now on, never cycle
    basis[leave] = enter;
  }
  // Iterative refinement on the final basis: z += B^-1 (h_W - B z), the residual computed
  // accurately, so that z is the vertex of these rows to nearly full precision.
  {
    double B[N][N], Binv[N][N];
    for (int k = 0; k < N; ++k)
      for (int j = 0; j < N; ++j) B[k][j] = rows.g[basis[k]][j];
    if (invert<N>(B, Binv))
      for (int round = 0; round < 2; ++round) {
        double res[N];
        for (int k = 0; k < N; ++k) res[k] = residual<N>(rows.g[basis[k]], rows.h[basis[k]], z);
        for (int j = 0; j < N; ++j)
          for (int k = 0; k < N; ++k) z[j] += Binv[j][k] * res[k];
      }
  }
  for (int k = 0; k < D; ++k) out.centre[k] = z[k];
  out.radius = z[D];
  for (int k = 0; k < N; ++k)
    if (!std::isfinite(z[k])) return ChebyshevResult<D>{};
  out.found = out.radius > 0;
  return out;
}

template ChebyshevResult<2> chebyshev_centre<2>(const std::vector<HalfSpace<2>>&,
                                                const std::array<double, 2>&,
                                                const std::array<double, 2>&);
template ChebyshevResult<3> chebyshev_centre<3>(const std::vector<HalfSpace<3>>&,
                                                const std::array<double, 3>&,
                                                const std::array<double, 3>&);

}  // namespace revmesh::pred
