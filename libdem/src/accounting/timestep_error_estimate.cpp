#include "dem/accounting/timestep_error_estimate.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <type_traits>

#include "dem/contact/contact_law_registry.h"
#include "dem/contact/hertz_impact.h"
#include "dem/core/buffer_room.h"
#include "dem/core/error.h"

namespace dem {

namespace {
constexpr double nan = std::numeric_limits<double>::quiet_NaN();

/// The impact alone: two equal spheres head-on with the same m*, R* and law (r = 2 R*, m = 2 m*:
/// the normal problem depends on m*, R* and the law only), touching half-way through the first step.
std::optional<ImpactResponse> replay(const ContactLawSpec& spec, const FastestImpact& f, double dt_s,
                                     Integrator integrator) {
  if (!ContactLawRegistry::global().contains(spec.law)) return std::nullopt;
  Simulation sim({dt_s, integrator, Vec3::Zero(), 0.0});
  const double radius = 2.0 * f.effective_radius_m;
  const double density = 2.0 * f.effective_mass_kg / (4.0 / 3.0 * M_PI * radius * radius * radius);
  const Material a{"a", density, spec.material_a.youngs_modulus_Pa, spec.material_a.poisson_ratio};
  const Material b{"b", density, spec.material_b.youngs_modulus_Pa, spec.material_b.poisson_ratio};
  const int ia = sim.interactions().add_material(a), ib = sim.interactions().add_material(b);
  sim.interactions().set(ia, ib, spec);
  const double v = f.approach_speed_m_per_s, x = radius + 0.25 * v * dt_s;
  sim.particles().add({0, ia, radius, density, {-x, 0, 0}, {0.5 * v, 0, 0}});
  sim.particles().add({1, ib, radius, density, {x, 0, 0}, {-0.5 * v, 0, 0}});
  try {
    return measure_impact(sim, static_cast<std::uint64_t>(std::ceil(50.0 * f.contact_time_s / dt_s)));
  } catch (const SimulationError&) {
    return std::nullopt;  // still touching after 50 t_c: an overdamped contact that never parts
  }
}

double relative_difference(double value, double reference) { return value / reference - 1.0; }
}  // namespace

double TimestepErrorReport::max_force_relative_error() const {
  return at_run_step && converged ? relative_difference(at_run_step->max_normal_force_N, converged->max_normal_force_N)
                                  : nan;
}

double TimestepErrorReport::contact_duration_relative_error() const {
  return at_run_step && converged ? relative_difference(at_run_step->contact_duration_s, converged->contact_duration_s)
                                  : nan;
}

double TimestepErrorReport::restitution_error() const {
  return at_run_step && converged ? at_run_step->restitution - converged->restitution : nan;
}

std::size_t TimestepErrorEstimate::memory_bytes() const {
  return heap_bytes(candidates_) + heap_bytes(group_candidates_);
}

void TimestepErrorEstimate::start_pass(const Simulation& sim, std::size_t groups) {
  pass_step_ = sim.step_count();
  group_candidates_.assign(groups, GroupCandidate{});
}

void TimestepErrorEstimate::observe_group(const Simulation& sim, const ObservedContactGroup& group) {
  // A group holds the contacts of one interaction. Its best in locals, the candidate made once.
  const bool linear = sim.interactions().spec(group.interaction).normal.model == NormalModel::linear;
  using F = ContactField;
  const double *rate = group.contacts[F::overlap_rate_m_per_s], *mass = group.contacts[F::effective_mass_kg],
               *radius = group.contacts[F::effective_radius_m];
  // A receding contact's denominator is 0, so it never wins, with no branch on the approach (half
  // the contacts recede). Only a contact with a smaller key than the run's best so far can change
  // the estimate (observe() takes a group's candidate only then), so the group starts from that
  // best: most groups hold no such contact, and their contacts are only tested in SIMD lanes
  // (started from 1 / 0, every group went through its first contacts in order, and the driver
  // from the reference mill's dense state took 1.03 times as long on one thread and on two;
  // docs/performance-history.md, "Twenty-eighth session").
  Candidate start;
  if (group.interaction < static_cast<int>(candidates_.size()) && candidates_[group.interaction])
    start = *candidates_[group.interaction];
  double best_numerator = start.key_numerator, best_denominator = start.key_denominator;
  std::size_t best = group.size;
  auto find_best = [&](auto linear_law) {
    constexpr bool linear = decltype(linear_law)::value;
    auto numerator = [&](std::size_t k) { return linear ? mass[k] : mass[k] * mass[k]; };
    auto denominator = [&](std::size_t k) {
      return linear ? double(rate[k] > 0.0) : radius[k] * std::max(rate[k], 0.0);  // max: no branch
    };
    auto beats_best = [&](std::size_t k) { return numerator(k) * best_denominator < best_numerator * denominator(k); };
    // A new best is rare after the first few contacts: each run of contacts is first tested
    // against the best at its start, in SIMD lanes, with no dependence from one contact to the
    // next (a running best made the loop wait on each comparison), and only a run that holds a
    // better one is gone through in order, which finds the same contact.
    constexpr std::size_t run = 32;
    for (std::size_t first = 0; first < group.size; first += run) {
      const std::size_t last = std::min(group.size, first + run);
      unsigned any = 0;
      for (std::size_t k = first; k < last; ++k) any |= unsigned(beats_best(k));
      if (!any) continue;
      for (std::size_t k = first; k < last; ++k)
        if (beats_best(k)) {
          best_numerator = numerator(k);
          best_denominator = denominator(k);
          best = k;
        }
    }
  };
  // The law's form chosen once per group: tested per contact, with a bool for `any`, GCC left the
  // runs' test scalar.
  if (linear)
    find_best(std::true_type{});
  else
    find_best(std::false_type{});
  if (best == group.size) return;
  FastestImpact f;
  f.interaction = group.interaction;
  f.kind = contact_kind(sim.particles(), group.refs[best]);
  f.time_s = sim.time_s();  // the pass runs at the force time, before the step's clock moves on
  f.approach_speed_m_per_s = rate[best];
  f.effective_mass_kg = mass[best];
  f.effective_radius_m = radius[best];
  group_candidates_[group.index].candidate = Candidate{best_numerator, best_denominator, f};
}

void TimestepErrorEstimate::observe(const Simulation& sim) {
  if (sim.step_count() == 0) return;
  require_pass_of_last_step(sim, pass_step_, group_candidates_.size(), "TimestepErrorEstimate: the estimate did not see",
                            "; add it to the simulation (Simulation::add_contact_observer) before the first step");
  if (candidates_.size() != sim.interactions().size()) candidates_.resize(sim.interactions().size());
  // The groups' candidates in group order: a candidate replaces only a larger key, so the first
  // smallest in contact order wins, as in one loop, on any number of threads.
  for (const GroupCandidate& g : group_candidates_) {
    if (!g.candidate) continue;
    std::optional<Candidate>& best = candidates_[g.candidate->impact.interaction];
    if (!best || g.candidate->has_smaller_key_than(*best)) best = g.candidate;
  }
}

std::optional<FastestImpact> TimestepErrorEstimate::fastest(const Simulation& sim) const {
  std::optional<FastestImpact> best;
  for (const std::optional<Candidate>& c : candidates_) {
    if (!c) continue;
    FastestImpact f = c->impact;
    const ContactLawSpec& spec = sim.interactions().spec(f.interaction);
    f.effective_modulus_Pa = effective_youngs_modulus_Pa(spec.material_a, spec.material_b);
    f.contact_time_s = spec.normal.model == NormalModel::linear
                           ? M_PI * std::sqrt(f.effective_mass_kg / spec.normal.stiffness_N_per_m)
                           : hertz_impact(f.effective_mass_kg, f.effective_radius_m, f.effective_modulus_Pa,
                                          f.approach_speed_m_per_s)
                                 .duration_s;
    if (!best || f.contact_time_s < best->contact_time_s) best = f;
  }
  return best;
}

std::optional<TimestepErrorReport> TimestepErrorEstimate::report(const Simulation& sim) const {
  const std::optional<FastestImpact> f = fastest(sim);
  if (!f) return std::nullopt;
  TimestepErrorReport r;
  r.time_step_s = sim.settings().time_step_s;
  r.integrator = sim.settings().integrator;
  r.impact = *f;
  r.steps_per_contact = f->contact_time_s / r.time_step_s;
  const ContactLawSpec& spec = sim.interactions().spec(f->interaction);
  r.at_run_step = replay(spec, *f, r.time_step_s, r.integrator);
  r.converged = replay(spec, *f, f->contact_time_s / TimestepErrorReport::converged_steps_per_contact,
                       Integrator::velocity_verlet);
  return r;
}

}  // namespace dem
