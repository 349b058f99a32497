#include "dem/accounting/timestep_error_estimate.h"

#include <cmath>
#include <limits>

#include "dem/contact/contact_law_registry.h"
#include "dem/contact/hertz_impact.h"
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

void TimestepErrorEstimate::observe(const Simulation& sim) {
  const InteractionTable& table = sim.interactions();
  const std::size_t interactions = table.size();
  if (candidates_.size() != interactions) candidates_.resize(interactions);
  const ParticleStore& p = sim.particles();
  // Each contact group's best candidate on the step's threads, then the groups' in group order:
  // a candidate replaces only a larger key, so the first smallest in contact order wins, as in
  // one loop, on any number of threads.
  const std::size_t groups = sim.contact_group_count();
  group_candidates_.assign(groups, std::nullopt);
  sim.for_each_contact_group_on_threads([&](std::size_t g) {
    // A group holds the contacts of one interaction. Its best in locals, the candidate made once.
    const int interaction = sim.contact_group_interaction(g);
    const bool linear = table.spec(interaction).normal.model == NormalModel::linear;
    double best_key = std::numeric_limits<double>::infinity();
    ContactRef best_ref{};
    double best_speed = 0.0, best_mass = 0.0, best_radius = 0.0;
    sim.for_each_contact_in_group(g, [&](const ContactRef& ref, const ContactKinematics& k, const ContactResult&) {
      const double v = k.overlap_rate_m_per_s;
      if (!(v > 0.0)) return;
      const double m = k.effective_mass_kg;
      const double key = linear ? m : m * m / (k.effective_radius_m * v);
      if (!(key < best_key)) return;
      best_key = key;
      best_ref = ref;
      best_speed = v;
      best_mass = m;
      best_radius = k.effective_radius_m;
    });
    if (best_key == std::numeric_limits<double>::infinity()) return;
    FastestImpact f;
    f.interaction = interaction;
    f.kind = contact_kind(p, best_ref);
    f.time_s = sim.force_time_s();
    f.approach_speed_m_per_s = best_speed;
    f.effective_mass_kg = best_mass;
    f.effective_radius_m = best_radius;
    group_candidates_[g] = Candidate{best_key, f};
  });
  for (const std::optional<Candidate>& c : group_candidates_) {
    if (!c) continue;
    std::optional<Candidate>& best = candidates_[c->impact.interaction];
    if (!best || c->key < best->key) best = c;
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
