// Random valid meshes (mesh_generators.hpp).
#include "reference/generate/mesh_generators.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>

#include "invariants/checker.hpp"
#include "reference/generate/delaunay.hpp"
#include "reference/generate/generate.hpp"
#include "reference/io/convert.hpp"

namespace revmesh::gen {

namespace {

// splitmix64: a small, fully specified generator, so that a seed gives the same mesh on
// every machine and standard library (std::uniform_real_distribution is not specified).
struct Random {
  std::uint64_t state;
  std::uint64_t next() {
    std::uint64_t z = (state += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
  }
  double unit() { return static_cast<double>(next() >> 11) * 0x1p-53; }  // [0, 1)
  std::uint64_t below(std::uint64_t n) { return next() % n; }
};

void check_dim(int dim) {
  if (dim != 2 && dim != 3) throw std::invalid_argument("dim must be 2 or 3");
}

// The integer points on the circle x^2 + y^2 = r2 / the sphere x^2 + y^2 + z^2 = r2, in
// lexicographic order.
std::vector<double> lattice_sphere(int dim, int r2) {
  std::vector<double> out;
  const int r = static_cast<int>(std::sqrt(static_cast<double>(r2)));
  for (int x = -r; x <= r; ++x)
    for (int y = -r; y <= r; ++y) {
      if (dim == 2) {
        if (x * x + y * y == r2) out.insert(out.end(), {double(x), double(y)});
        continue;
      }
      for (int z = -r; z <= r; ++z)
        if (x * x + y * y + z * z == r2) out.insert(out.end(), {double(x), double(y), double(z)});
    }
  return out;
}

// The circle x^2 + y^2 = 1105 (32 lattice points) and the sphere x^2 + y^2 + z^2 = 81
// (102 lattice points): many integer points exactly on one circle / sphere.
std::vector<double> sphere_points(int dim) {
  return lattice_sphere(dim, dim == 2 ? 1105 : 81);
}

// The fixed points of a configuration: the corners (except for cospherical) and the
// near-degenerate points.
std::vector<double> configuration(const std::string& kind, int dim, double eps) {
  std::vector<double> p;
  if (kind != "cospherical")
    for (int c = 0; c < (1 << dim); ++c)
      for (int k = 0; k < dim; ++k) p.push_back((c >> k) & 1);
  auto add = [&](std::initializer_list<double> x) { p.insert(p.end(), x); };
  if (kind == "sliver") {
    if (dim != 3) throw std::invalid_argument("a sliver is a 3D configuration");
    // Four points on the circle of radius 1/4 about (1/2, 1/2, 1/2) in the plane z = 1/2,
    // lifted alternately by +eps and -eps: their tetrahedron has volume ~eps / 24, and its
    // circumsphere, the sphere of the circle, holds no other point.
    add({0.75, 0.5, 0.5 + eps});
    add({0.25, 0.5, 0.5 + eps});
    add({0.5, 0.75, 0.5 - eps});
    add({0.5, 0.25, 0.5 - eps});
  } else if (kind == "cap") {
    // Just inside the middle of the bottom edge / face: the boundary element on it is
    // almost flat.
    if (dim == 2)
      add({0.5, eps});
    else
      add({0.5, 0.5, eps});
  } else if (kind == "needle") {
    if (dim == 2) {
      add({0.375, 0.4375});
      add({0.375 + eps, 0.4375});
    } else {
      add({0.375, 0.4375, 0.5625});
      add({0.375 + eps, 0.4375, 0.5625});
    }
  } else if (kind == "cospherical") {
    for (int k = 0; k < dim; ++k) p.push_back(0);  // the centre
  }
  return p;
}

void check_kind(const std::string& kind) {
  const auto& kinds = mesh_kinds();
  if (std::find(kinds.begin(), kinds.end(), kind) == kinds.end()) {
    std::string all;
    for (const auto& k : kinds) all += (all.empty() ? "" : ", ") + k;
    throw std::invalid_argument("unknown mesh kind '" + kind + "' (" + all + ")");
  }
}

void check_eps(double eps) {
  if (!(eps > 0 && eps <= 0.125)) throw std::invalid_argument("eps must be in (0, 1/8]");
}

// A generated mesh must be valid: anything else is a bug here.
io::RawMesh checked(io::RawMesh raw, const std::string& kind) {
  const bool ok =
      raw.dim == 2 ? check_mesh(to_mesh<2>(raw)).ok() : check_mesh(to_mesh<3>(raw)).ok();
  if (!ok) throw std::logic_error("revmesh generated an invalid '" + kind + "' mesh (a bug)");
  return raw;
}

}  // namespace

const std::vector<std::string>& mesh_kinds() {
  static const std::vector<std::string> kinds = {"grid",   "delaunay", "snapped", "cospherical",
                                                 "sliver", "cap",      "needle"};
  return kinds;
}

io::RawMesh delaunay_mesh(int dim, const std::vector<double>& points) {
  check_dim(dim);
  if (points.size() % dim) throw std::invalid_argument("points: a partial point");
  for (double x : points)
    if (!std::isfinite(x)) throw std::invalid_argument("points: a coordinate is not finite");
  // Repeated points once, in first-seen order.
  std::vector<double> unique;
  std::map<std::vector<double>, int> seen;
  for (std::size_t i = 0; i < points.size(); i += dim) {
    std::vector<double> p(points.begin() + i, points.begin() + i + dim);
    for (double& x : p) x = x == 0 ? 0.0 : x;  // -0 is 0
    if (seen.emplace(p, static_cast<int>(seen.size())).second)
      unique.insert(unique.end(), p.begin(), p.end());
  }
  io::RawMesh raw;
  raw.dim = dim;
  raw.world = unique;
  if (dim == 2) {
    std::vector<std::array<double, 2>> pts(unique.size() / 2);
    for (std::size_t i = 0; i < pts.size(); ++i) pts[i] = {unique[2 * i], unique[2 * i + 1]};
    for (const auto& t : delaunay_2d(pts)) raw.cells.insert(raw.cells.end(), t.begin(), t.end());
  } else {
    std::vector<std::array<double, 3>> pts(unique.size() / 3);
    for (std::size_t i = 0; i < pts.size(); ++i)
      pts[i] = {unique[3 * i], unique[3 * i + 1], unique[3 * i + 2]};
    for (const auto& t : delaunay_3d(pts)) raw.cells.insert(raw.cells.end(), t.begin(), t.end());
  }
  if (raw.cells.empty())
    throw std::invalid_argument(std::string("the points do not span the ") +
                                (dim == 2 ? "plane" : "space"));
  return raw;
}

io::RawMesh generate_mesh_from(const std::string& kind, int dim, const std::vector<double>& points,
                               double eps) {
  check_kind(kind);
  check_dim(dim);
  check_eps(eps);
  if (kind == "grid") throw std::invalid_argument("a grid has no extra points: use generate_mesh");
  std::vector<double> all = configuration(kind, dim, eps);
  if (kind == "cospherical") {
    // Each value picks one lattice point of the circle / sphere and its antipode (which
    // has the mirrored index: negation reverses the lexicographic order of a set that is
    // symmetric about 0), so that the centre is inside.
    const std::vector<double> sphere = sphere_points(dim);
    const std::size_t count = sphere.size() / dim;
    for (double x : points) {
      if (!std::isfinite(x) || x < 0) throw std::invalid_argument("points: an index must be >= 0");
      const auto k = static_cast<std::size_t>(std::fmod(std::floor(x), double(count)));
      for (std::size_t j : {k, count - 1 - k})
        all.insert(all.end(), sphere.begin() + j * dim, sphere.begin() + (j + 1) * dim);
    }
  } else {
    if (points.size() % dim) throw std::invalid_argument("points: a partial point");
    for (std::size_t i = 0; i < points.size(); i += dim) {
      // A point inside the sliver's circumsphere (radius ~1/4 about the centre) would
      // make it non-Delaunay: such points are left out.
      if (kind == "sliver" &&
          std::hypot(points[i] - 0.5, points[i + 1] - 0.5, points[i + 2] - 0.5) < 0.3)
        continue;
      all.insert(all.end(), points.begin() + i, points.begin() + i + dim);
    }
  }
  if (kind == "cospherical") {
    // Picks that all lie in one line / plane through the centre span nothing: add the
    // lattice points in order (with antipodes) until they do.
    const std::vector<double> sphere = sphere_points(dim);
    const std::size_t count = sphere.size() / dim;
    for (std::size_t k = 0;; ++k) {
      try {
        return checked(delaunay_mesh(dim, all), kind);
      } catch (const std::invalid_argument&) {
        if (k == count) throw;
      }
      for (std::size_t j : {k, count - 1 - k})
        all.insert(all.end(), sphere.begin() + j * dim, sphere.begin() + (j + 1) * dim);
    }
  }
  return checked(delaunay_mesh(dim, all), kind);
}

io::RawMesh generate_mesh(const MeshSpec& s) {
  check_kind(s.kind);
  check_dim(s.dim);
  check_eps(s.eps);
  if (s.n < 0) throw std::invalid_argument("n must be >= 0");
  if (s.lattice < 1) throw std::invalid_argument("lattice must be >= 1");
  if (s.kind == "grid") {
    if (s.n < 1 || s.n > (s.dim == 2 ? 1000 : 100))
      throw std::invalid_argument("grid: n must be in [1, 1000] (2D) or [1, 100] (3D)");
    if (s.dim == 2) {
      RectOptions o;
      o.size = {1.0, 1.0};
      o.h = 1.0 / s.n;
      return checked(generate_rect(o), s.kind);
    }
    BoxOptions o;
    o.size = {1.0, 1.0, 1.0};
    o.h = 1.0 / s.n;
    return checked(generate_box(o), s.kind);
  }
  if (s.n > 100000) throw std::invalid_argument("n must be at most 100000");
  Random rng{s.seed};
  std::vector<double> points;
  if (s.kind == "cospherical") {
    // n lattice points of the circle / sphere, each with its antipode (at least dim of
    // them, so that they span).
    const std::size_t count = sphere_points(s.dim).size() / s.dim;
    std::vector<std::size_t> order(count);
    for (std::size_t i = 0; i < count; ++i) order[i] = i;
    for (std::size_t i = count; i > 1; --i) std::swap(order[i - 1], order[rng.below(i)]);
    const std::size_t take = std::min(count, std::max<std::size_t>(s.n, s.dim));
    for (std::size_t i = 0; i < take; ++i) points.push_back(static_cast<double>(order[i]));
    return generate_mesh_from(s.kind, s.dim, points, s.eps);
  }
  for (int i = 0; i < s.n; ++i)
    for (int k = 0; k < s.dim; ++k) {
      double x = rng.unit();
      if (s.kind == "snapped") x = std::round(x * s.lattice) / s.lattice;
      points.push_back(x);
    }
  return generate_mesh_from(s.kind, s.dim, points, s.eps);
}

}  // namespace revmesh::gen
