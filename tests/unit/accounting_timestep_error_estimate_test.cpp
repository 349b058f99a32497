// The per-run time-step error estimate: it finds the impact with the shortest contact time and
// replays it alone. The replay is two equal spheres with the impact's m*, R* and law, so for a
// sphere on a wall it must give exactly what that wall impact gives when run directly
// (measure_impact), and its converged run must agree with the Hertz closed form.
#include <catch2/catch.hpp>
#include <limits>
#include <optional>

#include "dem/accounting/impact_response.h"
#include "dem/accounting/timestep_error_estimate.h"
#include "dem/contact/hertz_impact.h"
#include "dem/core/error.h"
#include "support/scenes.h"

using namespace dem;

namespace {
constexpr double radius = 1.5e-3;

std::unique_ptr<Simulation> ball_on_floor(double speed, double dt, Integrator integrator, const ContactLawSpec& law) {
  auto sim = test::one_material({dt, integrator, Vec3::Zero(), 0.0}, law);
  test::add_floor(*sim);
  test::add_ball_above_floor(*sim, radius, 0.5 * speed * dt, {0, 0, -speed});  // touches mid-step
  return sim;
}
}  // namespace

TEST_CASE("Parabolic peak: exact on a parabola, the end sample at an end", "[accounting][impact]") {
  const std::vector<double> y{1.0 - 1.7 * 1.7, 1.0 - 0.7 * 0.7, 1.0 - 0.3 * 0.3, 1.0 - 1.3 * 1.3};  // 1 - (x - 1.7)^2
  CHECK(parabolic_peak(y) == Approx(1.0).epsilon(1e-12));
  CHECK(parabolic_peak(std::vector<double>{3.0, 2.0, 1.0}) == 3.0);
}

TEST_CASE("Impact response: a sphere on a wall against the Hertz closed form", "[accounting][impact]") {
  const Material mat = test::alumina_study();
  const double speed = 1.0, mass = test::sphere_mass_kg(mat, radius);
  const HertzImpact ref = hertz_impact(mass, radius, effective_youngs_modulus_Pa(mat, mat), speed);
  auto sim = ball_on_floor(speed, ref.duration_s / 400, Integrator::velocity_verlet, ContactLawSpec{});
  const ImpactResponse r = measure_impact(*sim, 2000);
  CHECK(r.start.approach_speed_m_per_s == Approx(speed));
  CHECK(r.start.effective_mass_kg == Approx(mass));
  CHECK(r.max_normal_force_N == Approx(ref.max_force_N).epsilon(1e-3));
  CHECK(r.max_overlap_m == Approx(ref.max_overlap_m).epsilon(1e-3));
  CHECK(r.contact_duration_s == Approx(ref.duration_s).epsilon(1e-3));
  CHECK(r.restitution == Approx(1.0).epsilon(1e-3));
  CHECK(r.rebound_spin_rad_per_s == 0.0);
}

TEST_CASE("Time-step estimate: the fastest impact and its replay match the impact run directly",
          "[accounting][timestep_error]") {
  const Material mat = test::alumina_study();
  const double speed = 1.0, mass = test::sphere_mass_kg(mat, radius);
  const HertzImpact ref = hertz_impact(mass, radius, effective_youngs_modulus_Pa(mat, mat), speed);
  ContactLawSpec law;
  SECTION("elastic Hertz") {}
  SECTION("the study's damping") {
    law.normal.incremental = true;
    law.damping.rule = DampingRule::study;
  }
  for (Integrator integrator : {Integrator::forward_euler, Integrator::velocity_verlet}) {
    const double dt = ref.duration_s / 20;
    auto observed = ball_on_floor(speed, dt, integrator, law);
    TimestepErrorEstimate estimate;
    observed->add_contact_observer(estimate);
    for (int s = 0; s < 200; ++s) {
      observed->step();
      estimate.observe(*observed);
    }
    const auto report = estimate.report(*observed);
    REQUIRE(report);
    INFO(to_string(integrator) << ": approach " << report->impact.approach_speed_m_per_s << " t_c "
                               << report->impact.contact_time_s << " steps/contact " << report->steps_per_contact);
    // The first force evaluation in contact sees the velocity before any contact force acted.
    CHECK(report->impact.approach_speed_m_per_s == Approx(speed).epsilon(1e-12));
    CHECK(report->impact.kind == ContactKind::ball_wall);
    CHECK(report->impact.effective_mass_kg == Approx(mass));
    CHECK(report->impact.effective_radius_m == Approx(radius));
    CHECK(report->impact.contact_time_s == Approx(ref.duration_s).epsilon(1e-12));
    CHECK(report->steps_per_contact == Approx(20.0));

    const ImpactResponse direct = measure_impact(*ball_on_floor(speed, dt, integrator, law), 2000);
    REQUIRE(report->at_run_step);
    CHECK(report->at_run_step->restitution == Approx(direct.restitution).epsilon(1e-9));
    CHECK(report->at_run_step->max_normal_force_N == Approx(direct.max_normal_force_N).epsilon(1e-9));
    CHECK(report->at_run_step->contact_duration_s == Approx(direct.contact_duration_s).epsilon(1e-9));
    REQUIRE(report->converged);
    if (law.damping.rule == DampingRule::none) {
      CHECK(report->converged->restitution == Approx(1.0).epsilon(1e-5));
      CHECK(report->converged->max_normal_force_N == Approx(ref.max_force_N).epsilon(1e-5));
      CHECK(report->max_force_relative_error() ==
            Approx(direct.max_normal_force_N / report->converged->max_normal_force_N - 1.0));
    }
  }
}

TEST_CASE("Time-step estimate: a linear law's contact time is the half period, whatever the speed",
          "[accounting][timestep_error]") {
  ContactLawSpec law;
  law.normal.model = NormalModel::linear;
  law.normal.stiffness_N_per_m = 1e5;
  const double mass = test::sphere_mass_kg(test::alumina_study(), radius);
  auto sim = ball_on_floor(3.0, 1e-6, Integrator::velocity_verlet, law);
  TimestepErrorEstimate estimate;
  sim->add_contact_observer(estimate);
  CHECK_FALSE(estimate.report(*sim));  // no contact seen yet
  for (int s = 0; s < 100; ++s) {
    sim->step();
    estimate.observe(*sim);
  }
  const auto report = estimate.report(*sim);
  REQUIRE(report);
  CHECK(report->impact.contact_time_s == Approx(M_PI * std::sqrt(mass / 1e5)).epsilon(1e-12));
}

TEST_CASE("Time-step estimate: the force pass's candidates are the fastest impact of the records, with or without them",
          "[accounting][timestep_error]") {
  // Forty balls of two sizes dropped on the floor at different speeds, touching at different
  // steps. The reference goes through every contact of every step's records with the key's
  // definition (Hertz t_c grows with m*^2 / (R* v)); the estimate reads the contacts in the force
  // pass, in runs of 32, each group against the best of the steps before.
  auto run = [](bool records) {
    auto sim = test::one_material({1e-6, Integrator::velocity_verlet, Vec3::Zero(), 0.0}, ContactLawSpec{});
    sim->set_keep_contact_records(records);
    test::add_floor(*sim);
    const double rho = sim->interactions().materials()[0].density_kg_per_m3;
    for (int k = 0; k < 40; ++k) {
      const double speed = 0.5 + 0.05 * ((k * 17) % 37), r = k % 3 == 0 ? 1.0e-3 : 1.5e-3;
      sim->particles().add({-1, 0, r, rho, {4e-3 * k, 0, r + (1.0 + 0.37 * (k % 5)) * 1e-6 * speed}, {0, 0, -speed}});
    }
    TimestepErrorEstimate estimate;
    sim->add_contact_observer(estimate);
    double best_key = std::numeric_limits<double>::infinity(), best_speed = 0.0, best_time = 0.0;
    for (int s = 0; s < 300; ++s) {
      sim->step();
      estimate.observe(*sim);
      if (!records) continue;
      sim->for_each_contact([&](const ContactRef&, const ContactKinematics& k, const ContactResult&) {
        const double v = k.overlap_rate_m_per_s;
        if (!(v > 0.0)) return;
        const double key = k.effective_mass_kg * k.effective_mass_kg / (k.effective_radius_m * v);
        if (key < best_key) {
          best_key = key;
          best_speed = v;
          best_time = sim->force_time_s();
        }
      });
    }
    const std::optional<FastestImpact> f = estimate.fastest(*sim);
    REQUIRE(f);
    if (records) {
      CHECK(f->approach_speed_m_per_s == best_speed);
      CHECK(f->time_s == best_time);
    }
    return *f;
  };
  const FastestImpact with = run(true), without = run(false);
  // A 1 mm ball (every third) at the fastest of their speeds, 2.2 m/s: a 1.5 mm one's m*^2 / R*
  // is 1.5^5 = 7.6 times as large, and the fastest of them comes at 2.3 m/s.
  CHECK(with.effective_radius_m == 1.0e-3);
  CHECK(with.approach_speed_m_per_s == Approx(2.2).epsilon(1e-3));
  CHECK(without.approach_speed_m_per_s == with.approach_speed_m_per_s);
  CHECK(without.time_s == with.time_s);

  auto sim = ball_on_floor(1.0, 1e-6, Integrator::velocity_verlet, ContactLawSpec{});
  TimestepErrorEstimate unseen;
  sim->step();
  CHECK_THROWS_WITH(unseen.observe(*sim), Catch::Contains("add_contact_observer"));
}
