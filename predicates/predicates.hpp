/// \file
/// Exact geometric predicates on double coordinates.
///
/// Every predicate returns the exact sign (-1, 0, +1) of a determinant evaluated on the
/// stored doubles as if in infinite precision. A fast floating-point filter answers when
/// its error bound proves the sign; otherwise CGAL's exact evaluation decides.
/// See docs/predicates.md for the filter and its error bound. Coordinates must be finite:
/// a NaN or infinity throws std::domain_error (the mesh readers reject them first).
#pragma once

#include <cstdint>
#include <memory>
#include <string>

/// The exact predicates and measures: every yes/no of revmesh that depends on a sign is
/// decided here, exactly, on the stored doubles.
namespace revmesh::pred {

/// +1 iff a, b, c make a counter-clockwise turn: det[b-a, c-a] > 0; 0 if they are
/// collinear, -1 if clockwise. Exact; throws std::domain_error on a non-finite coordinate.
int orient2d(const double* a, const double* b, const double* c);

/// +1 iff det[b-a, c-a, d-a] > 0, 0 if the four points are coplanar, else -1
/// (revmesh's convention; on the canonical simplex (0,0,0),(1,0,0),(0,1,0),(0,0,1) it is
/// +1). Equivalently d lies on the side of the plane (a,b,c) from which a, b, c are seen
/// counter-clockwise. Exact; throws std::domain_error on a non-finite coordinate.
int orient3d(const double* a, const double* b, const double* c, const double* d);

/// For counter-clockwise a, b, c: +1 iff d lies strictly inside their circumcircle,
/// 0 on it, -1 outside. (For clockwise a, b, c the sign flips.) Exact; throws
/// std::domain_error on a non-finite coordinate.
int incircle(const double* a, const double* b, const double* c, const double* d);

/// For positively oriented a, b, c, d: +1 iff e lies strictly inside their circumsphere,
/// 0 on it, -1 outside. (For negatively oriented a, b, c, d the sign flips.) Exact;
/// throws std::domain_error on a non-finite coordinate.
int insphere(const double* a, const double* b, const double* c, const double* d, const double* e);

/// Orientation of a simplex of dimension D (2 or 3) given as D+1 point pointers p[0..D]:
/// orient2d for D = 2, orient3d for D = 3. +1 is a positive (valid) element.
template <int D>
int orient(const double* const* p);

/// Plain double determinant det[b-a, c-a], no filter: fast, and its sign is sometimes
/// wrong near degeneracy. Used by benchmarks, by tests that show why the exact versions are
/// needed, and where a rounded value (not a decision) is wanted, e.g. barycentric weights.
double orient2d_double(const double* a, const double* b, const double* c);
/// Plain double determinant det[b-a, c-a, d-a]: the 3D counterpart of orient2d_double,
/// with the same caveat.
double orient3d_double(const double* a, const double* b, const double* c, const double* d);

/// Exact sum of signed simplex measures.
///
/// Signed measure of a triangle = det[b-a, c-a] / 2, of a tetrahedron = det[...] / 6.
/// Used for invariant I4 (domain preservation): the measure sum of the removed elements
/// must equal that of the added ones exactly. The sum is kept as a floating-point
/// expansion (a short list of doubles whose exact sum is the value, exact_measure.cpp),
/// with GMP rationals as the fallback for coordinates of extreme magnitude and for
/// printing. Adding a simplex does not allocate. Every comparison is exact; adding a
/// simplex with a non-finite coordinate throws std::domain_error.
class ExactMeasure {
 public:
  ExactMeasure();  ///< The empty sum, 0.
  ~ExactMeasure();
  ExactMeasure(const ExactMeasure&);                 ///< Copies the exact value.
  ExactMeasure& operator=(const ExactMeasure&);      ///< Copies the exact value.
  ExactMeasure(ExactMeasure&&) noexcept;             ///< Moves the exact value.
  ExactMeasure& operator=(ExactMeasure&&) noexcept;  ///< Moves the exact value.

  /// Adds sign * (signed measure of the triangle a, b, c) to the sum; sign is +1 or -1.
  void add_triangle(const double* a, const double* b, const double* c, int sign = +1);
  /// Adds sign * (signed measure of the tetrahedron a, b, c, d) to the sum.
  void add_tetrahedron(const double* a, const double* b, const double* c, const double* d,
                       int sign = +1);
  /// add_triangle (D = 2) or add_tetrahedron (D = 3) of the D+1 points p[0..D].
  template <int D>
  void add_simplex(const double* const* p, int sign = +1);
  /// Adds sign * other.
  void add(const ExactMeasure& other, int sign = +1);

  /// -1, 0, +1 as *this <, ==, > other, exactly.
  int compare(const ExactMeasure& other) const;
  /// Exact equality of the two sums.
  bool operator==(const ExactMeasure& other) const { return compare(other) == 0; }
  /// Exact inequality of the two sums.
  bool operator!=(const ExactMeasure& other) const { return compare(other) != 0; }
  int sign() const;               ///< The exact sign of the sum: -1, 0 or +1.
  double to_double() const;       ///< Nearest double (for reporting only, never decisions).
  std::string to_string() const;  ///< Exact rational as "p/q".

  /// Most components the expansion holds: the sum times 6 (the measure's unit here:
  /// tetrahedra are det / 6, triangles 3 det / 6) is kept as a nonoverlapping expansion,
  /// smallest component first, whose value is exactly the sum of the components; beyond
  /// kCapacity components it switches to the rational fallback.
  static constexpr int kCapacity = 40;

 private:
  void add_term(double t);  // adds one double exactly
  void compress();
  void to_big();  // switches to the rational fallback
  double e_[kCapacity];
  int n_ = 0;
  struct Big;
  std::unique_ptr<Big> big_;  // non-null: the value is big_'s rational (times 6)
};

}  // namespace revmesh::pred
