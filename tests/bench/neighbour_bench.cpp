// (c) Candidate-pair search (CellGrid::find_pairs) on the dense packing, per particle.
#include <benchmark/benchmark.h>

#include "dem/neighbour/pair_search.h"
#include "scenes.h"

namespace dem::bench {
namespace {

void BM_find_pairs(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const ParticleStore& particles = cached(n, [n] {
    auto store = std::make_unique<ParticleStore>();
    add_dense_packing(*store, n, 0);
    return store;
  });
  const double skin_m = 0.4 * media_radius_m;  // the Simulation's default skin
  CellGrid grid;
  std::vector<IndexPair> pairs;
  grid.find_pairs(particles, skin_m, pairs);  // sizes the buffers outside the timing
  for (auto _ : state) {
    grid.find_pairs(particles, skin_m, pairs);
    benchmark::DoNotOptimize(pairs.data());
  }
  state.counters["time_per_particle"] = benchmark::Counter(
      static_cast<double>(n), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["pairs_per_particle"] = static_cast<double>(pairs.size()) / static_cast<double>(n);
}

BENCHMARK(BM_find_pairs)->Arg(2000)->Arg(20000)->Arg(200000)->Arg(500000)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace dem::bench
