#include "reference/run/deform.hpp"

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "predicates/predicates.hpp"
#include "reference/mesh/barycentric.hpp"

namespace revmesh {

namespace {
constexpr double kPi = 3.14159265358979323846;
}

template <int D>
Box<D> material_box(const Mesh<D>& m) {
  Box<D> b;
  b.lo.fill(std::numeric_limits<double>::infinity());
  b.hi.fill(-std::numeric_limits<double>::infinity());
  for (VId v = 0; v < m.vertex_slots(); ++v) {
    if (!m.vertex_alive(v)) continue;
    for (int k = 0; k < D; ++k) {
      b.lo[k] = std::min(b.lo[k], m.material(v)[k]);
      b.hi[k] = std::max(b.hi[k], m.material(v)[k]);
    }
  }
  for (int k = 1; k < D; ++k)
    if (b.hi[k] - b.lo[k] > b.hi[b.long_axis] - b.lo[b.long_axis]) b.long_axis = k;
  return b;
}

template <int D>
Deformation<D>::Deformation(const std::string& kind, double amount, const Mesh<D>& rest)
    : kind_(kind), amount_(amount), box_(material_box(rest)) {
  if (!std::isfinite(amount)) throw std::invalid_argument("--amount must be finite");
  if (kind == "stretch" || kind == "compress") {
    if (!(amount > 0)) throw std::invalid_argument(kind + " needs a factor > 0");
  } else if (kind == "twist") {
    if (D != 3) throw std::invalid_argument("twist is a 3D deformation");
  } else if (kind == "bend") {
  } else if (kind.rfind("keyframes:", 0) == 0) {
    const std::string path = kind.substr(10);
    std::ifstream in(path);
    if (!in) throw std::invalid_argument(path + ": cannot open keyframe file");
    // "frames K vertices N dim D", then K*N lines of D numbers.
    std::string w1, w2, w3;
    long nf = 0, nv = 0, dim = 0;
    if (!(in >> w1 >> nf >> w2 >> nv >> w3 >> dim) || w1 != "frames" || w2 != "vertices" ||
        w3 != "dim")
      throw std::invalid_argument(path + ":1: expected 'frames K vertices N dim D'");
    if (dim != D || nv != rest.vertex_slots() || nf < 1 || nf > 100000)
      throw std::invalid_argument(path +
                                  ":1: frame count, vertex count or dimension does not "
                                  "match the mesh");
    frames_.assign(nf, std::vector<Point<D>>(nv));
    for (long f = 0; f < nf; ++f)
      for (long v = 0; v < nv; ++v)
        for (int k = 0; k < D; ++k)
          if (!(in >> frames_[f][v][k]) || !std::isfinite(frames_[f][v][k]))
            throw std::invalid_argument(path + ": frame " + std::to_string(f) + ", vertex " +
                                        std::to_string(v) + ": missing or non-finite number");
    for (VId v = 0; v < rest.vertex_slots(); ++v) rest_points_.push_back(rest.material(v));
    for (EId e = 0; e < rest.element_slots(); ++e)
      if (rest.element_alive(e)) rest_elements_.push_back(rest.element(e));
  } else {
    throw std::invalid_argument("unknown deformation '" + kind +
                                "' (stretch, compress, twist, bend, keyframes:FILE)");
  }
  if (frames_.empty()) refuse_non_finite(rest);
}

// A built-in deformation at its full amount must keep every vertex at finite
// coordinates: a stretch by 1e-20 rounds its factor to 0 and narrows the middle by
// 1 / sqrt(0); a twist by 1e308 degrees overflows its angle. Over a run the amount grows
// from none to the full one, and every built-in moves a point no further than at t = 1
// (a point of the material box, where remeshing keeps its vertices), so t = 1 is the
// case to check.
template <int D>
void Deformation<D>::refuse_non_finite(const Mesh<D>& rest) const {
  for (VId v = 0; v < rest.vertex_slots(); ++v) {
    if (!rest.vertex_alive(v)) continue;
    const Point<D> y = (*this)(rest.material(v), 1.0);
    for (int k = 0; k < D; ++k)
      if (!std::isfinite(y[k])) {
        std::ostringstream why;
        why << "--amount " << amount_ << ": " << kind_ << " moves vertex " << v
            << " to a non-finite position";
        throw std::invalid_argument(why.str());
      }
  }
}

template <int D>
Point<D> Deformation<D>::operator()(const Point<D>& X, double t) const {
  if (!frames_.empty()) return keyframe_position(X, t);
  const int a = box_.long_axis;
  const double L = box_.hi[a] - box_.lo[a];
  const double u = L > 0 ? std::clamp((X[a] - box_.lo[a]) / L, 0.0, 1.0) : 0.0;
  Point<D> c;
  for (int k = 0; k < D; ++k) c[k] = 0.5 * (box_.lo[k] + box_.hi[k]);
  Point<D> Y = X;
  if (kind_ == "stretch" || kind_ == "compress") {
    const double f = 1.0 + (amount_ - 1.0) * t;
    Y[a] = box_.lo[a] + (X[a] - box_.lo[a]) * f;
    const double lateral = 1.0 - (1.0 - 1.0 / std::sqrt(f)) * 4.0 * u * (1.0 - u);
    for (int k = 0; k < D; ++k)
      if (k != a) Y[k] = c[k] + (X[k] - c[k]) * lateral;
  } else if (kind_ == "twist") {
    const double angle = t * amount_ * u * kPi / 180.0;
    const int p = (a + 1) % 3, q = (a + 2) % 3;
    const double y = X[p] - c[p], z = X[q] - c[q];
    Y[p] = c[p] + std::cos(angle) * y - std::sin(angle) * z;
    Y[q] = c[q] + std::sin(angle) * y + std::cos(angle) * z;
  } else if (kind_ == "bend") {
    // The lateral axis of the bend plane: the longest side other than the long axis.
    int b = (a + 1) % D;
    for (int k = 0; k < D; ++k)
      if (k != a && box_.hi[k] - box_.lo[k] > box_.hi[b] - box_.lo[b]) b = k;
    const double total = t * amount_ * kPi / 180.0;
    if (std::abs(total) < 1e-12 || !(L > 0)) return Y;
    const double R = L / total;  // the centre line keeps its length
    const double phi = u * total, y = X[b] - c[b];
    Y[a] = box_.lo[a] + (R - y) * std::sin(phi);
    Y[b] = c[b] + R - (R - y) * std::cos(phi);
  }
  return Y;
}

// Frames are equally spaced over [0, 1]: time t lies between frames f0 and f1 = f0 + 1,
// a fraction w of the way.
template <int D>
typename Deformation<D>::FrameTime Deformation<D>::frame_time(double t) const {
  const double s = t * (frames_.size() - 1);
  const std::size_t f0 = std::min<std::size_t>(static_cast<std::size_t>(s), frames_.size() - 1);
  return {f0, std::min(f0 + 1, frames_.size() - 1), s - f0};
}

template <int D>
Point<D> Deformation<D>::of_vertex(VId v, const Point<D>& X, double t) const {
  if (frames_.empty() || v < 0 || static_cast<std::size_t>(v) >= rest_points_.size() ||
      X != rest_points_[v])
    return (*this)(X, t);
  const auto [f0, f1, w] = frame_time(t);
  Point<D> Y;
  for (int k = 0; k < D; ++k)
    Y[k] = w == 0 ? frames_[f0][v][k] : (1 - w) * frames_[f0][v][k] + w * frames_[f1][v][k];
  return Y;
}

template <int D>
Point<D> Deformation<D>::keyframe_position(const Point<D>& X, double t) const {
  const auto [f0, f1, w] = frame_time(t);
  // Locate X in the input's material mesh (exact containment), interpolate the frames.
  for (const auto& el : rest_elements_) {
    const double* p[D + 1];
    for (int i = 0; i <= D; ++i) p[i] = rest_points_[el[i]].data();
    double lambda[D + 1];
    if (!barycentric_in<D>(p, X.data(), lambda)) continue;
    Point<D> Y{};
    for (int i = 0; i <= D; ++i)
      for (int k = 0; k < D; ++k)
        Y[k] += lambda[i] * ((1 - w) * frames_[f0][el[i]][k] + w * frames_[f1][el[i]][k]);
    return Y;
  }
  return X;  // outside the input domain: not moved
}

template Box<2> material_box<2>(const Mesh<2>&);
template Box<3> material_box<3>(const Mesh<3>&);
template class Deformation<2>;
template class Deformation<3>;

}  // namespace revmesh
