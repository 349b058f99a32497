// (a) The force loop per contact law on the dense packing, and (b) a user-defined law against the
// built-in law with the same arithmetic. Two views: the law's own pass over a batch of the
// packing's contacts, and a whole Simulation::step() (gather, law, scatter, kick, drift).
#include <benchmark/benchmark.h>

#include "scenes.h"

namespace dem::bench {
namespace {

PackedScene& scene(LawCase law) {
  return cached(law, [law] { return std::make_unique<PackedScene>(force_loop_particles, law); });
}

void set_per_contact_counters(benchmark::State& state, std::size_t contacts) {
  state.counters["contacts"] = static_cast<double>(contacts);
  state.counters["time_per_contact"] = benchmark::Counter(
      static_cast<double>(contacts), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

void BM_contact_law(benchmark::State& state, LawCase law_case) {
  const ContactLaw& law = scene(law_case).sim->interactions().law(0);
  ContactBatch& batch = scene(law_case).contacts;
  law.evaluate(batch);  // sizes the results outside the timing
  if (law_case == LawCase::user_linear) {
    // Same arithmetic as the built-in linear law: the results must agree bit for bit.
    ContactBatch reference = batch;
    scene(LawCase::linear_none).sim->interactions().law(0).evaluate(reference);
    for (std::size_t k = 0; k < batch.size(); ++k)
      if (batch.result(k).normal_force_N != reference.result(k).normal_force_N ||
          batch.result(k).normal_damping_power_W != reference.result(k).normal_damping_power_W ||
          batch.result(k).elastic_energy_J != reference.result(k).elastic_energy_J) {
        state.SkipWithError("user_linear differs from the built-in linear law");
        return;
      }
  }
  for (auto _ : state) {
    law.evaluate(batch);
    benchmark::DoNotOptimize(batch[ContactField::normal_force_N]);
    benchmark::ClobberMemory();
  }
  set_per_contact_counters(state, batch.size());
  // The kinematics stay frozen, so tangential springs grow until their contact slides.
  std::size_t sliding = 0;
  for (std::size_t k = 0; k < batch.size(); ++k) sliding += batch.result(k).sliding;
  state.counters["sliding_fraction"] = static_cast<double>(sliding) / static_cast<double>(batch.size());
}

void BM_step(benchmark::State& state, LawCase law_case) {
  PackedScene& s = scene(law_case);
  // Every step starts from the same state, so the packing neither relaxes nor triggers a
  // neighbour rebuild; the restore is not timed.
  for (auto _ : state) {
    s.sim->step();
    state.PauseTiming();
    s.restore();
    state.ResumeTiming();
  }
  set_per_contact_counters(state, s.sim->contact_totals().pair_contacts);
}

BENCHMARK_CAPTURE(BM_contact_law, hertz_ratio, LawCase::hertz_ratio);
BENCHMARK_CAPTURE(BM_contact_law, hertz_frictionless, LawCase::hertz_frictionless);
BENCHMARK_CAPTURE(BM_contact_law, hertz_mindlin, LawCase::hertz_mindlin);
BENCHMARK_CAPTURE(BM_contact_law, linear_none, LawCase::linear_none);
BENCHMARK_CAPTURE(BM_contact_law, user_linear, LawCase::user_linear);
BENCHMARK_CAPTURE(BM_step, hertz_ratio, LawCase::hertz_ratio)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_step, hertz_frictionless, LawCase::hertz_frictionless)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_step, hertz_mindlin, LawCase::hertz_mindlin)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_step, linear_none, LawCase::linear_none)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_step, user_linear, LawCase::user_linear)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace dem::bench
