#pragma once
// Shared setup of the benchmarks: a dense random packing of the mill's media, the contact laws
// compared, and a frozen batch of the packing's contacts for timing a law on its own.
#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <random>
#include <vector>

#include "dem/contact/contact_law.h"
#include "dem/contact/contact_law_spec.h"
#include "dem/simulation/simulation.h"
#include "user_linear_law.h"

namespace dem::bench {

inline Material media() { return {"alumina", 3600.0, 2.0e9, 0.25}; }  // the reference case's balls
inline constexpr double media_radius_m = 1.5e-3;
inline constexpr double time_step_s = 2.0e-6;  // the reference case's step
inline constexpr std::size_t force_loop_particles = 20000;

/// n spheres of the media on a face-centred cubic lattice whose nearest-neighbour distance is
/// 0.995 diameters, each centre moved by a uniform random offset of up to 0.5% of a diameter per
/// axis (so most of the 12 neighbours touch, at random overlaps), with random velocities
/// (+-0.1 m/s per component) and spins (+-100 rad/s). Lattice order, as after a spatial sort.
inline void add_dense_packing(ParticleStore& store, std::size_t n, int material, unsigned seed = 1) {
  const double d = 2.0 * media_radius_m;
  const double cell_m = std::sqrt(2.0) * 0.995 * d;
  const auto cells = static_cast<int>(std::ceil(std::cbrt(static_cast<double>(n) / 4.0)));
  const Vec3 sites[4] = {{0, 0, 0}, {0.5, 0.5, 0}, {0.5, 0, 0.5}, {0, 0.5, 0.5}};
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  auto random_vec = [&](double scale) -> Vec3 { return Vec3(unit(rng), unit(rng), unit(rng)) * scale; };
  for (int k = 0; k < cells; ++k)
    for (int j = 0; j < cells; ++j)
      for (int i = 0; i < cells; ++i)
        for (const Vec3& site : sites) {
          if (store.size() == n) return;
          const Vec3 centre = (Vec3(i, j, k) + site) * cell_m + random_vec(0.005 * d);
          store.add({-1, material, media_radius_m, media().density_kg_per_m3, centre, random_vec(0.1), random_vec(100.0)});
        }
}

enum class LawCase { hertz_ratio, hertz_frictionless, hertz_mindlin, linear_none, user_linear };

inline ContactLawSpec law_spec(LawCase c) {
  ContactLawSpec s;
  switch (c) {
    case LawCase::hertz_ratio:  // the source study's law
      s.normal.incremental = true;
      s.tangential = {TangentialModel::linear_ratio, 0.2};
      s.damping.rule = DampingRule::study;
      s.friction_coefficient = 0.2;
      break;
    case LawCase::hertz_frictionless:  // the same normal law, no tangential force: what friction costs
      s.normal.incremental = true;
      s.damping.rule = DampingRule::study;
      break;
    case LawCase::hertz_mindlin:
      s.tangential.model = TangentialModel::mindlin;
      s.damping.rule = DampingRule::restitution;
      s.damping.restitution = 0.9;
      s.friction_coefficient = 0.2;
      break;
    case LawCase::user_linear:
      register_user_linear_law();
      s.law = user_linear_name;
      [[fallthrough]];
    case LawCase::linear_none:
      s.normal = {NormalModel::linear, 2.0e5};  // about the Hertz tangent stiffness at the packing's overlaps
      s.damping.rule = DampingRule::restitution;
      s.damping.restitution = 0.9;
      break;
  }
  return s;
}

/// The touching contacts of a simulation's last force evaluation, with fresh histories.
inline ContactBatch frozen_batch(const Simulation& sim) {
  ContactBatch batch;
  batch.set_time_step_s(sim.settings().time_step_s);
  sim.for_each_contact([&](const ContactRef&, const ContactKinematics& k, const ContactResult&) {
    batch.append(k, ContactHistory{});
  });
  return batch;
}

/// The packing as a simulation with one law, started (forces and contacts evaluated once), with
/// its contacts frozen at that state and the state kept, so that every benchmark starts from the
/// same contacts whatever ran before. Its steps keep no contact records.
struct PackedScene {
  std::unique_ptr<Simulation> sim;
  ContactBatch contacts;
  std::vector<Vec3> position_m, velocity_m_per_s, angular_velocity_rad_per_s, force_N, torque_N_m;

  PackedScene(std::size_t n, LawCase law)
      : sim(std::make_unique<Simulation>(
            SimulationSettings{time_step_s, Integrator::velocity_verlet, Vec3::Zero(), 0.0})) {
    const int m = sim->interactions().add_material(media());
    sim->interactions().set(m, m, law_spec(law));
    add_dense_packing(sim->particles(), n, m);
    sim->step();
    contacts = frozen_batch(*sim);
    sim->set_keep_contact_records(false);
    const ParticleStore& p = sim->particles();
    position_m = p.position_m;
    velocity_m_per_s = p.velocity_m_per_s;
    angular_velocity_rad_per_s = p.angular_velocity_rad_per_s;
    force_N = p.force_N;
    torque_N_m = p.torque_N_m;
  }
  /// Puts the particles back in the kept state, forces included (Verlet's first half kick uses
  /// them); contact histories go on.
  void restore() {
    ParticleStore& p = sim->particles();
    p.position_m = position_m;
    p.velocity_m_per_s = velocity_m_per_s;
    p.angular_velocity_rad_per_s = angular_velocity_rad_per_s;
    p.force_N = force_N;
    p.torque_N_m = torque_N_m;
  }
};

/// Built once per key and kept: Google Benchmark calls a benchmark function many times.
template <class Key, class Make>
auto& cached(const Key& key, Make make) {
  static std::map<Key, decltype(make())> cache;
  auto it = cache.find(key);
  if (it == cache.end()) it = cache.emplace(key, make()).first;
  return *it->second;
}

}  // namespace dem::bench
