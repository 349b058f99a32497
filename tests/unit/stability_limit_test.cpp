// The measured stability limit: the edge of the criterion, against the closed forms it should
// follow (forward Euler's energy gain on an undamped spring, the damped oscillator's eigenvalue
// bound, Hertz's self-similarity in E*), and a step that tunnels is never stable.
#include <catch2/catch.hpp>

#include "dem/simulation/stability.h"
#include "support/scenes.h"

using namespace dem;

namespace {
constexpr double radius = 1.5e-3;

struct Pair {
  std::unique_ptr<Simulation> sim;
  ImpactCase impact;
  StabilityEstimates estimates;
};

/// Two alumina balls head-on at `speed`, with the law and integrator; the check's one case.
Pair head_on(const ContactLawSpec& law, Integrator integrator, double speed, Material mat = test::alumina_study()) {
  Pair p;
  p.sim = test::one_material({1e-6, integrator, Vec3::Zero(), 0.0}, law, mat);
  test::add_head_on_pair(*p.sim, radius, speed, 1e-6);
  const auto cases = impact_cases(*p.sim, speed_bounds(*p.sim, 0.0));
  REQUIRE(cases.size() == 1);
  p.impact = cases[0];
  p.estimates = estimate(p.impact, p.sim->interactions(), integrator);
  return p;
}

double limit(const Pair& p, Integrator integrator) {
  return measured_stability_limit_s(p.impact, p.sim->interactions(), integrator, {});
}

ContactLawSpec linear_law(double restitution) {
  ContactLawSpec law;
  law.normal.model = NormalModel::linear;
  law.normal.stiffness_N_per_m = 3e5;
  if (restitution < 1.0) {
    law.damping.rule = DampingRule::restitution;
    law.damping.restitution = restitution;
  }
  return law;
}
}  // namespace

TEST_CASE("Stability limit: forward Euler on an undamped spring stops at its 5% energy gain", "[stability]") {
  // |lambda|^2 = 1 + (omega dt)^2 per step over pi / (omega dt) steps: e^2 = exp(pi omega dt), so
  // the 5% tolerance is reached at omega dt = ln(1.05) / pi.
  const Pair p = head_on(linear_law(1.0), Integrator::forward_euler, 2.0);
  const double dt = limit(p, Integrator::forward_euler);
  CHECK(dt / p.estimates.oscillator_time_s == Approx(std::log(1.05) / M_PI).epsilon(0.05));
  const ImpactOutcome at = stability_impact(p.impact, p.sim->interactions(), Integrator::forward_euler, dt);
  CHECK(at.stable({}));
  CHECK(at.normal_energy_ratio == Approx(1.05).margin(0.005));  // the edge is the energy criterion
  CHECK_FALSE(stability_impact(p.impact, p.sim->interactions(), Integrator::forward_euler, 2.0 * dt).stable({}));
  // The same holds for Hertz: gaining energy at every dt, it has the same kind of limit.
  const Pair h = head_on(ContactLawSpec{}, Integrator::forward_euler, 2.0);
  CHECK(limit(h, Integrator::forward_euler) / h.estimates.oscillator_time_s < 0.03);
}

TEST_CASE("Stability limit: a damped linear spring under forward Euler follows the eigenvalue bound 2 zeta",
          "[stability]") {
  for (double e : {0.1, 0.5}) {
    const Pair p = head_on(linear_law(e), Integrator::forward_euler, 2.0);
    INFO("restitution " << e << ", zeta " << p.estimates.damping_ratio);
    CHECK(limit(p, Integrator::forward_euler) == Approx(p.estimates.oscillator_limit_s).epsilon(0.1));
  }
}

TEST_CASE("Stability limit: the study's critically damped Hertz law under velocity Verlet is the oscillator bound",
          "[stability]") {
  ContactLawSpec study;
  study.normal.incremental = true;
  study.damping.rule = DampingRule::study;
  const Pair p = head_on(study, Integrator::velocity_verlet, 2.0);
  REQUIRE(p.estimates.damping_ratio == Approx(1.0));
  // 2 (sqrt(2) - 1) sqrt(m*/k_max): the Hertz stiffness peaks where the dashpot matters most.
  CHECK(limit(p, Integrator::velocity_verlet) == Approx(p.estimates.oscillator_limit_s).epsilon(0.05));
}

TEST_CASE("Stability limit: Hertz limits scale as E*^(-2/5) at a given speed", "[stability]") {
  // In units of delta_max and delta_max / v the Hertz impact is the same for every E*, and
  // omega_max ~ E*^(2/5): the limit moves by 8^0.4 when E grows 8 times.
  ContactLawSpec study;
  study.normal.incremental = true;
  study.damping.rule = DampingRule::study;
  Material soft = test::alumina_study(), stiff = soft;
  stiff.youngs_modulus_Pa *= 8.0;
  const Pair a = head_on(study, Integrator::forward_euler, 2.0, soft);
  const Pair b = head_on(study, Integrator::forward_euler, 2.0, stiff);
  CHECK(limit(a, Integrator::forward_euler) / limit(b, Integrator::forward_euler) ==
        Approx(std::pow(8.0, 0.4)).epsilon(0.03));
}

TEST_CASE("Stability limit: a step that carries a ball through its partner is never stable", "[stability]") {
  const double speed = 50.0;
  const Pair p = head_on(ContactLawSpec{}, Integrator::velocity_verlet, speed);
  // Far beyond 2R per step at 50 m/s: the balls never see each other.
  const ImpactOutcome o = stability_impact(p.impact, p.sim->interactions(), Integrator::velocity_verlet, 4.0 * radius / speed);
  CHECK_FALSE(o.stable({}));
  CHECK(std::isinf(o.max_overlap_fraction));
  // And the limit keeps the overlap of a resolved impact, under 30% of the radius at 50 m/s.
  const double dt = limit(p, Integrator::velocity_verlet);
  const ImpactOutcome at = stability_impact(p.impact, p.sim->interactions(), Integrator::velocity_verlet, dt);
  CHECK(at.max_overlap_fraction < 0.3);
  CHECK(at.max_overlap_fraction > 0.5 * p.estimates.max_overlap_m / radius);
}
