// The side-by-side peer of bench/bench_runs.py: CGAL's tetrahedral_isotropic_remeshing
// (Faraj, Thiery, Boubekeur 2016; CGAL's Tetrahedral_remeshing package) on the same mesh,
// for a given number of iterations (default 1) at a uniform target edge length.
//   bench_cgal_peer MESH.mesh TARGET_EDGE_LENGTH [ITERATIONS]
// Prints one line: "read_cpu_s remesh_cpu_s cells_in cells_out". Built only with
// -DREVMESH_BENCH_PEER=ON (scripts/bench_runs.sh), never in the default build.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/File_medit.h>
#include <CGAL/Tetrahedral_remeshing/Remeshing_triangulation_3.h>
#include <CGAL/tetrahedral_remeshing.h>

#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <iostream>

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Triangulation = CGAL::Tetrahedral_remeshing::Remeshing_triangulation_3<K>;

int main(int argc, char** argv) {
  if (argc < 3) {
    std::cerr << "usage: bench_cgal_peer MESH.mesh TARGET_EDGE_LENGTH [ITERATIONS]\n";
    return 2;
  }
  const double target = std::atof(argv[2]);
  const unsigned iterations = argc > 3 ? static_cast<unsigned>(std::atoi(argv[3])) : 1u;
  const std::clock_t t0 = std::clock();
  Triangulation tr;
  std::ifstream in(argv[1]);
  if (!in || !CGAL::IO::read_MEDIT(in, tr)) {
    std::cerr << "bench_cgal_peer: cannot read " << argv[1] << "\n";
    return 2;
  }
  const std::size_t cells_in = tr.number_of_finite_cells();
  const std::clock_t t1 = std::clock();
  CGAL::tetrahedral_isotropic_remeshing(tr, target,
                                        CGAL::parameters::number_of_iterations(iterations));
  const std::clock_t t2 = std::clock();
  std::printf("%.3f %.3f %zu %zu\n", double(t1 - t0) / CLOCKS_PER_SEC,
              double(t2 - t1) / CLOCKS_PER_SEC, cells_in, tr.number_of_finite_cells());
  return 0;
}
