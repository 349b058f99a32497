// (d) One kick and one drift (the explicit integrators' building blocks), per particle.
#include <benchmark/benchmark.h>

#include "dem/integrate/integrator.h"
#include "scenes.h"

namespace dem::bench {
namespace {

void BM_kick_drift(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  ParticleStore& p = cached(n, [n] {
    auto store = std::make_unique<ParticleStore>();
    add_dense_packing(*store, n, 0);
    for (std::size_t k = 0; k < n; ++k) store->force_N[k] = store->mass_kg[k] * Vec3(0, 0, -9.81);
    return store;
  });
  for (auto _ : state) {
    kick(p, time_step_s);
    drift(p, time_step_s);
    benchmark::ClobberMemory();
  }
  state.counters["time_per_particle"] = benchmark::Counter(
      static_cast<double>(n), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

BENCHMARK(BM_kick_drift)->Arg(20000)->Arg(200000)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace dem::bench
