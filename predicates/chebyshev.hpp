// The Chebyshev centre of a polytope: the centre of its largest inscribed ball (thesis
// section 4.4.2.1). Used to fill a cavity (insertion) and to smooth a vertex in 3D.
//
// The polytope is given by half-spaces n·x >= b (n need not be unit). The centre solves
// the linear program
//     maximize r  subject to  n_i·x - r |n_i| >= b_i,  lo <= x <= hi,  0 <= r
// which CGAL's exact LP solver decides on the given doubles (|n_i| rounded once). The
// result is rounded to doubles; callers judge it with the exact predicates, never with r.
#pragma once

#include <array>
#include <vector>

namespace revmesh::pred {

template <int D>
struct HalfSpace {
  std::array<double, D> n;  // inward normal
  double b;                 // n·x >= b
};

template <int D>
struct ChebyshevResult {
  bool found = false;  // the LP had an optimum with r > 0
  std::array<double, D> centre{};
  double radius = 0;
};

// lo/hi bound the centre (a box around the polytope keeps the LP bounded even for
// half-spaces that do not close it).
template <int D>
ChebyshevResult<D> chebyshev_centre(const std::vector<HalfSpace<D>>& h,
                                    const std::array<double, D>& lo,
                                    const std::array<double, D>& hi);

}  // namespace revmesh::pred
