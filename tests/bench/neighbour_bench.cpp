// (c) Candidate-pair search (CellGrid::find_pairs) on the dense packing, per particle, and on the
// same packing with balls of mixed or spread sizes; and the whole neighbour rebuild
// (NeighbourList::rebuild: the search and the carry-over of the touching pairs' histories), on 1
// and 2 threads.
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>

#include "dem/neighbour/neighbour_list.h"
#include "dem/neighbour/pair_search.h"
#include "scenes.h"

namespace dem::bench {
namespace {

/// Times CellGrid::find_pairs on `particles`, the Simulation's default skin of the media.
void time_find_pairs(benchmark::State& state, const ParticleStore& particles) {
  const double skin_m = 0.4 * media_radius_m;
  CellGrid grid;
  std::vector<IndexPair> pairs;
  grid.find_pairs(particles, skin_m, pairs);  // sizes the buffers outside the timing
  for (auto _ : state) {
    grid.find_pairs(particles, skin_m, pairs);
    benchmark::DoNotOptimize(pairs.data());
  }
  const auto n = static_cast<double>(particles.size());
  state.counters["time_per_particle"] =
      benchmark::Counter(n, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["pairs_per_particle"] = static_cast<double>(pairs.size()) / n;
}

void BM_find_pairs(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  time_find_pairs(state, cached(n, [n] {
                    auto store = std::make_unique<ParticleStore>();
                    add_dense_packing(*store, n, 0);
                    return store;
                  }));
}

BENCHMARK(BM_find_pairs)->Arg(2000)->Arg(20000)->Arg(200000)->Arg(500000)->Unit(benchmark::kMillisecond);

// The same packing of 20,000 balls with every k-th ball's radius multiplied by a ratio (arguments
// k and the ratio; k = 0: none), overlaps and all: a search only.
void BM_find_pairs_mixed_sizes(benchmark::State& state) {
  const auto every = static_cast<std::size_t>(state.range(0));
  const double ratio = static_cast<double>(state.range(1));
  time_find_pairs(state, cached(std::pair(every, ratio), [every, ratio] {
                    auto store = std::make_unique<ParticleStore>();
                    add_dense_packing(*store, 20000, 0);
                    for (std::size_t k = 0; every > 0 && k < store->size(); k += every) store->radius_m[k] *= ratio;
                    return store;
                  }));
}

BENCHMARK(BM_find_pairs_mixed_sizes)
    ->Args({0, 1})
    ->Args({1000, 10})
    ->Args({100, 4})
    ->Args({10, 2})
    ->Args({2, 2})
    ->Unit(benchmark::kMillisecond);

// The same packing with radii spread evenly in log from r / sqrt(q) to r sqrt(q), r the media's
// radius, q the argument: a search only.
void BM_find_pairs_spread_sizes(benchmark::State& state) {
  const double ratio = static_cast<double>(state.range(0));
  time_find_pairs(state, cached(ratio, [ratio] {
                    auto store = std::make_unique<ParticleStore>();
                    add_dense_packing(*store, 20000, 0);
                    std::mt19937_64 rng(7);
                    std::uniform_real_distribution<double> unit(-0.5, 0.5);
                    for (double& r : store->radius_m) r *= std::pow(ratio, unit(rng));
                    return store;
                  }));
}

BENCHMARK(BM_find_pairs_spread_sizes)->Arg(2)->Arg(4)->Arg(8)->Unit(benchmark::kMillisecond);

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
