// (e) The particle store's reorder (the spatial sort at a neighbour rebuild), per particle: the
// packing, in lattice order, put into cell order and back. Like a sort between rebuilds, that
// moves most particles a short way.
#include <benchmark/benchmark.h>

#include "dem/neighbour/pair_search.h"
#include "scenes.h"

namespace dem::bench {
namespace {

void BM_reorder(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  ParticleStore store;
  add_dense_packing(store, n, 0);
  CellGrid grid;
  std::vector<std::uint32_t> to_cells, back(n);
  grid.cell_order(store, 0.4 * media_radius_m, to_cells);
  for (std::uint32_t k = 0; k < n; ++k) back[to_cells[k]] = k;
  for (auto _ : state) {
    store.reorder(to_cells);
    store.reorder(back);
    benchmark::DoNotOptimize(store.position_m.data());
  }
  state.counters["time_per_particle"] = benchmark::Counter(
      2.0 * static_cast<double>(n), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

BENCHMARK(BM_reorder)->Arg(20000)->Arg(500000)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace dem::bench
