// The third CGAL translation unit (besides predicates/): Delaunay triangulations for the
// mesh generators (library revmesh_generators, kept apart so that the remesher's own
// libraries do not pay for CGAL's triangulation headers).
#include "reference/generate/delaunay.hpp"

#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>

#include "predicates/predicates.hpp"

namespace revmesh {

namespace {
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb2 = CGAL::Triangulation_vertex_base_with_info_2<int, K>;
using Dt2 = CGAL::Delaunay_triangulation_2<K, CGAL::Triangulation_data_structure_2<Vb2>>;
using Vb3 = CGAL::Triangulation_vertex_base_with_info_3<int, K>;
using Dt3 = CGAL::Delaunay_triangulation_3<K, CGAL::Triangulation_data_structure_3<Vb3>>;
}  // namespace

std::vector<std::array<int, 3>> delaunay_2d(const std::vector<std::array<double, 2>>& points) {
  std::vector<std::pair<K::Point_2, int>> input;
  for (std::size_t i = 0; i < points.size(); ++i)
    input.emplace_back(K::Point_2(points[i][0], points[i][1]), static_cast<int>(i));
  Dt2 dt(input.begin(), input.end());
  std::vector<std::array<int, 3>> out;
  if (dt.dimension() < 2) return out;
  for (auto f = dt.finite_faces_begin(); f != dt.finite_faces_end(); ++f) {
    std::array<int, 3> t{f->vertex(0)->info(), f->vertex(1)->info(), f->vertex(2)->info()};
    if (pred::orient2d(points[t[0]].data(), points[t[1]].data(), points[t[2]].data()) < 0)
      std::swap(t[1], t[2]);
    out.push_back(t);
  }
  return out;
}

std::vector<std::array<int, 4>> delaunay_3d(const std::vector<std::array<double, 3>>& points) {
  std::vector<std::pair<K::Point_3, int>> input;
  for (std::size_t i = 0; i < points.size(); ++i)
    input.emplace_back(K::Point_3(points[i][0], points[i][1], points[i][2]), static_cast<int>(i));
  Dt3 dt(input.begin(), input.end());
  std::vector<std::array<int, 4>> out;
  if (dt.dimension() < 3) return out;
  for (auto c = dt.finite_cells_begin(); c != dt.finite_cells_end(); ++c) {
    std::array<int, 4> t{c->vertex(0)->info(), c->vertex(1)->info(), c->vertex(2)->info(),
                         c->vertex(3)->info()};
    if (pred::orient3d(points[t[0]].data(), points[t[1]].data(), points[t[2]].data(),
                       points[t[3]].data()) < 0)
      std::swap(t[2], t[3]);
    out.push_back(t);
  }
  return out;
}

}  // namespace revmesh
