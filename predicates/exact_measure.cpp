// ExactMeasure: an exact sum of signed simplex measures (invariant I4).
//
// Every double is a dyadic rational, so the measure of a simplex with double corners is
// an exact rational, and so is any sum of them. revmesh keeps the sum (times 6, so that
// a tetrahedron contributes its determinant and a triangle three times its) as a
// floating-point *expansion*: a few doubles, nonoverlapping and sorted by magnitude,
// whose exact sum is the value (Priest; Shewchuk, "Adaptive precision floating-point
// arithmetic and fast robust geometric predicates", 1997). Two error-free
// transformations do all the work:
//   two_sum(a, b)      = (x, y) with x = fl(a + b) and x + y = a + b exactly (Knuth);
//   two_product(a, b)  = (x, y) with x = fl(a * b) and x + y = a * b exactly (one FMA).
// A determinant becomes a list of exact products of coordinates, each split into doubles,
// and every double is added to the expansion exactly (grow_expansion, zeros dropped).
//
// This is exact as long as no product underflows or overflows; that holds when every
// nonzero coordinate lies in [2^-150, 2^150] (then every partial product is far inside
// the normal range). Other coordinates, and printing, use GMP rationals.
//   triangle:     det[b-a, c-a] / 2
//   tetrahedron:  det[b-a, c-a, d-a] / 6
#include <gmpxx.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <stdexcept>

#include "predicates/predicates.hpp"

namespace revmesh::pred {

struct ExactMeasure::Big {
  mpq_class q{0};  // the value times 6
};

namespace {

inline void two_sum(double a, double b, double& x, double& y) {
  x = a + b;
  const double bv = x - a;
  const double av = x - bv;
  y = (a - av) + (b - bv);
}

inline void two_product(double a, double b, double& x, double& y) {
  x = a * b;
  y = std::fma(a, b, -x);
}

// |a| >= |b| (or a == 0): x = fl(a + b), y its error.
inline void fast_two_sum(double a, double b, double& x, double& y) {
  x = a + b;
  y = b - (x - a);
}

void check_finite(double x) {
  if (!std::isfinite(x))
    throw std::domain_error("revmesh::pred::ExactMeasure: non-finite coordinate");
}

// Coordinates for which the expansion arithmetic below is exact.
bool tame(double x) {
  const double a = std::fabs(x);
  return a == 0 || (a >= 0x1p-150 && a <= 0x1p150);
}

mpq_class exact(double x) {
  return mpq_class(x);
}

}  // namespace

ExactMeasure::ExactMeasure() = default;
ExactMeasure::~ExactMeasure() = default;
ExactMeasure::ExactMeasure(const ExactMeasure& other) : n_(other.n_) {
  std::copy(other.e_, other.e_ + other.n_, e_);
  if (other.big_) big_ = std::make_unique<Big>(*other.big_);
}
ExactMeasure& ExactMeasure::operator=(const ExactMeasure& other) {
  if (this == &other) return *this;
  n_ = other.n_;
  std::copy(other.e_, other.e_ + other.n_, e_);
  big_ = other.big_ ? std::make_unique<Big>(*other.big_) : nullptr;
  return *this;
}
// A moved-from ExactMeasure is a valid zero sum.
ExactMeasure::ExactMeasure(ExactMeasure&& other) noexcept
    : n_(other.n_), big_(std::move(other.big_)) {
  std::copy(other.e_, other.e_ + other.n_, e_);
  other.n_ = 0;
}
ExactMeasure& ExactMeasure::operator=(ExactMeasure&& other) noexcept {
  if (this == &other) return *this;
  n_ = other.n_;
  std::copy(other.e_, other.e_ + other.n_, e_);
  big_ = std::move(other.big_);
  other.n_ = 0;
  return *this;
}

// Grow-expansion with zero elimination: adds t exactly. The running sum q absorbs the
// components from the smallest up; each rounding error h is a new (smaller) component.
void ExactMeasure::add_term(double t) {
  if (big_) {
    big_->q += exact(t);
    return;
  }
  if (t == 0) return;
  if (n_ == kCapacity) {
    compress();
    if (n_ == kCapacity) {
      to_big();
      big_->q += exact(t);
      return;
    }
  }
  double q = t;
  int out = 0;
  for (int i = 0; i < n_; ++i) {
    double h;
    two_sum(q, e_[i], q, h);
    if (h != 0) e_[out++] = h;
  }
  if (q != 0) e_[out++] = q;
  n_ = out;
}

// Shewchuk's compression: the same value in as few components as possible, the largest
// a good approximation of the whole.
void ExactMeasure::compress() {
  if (n_ < 2) return;
  double g[kCapacity];
  int bottom = n_ - 1;
  double Q = e_[n_ - 1];
  for (int i = n_ - 2; i >= 0; --i) {
    double q;
    fast_two_sum(Q, e_[i], Q, q);
    if (q != 0) {
      g[bottom--] = Q;
      Q = q;
    }
  }
  g[bottom] = Q;
  int top = 0;
  for (int i = bottom + 1; i < n_; ++i) {
    double q;
    fast_two_sum(g[i], Q, Q, q);
    if (q != 0) e_[top++] = q;
  }
  e_[top++] = Q;
  n_ = top;
  if (n_ == 1 && e_[0] == 0) n_ = 0;
}

void ExactMeasure::to_big() {
  if (big_) return;
  big_ = std::make_unique<Big>();
  for (int i = 0; i < n_; ++i) big_->q += exact(e_[i]);
  n_ = 0;
}

void ExactMeasure::add_triangle(const double* a, const double* b, const double* c, int sign) {
  if (sign == 0) return;
  const double* p[3] = {a, b, c};
  bool all_tame = true;
  for (const double* x : p)
    for (int k = 0; k < 2; ++k) {
      check_finite(x[k]);
      all_tame = all_tame && tame(x[k]);
    }
  const double s = sign > 0 ? 3.0 : -3.0;  // the unit is 1/6: a triangle counts 3 det
  if (!all_tame) {
    to_big();
    const mpq_class ax = exact(a[0]), ay = exact(a[1]);
    const mpq_class det =
        (exact(b[0]) - ax) * (exact(c[1]) - ay) - (exact(b[1]) - ay) * (exact(c[0]) - ax);
    big_->q += s * det;
    return;
  }
  // det[b-a, c-a] = det2(b, c) - det2(a, c) + det2(a, b), det2(p, q) = p_x q_y - p_y q_x:
  // six exact products, each times 3 exactly.
  auto add_product = [&](double x, double y, double sgn) {
    double hi, lo;
    two_product(x, y, hi, lo);
    double h1, l1, h2, l2;
    two_product(s * sgn, hi, h1, l1);
    two_product(s * sgn, lo, h2, l2);
    add_term(l2);
    add_term(l1);
    add_term(h2);
    add_term(h1);
  };
  const double* minors[3][2] = {{b, c}, {a, c}, {a, b}};
  const double signs[3] = {1, -1, 1};
  for (int m = 0; m < 3; ++m) {
    add_product(minors[m][0][0], minors[m][1][1], signs[m]);
    add_product(minors[m][0][1], minors[m][1][0], -signs[m]);
  }
  if (n_ > kCapacity / 2) compress();
}

void ExactMeasure::add_tetrahedron(const double* a, const double* b, const double* c,
                                   const double* d, int sign) {
  if (sign == 0) return;
  const double* p[4] = {a, b, c, d};
  bool all_tame = true;
  for (const double* x : p)
    for (int k = 0; k < 3; ++k) {
      check_finite(x[k]);
      all_tame = all_tame && tame(x[k]);
    }
  if (!all_tame) {
    to_big();
    const mpq_class ax = exact(a[0]), ay = exact(a[1]), az = exact(a[2]);
    const mpq_class ux = exact(b[0]) - ax, uy = exact(b[1]) - ay, uz = exact(b[2]) - az;
    const mpq_class vx = exact(c[0]) - ax, vy = exact(c[1]) - ay, vz = exact(c[2]) - az;
    const mpq_class wx = exact(d[0]) - ax, wy = exact(d[1]) - ay, wz = exact(d[2]) - az;
    const mpq_class det =
        uz * (vx * wy - wx * vy) + vz * (wx * uy - ux * wy) + wz * (ux * vy - vx * uy);
    big_->q += sign > 0 ? det : mpq_class(-det);
    return;
  }
  const double s = sign > 0 ? 1.0 : -1.0;
  // sgn * x * y * z exactly, as four doubles.
  auto add_triple = [&](double x, double y, double z, double sgn) {
    double hi, lo, h1, l1, h2, l2;
    two_product(y, z, hi, lo);
    two_product(sgn * x, hi, h1, l1);
    two_product(sgn * x, lo, h2, l2);
    add_term(l2);
    add_term(l1);
    add_term(h2);
    add_term(h1);
  };
  // u·(v × w) = u_x (v_y w_z - v_z w_y) + u_y (v_z w_x - v_x w_z) + u_z (v_x w_y - v_y w_x).
  auto add_det3 = [&](const double* u, const double* v, const double* w, double sgn) {
    add_triple(u[0], v[1], w[2], sgn);
    add_triple(u[0], v[2], w[1], -sgn);
    add_triple(u[1], v[2], w[0], sgn);
    add_triple(u[1], v[0], w[2], -sgn);
    add_triple(u[2], v[0], w[1], sgn);
    add_triple(u[2], v[1], w[0], -sgn);
  };
  // Usually the edge vectors are exact in doubles (nearby points: Sterbenz's lemma); then
  // det[u, v, w] is six triple products. Otherwise expand the 4x4 determinant of the
  // homogeneous corners: det[b-a, c-a, d-a] = det3(b,c,d) - det3(a,c,d) + det3(a,b,d)
  // - det3(a,b,c), 24 triple products of the coordinates themselves.
  double u[3], v[3], w[3];
  bool exact_edges = true;
  for (int k = 0; k < 3 && exact_edges; ++k) {
    double lo;
    two_sum(b[k], -a[k], u[k], lo);
    exact_edges = exact_edges && lo == 0;
    two_sum(c[k], -a[k], v[k], lo);
    exact_edges = exact_edges && lo == 0;
    two_sum(d[k], -a[k], w[k], lo);
    exact_edges = exact_edges && lo == 0;
  }
  if (exact_edges) {
    add_det3(u, v, w, s);
  } else {
    add_det3(b, c, d, s);
    add_det3(a, c, d, -s);
    add_det3(a, b, d, s);
    add_det3(a, b, c, -s);
  }
  if (n_ > kCapacity / 2) compress();
}

template <int D>
void ExactMeasure::add_simplex(const double* const* p, int sign) {
  static_assert(D == 2 || D == 3, "add_simplex<D> is defined for triangles and tetrahedra");
  if constexpr (D == 2) {
    add_triangle(p[0], p[1], p[2], sign);
  } else {
    add_tetrahedron(p[0], p[1], p[2], p[3], sign);
  }
}
template void ExactMeasure::add_simplex<2>(const double* const* p, int sign);
template void ExactMeasure::add_simplex<3>(const double* const* p, int sign);

void ExactMeasure::add(const ExactMeasure& other, int sign) {
  if (sign == 0) return;
  if (other.big_) {
    to_big();
    if (sign > 0) {
      big_->q += other.big_->q;
    } else {
      big_->q -= other.big_->q;
    }
    return;
  }
  for (int i = 0; i < other.n_; ++i) add_term(sign > 0 ? other.e_[i] : -other.e_[i]);
}

int ExactMeasure::sign() const {
  if (big_) return sgn(big_->q);
  // Nonoverlapping components sorted by magnitude: the largest decides the sign.
  return n_ == 0 ? 0 : (e_[n_ - 1] > 0 ? 1 : -1);
}

int ExactMeasure::compare(const ExactMeasure& other) const {
  ExactMeasure difference(*this);
  difference.add(other, -1);
  return difference.sign();
}

namespace {
// The exact value (the measure itself, not times 6).
mpq_class value_of(const mpq_class& times6) {
  mpq_class q = times6 / 6;
  q.canonicalize();
  return q;
}
}  // namespace

// mpq_class::get_d truncates toward zero; step to the neighbour away from zero when it is
// nearer (ties to the even mantissa), so the result is the nearest double.
double ExactMeasure::to_double() const {
  ExactMeasure copy(*this);
  copy.to_big();
  const mpq_class q = value_of(copy.big_->q);
  const double toward_zero = q.get_d();
  if (!std::isfinite(toward_zero) || mpq_class(toward_zero) == q) return toward_zero;
  const double away = std::nextafter(toward_zero, q > 0 ? HUGE_VAL : -HUGE_VAL);
  if (!std::isfinite(away)) return toward_zero;
  const mpq_class gap_low = abs(q - mpq_class(toward_zero));
  const mpq_class gap_high = abs(mpq_class(away) - q);
  if (gap_low < gap_high) return toward_zero;
  if (gap_high < gap_low) return away;
  // Tie: the double whose last mantissa bit (the last bit of its encoding) is zero.
  return (std::bit_cast<std::uint64_t>(toward_zero) & 1u) == 0 ? toward_zero : away;
}

// Always "p/q" in lowest terms with q > 0 (so an integer n prints as "n/1").
std::string ExactMeasure::to_string() const {
  ExactMeasure copy(*this);
  copy.to_big();
  const mpq_class q = value_of(copy.big_->q);
  return q.get_num().get_str() + "/" + q.get_den().get_str();
}

}  // namespace revmesh::pred
