#pragma once
// Explicit time integrators for translation and rotation of the integrated particles.
// forward_euler:    x += v dt, v += a dt (both from the state at t; the source study's scheme; order 1)
// symplectic_euler: v += a dt, x += v dt (semi-implicit; order 1, bounded energy error)
// velocity_verlet:  v += a dt/2, x += v dt, new forces, v += a dt/2 (order 2)
#include <optional>
#include <string>
#include <string_view>

#include "dem/particles/particle_store.h"

namespace dem {

enum class Integrator { forward_euler, symplectic_euler, velocity_verlet };

std::string_view to_string(Integrator integrator);
/// The integrator of that name, or nothing.
std::optional<Integrator> integrator_from_string(std::string_view name);
/// Order of accuracy of the scheme (1 or 2).
int order_of_accuracy(Integrator integrator);

/// v += F/m dt and omega += T/I dt for every integrated particle.
void kick(ParticleStore& particles, double dt_s);
/// x += v dt for every integrated particle.
void drift(ParticleStore& particles, double dt_s);

/// The same updates for one integrated particle k, for loops that fuse them with other work. The
/// store's arrays are held as plain pointers: Eigen's vector stores may alias anything, and a loop
/// that reads them through the store's vectors loads each array's start again after every store
/// (the one-thread step of the reference case took 1.009 times as long so). Valid until the store
/// grows or is reordered.
struct IntegratedArrays {
  explicit IntegratedArrays(ParticleStore& p)
      : position_m(p.position_m.data()), velocity_m_per_s(p.velocity_m_per_s.data()),
        angular_velocity_rad_per_s(p.angular_velocity_rad_per_s.data()), force_N(p.force_N.data()),
        torque_N_m(p.torque_N_m.data()), mass_kg(p.mass_kg.data()),
        moment_of_inertia_kg_m2(p.moment_of_inertia_kg_m2.data()),
        motion(p.motion.data()) {}

  void kick_translation(std::size_t k, double dt_s) const { velocity_m_per_s[k] += force_N[k] * (dt_s / mass_kg[k]); }
  void kick_rotation(std::size_t k, double dt_s) const {
    angular_velocity_rad_per_s[k] += torque_N_m[k] * (dt_s / moment_of_inertia_kg_m2[k]);
  }
  void drift(std::size_t k, double dt_s) const { position_m[k] += velocity_m_per_s[k] * dt_s; }

  Vec3 *const position_m, *const velocity_m_per_s, *const angular_velocity_rad_per_s, *const force_N, *const torque_N_m;
  const double *const mass_kg, *const moment_of_inertia_kg_m2;
  const Motion* const motion;
};

}  // namespace dem
