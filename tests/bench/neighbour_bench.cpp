// (c) Candidate-pair search (CellGrid::find_pairs) on the dense packing, per particle; and the
// whole neighbour rebuild (NeighbourList::rebuild: the search and the carry-over of the touching
// pairs' histories), on 1 and 2 threads.
#include <benchmark/benchmark.h>

#include "dem/neighbour/neighbour_list.h"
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

void BM_rebuild(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const int threads = static_cast<int>(state.range(1));
  const ParticleStore& particles = cached(n, [n] {
    auto store = std::make_unique<ParticleStore>();
    add_dense_packing(*store, n, 0);
    return store;
  });
  NeighbourList list(0.4 * media_radius_m);
  const std::vector<std::unique_ptr<Wall>> no_walls;
  list.rebuild(particles, no_walls, 0.0, threads);
  // The overlapping candidates touch, as a force pass would mark them; each rebuild carries them.
  std::size_t touching = 0;
  for (std::size_t u = 0; u < list.pairs().size(); ++u) {
    const PairCandidate c = list.pairs()[u];
    const double reach = particles.radius_m[c.i] + particles.radius_m[c.j];
    if ((particles.position_m[c.i] - particles.position_m[c.j]).squaredNorm() >= reach * reach) continue;
    list.pair_histories().set(static_cast<std::uint32_t>(u), ContactHistory{});
    ++touching;
  }
  for (auto _ : state) {
    list.rebuild(particles, no_walls, 0.0, threads);
    benchmark::DoNotOptimize(list.pairs().data());
  }
  state.counters["touching_per_particle"] = static_cast<double>(touching) / static_cast<double>(n);
  state.counters["candidates_per_particle"] = static_cast<double>(list.pairs().size()) / static_cast<double>(n);
}

BENCHMARK(BM_rebuild)
    ->ArgsProduct({{20000, 200000}, {1, 2}})
    ->UseRealTime()  // two threads: the main thread's CPU time is not the rebuild's
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace dem::bench
