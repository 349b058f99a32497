// Stirrer torque and power: none without media; force times lever arm for a ball against a
// turning blade; the contact loads on the blade and the ledger's stirrer work agree with
// RotatingBody::torque_about_axis_N_m and drive_power_W; BladeTorques, which sums them on the
// step's threads, agrees with it and is the same on any number of threads.
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "dem/accounting/blade_torques.h"
#include "dem/accounting/contact_statistics.h"
#include "dem/accounting/energy_ledger.h"
#include "support/accounting_scenes.h"
#include "support/scenes.h"

using namespace dem;

namespace {
constexpr double r = 1.5e-3;
}

TEST_CASE("Stirrer: a blade turning in an empty pot draws no power", "[accounting][stirrer]") {
  auto sim = test::one_material({2e-6, Integrator::velocity_verlet, Vec3(0, 0, -9.81), 0.0}, ContactLawSpec{});
  test::add_pot(*sim, 51e-3, 135e-3);
  // One row of the reference case's paddle: 27 touching balls along x, at 900 rpm.
  std::vector<double> radii;
  for (int i = 0; i < 27; ++i) radii.push_back((i - 13) * 3e-3);
  const RotatingBody& blade = test::add_blade(*sim, radii, 12e-3, r, {900.0, 0.0});
  EnergyLedger ledger;
  sim->add_contact_observer(ledger);
  for (int k = 0; k < 2000; ++k) {
    sim->step();
    ledger.observe(*sim);
    REQUIRE(count_contacts(*sim).total() == 0);
    REQUIRE(blade.torque_about_axis_N_m(sim->particles()) == 0.0);
    REQUIRE(blade.drive_power_W(sim->particles(), sim->time_s()) == 0.0);
  }
  CHECK(ledger.total().stirrer_work_J == 0.0);
  // The blade did turn: 2000 steps (4 ms) at 900 rpm are 0.06 turn.
  const Vec3& tip = sim->particles().position_m[sim->particles().index_of(26)];
  CHECK(std::atan2(tip.y(), tip.x()) == Approx(900.0 / 60 * 2 * M_PI * sim->time_s()).epsilon(1e-9));
}

TEST_CASE("Stirrer: torque of a ball against a turning blade is force times lever arm", "[accounting][stirrer]") {
  // One blade ball 10 mm from the axis, turning at 60 rpm; a media ball ahead of it in the sense
  // of rotation, overlapping 5 um. Elastic frictionless Hertz, no gravity.
  auto sim = test::one_material({1e-7, Integrator::velocity_verlet, Vec3::Zero(), 0.0}, ContactLawSpec{});
  const RotatingBody& blade = test::add_blade(*sim, {10e-3}, 0.0, r, {60.0, 0.0});
  sim->particles().add({-1, 0, r, 3600.0, {10e-3, 2 * r - 5e-6, 0}});
  const Material mat = test::alumina_study();
  const double e_star = effective_youngs_modulus_Pa(mat, mat), omega = 2 * M_PI;
  EnergyLedger ledger;
  sim->add_contact_observer(ledger);
  double drive_work = 0.0, previous_power = 0.0;
  for (int k = 1; k <= 200; ++k) {
    sim->step();
    ledger.observe(*sim);
    // Independently of the contact code: the blade ball where the schedule puts it, the
    // Hertz force of the overlap, acting on the blade along the line of centres.
    const ParticleStore& p = sim->particles();
    const double angle = omega * sim->time_s();
    const Vec3 blade_ball = 10e-3 * Vec3(std::cos(angle), std::sin(angle), 0);
    const Vec3 apart = p.position_m[p.index_of(1)] - blade_ball;
    const double overlap = 2 * r - apart.norm();
    const double force = 4.0 / 3.0 * e_star * std::sqrt(0.5 * r) * std::pow(overlap, 1.5);
    const Vec3 n = apart.normalized();                 // from the blade ball to the media ball
    const double lever_arm = blade_ball.cross(n).z();  // distance of the line of action from the axis
    const double torque = -force * lever_arm;          // the media push the blade back
    INFO("step " << k << ": overlap " << overlap << " m, force " << force << " N, lever arm " << lever_arm << " m");
    REQUIRE(overlap > 0.0);
    CHECK(blade.torque_about_axis_N_m(p) == Approx(torque).epsilon(1e-9));
    const double power = blade.drive_power_W(p, sim->time_s());
    CHECK(power == Approx(omega * force * lever_arm).epsilon(1e-9));
    if (k > 1) drive_work += 0.5 * sim->settings().time_step_s * (previous_power + power);
    previous_power = power;
  }
  CHECK(ledger.total().stirrer_work_J == Approx(drive_work).epsilon(1e-12));
  CHECK(drive_work > 0.0);
}

TEST_CASE("Stirrer: axis torque is the sum of contact point x force over the blade contacts, with friction",
          "[accounting][stirrer]") {
  // Balls resting on a frictional blade ramping up to 300 rpm, which slides and rolls them: the
  // torque from the particle store must equal the moment of the contact forces at their
  // contact points.
  ContactLawSpec law;
  law.tangential = {TangentialModel::linear_ratio, 0.2};
  law.damping = {DampingRule::restitution, 0.5};
  law.friction_coefficient = 0.3;
  auto sim = test::one_material({5e-7, Integrator::velocity_verlet, Vec3(0, 0, -9.81), 0.0}, law);
  const RotatingBody& blade = test::add_blade(*sim, {3e-3, 6e-3, 9e-3, 12e-3, 15e-3}, 0.0, r, {300.0, 1e-3});
  // On top of the 3 and 15 mm balls, and in the saddles between 6 and 9 and between 9 and 12 mm.
  const double saddle = std::sqrt(4 * r * r - 2.25e-6);
  for (const Vec3& x : {Vec3(3e-3, 0, 2 * r), Vec3(7.5e-3, 0, saddle), Vec3(10.5e-3, 0, saddle), Vec3(15e-3, 0, 2 * r)})
    sim->particles().add({-1, 0, r, 3600.0, x - Vec3(0, 0, 5e-8)});  // about the resting overlap
  const StirrerAxis axis = StirrerAxis::of(blade);
  EnergyLedger ledger;
  sim->add_contact_observer(ledger);
  double drive_work = 0.0, previous_power = 0.0;
  std::size_t checked = 0;
  for (int k = 1; k <= 4000; ++k) {
    sim->step();
    ledger.observe(*sim);
    const ParticleStore& p = sim->particles();
    double moment = 0.0;
    int blade_contacts = 0;
    sim->for_each_contact([&](const ContactRef& ref, const ContactKinematics& kin, const ContactResult& res) {
      if (contact_kind(p, ref) != ContactKind::ball_blade) return;
      ++blade_contacts;
      const bool blade_is_i = p.motion[ref.i] == Motion::prescribed;
      const Vec3 force_on_i = res.normal_force_N * kin.normal + res.tangential_force_N;
      // The contact point, x_i - lever_i n = x_j + lever_j n.
      const Vec3 point = p.position_m[ref.i] - ref.lever_i_m * kin.normal;
      const Vec3 force_on_blade = blade_is_i ? force_on_i : -force_on_i;
      moment += (point - axis.point_m()).cross(force_on_blade).dot(axis.direction());
    });
    const double torque = blade.torque_about_axis_N_m(p);
    if (moment != 0.0) {
      ++checked;
      // The store's loads are each contact's, rounded onto the pass's sum grids (at most half a
      // unit per component, Simulation::force_sum_grid); the blade balls' centres lie within
      // 20 mm of the axis.
      const double room_N_m = blade_contacts * std::sqrt(3.0) / 2 *
                                  (0.02 * sim->force_sum_grid().unit() + sim->torque_sum_grid().unit()) +
                              1e-12 * std::abs(moment);
      INFO("step " << k << ": torque " << torque << " N m, contact moment " << moment << " N m, room " << room_N_m);
      CHECK(std::abs(torque - moment) <= room_N_m);
      CHECK(room_N_m <= 1e-7 * std::abs(moment));  // the grid stays fine against the torque
    }
    const double power = blade.drive_power_W(p, sim->time_s());
    if (k > 1) drive_work += 0.5 * sim->settings().time_step_s * (previous_power + power);
    previous_power = power;
  }
  CHECK(checked > 1000);
  CHECK(ledger.total().stirrer_work_J == Approx(drive_work).epsilon(1e-12));
  CHECK(ledger.total().friction_J > 0.0);
}

TEST_CASE("Stirrer: the blades' torques summed on the threads are RotatingBody's, the same on 1, 2 and 3 threads",
          "[accounting][stirrer][threads]") {
  // Two blades of 9 balls at two heights in a pot of 3,000 balls settling under gravity, turning
  // at 600 rpm; spatial sorting on, so that the blades' balls move in the store. BladeTorques adds
  // each blade's balls by blocks of the store (another order than RotatingBody's, by id), on the
  // step's threads: to within round-off of RotatingBody's sum, and bitwise the same on any number
  // of threads.
  auto run = [](int threads) {
    ContactLawSpec law;
    law.normal.incremental = true;
    law.tangential = {TangentialModel::linear_ratio, 0.2};
    law.damping.rule = DampingRule::study;
    law.friction_coefficient = 0.2;
    SimulationSettings settings{2e-6, Integrator::forward_euler, {0, 0, -9.81}, 3e-4};
    settings.threads = threads;
    settings.min_work_per_thread = 0;
    settings.spatial_sort_every_rebuilds = 1;
    settings.spatial_sort_min_particles = 1000;
    auto sim = test::one_material(settings, law);
    test::add_pot(*sim, 0.03, 0.1);
    std::vector<double> radii;
    for (int k = 0; k < 9; ++k) radii.push_back(0.004 + 0.003 * k);
    const double pitch = 2 * r - 1e-6;
    const std::vector<const RotatingBody*> blades{&test::add_blade(*sim, radii, r + 2 * pitch, r, {600.0, 0.0}),
                                                  &test::add_blade(*sim, radii, r + 6 * pitch, r, {-600.0, 0.0})};
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (int k = 0; sim->particles().size() < 3018; ++k) {
      const int i = k % 19, j = (k / 19) % 19, l = k / 361;
      const Vec3 x(pitch * (i - 9), pitch * (j - 9), r - 1e-6 + pitch * l);
      bool clear = std::hypot(x.x(), x.y()) < 0.0285;
      for (const RotatingBody* b : blades)
        for (ParticleId id : b->ball_ids()) clear = clear && (x - sim->particles().position_m[sim->particles().index_of(id)]).norm() > 2 * r + 5e-5;
      if (clear) sim->particles().add({-1, 0, r, 3600.0, x, Vec3(u(rng), u(rng), u(rng)) * 0.3});
    }
    BladeTorques torques(blades);
    std::vector<std::vector<double>> measured;
    std::size_t turning = 0;
    for (int s = 0; s < 120; ++s) {
      sim->step();
      const std::vector<double>& t = torques.measure(*sim);
      REQUIRE(t.size() == 2);
      for (std::size_t b = 0; b < 2; ++b) {
        const double reference = blades[b]->torque_about_axis_N_m(sim->particles());
        CHECK(std::abs(t[b] - reference) <= 1e-12 * (std::abs(reference) + 1e-9));
        turning += reference != 0.0;
      }
      measured.push_back(t);
    }
    REQUIRE(sim->threads_used() == threads);
    REQUIRE(sim->neighbours().rebuild_count() > 1);
    REQUIRE(turning > 100);  // the media load the blades at many steps
    return measured;
  };
  const auto one = run(1);
  CHECK(run(2) == one);
  CHECK(run(3) == one);
}
