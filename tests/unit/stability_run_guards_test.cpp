// Run guards: a deep overlap and energy that appears with no input stop the run with the
// particles, time and step named; a stable run of the same scene is not stopped.
#include <catch2/catch.hpp>

#include "dem/core/error.h"
#include "dem/simulation/run_guards.h"
#include "support/scenes.h"

using namespace dem;
using Catch::Matchers::Contains;

namespace {
constexpr double radius = 1.5e-3;

/// The guards' error after the next step of `sim`, the last of their run, allowing `fraction` of
/// the radius.
std::string overlap_error(Simulation& sim, double fraction) {
  RunGuards guards({fraction, 0.5, 10}, sim.step_count() + 1);
  const ScopedContactObserver in_pass(sim, guards);
  sim.step();
  try {
    guards.check(sim, EnergyLedger{}, true);
  } catch (const SimulationError& e) {
    return e.what();
  }
  return "(no error)";
}

/// A ball dropped on the floor, undamped Hertz, bouncing for `steps` steps under the guards.
/// Returns the guards' error, or "(no error)".
std::string bounce(Integrator integrator, double dt, int steps) {
  auto sim = test::one_material({dt, integrator, {0, 0, -9.81}, 0.0}, ContactLawSpec{});
  test::add_floor(*sim);
  test::add_ball_above_floor(*sim, radius, 1e-3, Vec3::Zero());
  EnergyLedger ledger;
  sim->add_contact_observer(ledger);
  RunGuards guards({0.3, 0.5, 10}, steps);
  sim->add_contact_observer(guards);
  try {
    for (int s = 1; s <= steps; ++s) {
      sim->step();
      ledger.observe(*sim);
      guards.check(*sim, ledger, s == steps);
    }
  } catch (const SimulationError& e) {
    return e.what();
  }
  return "(no error)";
}
}  // namespace

TEST_CASE("Run guards: an overlap deeper than the fraction names the pair, the time and the step", "[stability][guard]") {
  auto pair = test::one_material({1e-8, Integrator::velocity_verlet, Vec3::Zero(), 0.0}, ContactLawSpec{});
  test::add_head_on_pair(*pair, radius, 0.0, -0.4 * radius);  // 40% of the radius
  const std::string e = overlap_error(*pair, 0.3);
  CHECK_THAT(e, Contains("particle id 0 and particle id 1 overlap by"));
  CHECK_THAT(e, Contains("(step 1)"));
  CHECK_THAT(e, Contains("the guard allows 30%"));
  CHECK(overlap_error(*pair, 0.5) == "(no error)");

  auto wall = test::one_material({1e-8, Integrator::velocity_verlet, Vec3::Zero(), 0.0}, ContactLawSpec{});
  test::add_floor(*wall);
  test::add_ball_above_floor(*wall, radius, -0.4 * radius, Vec3::Zero());
  CHECK_THAT(overlap_error(*wall, 0.3), Contains("particle id 0 and wall floor"));
}

TEST_CASE("Run guards: a check of a step whose force pass they did not see is refused", "[stability][guard]") {
  auto pair = test::one_material({1e-8, Integrator::velocity_verlet, Vec3::Zero(), 0.0}, ContactLawSpec{});
  test::add_head_on_pair(*pair, radius, 0.0, -0.4 * radius);
  RunGuards not_added({0.3, 0.5, 10});
  pair->step();
  CHECK_THROWS_WITH(not_added.check(*pair, EnergyLedger{}, false),
                    Contains("did not see the force pass of step 1") && Contains("add_contact_observer"));
  // Added, but not told that step 2 is the last: its pass was not kept.
  const ScopedContactObserver in_pass(*pair, not_added);
  pair->step();
  CHECK_THROWS_WITH(not_added.check(*pair, EnergyLedger{}, true), Contains("the run's last step"));
}

TEST_CASE("Run guards: forward Euler pumping energy into bounces is stopped, velocity Verlet is not",
          "[stability][guard]") {
  // Each undamped bounce under forward Euler at ~8 steps per contact returns about twice its
  // energy: within a few bounces the ledger holds more created energy than half the scale.
  const double dt = 5e-6;
  const int steps = 20000;  // 0.1 s: about six bounces from 1 mm
  const std::string euler = bounce(Integrator::forward_euler, dt, steps);
  CHECK_THAT(euler, Contains("energy grew with no input"));
  CHECK_THAT(euler, Contains("fastest balls: id 0"));
  CHECK(bounce(Integrator::velocity_verlet, dt, steps) == "(no error)");
}

TEST_CASE("Run guards: a ball far faster than the guard's speed is named with its speed", "[stability][guard]") {
  auto sim = test::one_material({1e-8, Integrator::velocity_verlet, Vec3::Zero(), 0.0}, ContactLawSpec{});
  test::add_head_on_pair(*sim, radius, 2.0, 1e-3);
  sim->step();
  CHECK_NOTHROW(check_speeds(*sim, 20.0));
  sim->particles().velocity_m_per_s[1] = {0, 300, 400};
  CHECK_THROWS_WITH(check_speeds(*sim, 20.0), Contains("particle id 1 moves at 500 m/s at t = 1e-08 s (step 1)"));
}

TEST_CASE("A ball gone non-finite between two guard checks is named by the next neighbour rebuild, and one flung "
          "1e30 m away is binned",
          "[stability][guard]") {
  auto sim = test::one_material({1e-6, Integrator::velocity_verlet, Vec3::Zero(), 0.0}, ContactLawSpec{});
  test::add_head_on_pair(*sim, radius, 2.0, 1e-3);
  sim->step();
  // Far but finite: the cell grid grows its edge instead of overflowing its cell count.
  // (each position set below is beyond the skin from the last build: the next step rebuilds)
  sim->particles().position_m[1] = {1e30, -1e30, 1e30};
  CHECK_NOTHROW(sim->step());
  sim->particles().position_m[1] = Vec3::Zero();
  sim->particles().position_m[0].x() = std::nan("");
  CHECK_THROWS_WITH(sim->step(), Contains("particle id 0 has a non-finite position at t = 3e-06 s (step 3)"));
}
