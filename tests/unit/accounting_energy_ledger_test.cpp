// Energy balance closure: the ledger's integrated powers against the simulation's own energy
// changes, for elastic and dissipative scenes, with and without a stirrer.
#include <catch2/catch.hpp>
#include <cmath>
#include <sstream>

#include "dem/accounting/energy_ledger.h"
#include "dem/contact/dashpot.h"
#include "dem/contact/spring_dashpot_law.h"
#include "dem/core/error.h"
#include "support/accounting_scenes.h"
#include "support/scenes.h"

using namespace dem;

namespace {
constexpr double radius = 1.5e-3;
const Vec3 gravity(0, 0, -9.81);

// Five balls thrown into a 20 mm box, so that they hit the floor, the side walls and each other.
void add_bouncing_balls(Simulation& sim) {
  const double rho = sim.interactions().materials()[0].density_kg_per_m3;
  const Vec3 x[] = {
      {5e-3, 5e-3, 12e-3}, {15e-3, 5e-3, 8e-3}, {10e-3, 12e-3, 15e-3}, {5e-3, 15e-3, 6e-3}, {15e-3, 15e-3, 10e-3}};
  const Vec3 v[] = {{0.2, 0.05, 0}, {-0.2, 0.03, 0.1}, {0.02, -0.15, 0}, {0.1, -0.1, 0.2}, {-0.1, -0.1, -0.1}};
  for (int k = 0; k < 5; ++k) sim.particles().add({-1, 0, radius, rho, x[k], v[k], {0, 0, 30.0 * k}});
}

// A five-ball blade turning at 120 rpm (reached after ramp_time_s) in a 22 mm pot, with six
// balls in its way.
const RotatingBody& add_stirred_scene(Simulation& sim, double ramp_time_s = 0.0) {
  test::add_pot(sim, 22e-3, 12e-3);
  const RotatingBody& blade =
      test::add_blade(sim, {4.5e-3, 7.5e-3, 10.5e-3, 13.5e-3, 16.5e-3}, 2.5e-3, radius, {120.0, ramp_time_s});
  const double rho = sim.interactions().materials()[0].density_kg_per_m3;
  const double r[] = {6e-3, 10e-3, 14e-3, 8e-3, 12e-3, 17e-3};
  const double angle[] = {0.8, 1.4, 2.0, 2.7, 3.6, 4.6};
  const double z[] = {5e-3, 5.5e-3, 4.5e-3, 6e-3, 3e-3, 5e-3};
  for (int k = 0; k < 6; ++k)
    sim.particles().add({-1, 0, radius, rho, {r[k] * std::cos(angle[k]), r[k] * std::sin(angle[k]), z[k]}});
  return blade;
}

// The source study's law: incremental Hertz, k_t = k_n / 5, eta = 2 sqrt(m k), mu = 0.2.
ContactLawSpec study_law() {
  ContactLawSpec law;
  law.normal.incremental = true;
  law.tangential = {TangentialModel::linear_ratio, 0.2};
  law.damping.rule = DampingRule::study;
  law.friction_coefficient = 0.2;
  return law;
}

// Hertz with restitution 0.7 and a Mindlin tangential spring, mu = 0.3.
ContactLawSpec restitution_law() {
  ContactLawSpec law;
  law.tangential.model = TangentialModel::mindlin;
  law.damping = {DampingRule::restitution, 0.7};
  law.friction_coefficient = 0.3;
  return law;
}

// A tangential dashpot without a spring: the built-in law with zero tangential stiffness, so
// that it stores no tangential energy and reports every joule the tangential force takes as
// damping (sticking) or friction (sliding).
struct DashpotOnlyTangential {
  static constexpr bool active = true;
  double stiffness(double, double, double) const { return 0.0; }
};

void use_viscous_coulomb_law(Simulation& sim) {
  ContactLawSpec spec;
  spec.damping = {DampingRule::restitution, 0.7};
  spec.friction_coefficient = 0.3;
  spec.material_a = spec.material_b = sim.interactions().materials()[0];
  DashpotPair dashpots = make_dashpots(spec);
  dashpots.tangential = {0.0, 0.5};  // 0.5 N s/m: sticks at low slip speeds, slides at high ones
  const double e_star = effective_youngs_modulus_Pa(spec.material_a, spec.material_b);
  sim.interactions().set(0, 0,
                         std::make_unique<SpringDashpotLaw<HertzNormal, DashpotOnlyTangential>>(
                             HertzNormal{e_star}, DashpotOnlyTangential{}, dashpots, spec.friction_coefficient),
                         spec);
}

struct Run {
  EnergyBalance balance;
  double potential_drop_J;  ///< -(change of gravitational energy) over the balance's span
};

Run run_box(const ContactLawSpec& law, Integrator integrator, double dt, double duration,
            bool viscous_coulomb = false) {
  auto sim = test::one_material({dt, integrator, gravity, 0.0}, law);
  if (viscous_coulomb) use_viscous_coulomb_law(*sim);
  test::add_box(*sim, Vec3::Zero(), Vec3::Constant(20e-3));
  add_bouncing_balls(*sim);
  EnergyLedger ledger;
  sim->add_contact_observer(ledger);
  double potential_at_start = 0.0;
  while (sim->time_s() < duration) {
    sim->step();
    ledger.observe(*sim);
    if (sim->step_count() == 1) potential_at_start = sim->gravitational_energy_J();
  }
  return {ledger.total(), potential_at_start - sim->gravitational_energy_J()};
}

EnergyBalance run_stirred(const ContactLawSpec& law, double dt, double duration, bool viscous_coulomb = false,
                          Integrator integrator = Integrator::velocity_verlet) {
  auto sim = test::one_material({dt, integrator, gravity, 0.0}, law);
  if (viscous_coulomb) use_viscous_coulomb_law(*sim);
  add_stirred_scene(*sim);
  EnergyLedger ledger;
  sim->add_contact_observer(ledger);
  while (sim->time_s() < duration) {
    sim->step();
    ledger.observe(*sim);
  }
  return ledger.total();
}

std::string describe(const EnergyBalance& b) {
  std::ostringstream os;
  os << "W_stirrer " << b.stirrer_work_J << " W_gravity " << b.gravity_work_J << " dKE_t "
     << b.translational_kinetic_change_J << " dKE_r " << b.rotational_kinetic_change_J << " dE_el "
     << b.elastic_change_J << " D_n " << b.normal_damping_J << " D_t " << b.tangential_damping_J << " D_f "
     << b.friction_J << " W_contact " << b.contact_work_J << " error " << b.closure_error_J() << " J, relative "
     << b.relative_closure_error() << " (particles " << b.relative_particle_balance_error() << ", contacts "
     << b.relative_contact_balance_error() << ")";
  return os.str();
}
}  // namespace

TEST_CASE("Energy ledger: elastic frictionless balls in a box close to 1e-6", "[accounting][energy]") {
  // 56 wall and 18 ball-ball impacts of 64 us on average at dt = 2e-7 s (t_c / 300).
  const Run run = run_box(ContactLawSpec{}, Integrator::velocity_verlet, 2e-7, 0.3);
  const EnergyBalance& b = run.balance;
  INFO(describe(b));
  CHECK(b.stirrer_work_J == 0.0);
  CHECK(b.dissipated_J() == 0.0);
  CHECK(b.relative_closure_error() < 1e-6);
  // Gravity's work is the drop of potential energy, computed from the positions.
  CHECK(b.gravity_work_J == Approx(run.potential_drop_J).epsilon(1e-9));
  CHECK(b.peak_mechanical_energy_J > 1e-5);
}

TEST_CASE("Energy ledger: an elastic stirrer pushing balls closes to 1e-6 of its work", "[accounting][energy]") {
  const EnergyBalance b = run_stirred(ContactLawSpec{}, 1e-7, 0.25);
  INFO(describe(b));
  CHECK(b.stirrer_work_J > 1e-6);
  CHECK(b.dissipated_J() == 0.0);
  CHECK(b.relative_closure_error() < 1e-6);
}

TEST_CASE("Energy ledger: a damped frictional run closes to well under 1% of the input work", "[accounting][energy]") {
  const EnergyBalance box = run_box(ContactLawSpec{}, Integrator::velocity_verlet, 2e-7, 0.1, true).balance;
  const EnergyBalance stirred = run_stirred(ContactLawSpec{}, 2e-7, 0.25, true);
  for (const EnergyBalance& b : {box, stirred}) {
    INFO(describe(b));
    CHECK(b.normal_damping_J > 0.0);
    CHECK(b.tangential_damping_J > 0.0);
    CHECK(b.friction_J > 0.0);
    CHECK(b.rotational_kinetic_change_J != 0.0);
    CHECK(std::abs(b.closure_error_J()) < 3e-3 * (b.stirrer_work_J + b.gravity_work_J));
  }
  CHECK(stirred.stirrer_work_J > 1e-6);
}

TEST_CASE("Energy ledger: with the built-in tangential springs the particles' work balance still closes",
          "[accounting][energy]") {
  // The built-in spring's stored energy 0.5 k_t s^2 is not a potential when k_t depends on the
  // overlap, its friction power leaves out the change of that energy, and the dashpots see
  // Verlet's half-step velocities (first order in dt): those show in contact_balance_error_J(),
  // 0.8 to 7% of the input here. The particles' side must close whatever the law reports.
  for (const ContactLawSpec& law : {study_law(), restitution_law()}) {
    const EnergyBalance box = run_box(law, Integrator::velocity_verlet, 2e-7, 0.1).balance;
    const EnergyBalance stirred = run_stirred(law, 2e-7, 0.15);
    for (const EnergyBalance& b : {box, stirred}) {
      INFO(describe(b));
      CHECK(b.normal_damping_J > 0.0);
      CHECK(b.tangential_damping_J > 0.0);
      CHECK(b.friction_J > 0.0);
      CHECK(std::abs(b.particle_balance_error_J()) < 1e-6 * (b.stirrer_work_J + b.gravity_work_J));
      CHECK(b.closure_error_J() == Approx(b.particle_balance_error_J() + b.contact_balance_error_J()).margin(1e-15));
    }
  }
}

TEST_CASE("Energy ledger: forward Euler closes to first order in dt, symplectic Euler to second",
          "[accounting][energy]") {
  ContactLawSpec law;
  law.damping = {DampingRule::restitution, 0.7};
  for (Integrator integrator : {Integrator::symplectic_euler, Integrator::forward_euler}) {
    const EnergyBalance coarse = run_box(law, integrator, 4e-7, 0.1).balance;
    const EnergyBalance fine = run_box(law, integrator, 2e-7, 0.1).balance;
    INFO(to_string(integrator) << "\ncoarse: " << describe(coarse) << "\nfine: " << describe(fine));
    // Each step's work is F_n . (v_n + v_n+1)/2 dt, exactly the kick's kinetic energy; the blade
    // balls' velocities are those at t_n, when the forces on them were evaluated.
    CHECK(std::abs(coarse.particle_balance_error_J()) < 1e-9 * coarse.gravity_work_J);
    const EnergyBalance stirred = run_stirred(restitution_law(), 2e-7, 0.1, false, integrator);
    INFO("stirred: " << describe(stirred));
    CHECK(stirred.stirrer_work_J > 1e-6);
    CHECK(std::abs(stirred.particle_balance_error_J()) < 1e-9 * stirred.stirrer_work_J);
    // Forward Euler's elastic energy gain is first order. Symplectic Euler's spring is
    // near-conservative, and with the dashpots booked at the velocities the scheme moves with
    // (energy_ledger.cpp) what is left closes at second order.
    const double order = std::log2(coarse.closure_error_J() / fine.closure_error_J());
    CHECK(order == Approx(integrator == Integrator::forward_euler ? 1.0 : 2.0).margin(0.25));
  }
}

TEST_CASE("Energy ledger: starts at the first evaluated step and refuses skipped steps", "[accounting][energy]") {
  auto sim = test::one_material({1e-6, Integrator::velocity_verlet, gravity, 0.0}, ContactLawSpec{});
  add_bouncing_balls(*sim);
  EnergyLedger ledger;
  sim->add_contact_observer(ledger);
  ledger.observe(*sim);
  CHECK_FALSE(ledger.started());
  sim->step();
  ledger.observe(*sim);
  REQUIRE(ledger.started());
  CHECK(ledger.total().start_time_s == Approx(1e-6));
  sim->step();
  sim->step();
  CHECK_THROWS_AS(ledger.observe(*sim), SimulationError);
}

TEST_CASE("Energy ledger: intervals partition the total", "[accounting][energy]") {
  auto sim = test::one_material({2e-7, Integrator::velocity_verlet, gravity, 0.0}, restitution_law());
  test::add_box(*sim, Vec3::Zero(), Vec3::Constant(20e-3));
  add_bouncing_balls(*sim);
  EnergyLedger ledger;
  sim->add_contact_observer(ledger);
  std::vector<EnergyBalance> intervals;
  for (int k = 1; k <= 100000; ++k) {
    sim->step();
    ledger.observe(*sim);
    if (k % 25000 == 0) intervals.push_back(ledger.close_interval());
  }
  const EnergyBalance total = ledger.total();
  double stirrer = 0, gravity_work = 0, kinetic = 0, dissipated = 0, error = 0;
  for (std::size_t k = 0; k < intervals.size(); ++k) {
    if (k > 0) CHECK(intervals[k].start_time_s == intervals[k - 1].end_time_s);
    stirrer += intervals[k].stirrer_work_J;
    gravity_work += intervals[k].gravity_work_J;
    kinetic += intervals[k].translational_kinetic_change_J + intervals[k].rotational_kinetic_change_J;
    dissipated += intervals[k].dissipated_J();
    error += intervals[k].closure_error_J();
    CHECK(intervals[k].peak_mechanical_energy_J <= total.peak_mechanical_energy_J);
  }
  CHECK(intervals.back().end_time_s == total.end_time_s);
  CHECK(gravity_work == Approx(total.gravity_work_J).epsilon(1e-12));
  CHECK(kinetic == Approx(total.translational_kinetic_change_J + total.rotational_kinetic_change_J).epsilon(1e-9));
  CHECK(dissipated == Approx(total.dissipated_J()).epsilon(1e-12));
  CHECK(error == Approx(total.closure_error_J()).epsilon(1e-9));
  CHECK(stirrer == 0.0);
}

TEST_CASE("Energy ledger: reordering the store between steps keeps the blade velocities right",
          "[accounting][energy]") {
  // The Euler schemes pair the forces of a step with the blade velocities of the state they were
  // evaluated on: the ledger finds the blade balls again after the store was reordered.
  auto sim = test::one_material({1e-6, Integrator::forward_euler, gravity, 0.0}, restitution_law());
  add_stirred_scene(*sim);
  EnergyLedger ledger;
  sim->add_contact_observer(ledger);
  for (int k = 1; k <= 150000; ++k) {  // 0.15 s: the blade sweeps two balls
    sim->step();
    ledger.observe(*sim);
    if (k % 1000 == 0) {  // reverse the dense order: blade and media balls swap places
      std::vector<std::uint32_t> order(sim->particles().size());
      for (std::uint32_t i = 0; i < order.size(); ++i) order[i] = static_cast<std::uint32_t>(order.size() - 1 - i);
      sim->particles().reorder(order);
    }
  }
  const EnergyBalance b = ledger.total();
  INFO(describe(b));
  REQUIRE(b.stirrer_work_J > 1e-6);
  CHECK(std::abs(b.particle_balance_error_J()) < 1e-9 * b.stirrer_work_J);
}

namespace {
// The dissipation and contact powers of the last force pass, contact by contact from its
// records, at the velocities the scheme moves the bodies with (the law's relative velocity
// plus the half kicks of the forces in the store; energy_ledger.cpp): the formula the ledger
// splits between the force pass and the step's end, written out whole.
struct ReferencePowers {
  double contact_W = 0.0, normal_damping_W = 0.0, tangential_damping_W = 0.0, friction_W = 0.0;
};
ReferencePowers reference_powers(const Simulation& sim) {
  const ParticleStore& p = sim.particles();
  const double half_dt = 0.5 * sim.settings().time_step_s;
  auto velocity_kick = [&](std::uint32_t k) -> Vec3 {
    return p.motion[k] == Motion::integrated ? Vec3(p.force_N[k] * (half_dt / p.mass_kg[k])) : Vec3::Zero();
  };
  auto spin_kick = [&](std::uint32_t k) -> Vec3 {
    return p.motion[k] == Motion::integrated ? Vec3(p.torque_N_m[k] * (half_dt / p.moment_of_inertia_kg_m2[k]))
                                             : Vec3::Zero();
  };
  ReferencePowers r;
  sim.for_each_contact([&](const ContactRef& ref, const ContactKinematics& kin, const ContactResult& res) {
    const bool pair = ref.wall == ContactRef::no_wall;
    const Vec3 dv_j = pair ? velocity_kick(ref.j) : Vec3::Zero(), dw_j = pair ? spin_kick(ref.j) : Vec3::Zero();
    const Vec3 v_rel = kin.tangential_velocity_m_per_s - kin.overlap_rate_m_per_s * kin.normal + velocity_kick(ref.i) -
                       dv_j - (ref.lever_i_m * spin_kick(ref.i) + ref.lever_j_m * dw_j).cross(kin.normal);
    const Vec3 w_rel = kin.relative_angular_velocity_rad_per_s + spin_kick(ref.i) - dw_j;
    r.contact_W +=
        (res.normal_force_N * kin.normal + res.tangential_force_N).dot(v_rel) + res.extra_torque_on_i_N_m.dot(w_rel);
    if (kin.overlap_rate_m_per_s != 0.0)
      r.normal_damping_W += res.normal_damping_power_W * (-v_rel.dot(kin.normal) / kin.overlap_rate_m_per_s);
    const Vec3& v_t = kin.tangential_velocity_m_per_s;
    if (v_t.squaredNorm() > 0.0) {
      const double scale = (v_rel - v_rel.dot(kin.normal) * kin.normal).dot(v_t) / v_t.squaredNorm();
      r.tangential_damping_W += res.tangential_damping_power_W * scale;
      r.friction_W += res.friction_power_W * scale;
    }
  });
  return r;
}
}  // namespace

TEST_CASE("Energy ledger: its powers, split between the force pass and the step's end, equal those contact by contact",
          "[accounting][energy]") {
  // The ledger reads each contact in the force pass, before the forces are summed, and adds the
  // half kicks' terms at the step's end (they are linear in the kicks). Integrated with the
  // scheme's rule, its dissipation and contact work must equal those of the whole formula
  // evaluated from the records after each step, to the single-precision rounding of the terms.
  for (Integrator integrator : {Integrator::velocity_verlet, Integrator::forward_euler}) {
    auto sim = test::one_material({1e-6, integrator, gravity, 0.0}, study_law());
    add_stirred_scene(*sim);
    EnergyLedger ledger;
    sim->add_contact_observer(ledger);
    const double dt = sim->settings().time_step_s;
    const bool verlet = integrator == Integrator::velocity_verlet;
    ReferencePowers previous, sum;
    for (int k = 1; k <= 100000; ++k) {  // 0.1 s: the blade sweeps a ball
      sim->step();
      ledger.observe(*sim);
      const ReferencePowers now = reference_powers(*sim);
      // Verlet's samples start at step 1, the trapezoidal rule between them; the Euler schemes'
      // at step 2, each sample's powers over the step that follows it (energy_ledger.cpp).
      const bool integrate = verlet ? k >= 2 : k >= 3;
      auto add = [&](double ReferencePowers::*power) {
        if (integrate) sum.*power += verlet ? 0.5 * dt * (previous.*power + now.*power) : dt * (previous.*power);
      };
      add(&ReferencePowers::contact_W);
      add(&ReferencePowers::normal_damping_W);
      add(&ReferencePowers::tangential_damping_W);
      add(&ReferencePowers::friction_W);
      previous = now;
    }
    const EnergyBalance b = ledger.total();
    INFO(to_string(integrator) << ": " << describe(b));
    REQUIRE(b.stirrer_work_J > 1e-7);
    REQUIRE(b.tangential_damping_J > 0.0);
    REQUIRE(b.friction_J > 0.0);
    CHECK(b.contact_work_J == Approx(sum.contact_W).epsilon(1e-9));
    CHECK(b.normal_damping_J == Approx(sum.normal_damping_W).epsilon(1e-7));
    CHECK(b.tangential_damping_J == Approx(sum.tangential_damping_W).epsilon(1e-7));
    CHECK(b.friction_J == Approx(sum.friction_W).epsilon(1e-7));
  }
}

TEST_CASE("Energy ledger: needs no contact records, and refuses a step whose force pass it did not see",
          "[accounting][energy]") {
  auto run = [](bool records) {
    auto sim = test::one_material({1e-6, Integrator::velocity_verlet, gravity, 0.0}, restitution_law());
    sim->set_keep_contact_records(records);
    add_stirred_scene(*sim);
    EnergyLedger ledger;
    sim->add_contact_observer(ledger);
    for (int k = 1; k <= 100000; ++k) {
      sim->step();
      ledger.observe(*sim);
    }
    return ledger.total();
  };
  const EnergyBalance with = run(true), without = run(false);
  REQUIRE(with.dissipated_J() > 0.0);
  CHECK(without.dissipated_J() == with.dissipated_J());
  CHECK(without.contact_work_J == with.contact_work_J);
  CHECK(without.closure_error_J() == with.closure_error_J());

  auto sim = test::one_material({2e-7, Integrator::velocity_verlet, gravity, 0.0}, restitution_law());
  add_bouncing_balls(*sim);
  EnergyLedger unseen;
  sim->step();
  CHECK_THROWS_WITH(unseen.observe(*sim), Catch::Contains("add_contact_observer"));
  {
    EnergyLedger ledger;
    ScopedContactObserver in_pass(*sim, ledger);
    CHECK_THROWS_AS(sim->add_contact_observer(ledger), InputError);
    sim->step();
    ledger.observe(*sim);
    CHECK(ledger.started());
  }
  sim->step();  // the scope removed the ledger: stepping on must not reach it
  CHECK(sim->step_count() == 3);
}

TEST_CASE("Energy ledger: its kinetic energy is the integrated balls' alone, while the blade speeds up",
          "[accounting][energy]") {
  // The blade balls' kinetic energy grows with the ramp; the ledger must leave it out, as
  // Simulation::kinetic_energy_J() does. Verlet's samples hold the state after each step, the
  // Euler schemes' the state one step back (the balance starts after the second step).
  for (Integrator integrator : {Integrator::velocity_verlet, Integrator::forward_euler}) {
    auto sim = test::one_material({2e-7, integrator, gravity, 0.0}, study_law());
    add_stirred_scene(*sim, 0.02);
    EnergyLedger ledger;
    sim->add_contact_observer(ledger);
    // After the first step, the one before the last and the last.
    double first_J = 0.0, previous_J = 0.0, last_J = 0.0;
    while (sim->time_s() < 0.1) {
      sim->step();
      ledger.observe(*sim);
      previous_J = last_J;
      last_J = sim->kinetic_energy_J();
      if (sim->step_count() == 1) first_J = last_J;
    }
    const EnergyBalance b = ledger.total();
    const bool verlet = integrator == Integrator::velocity_verlet;
    const double expected = (verlet ? last_J : previous_J) - first_J;
    INFO(to_string(integrator) << ": " << describe(b));
    CHECK(b.stirrer_work_J > 1e-6);
    CHECK(std::abs(expected) > 1e-7);
    CHECK(b.translational_kinetic_change_J + b.rotational_kinetic_change_J == Approx(expected).epsilon(1e-10));
  }
}
