/// \file
/// Element quality measures (docs/architecture.md, "Quality"), evaluated on one space's
/// coordinates.
///
/// Two kinds of numbers: a *quality* q (higher is better, 1 for the regular simplex,
/// 0 degenerate, < 0 inverted) and an *energy* E (lower is better, 0 for no distortion,
/// +inf for degenerate or inverted). Measure folds both into one ordering through
/// goodness(): q itself, or -E. "Worst of a set" is the minimum goodness.
///
/// The sign of every measure agrees with the exact orientation predicate: an element
/// whose exact orientation is <= 0 never gets a positive quality or a finite energy.
#pragma once

#include <cstdint>
#include <limits>
#include <string>

#include "reference/mesh/mesh.hpp"

namespace revmesh {

/// Quality of the triangle a, b, c after Freitag: 4 sqrt(3) area / (sum of squared edge
/// lengths); 1 for the equilateral triangle. Raw formula in doubles: its sign is not
/// exact on its own (Measure makes it so).
double triangle_quality(const double* a, const double* b, const double* c);  // Freitag
/// Which mean of the edge lengths tet_quality() uses.
/// Wicke: 6·sqrt(2)·V·l_harm / l_rms^4, l_harm = (mean of 1/l^2)^(-1/2) (Stellar's
/// vlhlrms4ratio). The thesis variant uses the plain harmonic mean of the lengths.
enum class TetHarmonic {
  inverse_square,  ///< l_harm = (mean of 1/l^2)^(-1/2), Wicke's and Stellar's (the default)
  plain            ///< the plain harmonic mean of the lengths (the thesis's variant)
};
/// Quality of the tetrahedron a, b, c, d (Wicke et al.): 6·sqrt(2)·V·l_harm / l_rms^4, 1 for
/// the regular tetrahedron. Raw formula in doubles; its sign is not exact on its own.
double tet_quality(const double* a, const double* b, const double* c, const double* d,
                   TetHarmonic h = TetHarmonic::inverse_square);
/// The form of the symmetric Dirichlet energy: `squared`, ||J||_F^2 + ||J^-1||_F^2 - 2D
/// (0 exactly for J = I; the default), or `thesis`, the thesis's eq. 3.3 as written,
/// ||J||_F + ||J^-1||_F - 2D (unsquared norms; 2 sqrt(D) - 2D < 0 for J = I), so that
/// thresholds compare with the thesis's figures.
enum class DirichletForm {
  squared,  ///< squared Frobenius norms (0 for no distortion; the default)
  thesis    ///< the thesis's eq. 3.3 as written (unsquared norms)
};
/// Symmetric Dirichlet energy of the affine map taking `reference` to `element` (both D+1
/// points). +inf if det J <= 0 (in doubles; callers also apply the exact orientation).
template <int D>
double dirichlet_energy(const double* const* element, const double* const* reference,
                        DirichletForm form = DirichletForm::squared);
/// Symmetric Dirichlet energy of the element against the regular simplex with the same
/// (absolute) measure as the element.
template <int D>
double dirichlet_energy_regular(const double* const* element,
                                DirichletForm form = DirichletForm::squared);
/// Smallest angle of a triangle, in degrees.
double min_angle_degrees(const double* a, const double* b, const double* c);
/// Smallest dihedral angle of a tetrahedron, in degrees.
double min_dihedral_degrees(const double* a, const double* b, const double* c, const double* d);

/// The kind of number a Measure computes.
enum class Metric {
  quality,   ///< triangle_quality() / tet_quality(): higher is better, 1 is ideal
  dirichlet  ///< symmetric Dirichlet energy: lower is better, 0 is ideal
};
/// What the Dirichlet energy measures distortion against.
enum class DirichletReference {
  regular,  ///< the regular simplex of the element's measure (the default)
  rest      ///< the element itself in material space
};

/// The choice of measure: metric and its variants (the command line's --metric and
/// friends).
struct MeasureConfig {
  Metric metric = Metric::quality;                             ///< quality or energy
  TetHarmonic harmonic = TetHarmonic::inverse_square;          ///< tet quality's mean
  DirichletReference reference = DirichletReference::regular;  ///< energy's reference
  DirichletForm form = DirichletForm::squared;                 ///< energy's form
};

/// The selected measure of a mesh's elements, in world space unless told otherwise.
///
/// Every value has its sign made exact with pred::orient: an element whose exact
/// orientation is 0 gets quality 0, a negative one a negative quality, a positive one a
/// positive quality, even where the double formula rounds otherwise; the energy of an
/// element that is not positive (exactly; with the rest reference, in material space too)
/// is +inf.
template <int D>
class Measure {
 public:
  /// The measure that config c selects.
  explicit Measure(MeasureConfig c = {}) : config_(c) {}
  const MeasureConfig& config() const { return config_; }  ///< The configuration.
  /// True iff values are energies (lower is better), false for qualities.
  bool is_energy() const { return config_.metric == Metric::dirichlet; }
  /// The name reports and summary.json use: "quality", "quality-plain-harmonic",
  /// "dirichlet", "dirichlet-rest", with "-thesis" for the thesis form.
  std::string name() const;

  /// Value in user units (q, or E) of element e in space s, with its sign made exact.
  double value(const Mesh<D>& m, EId e, Space s = Space::world) const;
  /// Value of a candidate element given by vertex ids (need not exist in the mesh).
  double value(const Mesh<D>& m, const Simplex<D>& s, Space sp = Space::world) const;
  /// Value of a simplex given by corner pointers in world and material space (material
  /// serves as the reference of the rest energy).
  double value_of(const double* const* world, const double* const* material) const {
    return evaluate(world, material);
  }
  /// value_of() for a simplex already known to be positive in world space (its exact
  /// orientation decided by the caller): the same value, without deciding it again.
  double value_of_positive(const double* const* world, const double* const* material) const {
    return evaluate(world, material, 1);
  }
  /// True iff values depend on the material corners (the rest energy's reference).
  bool needs_material() const {
    return config_.metric == Metric::dirichlet && config_.reference == DirichletReference::rest;
  }
  /// Higher is better: q, or -E.
  double goodness_of(double value) const { return is_energy() ? -value : value; }
  /// The goodness of element e in world space.
  double goodness(const Mesh<D>& m, EId e) const { return goodness_of(value(m, e)); }
  /// Bad: q < threshold, or E > threshold (a NaN energy is bad).
  bool is_bad(double value, double threshold) const {
    return is_energy() ? !(value <= threshold) : value < threshold;
  }
  /// The value that is "worst" for an empty set (so any set improves on nothing).
  double best_possible() const {
    return is_energy() ? 0.0 : std::numeric_limits<double>::infinity();
  }

 private:
  double evaluate(const double* const* w, const double* const* mat) const;
  // The same, given the sign of w's exact orientation.
  double evaluate(const double* const* w, const double* const* mat, int world_orientation) const;
  MeasureConfig config_;
};

/// The figures reports print about a whole mesh, in world space.
struct QualitySummary {
  double worst = 0;        ///< in user units: the minimum q or the maximum E
  double mean = 0;         ///< over elements with a finite value
  double min_angle = 180;  ///< smallest angle (2D) / dihedral angle (3D), if asked for
  /// Numbers of alive elements and vertices.
  ///@{
  std::int64_t elements = 0, vertices = 0;
  ///@}
  std::int64_t nonpositive = 0;  ///< elements with exact orientation <= 0
};
/// The QualitySummary of m's alive elements under `measure`, in world space; the angles
/// only if `angles` (they cost a pass of their own).
template <int D>
QualitySummary summarize(const Mesh<D>& m, const Measure<D>& measure, bool angles = false);

}  // namespace revmesh
