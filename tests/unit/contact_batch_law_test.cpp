// The built-in law evaluates a batch in one vectorised loop (several contacts per instruction,
// a scalar remainder). Every contact of a large batch, sticking and sliding ones side by side in
// the same SIMD registers, must get what the law's equations give it alone, written here from the
// formulas without libdem's contact code:
//   k_n = 2 E* sqrt(R* delta), F_total = 4/3 E* sqrt(R*) delta^1.5      (Hertz; Johnson 1985, 4.23)
//   F_el = F_total, or max(0, F_el,prev + k_n (delta - delta_prev))     (incremental)
//   k_t = ratio k_n, or 8 G* sqrt(R* delta)                             (Mindlin)
//   eta = 2 sqrt(m* k) for both directions (the "study" damping rule),  F_n = F_el + eta_n d(delta)/dt
//   xi turned into the tangent plane keeping its length, xi += v_t dt, F_t = -k_t xi - eta_t v_t;
//   if |F_t| > mu max(F_n, 0): F_t scaled to that limit and xi = -F_t / k_t;
//   with the spring-force slider (LIGGGHTS 3.8): if |k_t xi| > mu |F_n|: F_t = -k_t xi scaled to
//   mu |F_n| and xi = -F_t / k_t, else F_t = -k_t xi - eta_t v_t.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>

#include "dem/contact/contact_law_registry.h"
#include "dem/particles/material.h"
#include "dem/simulation/simulation.h"

using namespace dem;

namespace {
constexpr double dt = 2e-6, mu = 0.3;

struct Case {
  const char* name;
  NormalModel normal;
  bool incremental;
  TangentialModel tangential;
  CoulombSlider slider = CoulombSlider::trial_force;
};

ContactLawSpec spec_for(const Case& c, const Material& m) {
  ContactLawSpec s;
  s.material_a = s.material_b = m;
  s.normal.model = c.normal;
  s.normal.stiffness_N_per_m = 2.0e5;
  s.normal.incremental = c.incremental;
  s.tangential.model = c.tangential;
  s.tangential.stiffness_ratio = 0.2;
  s.tangential.slider = c.slider;
  s.damping.rule = DampingRule::study;
  s.friction_coefficient = c.tangential == TangentialModel::none ? 0.0 : mu;
  return s;
}

/// One contact by the equations of the file comment.
ContactResult reference(const Case& c, const Material& m, const ContactKinematics& k, ContactHistory& h) {
  const double e_star = m.youngs_modulus_Pa / (2.0 * (1.0 - m.poisson_ratio * m.poisson_ratio));
  const double g_star = m.shear_modulus_Pa() / (2.0 * (2.0 - m.poisson_ratio));
  const double delta = k.overlap_m, r = k.effective_radius_m;
  const bool hertz = c.normal == NormalModel::hertz;
  const double k_n = hertz ? 2.0 * e_star * std::sqrt(r * delta) : 2.0e5;
  const double total = hertz ? 4.0 / 3.0 * e_star * std::sqrt(r) * std::pow(delta, 1.5) : 2.0e5 * delta;
  double elastic = total;
  if (c.incremental) {
    elastic = std::max(0.0, h.normal_force_N + k_n * (delta - h.overlap_m));
    h.normal_force_N = elastic;
    h.overlap_m = delta;
  }
  ContactResult out;
  const double eta_n = 2.0 * std::sqrt(k.effective_mass_kg * k_n);
  out.normal_force_N = elastic + eta_n * k.overlap_rate_m_per_s;
  out.normal_damping_power_W = eta_n * k.overlap_rate_m_per_s * k.overlap_rate_m_per_s;
  out.elastic_energy_J = hertz ? 0.4 * total * delta : 0.5 * k_n * delta * delta;
  if (c.tangential == TangentialModel::none) return out;
  const double k_t = c.tangential == TangentialModel::mindlin ? 8.0 * g_star * std::sqrt(r * delta) : 0.2 * k_n;
  const double eta_t = 2.0 * std::sqrt(k.effective_mass_kg * k_t);
  Vec3& xi = h.tangential_displacement_m;
  const double length = xi.norm();
  xi -= k.normal * k.normal.dot(xi);
  if (xi.norm() > 0.0) xi *= length / xi.norm();
  const Vec3& v_t = k.tangential_velocity_m_per_s;
  xi += v_t * k.time_step_s;
  const bool spring_test = c.slider == CoulombSlider::spring_force;
  out.tangential_force_N = spring_test ? Vec3(-k_t * xi) : Vec3(-k_t * xi - eta_t * v_t);
  const double limit = mu * (spring_test ? std::abs(out.normal_force_N) : std::max(out.normal_force_N, 0.0));
  out.sliding = out.tangential_force_N.norm() > limit;
  if (!out.sliding && spring_test) out.tangential_force_N -= eta_t * v_t;
  if (out.sliding) {
    out.tangential_force_N *= limit / out.tangential_force_N.norm();
    xi = -out.tangential_force_N / k_t;
    out.friction_power_W = -out.tangential_force_N.dot(v_t);
  } else {
    out.tangential_damping_power_W = eta_t * v_t.squaredNorm();
  }
  out.elastic_energy_J += 0.5 * k_t * xi.squaredNorm();
  return out;
}

/// Random contacts of 3 mm alumina balls: overlaps of 0.01-10 um, springs and speeds at which
/// some contacts slide and others stick.
void fill(ContactBatch& batch, std::size_t n, double spring_scale, double e_star, std::mt19937& rng) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0), fraction(0.0, 1.0);
  batch.clear();
  batch.set_time_step_s(dt);
  for (std::size_t c = 0; c < n; ++c) {
    ContactKinematics k;
    k.normal = Vec3(unit(rng), unit(rng), unit(rng)).normalized();
    k.overlap_m = 1e-8 * std::pow(1e3, fraction(rng));
    // Speeds at which the dashpots and the springs are of the size of the Coulomb limit (F_n
    // grows as delta^1.5, the dashpots as delta^0.25).
    const double speed = 0.01 * std::pow(k.overlap_m / 1e-6, 1.25);
    k.overlap_rate_m_per_s = speed * unit(rng);
    const Vec3 v = speed * Vec3(unit(rng), unit(rng), unit(rng));
    k.tangential_velocity_m_per_s = v - k.normal * k.normal.dot(v);
    k.effective_radius_m = 0.75e-3;
    k.effective_mass_kg = 2.5e-5 * (0.5 + fraction(rng));
    k.time_step_s = dt;
    ContactHistory h;
    // |k_t xi| = mu F_total at xi = delta for k_t = k_n/5 and mu = 0.3.
    h.tangential_displacement_m =
        spring_scale * k.overlap_m * fraction(rng) * Vec3(unit(rng), unit(rng), unit(rng)).normalized();
    h.normal_force_N = 4.0 / 3.0 * e_star * std::sqrt(k.effective_radius_m) * std::pow(k.overlap_m, 1.5) *
                       (0.8 + 0.4 * fraction(rng));
    h.overlap_m = k.overlap_m * (0.9 + 0.2 * fraction(rng));
    batch.append(k, h);
  }
}

/// A user law with a rolling-resistance-like torque and no force: extra torque on i = -c (w_i - w_j).
class SpinDashpotLaw final : public ContactLawBase<SpinDashpotLaw> {
 public:
  static constexpr double coefficient_N_m_s = 2e-6;
  ContactResult evaluate_contact(const ContactKinematics& c, ContactHistory&) const {
    ContactResult r;
    r.extra_torque_on_i_N_m = -coefficient_N_m_s * c.relative_angular_velocity_rad_per_s;
    return r;
  }
  double stiffness_N_per_m(double, double) const override { return 1.0; }
};

double relative_difference(double a, double b) {
  const double scale = std::max(std::abs(a), std::abs(b));
  return scale == 0.0 ? 0.0 : std::abs(a - b) / scale;
}
double relative_difference(const Vec3& a, const Vec3& b) {
  const double scale = std::max(a.norm(), b.norm());
  return scale == 0.0 ? 0.0 : (a - b).norm() / scale;
}
}  // namespace

TEST_CASE("Built-in law: each contact of a vectorised batch gets what its equations give it alone",
          "[contact]") {
  const Material alumina{"alumina", 3600.0, 2.0e9, 0.25};
  const Case cases[] = {{"Hertz, k_t = k_n/5", NormalModel::hertz, false, TangentialModel::linear_ratio},
                        {"incremental Hertz, k_t = k_n/5", NormalModel::hertz, true, TangentialModel::linear_ratio},
                        {"Hertz, Mindlin", NormalModel::hertz, false, TangentialModel::mindlin},
                        {"linear, k_t = k_n/5", NormalModel::linear, false, TangentialModel::linear_ratio},
                        {"Hertz, frictionless", NormalModel::hertz, false, TangentialModel::none},
                        {"Hertz, Mindlin, spring-force slider", NormalModel::hertz, false, TangentialModel::mindlin,
                         CoulombSlider::spring_force},
                        {"incremental Hertz, k_t = k_n/5, spring-force slider", NormalModel::hertz, true,
                         TangentialModel::linear_ratio, CoulombSlider::spring_force}};
  std::mt19937 rng(12345);
  for (const Case& c : cases)
    // 1 and 7 contacts run only the scalar remainder; 203 = 25 x 8 + 3 fills AVX-512 registers too.
    for (std::size_t n : {1u, 7u, 203u}) {
      const auto law = ContactLawRegistry::global().create(spec_for(c, alumina));
      ContactBatch batch;
      // Springs of up to 2 delta (k_t = k_n/5) or 0.3 delta (Mindlin's k_t is 0.86 k_n here):
      // about half of the contacts slide.
      const double spring_scale = c.tangential == TangentialModel::mindlin ? 0.3 : 2.0;
      fill(batch, n, spring_scale, effective_youngs_modulus_Pa(alumina, alumina), rng);
      std::vector<ContactHistory> histories(n);
      for (std::size_t k = 0; k < n; ++k) histories[k] = batch.history(k);
      double worst = 0.0;
      std::size_t sliding = 0, sticking_above_limit = 0;
      // Two passes: the second starts from the histories the first wrote.
      for (int pass = 0; pass < 2; ++pass) {
        law->evaluate(batch);
        for (std::size_t k = 0; k < n; ++k) {
          const ContactResult expected = reference(c, alumina, batch.kinematics(k), histories[k]);
          const ContactResult got = batch.result(k);
          const ContactHistory kept = batch.history(k);
          CHECK(got.sliding == expected.sliding);
          sliding += got.sliding;
          sticking_above_limit += !got.sliding && got.tangential_force_N.norm() > mu * std::abs(got.normal_force_N);
          worst = std::max({worst, relative_difference(got.normal_force_N, expected.normal_force_N),
                            relative_difference(got.tangential_force_N, expected.tangential_force_N),
                            relative_difference(got.elastic_energy_J, expected.elastic_energy_J),
                            relative_difference(got.normal_damping_power_W, expected.normal_damping_power_W),
                            relative_difference(got.tangential_damping_power_W, expected.tangential_damping_power_W),
                            relative_difference(got.friction_power_W, expected.friction_power_W),
                            relative_difference(kept.tangential_displacement_m, histories[k].tangential_displacement_m),
                            relative_difference(kept.normal_force_N, histories[k].normal_force_N)});
          CHECK(got.extra_torque_on_i_N_m == Vec3::Zero());
        }
      }
      INFO(c.name << ", " << n << " contacts: " << sliding << " of " << 2 * n
                  << " evaluations sliding; worst relative difference " << worst);
      CHECK(worst < 1e-12);
      if (n == 203 && c.tangential != TangentialModel::none) {
        CHECK(sliding > 40);         // both branches of the slider in the vector loop
        CHECK(sliding < 2 * n - 40);
        // Only the spring-force rule lets the dashpot take a sticking contact past the limit.
        if (c.slider == CoulombSlider::spring_force) CHECK(sticking_above_limit > 10);
        else CHECK(sticking_above_limit == 0);
      }
    }
}

TEST_CASE("Contact laws say which optional parts they use; batches hold rotation arrays only if used", "[contact]") {
  const Material alumina{"alumina", 3600.0, 2.0e9, 0.25};
  auto used = [&](const Case& c) { return ContactLawRegistry::global().create(spec_for(c, alumina))->fields_used(); };
  using Fields = ContactFieldsUsed;
  CHECK(used({"", NormalModel::hertz, false, TangentialModel::linear_ratio}) ==
        Fields{.relative_rotation = false, .tangential_spring = true, .normal_history = false});
  CHECK(used({"", NormalModel::hertz, true, TangentialModel::linear_ratio}) ==
        Fields{.relative_rotation = false, .tangential_spring = true, .normal_history = true});
  CHECK(used({"", NormalModel::linear, false, TangentialModel::none}) ==
        Fields{.relative_rotation = false, .tangential_spring = false, .normal_history = false});
  CHECK(SpinDashpotLaw{}.fields_used() == Fields{});  // a user law holds everything unless it says otherwise
  const ContactLawSpec spec = spec_for({"Hertz, k_t = k_n/5", NormalModel::hertz, false, TangentialModel::linear_ratio}, alumina);

  // Two touching balls, one spinning: the user law's extra torque reaches both, opposite.
  auto sim = std::make_unique<Simulation>(SimulationSettings{dt, Integrator::forward_euler, Vec3::Zero(), 1e-4});
  const int m = sim->interactions().add_material(alumina);
  sim->interactions().set(m, m, std::make_unique<SpinDashpotLaw>(), spec);
  const double radius = 1.5e-3;
  sim->particles().add({0, m, radius, alumina.density_kg_per_m3, {0, 0, 0}, {0, 0, 0}, {0, 0, 30}});
  sim->particles().add({1, m, radius, alumina.density_kg_per_m3, {2 * radius - 1e-6, 0, 0}, {0, 0, 0}, {0, 5, 10}});
  sim->step();
  const Vec3 expected = -SpinDashpotLaw::coefficient_N_m_s * Vec3(0, -5, 20);
  const ParticleStore& p = sim->particles();
  CHECK((p.torque_N_m[p.index_of(0)] - expected).norm() < 1e-15 * expected.norm());
  CHECK((p.torque_N_m[p.index_of(1)] + expected).norm() < 1e-15 * expected.norm());
  std::size_t contacts = 0;
  sim->for_each_contact([&](const ContactRef&, const ContactKinematics& k, const ContactResult& r) {
    ++contacts;
    CHECK(k.relative_angular_velocity_rad_per_s == Vec3(0, -5, 20));
    CHECK(r.extra_torque_on_i_N_m == expected);
  });
  CHECK(contacts == 1);

  // Without them a batch takes 24 arrays instead of 30, and a copy keeps its contacts.
  ContactBatch batch;
  batch.set_relative_rotation(false);
  std::mt19937 rng(7);
  fill(batch, 40, 2.0, effective_youngs_modulus_Pa(alumina, alumina), rng);
  ContactBatch full;
  fill(full, 40, 2.0, effective_youngs_modulus_Pa(alumina, alumina), rng);
  CHECK(batch.memory_bytes() * 30 == full.memory_bytes() * 24);
  const ContactBatch copy = batch;
  for (std::size_t k = 0; k < batch.size(); ++k) {
    CHECK(copy.kinematics(k).overlap_m == batch.kinematics(k).overlap_m);
    CHECK(copy.history(k).tangential_displacement_m == batch.history(k).tangential_displacement_m);
    CHECK(copy.kinematics(k).relative_angular_velocity_rad_per_s == Vec3::Zero());
  }
}

namespace {
/// A scene's law, claiming to use every optional part (as any law did before fields_used): its
/// batches and the neighbour list then hold and carry all of them.
class HoldingEverything final : public ContactLaw {
 public:
  explicit HoldingEverything(std::unique_ptr<ContactLaw> law) : law_(std::move(law)) {}
  void evaluate(ContactBatch& batch) const override { law_->evaluate(batch); }
  bool produces_torque() const override { return law_->produces_torque(); }
  double stiffness_N_per_m(double effective_radius_m, double overlap_m) const override {
    return law_->stiffness_N_per_m(effective_radius_m, overlap_m);
  }

 private:
  std::unique_ptr<ContactLaw> law_;
};

struct ClusterRun {
  std::vector<Vec3> x, v, w;
  std::size_t bytes = 0;
  std::size_t fewest_contacts = ~std::size_t{0}, most_contacts = 0;
  double friction_energy_J = 0.0;
};

/// 216 balls of 3 mm in a simple cubic block pressed by 2 um at every contact, with random
/// velocities and spins, 400 steps: contacts open, close and slide.
ClusterRun run_cluster(const ContactLawSpec& spec, bool holding_everything) {
  const Material alumina{"alumina", 3600.0, 2.0e9, 0.25};
  Simulation sim(SimulationSettings{dt, Integrator::velocity_verlet, Vec3::Zero(), 3e-4});
  const int m = sim.interactions().add_material(alumina);
  std::unique_ptr<ContactLaw> law = ContactLawRegistry::global().create(spec);
  if (holding_everything) law = std::make_unique<HoldingEverything>(std::move(law));
  sim.interactions().set(m, m, std::move(law), spec);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double r = 1.5e-3, pitch = 2 * r - 2e-6;
  for (int k = 0; k < 216; ++k)
    sim.particles().add({k, m, r, alumina.density_kg_per_m3, pitch * Vec3(k % 6, (k / 6) % 6, k / 36),
                         0.2 * Vec3(u(rng), u(rng), u(rng)), 100.0 * Vec3(u(rng), u(rng), u(rng))});
  ClusterRun out;
  for (int s = 0; s < 400; ++s) {
    sim.step();
    const ContactTotals& totals = sim.contact_totals();
    out.fewest_contacts = std::min(out.fewest_contacts, totals.pair_contacts);
    out.most_contacts = std::max(out.most_contacts, totals.pair_contacts);
    out.friction_energy_J += totals.friction_power_W * dt;
  }
  const ParticleStore& p = sim.particles();
  for (ParticleId id = 0; id < 216; ++id) {
    const std::size_t k = p.index_of(id);
    out.x.push_back(p.position_m[k]);
    out.v.push_back(p.velocity_m_per_s[k]);
    out.w.push_back(p.angular_velocity_rad_per_s[k]);
  }
  out.bytes = sim.neighbours().memory_bytes();
  return out;
}
}  // namespace

// Dropping the parts a law does not use changes nothing but the memory: the same run, bitwise, as
// with a wrapper that makes the batches and the neighbour list hold and carry all of them.
TEST_CASE("Contact laws: the parts a law does not use change nothing when dropped", "[contact][neighbour]") {
  const Material alumina{"alumina", 3600.0, 2.0e9, 0.25};
  const Case cases[] = {{"Hertz, k_t = k_n/5 (LIGGGHTS' law)", NormalModel::hertz, false, TangentialModel::linear_ratio},
                        {"incremental Hertz, k_t = k_n/5 (the study's)", NormalModel::hertz, true, TangentialModel::linear_ratio},
                        {"Hertz, frictionless", NormalModel::hertz, false, TangentialModel::none}};
  for (const Case& c : cases) {
    INFO(c.name);
    const ContactLawSpec spec = spec_for(c, alumina);
    const ClusterRun dropped = run_cluster(spec, false), held = run_cluster(spec, true);
    CHECK(dropped.x == held.x);
    CHECK(dropped.v == held.v);
    CHECK(dropped.w == held.w);
    // Not a trivial run: the block's 540 contacts open (and some close again), and slide.
    INFO("pair contacts " << dropped.fewest_contacts << " to " << dropped.most_contacts << ", friction "
                          << dropped.friction_energy_J << " J");
    CHECK(dropped.most_contacts == 540);
    CHECK(dropped.fewest_contacts < 400);
    if (c.tangential != TangentialModel::none) CHECK(dropped.friction_energy_J > 0.0);
    // The list's histories: 40 B per candidate held; less when the law drops the spring or the
    // normal history.
    const bool drops_a_part = c.tangential == TangentialModel::none || !c.incremental;
    if (drops_a_part)
      CHECK(dropped.bytes < held.bytes);
    else
      CHECK(dropped.bytes == held.bytes);
  }
}
