/// \file
/// The Chebyshev centre of a polytope: the centre of its largest inscribed ball (thesis
/// section 4.4.2.1). Used to fill a cavity (insertion) and to smooth a vertex in 3D.
///
/// The polytope is given by half-spaces n·x >= b (n need not be unit). The centre solves
/// the linear program in the D+1 unknowns (x, r)
///     maximize r  subject to  n_i·x - r |n_i| >= b_i  and  lo <= x <= hi
/// (the box keeps the LP bounded even for half-spaces that do not close it; r is free, so
/// the LP is always feasible, and the polytope has interior exactly when r > 0).
///
/// A centre is a *construction*, not a decision: callers round it to doubles and then judge
/// it with the exact predicates (is every face seen from inside? is every new element
/// positive?), never with r. So chebyshev_centre() solves the LP in double precision
/// (a small simplex method, chebyshev.cpp): solving it exactly would buy nothing, because
/// the exact answer is rounded to the same doubles and judged the same way. The exact LP,
/// on CGAL's solver, stays as the test oracle (chebyshev_centre_exact, chebyshev_exact.cpp).
#pragma once

#include <array>
#include <vector>

namespace revmesh::pred {

/// One closed half-space n·x >= b of R^D, a face of the polytope whose Chebyshev centre is
/// sought.
template <int D>
struct HalfSpace {
  std::array<double, D> n;  ///< inward normal (need not be unit; zero or non-finite: no centre)
  double b;                 ///< n·x >= b
};

/// The answer of the Chebyshev LP: the centre x and radius r of the largest ball in the
/// polytope (within the box), rounded to doubles.
template <int D>
struct ChebyshevResult {
  bool found = false;              ///< the LP's optimum has r > 0: the polytope has interior
  std::array<double, D> centre{};  ///< the Chebyshev centre x (meaningful when found)
  double radius = 0;               ///< the optimal r (may be <= 0 when not found)
};

/// The Chebyshev centre of the polytope {x : n_i·x >= b_i for all i} within the box
/// [lo, hi], solved in double precision (the solver the remesher uses: 3D insertion fills
/// each star from it, 3D smoothing moves a vertex to it). Deterministic: the same input
/// gives the same bits. Not a decision: callers judge the rounded centre with the exact
/// predicates. A half-space with a zero or non-finite normal gives found = false. Never
/// throws for bad input.
template <int D>
ChebyshevResult<D> chebyshev_centre(const std::vector<HalfSpace<D>>& h,
                                    const std::array<double, D>& lo,
                                    const std::array<double, D>& hi);

/// The same LP solved exactly (CGAL's LP solver on the same doubles, |n_i| rounded once
/// in the same way), its answer rounded to doubles. Slow (hundreds of microseconds): only
/// the tests use it, as the oracle the double version is compared with.
template <int D>
ChebyshevResult<D> chebyshev_centre_exact(const std::vector<HalfSpace<D>>& h,
                                          const std::array<double, D>& lo,
                                          const std::array<double, D>& hi);

}  // namespace revmesh::pred
