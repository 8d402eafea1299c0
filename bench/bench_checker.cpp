// Whole-mesh checker throughput on a structured box of Kuhn tetrahedra (both spaces):
// the orientation pass alone (I1 + I2) and the full check (I1–I3), in tetrahedra per
// second, plus building the mesh from a soup. Run: build/bench/bench_checker
#include <benchmark/benchmark.h>

#include "invariants/checker.hpp"
#include "reference/generate/generate.hpp"
#include "reference/io/convert.hpp"

using namespace revmesh;

namespace {
const io::RawMesh& box_soup() {
  // 60 x 60 x 48 cubes x 6 = 1,036,800 tetrahedra.
  static const io::RawMesh raw = [] {
    BoxOptions o;
    o.size = {60, 60, 48};
    o.h = 1;
    return generate_box(o);
  }();
  return raw;
}
const Mesh<3>& box() {
  static const Mesh<3> m = to_mesh<3>(box_soup());
  return m;
}

void BM_FromSoup(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(to_mesh<3>(box_soup()));
  state.SetItemsProcessed(state.iterations() * box_soup().num_cells());
}

void BM_OrientationBothSpaces(benchmark::State& state) {
  const Mesh<3>& m = box();
  CheckOptions opt;
  opt.manifold = false;
  for (auto _ : state) {
    const CheckReport r = check_mesh(m, opt);
    if (r.world.positive != m.num_elements()) state.SkipWithError("wrong count");
  }
  state.SetItemsProcessed(state.iterations() * m.num_elements());
}

void BM_FullCheck(benchmark::State& state) {
  const Mesh<3>& m = box();
  for (auto _ : state) {
    const CheckReport r = check_mesh(m);
    if (!r.ok()) state.SkipWithError("mesh reported invalid");
  }
  state.SetItemsProcessed(state.iterations() * m.num_elements());
}
}  // namespace

BENCHMARK(BM_FromSoup)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OrientationBothSpaces)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FullCheck)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
