// The user-defined DMT law against closed forms: the pull at contact, the weight an adhesive
// contact can carry, and the energy balance of an elastic adhesive impact.
#define CATCH_CONFIG_MAIN
#include <catch2/catch.hpp>

#include <cmath>
#include <memory>
#include <numbers>

#include "dem/core/error.h"
#include "dem/geometry/plane_wall.h"
#include "dem/simulation/simulation.h"
#include "dmt_adhesion_law.h"
#include "wall_impact.h"

using namespace dem;
using custom_contact::dmt_adhesion_name;

namespace {
const Material alumina{"alumina", 3600.0, 2.0e9, 0.25};
constexpr double pi = std::numbers::pi;

ContactLawSpec dmt_spec(double surface_energy_J_per_m2) {
  custom_contact::register_dmt_adhesion_law();
  ContactLawSpec spec;
  spec.law = dmt_adhesion_name;
  spec.material_a = spec.material_b = alumina;
  spec.parameters["surface_energy_J_per_m2"] = surface_energy_J_per_m2;
  return spec;
}

double sphere_mass_kg(double radius_m) { return alumina.density_kg_per_m3 * 4.0 / 3.0 * pi * std::pow(radius_m, 3); }

/// Hertz load P = 4/3 E* sqrt(R) delta^1.5 solved for delta (Johnson 1985, eq. 4.23).
double hertz_overlap_m(double load_N, double effective_radius_m, double effective_modulus_Pa) {
  return std::pow(load_N / (4.0 / 3.0 * effective_modulus_Pa * std::sqrt(effective_radius_m)), 2.0 / 3.0);
}
}  // namespace

TEST_CASE("DMT law: contact force is Hertz minus 4 pi gamma R*", "[custom_contact]") {
  const double gamma = 0.05, r_star = 2.5e-6;  // two 5 um spheres
  auto law = ContactLawRegistry::global().create(dmt_spec(gamma));
  ContactBatch batch;
  for (double overlap : {1e-15, 2e-8}) {
    ContactKinematics k;
    k.overlap_m = overlap;
    k.effective_radius_m = r_star;
    k.effective_mass_kg = 1e-12;
    batch.append(k, ContactHistory{});
  }
  law->evaluate(batch);
  const double pull = 4.0 * pi * gamma * r_star;  // 1.571e-6 N
  const double e_star = effective_youngs_modulus_Pa(alumina, alumina);
  CHECK(batch.result(0).normal_force_N == Approx(-pull).epsilon(1e-9));
  CHECK(batch.result(1).normal_force_N ==
        Approx(4.0 / 3.0 * e_star * std::sqrt(r_star) * std::pow(2e-8, 1.5) - pull).epsilon(1e-12));
}

TEST_CASE("DMT law: a ball hangs from a ceiling iff 4 pi gamma R > m g, at the Hertz overlap of the net pull",
          "[custom_contact]") {
  const double radius = 1.5e-3, g = 9.81;
  const double weight = sphere_mass_kg(radius) * g;
  const double critical_gamma = weight / (4.0 * pi * radius);  // 0.0265 J/m^2
  const double e_star = effective_youngs_modulus_Pa(alumina, alumina);
  // Equilibrium at a net pull of 0.1 m g, and its small-oscillation period sqrt(m / k).
  const double overlap_eq = hertz_overlap_m(0.1 * weight, radius, e_star);
  const double period_s = 2.0 * pi * std::sqrt(sphere_mass_kg(radius) / (2.0 * e_star * std::sqrt(radius * overlap_eq)));

  for (double gamma_ratio : {1.1, 0.9}) {
    ContactLawSpec spec = dmt_spec(gamma_ratio * critical_gamma);
    spec.damping.rule = DampingRule::restitution;
    spec.damping.restitution = 0.3;
    Simulation sim({period_s / 200, Integrator::velocity_verlet, {0, 0, -g}, 0.0});
    const int m = sim.interactions().add_material(alumina);
    sim.interactions().set(m, m, spec);
    sim.add_wall(std::make_unique<PlaneWall>("ceiling", m, Vec3::Zero(), -Vec3::UnitZ()));
    sim.particles().add({0, m, radius, alumina.density_kg_per_m3, {0, 0, -(radius - 0.5 * overlap_eq)}});
    while (sim.time_s() < 20 * period_s) sim.step();

    const double overlap = radius + sim.particles().position_m[0].z();
    INFO("gamma / gamma_c = " << gamma_ratio << ": overlap " << overlap << " m, analytic " << overlap_eq << " m");
    if (gamma_ratio > 1.0) {
      CHECK(overlap == Approx(overlap_eq).epsilon(0.01));
      CHECK(std::abs(sim.particles().velocity_m_per_s[0].z()) < 1e-3 * overlap_eq / period_s);
    } else {
      CHECK(overlap < -100 * overlap_eq);  // came off and fell clear
    }
  }
}

TEST_CASE("DMT law: an elastic adhesive impact rebounds at the impact speed, with the energy-balance peak overlap",
          "[custom_contact]") {
  custom_contact::WallImpactSetup setup;
  setup.material = alumina;
  setup.radius_m = 5e-6;
  setup.impact_speed_m_per_s = 0.5;
  setup.steps_per_contact = 400;
  const double gamma = 0.05;
  setup.law = dmt_spec(gamma);
  const custom_contact::WallImpact impact = custom_contact::impact_on_wall(setup);

  // 1/2 m v^2 + F_adh delta = 8/15 E* sqrt(R) delta^2.5: the pull does work on the way in and
  // takes it back on the way out. Solved by bisection.
  const double e_star = effective_youngs_modulus_Pa(alumina, alumina);
  const double kinetic = 0.5 * sphere_mass_kg(setup.radius_m) * 0.25;
  const double pull = 4.0 * pi * gamma * setup.radius_m;
  double lo = 0.0, hi = 1e-6;
  for (int it = 0; it < 100; ++it) {
    const double mid = 0.5 * (lo + hi);
    (8.0 / 15.0 * e_star * std::sqrt(setup.radius_m) * std::pow(mid, 2.5) < kinetic + pull * mid ? lo : hi) = mid;
  }
  INFO("peak overlap " << impact.peak_overlap_m << " m, energy balance " << lo << " m, rebound "
                        << impact.rebound_speed_m_per_s << " m/s");
  REQUIRE_FALSE(impact.stuck);
  CHECK(impact.peak_overlap_m == Approx(lo).epsilon(0.005));
  CHECK(impact.rebound_speed_m_per_s == Approx(setup.impact_speed_m_per_s).epsilon(0.01));
}

TEST_CASE("DMT law: with gamma = 0 it rebounds at the restitution of the built-in Hertz dashpot", "[custom_contact]") {
  custom_contact::WallImpactSetup setup;
  setup.material = alumina;
  setup.radius_m = 5e-6;
  setup.impact_speed_m_per_s = 0.5;
  setup.law = dmt_spec(0.0);
  setup.law.damping.rule = DampingRule::restitution;
  setup.law.damping.restitution = 0.8;
  const custom_contact::WallImpact impact = custom_contact::impact_on_wall(setup);
  REQUIRE_FALSE(impact.stuck);
  CHECK(impact.rebound_speed_m_per_s == Approx(0.8 * 0.5).epsilon(0.01));
}

TEST_CASE("DMT law: bad specs are refused with the field named", "[custom_contact]") {
  const auto& registry = ContactLawRegistry::global();
  CHECK_THROWS_WITH(registry.create(dmt_spec(-1.0)), Catch::Contains("surface_energy_J_per_m2 = -1"));
  ContactLawSpec missing = dmt_spec(0.05);
  missing.parameters.clear();
  CHECK_THROWS_WITH(registry.create(missing), Catch::Contains("surface_energy_J_per_m2"));
  ContactLawSpec tangential = dmt_spec(0.05);
  tangential.tangential.model = TangentialModel::mindlin;
  CHECK_THROWS_AS(registry.create(tangential), InputError);
}
