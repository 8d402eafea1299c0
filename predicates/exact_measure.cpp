// ExactMeasure: an exact rational sum of signed simplex measures (invariant I4).
//
// Every double is a dyadic rational, so mpq_class(double) is exact, and so are the
// differences, products and sums below: the sum is the true measure of the stored
// doubles, with no rounding anywhere.
//   triangle:     det[b-a, c-a] / 2
//   tetrahedron:  det[b-a, c-a, d-a] / 6
#include <gmpxx.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <stdexcept>

#include "predicates/predicates.hpp"

namespace revmesh::pred {

struct ExactMeasure::Impl {
  mpq_class sum{0};
};

namespace {

mpq_class exact(double x) {
  if (!std::isfinite(x)) {
    throw std::domain_error("revmesh::pred::ExactMeasure: non-finite coordinate");
  }
  return mpq_class(x);
}

// Adds sign * det / denominator to sum; the determinant's rows are p - a.
void add_scaled(mpq_class& sum, const mpq_class& det, int denominator, int sign) {
  mpq_class term = det / denominator;
  if (sign >= 0) {
    sum += term;
  } else {
    sum -= term;
  }
}

}  // namespace

ExactMeasure::ExactMeasure() : impl_(std::make_unique<Impl>()) {}
ExactMeasure::~ExactMeasure() = default;
ExactMeasure::ExactMeasure(const ExactMeasure& other)
    : impl_(std::make_unique<Impl>(*other.impl_)) {}
ExactMeasure& ExactMeasure::operator=(const ExactMeasure& other) {
  if (this != &other) *impl_ = *other.impl_;
  return *this;
}
// A moved-from ExactMeasure is left as a valid zero sum, never an empty pointer (the
// allocation of that small zero is the only way this could fail: then terminate).
ExactMeasure::ExactMeasure(ExactMeasure&& other) noexcept : ExactMeasure() {
  impl_.swap(other.impl_);
}
ExactMeasure& ExactMeasure::operator=(ExactMeasure&& other) noexcept {
  impl_.swap(other.impl_);
  return *this;
}

void ExactMeasure::add_triangle(const double* a, const double* b, const double* c, int sign) {
  if (sign == 0) return;
  const mpq_class ax = exact(a[0]), ay = exact(a[1]);
  const mpq_class ux = exact(b[0]) - ax, uy = exact(b[1]) - ay;
  const mpq_class vx = exact(c[0]) - ax, vy = exact(c[1]) - ay;
  add_scaled(impl_->sum, ux * vy - uy * vx, 2, sign);
}

void ExactMeasure::add_tetrahedron(const double* a, const double* b, const double* c,
                                   const double* d, int sign) {
  if (sign == 0) return;
  const mpq_class ax = exact(a[0]), ay = exact(a[1]), az = exact(a[2]);
  const mpq_class ux = exact(b[0]) - ax, uy = exact(b[1]) - ay, uz = exact(b[2]) - az;
  const mpq_class vx = exact(c[0]) - ax, vy = exact(c[1]) - ay, vz = exact(c[2]) - az;
  const mpq_class wx = exact(d[0]) - ax, wy = exact(d[1]) - ay, wz = exact(d[2]) - az;
  const mpq_class det =
      uz * (vx * wy - wx * vy) + vz * (wx * uy - ux * wy) + wz * (ux * vy - vx * uy);
  add_scaled(impl_->sum, det, 6, sign);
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

int ExactMeasure::compare(const ExactMeasure& other) const {
  const int c = cmp(impl_->sum, other.impl_->sum);
  return (c > 0) - (c < 0);
}

int ExactMeasure::sign() const {
  return sgn(impl_->sum);
}

// mpq_class::get_d truncates toward zero; step to the neighbour away from zero when it is
// nearer (ties to the even mantissa), so the result is the nearest double.
double ExactMeasure::to_double() const {
  const mpq_class& q = impl_->sum;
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
  return impl_->sum.get_num().get_str() + "/" + impl_->sum.get_den().get_str();
}

}  // namespace revmesh::pred
