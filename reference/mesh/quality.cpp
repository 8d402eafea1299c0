#include "reference/mesh/quality.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <optional>

#include "predicates/predicates.hpp"

namespace revmesh {

namespace {
constexpr double kPi = 3.14159265358979323846;

template <int D>
double squared_distance(const double* a, const double* b) {
  double s = 0;
  for (int k = 0; k < D; ++k) s += (a[k] - b[k]) * (a[k] - b[k]);
  return s;
}

// Every measure here is invariant under scaling (the energy against the regular simplex
// or against the rest element scaled with it, the quality measures, the angles), but in
// doubles their products reach the sixth power of an edge length, which leaves the range
// of doubles (or loses digits to subnormals) for edges outside about 1e-50 to 1e50. Such
// an element is measured again after an exact change of scale: its edge vectors times the
// power of two that brings their largest component into [1, 2). An element of ordinary
// size never takes that path, so its value keeps its bits. The test is in two parts, the
// cheap one first (the measures are on the remesher's hot path): a determinant within
// ordinary_det() needs no look at the edges; otherwise the element is rescaled unless its
// largest edge component is ordinary (a sliver of ordinary size, measured as it is).
constexpr double kSmallestScale = 0x1p-150, kLargestScale = 0x1p150;
// Whether m, the largest |component| of an element's edge vectors, is an ordinary size:
// between the bounds, or 0, inf or NaN (degenerate or broken: measured as it is).
bool ordinary_scale(double m) {
  return (m >= kSmallestScale && m <= kLargestScale) || !(m > 0) || !std::isfinite(m);
}
// Whether the determinant of D edge vectors is that of an element of ordinary size with
// no doubt: within the D-th powers of the bounds.
template <int D>
bool ordinary_det(double det) {
  constexpr double lo = D == 2 ? 0x1p-300 : 0x1p-450, hi = D == 2 ? 0x1p300 : 0x1p450;
  const double a = std::abs(det);
  return a >= lo && a <= hi;
}
// The power of two that brings m into [1, 2).
double unit_scale(double m) {
  return std::ldexp(1.0, -std::ilogb(m));
}
// The corners p of an element rescaled, if its edges are far outside the ordinary range:
// (p_i - p_0) times the power of two that brings the largest |component| of those edge
// vectors into [1, 2), p_0 at the origin; nothing for an element of ordinary size.
template <int D, std::size_t N>
std::optional<std::array<std::array<double, D>, N>> rescaled_if_extreme(
    const std::array<const double*, N>& p) {
  double m = 0;
  for (const double* q : p)
    for (int k = 0; k < D; ++k) m = std::max(m, std::abs(q[k] - p[0][k]));
  if (ordinary_scale(m)) return std::nullopt;
  const double s = unit_scale(m);
  std::array<std::array<double, D>, N> q;
  for (std::size_t i = 0; i < N; ++i)
    for (int k = 0; k < D; ++k) q[i][k] = (p[i][k] - p[0][k]) * s;
  return q;
}

// Columns p[i] - p[0]: the Jacobian of the map from the unit simplex to the element.
template <int D>
Eigen::Matrix<double, D, D> edge_matrix(const double* const* p) {
  Eigen::Matrix<double, D, D> E;
  for (int i = 0; i < D; ++i)
    for (int k = 0; k < D; ++k) E(k, i) = p[i + 1][k] - p[0][k];
  return E;
}

// Edge matrix of the regular simplex with unit edges.
template <int D>
Eigen::Matrix<double, D, D> regular_edge_matrix() {
  Eigen::Matrix<double, D, D> R;
  if constexpr (D == 2) {
    R << 1, 0.5, 0, std::sqrt(3.0) / 2;
  } else {
    R << 1, 0.5, 0.5, 0, std::sqrt(3.0) / 2, std::sqrt(3.0) / 6, 0, 0, std::sqrt(2.0 / 3.0);
  }
  return R;
}

// The energy from the squared Frobenius norms of J and J^-1, in the chosen form.
template <int D>
double energy_of(double j2, double jinv2, DirichletForm form) {
  if (form == DirichletForm::thesis) {
    const double e = std::sqrt(j2) + std::sqrt(jinv2) - 2.0 * D;
    return std::isfinite(e) ? e : std::numeric_limits<double>::infinity();
  }
  const double e = j2 + jinv2 - 2.0 * D;
  return std::isfinite(e) ? std::max(e, 0.0) : std::numeric_limits<double>::infinity();
}

template <int D>
double symmetric_dirichlet(const Eigen::Matrix<double, D, D>& J, DirichletForm form) {
  const double det = J.determinant();
  if (!(det > 0)) return std::numeric_limits<double>::infinity();
  return energy_of<D>(J.squaredNorm(), J.inverse().squaredNorm(), form);
}
}  // namespace

double triangle_quality(const double* a, const double* b, const double* c) {
  const double det = pred::orient2d_double(a, b, c);
  if (!ordinary_det<2>(det))
    if (const auto q = rescaled_if_extreme<2>(std::array<const double*, 3>{a, b, c}))
      return triangle_quality((*q)[0].data(), (*q)[1].data(), (*q)[2].data());
  const double area = 0.5 * det;
  const double l2 =
      squared_distance<2>(a, b) + squared_distance<2>(b, c) + squared_distance<2>(c, a);
  if (!(l2 > 0)) return 0.0;
  return 4.0 * std::sqrt(3.0) * area / l2;
}

double tet_quality(const double* a, const double* b, const double* c, const double* d,
                   TetHarmonic h) {
  const double det = pred::orient3d_double(a, b, c, d);
  if (!ordinary_det<3>(det))
    if (const auto q = rescaled_if_extreme<3>(std::array<const double*, 4>{a, b, c, d}))
      return tet_quality((*q)[0].data(), (*q)[1].data(), (*q)[2].data(), (*q)[3].data(), h);
  const double* p[4] = {a, b, c, d};
  const double volume = det / 6.0;
  double sum_l2 = 0, sum_inv_l2 = 0, sum_inv_l = 0;
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j) {
      const double l2 = squared_distance<3>(p[i], p[j]);
      if (!(l2 > 0)) return 0.0;
      sum_l2 += l2;
      sum_inv_l2 += 1.0 / l2;
      sum_inv_l += 1.0 / std::sqrt(l2);
    }
  const double rms2 = sum_l2 / 6.0;  // l_rms^2
  const double harm =
      (h == TetHarmonic::inverse_square) ? 1.0 / std::sqrt(sum_inv_l2 / 6.0) : 6.0 / sum_inv_l;
  return 6.0 * std::sqrt(2.0) * volume * harm / (rms2 * rms2);
}

template <int D>
double dirichlet_energy(const double* const* element, const double* const* reference,
                        DirichletForm form) {
  auto E = edge_matrix<D>(element);
  auto R = edge_matrix<D>(reference);
  // J = E R^-1 is the same with both scaled alike; the rest element sets the scale.
  double rest_det = R.determinant();
  if (!ordinary_det<D>(rest_det))
    if (const double m = R.cwiseAbs().maxCoeff(); !ordinary_scale(m)) {
      const double s = unit_scale(m);
      E *= s;
      R *= s;
      rest_det = R.determinant();
    }
  if (!(rest_det > 0)) return std::numeric_limits<double>::infinity();
  return symmetric_dirichlet<D>(E * R.inverse(), form);
}

// The reference is the regular simplex with the element's own measure, s R1 with R1 the
// unit one and s^D = det E / det R1. With J = E (s R1)^-1:
//   ||J||^2   = ||E R1^-1||^2 / s^2,
//   ||J^-1||^2 = s^2 ||R1 E^-1||^2 = s^2 ||R1 adj E||^2 / det(E)^2.
// R1^-1 is a constant; adj E is made of cross products (no general inverse needed). The
// energy is evaluated several times per candidate element, so this is on the hot path.
template <int D>
double dirichlet_energy_regular(const double* const* element, DirichletForm form) {
  auto E = edge_matrix<D>(element);
  double det = E.determinant();
  if (!ordinary_det<D>(det))
    if (const double m = E.cwiseAbs().maxCoeff(); !ordinary_scale(m)) {
      E *= unit_scale(m);
      det = E.determinant();
    }
  if (!(det > 0)) return std::numeric_limits<double>::infinity();
  static const Eigen::Matrix<double, D, D> R1 = regular_edge_matrix<D>();
  static const Eigen::Matrix<double, D, D> R1_inverse = R1.inverse();
  static const double R1_det = R1.determinant();
  Eigen::Matrix<double, D, D> adj;  // det(E) E^-1
  if constexpr (D == 2) {
    adj << E(1, 1), -E(0, 1), -E(1, 0), E(0, 0);
  } else {
    const Eigen::Vector3d e1 = E.col(0), e2 = E.col(1), e3 = E.col(2);
    adj.row(0) = e2.cross(e3).transpose();
    adj.row(1) = e3.cross(e1).transpose();
    adj.row(2) = e1.cross(e2).transpose();
  }
  const double ratio = det / R1_det;
  const double s2 = D == 2 ? ratio : std::cbrt(ratio) * std::cbrt(ratio);  // s^2
  return energy_of<D>((E * R1_inverse).squaredNorm() / s2,
                      s2 * (R1 * adj).squaredNorm() / (det * det), form);
}

template double dirichlet_energy<2>(const double* const*, const double* const*, DirichletForm);
template double dirichlet_energy<3>(const double* const*, const double* const*, DirichletForm);
template double dirichlet_energy_regular<2>(const double* const*, DirichletForm);
template double dirichlet_energy_regular<3>(const double* const*, DirichletForm);

double min_angle_degrees(const double* a, const double* b, const double* c) {
  if (const auto q = rescaled_if_extreme<2>(std::array<const double*, 3>{a, b, c}))
    return min_angle_degrees((*q)[0].data(), (*q)[1].data(), (*q)[2].data());
  const double* p[3] = {a, b, c};
  double best = 180.0;
  for (int i = 0; i < 3; ++i) {
    const double* o = p[i];
    const double* u = p[(i + 1) % 3];
    const double* v = p[(i + 2) % 3];
    const double ux = u[0] - o[0], uy = u[1] - o[1], vx = v[0] - o[0], vy = v[1] - o[1];
    const double angle = std::atan2(std::abs(ux * vy - uy * vx), ux * vx + uy * vy);
    best = std::min(best, angle * 180.0 / kPi);
  }
  return best;
}

double min_dihedral_degrees(const double* a, const double* b, const double* c, const double* d) {
  if (const auto q = rescaled_if_extreme<3>(std::array<const double*, 4>{a, b, c, d}))
    return min_dihedral_degrees((*q)[0].data(), (*q)[1].data(), (*q)[2].data(), (*q)[3].data());
  const Eigen::Vector3d p[4] = {Eigen::Vector3d(a), Eigen::Vector3d(b), Eigen::Vector3d(c),
                                Eigen::Vector3d(d)};
  // Normal of the face opposite vertex k, pointing away from vertex k.
  Eigen::Vector3d n[4];
  for (int k = 0; k < 4; ++k) {
    const Eigen::Vector3d& q0 = p[(k + 1) % 4];
    const Eigen::Vector3d& q1 = p[(k + 2) % 4];
    const Eigen::Vector3d& q2 = p[(k + 3) % 4];
    Eigen::Vector3d normal = (q1 - q0).cross(q2 - q0);
    if (normal.dot(p[k] - q0) > 0) normal = -normal;
    const double len = normal.norm();
    n[k] = len > 0 ? Eigen::Vector3d(normal / len) : Eigen::Vector3d::Zero();
  }
  double best = 180.0;
  // The dihedral angle between faces k and l is pi minus the angle of their normals.
  for (int k = 0; k < 4; ++k)
    for (int l = k + 1; l < 4; ++l) {
      const double cosine = std::clamp(-n[k].dot(n[l]), -1.0, 1.0);
      best = std::min(best, std::acos(cosine) * 180.0 / kPi);
    }
  return best;
}

// ---- Measure ------------------------------------------------------------------------

template <int D>
std::string Measure<D>::name() const {
  if (config_.metric == Metric::dirichlet)
    return std::string(config_.reference == DirichletReference::rest ? "dirichlet-rest"
                                                                     : "dirichlet") +
           (config_.form == DirichletForm::thesis ? "-thesis" : "");
  if (D == 2) return "quality";
  return config_.harmonic == TetHarmonic::plain ? "quality-plain-harmonic" : "quality";
}

template <int D>
double Measure<D>::evaluate(const double* const* w, const double* const* mat) const {
  return evaluate(w, mat, pred::orient<D>(w));
}

template <int D>
double Measure<D>::evaluate(const double* const* w, const double* const* mat, int o) const {
  if (config_.metric == Metric::dirichlet) {
    if (o <= 0) return std::numeric_limits<double>::infinity();
    if (config_.reference == DirichletReference::rest) {
      if (pred::orient<D>(mat) <= 0) return std::numeric_limits<double>::infinity();
      return dirichlet_energy<D>(w, mat, config_.form);
    }
    return dirichlet_energy_regular<D>(w, config_.form);
  }
  double q;
  if constexpr (D == 2)
    q = triangle_quality(w[0], w[1], w[2]);
  else
    q = tet_quality(w[0], w[1], w[2], w[3], config_.harmonic);
  if (std::isnan(q)) q = 0.0;
  // Make the sign exact: rounding must not turn an inverted element into a valid one.
  const double tiny = std::numeric_limits<double>::denorm_min();
  if (o == 0) return 0.0;
  if (o > 0 && !(q > 0)) return tiny;
  if (o < 0 && !(q < 0)) return -tiny;
  return q;
}

template <int D>
double Measure<D>::value(const Mesh<D>& m, EId e, Space s) const {
  return value(m, m.element(e), s);
}

template <int D>
double Measure<D>::value(const Mesh<D>& m, const Simplex<D>& s, Space sp) const {
  const double* w[D + 1];
  const double* mat[D + 1];
  for (int i = 0; i <= D; ++i) {
    w[i] = m.position(sp, s[i]).data();
    mat[i] = m.material(s[i]).data();
  }
  return evaluate(w, mat);
}

template class Measure<2>;
template class Measure<3>;

template <int D>
QualitySummary summarize(const Mesh<D>& m, const Measure<D>& measure, bool angles) {
  QualitySummary st;
  double worst_goodness = std::numeric_limits<double>::infinity(), sum = 0;
  std::int64_t finite = 0;
  for (EId e = 0; e < m.element_slots(); ++e) {
    if (!m.element_alive(e)) continue;
    ++st.elements;
    const double v = measure.value(m, e);
    if (measure.goodness_of(v) < worst_goodness) {
      worst_goodness = measure.goodness_of(v);
      st.worst = v;
    }
    if (std::isfinite(v)) sum += v, ++finite;
    const auto p = m.corners(Space::world, e);
    if (pred::orient<D>(p.data()) <= 0) ++st.nonpositive;
    if (angles) {
      double a;
      if constexpr (D == 2)
        a = min_angle_degrees(p[0], p[1], p[2]);
      else
        a = min_dihedral_degrees(p[0], p[1], p[2], p[3]);
      st.min_angle = std::min(st.min_angle, a);
    }
  }
  st.vertices = m.num_vertices();
  st.mean = finite ? sum / finite : 0.0;
  return st;
}

template QualitySummary summarize<2>(const Mesh<2>&, const Measure<2>&, bool);
template QualitySummary summarize<3>(const Mesh<3>&, const Measure<3>&, bool);

}  // namespace revmesh
