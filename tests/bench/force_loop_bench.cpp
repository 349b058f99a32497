// (a) The force loop per contact law on the dense packing, and (b) a user-defined law against the
// built-in law with the same arithmetic. Two views: the law's own pass over a batch of the
// packing's contacts, and a whole Simulation::step() (gather, law, scatter, kick, drift) without
// contact records, and with them for one law; and (c) the step against the number of balls at the
// same packing structure.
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

/// Times Simulation::step() of s. Every step starts from the same state, so the packing neither
/// relaxes nor triggers a neighbour rebuild; the restore is not timed.
void time_steps(benchmark::State& state, PackedScene& s) {
  for (auto _ : state) {
    s.sim->step();
    state.PauseTiming();
    s.restore();
    state.ResumeTiming();
  }
  set_per_contact_counters(state, s.sim->contact_totals().pair_contacts);
}

void BM_step(benchmark::State& state, LawCase law_case) { time_steps(state, scene(law_case)); }

/// BM_step of the study's law keeping every contact's record, as a run that reads them does
/// (the driver's energy ledger): what the records cost.
void BM_step_contact_records(benchmark::State& state) {
  PackedScene& s = cached(force_loop_particles, [] {
    auto made = std::make_unique<PackedScene>(force_loop_particles, LawCase::hertz_ratio);
    made->sim->set_keep_contact_records(true);
    return made;
  });
  time_steps(state, s);
}

/// The step of the study's law on packings of 2,000 to 500,000 balls (first argument), on 1 or 2
/// threads (second): the same structure (contacts per ball) at every size, so that the cost per
/// particle-step shows what the size alone does. Run with --benchmark_enable_random_interleaving
/// to compare the thread counts side by side.
void BM_step_size(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  PackedScene& s = cached(n, [n] { return std::make_unique<PackedScene>(n, LawCase::hertz_ratio); });
  s.sim->set_thread_count(static_cast<int>(state.range(1)));
  time_steps(state, s);
  state.counters["time_per_particle"] = benchmark::Counter(
      static_cast<double>(n), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["contacts_per_particle"] =
      static_cast<double>(s.sim->contact_totals().pair_contacts) / static_cast<double>(n);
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
BENCHMARK(BM_step_contact_records)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_step_size)
    ->ArgsProduct({{2000, 6000, 20000, 60000, 200000, 500000}, {1, 2}})
    ->UseRealTime()  // two threads: the main thread's CPU time is not the step's
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace dem::bench
