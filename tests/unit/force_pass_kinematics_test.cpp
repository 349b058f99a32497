// The kinematics the force pass hands a contact law, contact by contact, against the formulas
// written here from the particles' state (the pass builds them for a whole group in one vectorised
// loop, several contacts per instruction and a scalar remainder):
//   n = (x_i - x_j) / |x_i - x_j|, delta = r_i + r_j - |x_i - x_j|, lever_k = r_k - delta / 2,
//   v_rel = v_i - v_j - (lever_i w_i + lever_j w_j) x n (at the contact point),
//   d(delta)/dt = -v_rel . n, v_t = v_rel - (v_rel . n) n, w_rel = w_i - w_j,
//   R* = r_i r_j / (r_i + r_j), m* = 1 / (1/m_i + 1/m_j) with a prescribed ball infinitely heavy.
// A pile of balls of two sizes and two densities, some of them prescribed, with random velocities
// and spins: the first force evaluation of forward Euler sees the state as set here.
#include <catch2/catch.hpp>

#include <cmath>
#include <map>
#include <memory>
#include <random>

#include "dem/contact/contact_law.h"
#include "dem/particles/material.h"
#include "dem/simulation/simulation.h"

using namespace dem;

namespace {

/// A user law that returns nothing: like every user law unless it says otherwise, its batches hold
/// the relative angular velocity.
class NoLoadLaw final : public ContactLawBase<NoLoadLaw> {
 public:
  ContactResult evaluate_contact(const ContactKinematics&, ContactHistory&) const { return {}; }
  double stiffness_N_per_m(double, double) const override { return 1.0; }
};

struct Setup {
  std::unique_ptr<Simulation> sim;
  std::vector<ParticleSpec> specs;  // by id
};

// A row of balls along x, each pressed into the next by up to 2% of a radius and offset sideways,
// and a second row on top of the first: about 3 contacts per ball, in several groups (two
// materials) and more than one SIMD width of contacts per group.
Setup pile(bool rotation_law) {
  const Material alumina{"alumina", 3600.0, 2.0e9, 0.25}, steel{"steel", 7800.0, 2.0e11, 0.3};
  Setup s;
  s.sim = std::make_unique<Simulation>(SimulationSettings{1e-7, Integrator::forward_euler, Vec3::Zero(), 2e-4});
  const int a = s.sim->interactions().add_material(alumina), b = s.sim->interactions().add_material(steel);
  ContactLawSpec spec;
  spec.normal.model = NormalModel::hertz;
  spec.tangential.model = TangentialModel::linear_ratio;
  spec.tangential.stiffness_ratio = 0.2;
  spec.friction_coefficient = 0.3;
  for (auto [m, n] : {std::pair{a, a}, std::pair{a, b}, std::pair{b, b}}) {
    spec.material_a = m == a ? alumina : steel;
    spec.material_b = n == a ? alumina : steel;
    if (rotation_law)
      s.sim->interactions().set(m, n, std::make_unique<NoLoadLaw>(), spec);
    else
      s.sim->interactions().set(m, n, spec);
  }
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const int per_row = 40;
  for (int row = 0; row < 2; ++row) {
    double x = 0.0, previous_r = 0.0;
    for (int k = 0; k < per_row; ++k) {
      ParticleSpec p;
      p.id = row * per_row + k;
      const bool big = (k * 7 + row) % 3 == 0;
      p.radius_m = big ? 1.5e-3 : 1.0e-3;
      p.material = (k / 3 + row) % 2 == 0 ? a : b;  // runs of three: a-a, a-b and b-b neighbours
      p.density_kg_per_m3 = p.material == a ? alumina.density_kg_per_m3 : steel.density_kg_per_m3;
      const double smaller = std::min(p.radius_m, previous_r > 0 ? previous_r : p.radius_m);
      const double press = 0.02 * (0.5 + 0.5 * std::abs(unit(rng))) * smaller;
      x += k == 0 ? 0.0 : previous_r + p.radius_m - press;
      p.position_m = Vec3(x, 1e-4 * unit(rng), row * 2.0e-3 + 1e-4 * unit(rng));
      p.velocity_m_per_s = Vec3(unit(rng), unit(rng), unit(rng));
      p.angular_velocity_rad_per_s = 100.0 * Vec3(unit(rng), unit(rng), unit(rng));
      p.motion = k % 5 == 2 ? Motion::prescribed : Motion::integrated;
      previous_r = p.radius_m;
      s.sim->particles().add(p);
      s.specs.push_back(p);
    }
  }
  return s;
}

double mass_of(const ParticleSpec& p) { return 4.0 / 3.0 * M_PI * std::pow(p.radius_m, 3) * p.density_kg_per_m3; }

void check_kinematics(bool rotation_law) {
  Setup s = pile(rotation_law);
  s.sim->step();
  const ParticleStore& store = s.sim->particles();
  std::map<int, std::size_t> per_group;
  std::size_t contacts = 0;
  for (std::size_t g = 0; g < s.sim->contact_group_count(); ++g)
    s.sim->for_each_contact_in_group(g, [&](const ContactRef& ref, const ContactKinematics& k, const ContactResult&) {
      ++contacts;
      ++per_group[static_cast<int>(g)];
      const ParticleSpec& a = s.specs[static_cast<std::size_t>(store.id[ref.i])];
      const ParticleSpec& b = s.specs[static_cast<std::size_t>(store.id[ref.j])];
      const Vec3 d = a.position_m - b.position_m;
      const double dist = d.norm(), delta = a.radius_m + b.radius_m - dist;
      const Vec3 n = d / dist;
      const double lever_a = a.radius_m - 0.5 * delta, lever_b = b.radius_m - 0.5 * delta;
      const Vec3 v_rel = a.velocity_m_per_s - b.velocity_m_per_s -
                         (lever_a * a.angular_velocity_rad_per_s + lever_b * b.angular_velocity_rad_per_s).cross(n);
      const double rate = -v_rel.dot(n);
      const Vec3 v_t = v_rel + rate * n;
      const double inverse_a = a.motion == Motion::integrated ? 1.0 / mass_of(a) : 0.0;
      const double inverse_b = b.motion == Motion::integrated ? 1.0 / mass_of(b) : 0.0;
      CHECK((k.normal - n).norm() < 1e-14);
      CHECK(k.overlap_m == Approx(delta).epsilon(1e-9));
      CHECK(ref.lever_i_m == Approx(lever_a).epsilon(1e-13));
      CHECK(ref.lever_j_m == Approx(lever_b).epsilon(1e-13));
      CHECK(k.overlap_rate_m_per_s == Approx(rate).margin(1e-12));
      CHECK((k.tangential_velocity_m_per_s - v_t).norm() < 1e-12);
      CHECK(k.effective_radius_m == Approx(a.radius_m * b.radius_m / (a.radius_m + b.radius_m)).epsilon(1e-14));
      CHECK(k.effective_mass_kg == Approx(1.0 / (inverse_a + inverse_b)).epsilon(1e-13));
      if (rotation_law)
        CHECK(k.relative_angular_velocity_rad_per_s == a.angular_velocity_rad_per_s - b.angular_velocity_rad_per_s);
      else
        CHECK(k.relative_angular_velocity_rad_per_s == Vec3::Zero());  // the batch holds no such arrays
    });
  // Every pressed neighbour along a row touches; the contacts come in more than one group (the
  // interactions of the two materials), and groups larger than a SIMD width.
  CHECK(contacts >= 78);
  CHECK(per_group.size() >= 2);
  std::size_t largest = 0;
  for (const auto& [group, count] : per_group) largest = std::max(largest, count);
  CHECK(largest > 16);
}

}  // namespace

TEST_CASE("Force pass: each contact's kinematics are those of its two particles", "[simulation][contact]") {
  SECTION("built-in law, without the relative rotation arrays") { check_kinematics(false); }
  SECTION("a law that reads the relative angular velocity") { check_kinematics(true); }
}
