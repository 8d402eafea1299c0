// The Chebyshev-centre LP on CGAL's exact linear-programming solver: the test oracle for
// the double-precision solver of chebyshev.cpp (one of the few CGAL translation units).
#include <CGAL/Gmpzf.h>
#include <CGAL/QP_functions.h>
#include <CGAL/QP_models.h>

#include <cmath>

#include "predicates/chebyshev.hpp"

namespace revmesh::pred {

template <int D>
ChebyshevResult<D> chebyshev_centre_exact(const std::vector<HalfSpace<D>>& h,
                                          const std::array<double, D>& lo,
                                          const std::array<double, D>& hi) {
  // Variables 0..D-1: the centre; D: the radius (free, as in chebyshev.cpp). CGAL's form
  // is A x (rel) b, minimize c·x. Each half-space becomes  -n·x + |n| r <= -b.
  CGAL::Quadratic_program<double> lp(CGAL::SMALLER, true, 0.0, false, 0.0);
  for (int k = 0; k < D; ++k) {
    lp.set_l(k, true, lo[k]);
    lp.set_u(k, true, hi[k]);
  }
  lp.set_l(D, false, 0.0);
  lp.set_u(D, false, 0.0);
  if (h.empty()) return {};  // r unbounded: no polytope
  for (std::size_t i = 0; i < h.size(); ++i) {
    double norm2 = 0;
    for (int k = 0; k < D; ++k) norm2 += h[i].n[k] * h[i].n[k];
    const double norm = std::sqrt(norm2);
    if (!(norm > 0) || !std::isfinite(norm)) return {};  // a degenerate facet: no ball fits
    const int row = static_cast<int>(i);
    for (int k = 0; k < D; ++k) lp.set_a(k, row, -h[i].n[k]);
    lp.set_a(D, row, norm);
    lp.set_b(row, -h[i].b);
  }
  lp.set_c(D, -1.0);
  const CGAL::Quadratic_program_solution<CGAL::Gmpzf> s =
      CGAL::solve_linear_program(lp, CGAL::Gmpzf());
  ChebyshevResult<D> out;
  if (!s.is_optimal()) return out;
  auto value = s.variable_values_begin();
  for (int k = 0; k < D; ++k, ++value) out.centre[k] = CGAL::to_double(*value);
  out.radius = CGAL::to_double(*value);
  out.found = out.radius > 0;
  return out;
}

template ChebyshevResult<2> chebyshev_centre_exact<2>(const std::vector<HalfSpace<2>>&,
                                                      const std::array<double, 2>&,
                                                      const std::array<double, 2>&);
template ChebyshevResult<3> chebyshev_centre_exact<3>(const std::vector<HalfSpace<3>>&,
                                                      const std::array<double, 3>&,
                                                      const std::array<double, 3>&);

}  // namespace revmesh::pred
