// Exact geometric predicates on double coordinates.
//
// Every predicate returns the exact sign (-1, 0, +1) of a determinant evaluated on the
// stored doubles as if in infinite precision. A fast floating-point filter answers when
// its error bound proves the sign; otherwise CGAL's exact evaluation decides.
// See docs/predicates.md for the filter and its error bound. Coordinates must be finite:
// a NaN or infinity throws std::domain_error (the mesh readers reject them first).
#pragma once

#include <cstdint>
#include <memory>
#include <string>

namespace revmesh::pred {

// +1 iff a, b, c make a counter-clockwise turn: det[b-a, c-a] > 0.
int orient2d(const double* a, const double* b, const double* c);

// +1 iff det[b-a, c-a, d-a] > 0 (revmesh's convention; on the canonical simplex
// (0,0,0),(1,0,0),(0,1,0),(0,0,1) it is +1). Equivalently d lies on the side of the
// plane (a,b,c) from which a, b, c are seen counter-clockwise.
int orient3d(const double* a, const double* b, const double* c, const double* d);

// For counter-clockwise a, b, c: +1 iff d lies strictly inside their circumcircle,
// 0 on it, -1 outside. (For clockwise a, b, c the sign flips.)
int incircle(const double* a, const double* b, const double* c, const double* d);

// For positively oriented a, b, c, d: +1 iff e lies strictly inside their circumsphere,
// 0 on it, -1 outside. (For negatively oriented a, b, c, d the sign flips.)
int insphere(const double* a, const double* b, const double* c, const double* d, const double* e);

// Orientation of a simplex of dimension D given as D+1 point pointers.
template <int D>
int orient(const double* const* p);

// Plain double determinants, no filter: fast, and sometimes wrong near degeneracy.
// Used by benchmarks and by tests that show why the exact versions are needed.
double orient2d_double(const double* a, const double* b, const double* c);
double orient3d_double(const double* a, const double* b, const double* c, const double* d);

// Exact sum of signed simplex measures.
// Signed measure of a triangle = det[b-a, c-a] / 2, of a tetrahedron = det[...] / 6.
// Used for invariant I4 (domain preservation): the measure sum of the removed elements
// must equal that of the added ones exactly. The sum is kept as a floating-point
// expansion (a short list of doubles whose exact sum is the value, exact_measure.cpp),
// with GMP rationals as the fallback for coordinates of extreme magnitude and for
// printing. Adding a simplex does not allocate.
class ExactMeasure {
 public:
  ExactMeasure();
  ~ExactMeasure();
  ExactMeasure(const ExactMeasure&);
  ExactMeasure& operator=(const ExactMeasure&);
  ExactMeasure(ExactMeasure&&) noexcept;
  ExactMeasure& operator=(ExactMeasure&&) noexcept;

  // Adds sign * (signed measure of the simplex) to the sum.
  void add_triangle(const double* a, const double* b, const double* c, int sign = +1);
  void add_tetrahedron(const double* a, const double* b, const double* c, const double* d,
                       int sign = +1);
  template <int D>
  void add_simplex(const double* const* p, int sign = +1);
  // Adds sign * other.
  void add(const ExactMeasure& other, int sign = +1);

  // -1, 0, +1 as *this <, ==, > other.
  int compare(const ExactMeasure& other) const;
  bool operator==(const ExactMeasure& other) const { return compare(other) == 0; }
  bool operator!=(const ExactMeasure& other) const { return compare(other) != 0; }
  int sign() const;
  double to_double() const;       // nearest double (for reporting only)
  std::string to_string() const;  // exact rational as "p/q"

  // The sum times 6 (the measure's unit here: tetrahedra are det / 6, triangles 3 det / 6)
  // as a nonoverlapping expansion, smallest component first; the value is exactly the
  // sum of the components. Capacity: see kCapacity; beyond it, the rational fallback.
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
