#pragma once
// The built-in law: an elastic normal force with a viscous dashpot, and optionally a tangential
// spring-dashpot with a Coulomb slider. Composed from small parts; one instantiation per
// (normal, tangential, slider rule), chosen once when the interaction is built. Its loop runs over the
// batch's arrays in plain doubles, so the compiler evaluates several contacts per instruction.
#include <algorithm>
#include <cmath>
#include <cstddef>

#include "dem/contact/contact_law.h"
#include "dem/contact/dashpot.h"
#include "dem/contact/normal_force.h"
#include "dem/contact/tangential_spring.h"
#include "dem/contact/tangential_stiffness.h"
#include "dem/core/independent_iterations.h"
#include "dem/core/plain_vec3.h"

namespace dem {

template <class Normal, class Tangential, CoulombSlider Slider = CoulombSlider::trial_force>
class SpringDashpotLaw final : public ContactLaw {
 public:
  SpringDashpotLaw(Normal normal, Tangential tangential, DashpotPair dashpots, double friction)
      : normal_(normal), tangential_(tangential), dashpots_(dashpots), friction_(friction) {
    if constexpr (requires { tangential_.root_ratio(); }) root_ratio_ = tangential_.root_ratio();
  }

  void evaluate(ContactBatch& batch) const override {
    using F = ContactField;
    const std::size_t n = batch.size();
    const ContactColumns b = batch.columns();
    const double dt = b.time_step_s;
    const double *nx = b[F::normal_x], *ny = b[F::normal_y], *nz = b[F::normal_z];
    const double *overlap = b[F::overlap_m], *rate = b[F::overlap_rate_m_per_s];
    const double *vx = b[F::tangential_velocity_x], *vy = b[F::tangential_velocity_y],
                 *vz = b[F::tangential_velocity_z];
    const double *radius = b[F::effective_radius_m], *mass = b[F::effective_mass_kg];
    double *sx = b[F::spring_x], *sy = b[F::spring_y], *sz = b[F::spring_z];
    double *history_force = b[F::history_normal_force_N], *history_overlap = b[F::history_overlap_m];
    double *normal_force = b[F::normal_force_N], *fx = b[F::tangential_force_x], *fy = b[F::tangential_force_y],
           *fz = b[F::tangential_force_z];
    double *energy = b[F::elastic_energy_J], *normal_damping = b[F::normal_damping_power_W],
           *tangential_damping = b[F::tangential_damping_power_W], *friction = b[F::friction_power_W],
           *sliding = b[F::sliding];
    // Local copies: the loop then reads the law's parameters from registers, not through `this`.
    const Normal normal_part = normal_;
    const Tangential tangential_part = tangential_;
    const DashpotPair dashpots = dashpots_;
    const double mu = friction_, root_ratio = root_ratio_;
    DEM_INDEPENDENT_ITERATIONS
    for (std::size_t k = 0; k < n; ++k) {
      NormalElastic elastic;
      if constexpr (Normal::keeps_history)
        elastic = normal_part.elastic(radius[k], overlap[k], history_force[k], history_overlap[k]);
      else
        elastic = normal_part.elastic(radius[k], overlap[k]);
      const double root_mass_stiffness = std::sqrt(mass[k] * elastic.stiffness_N_per_m);
      const double c_n = dashpots.normal.from_root(root_mass_stiffness);
      const double f_n = elastic.force_N + c_n * rate[k];
      normal_force[k] = f_n;
      normal_damping[k] = c_n * rate[k] * rate[k];
      double stored = elastic.energy_J;
      PlainVec3 f_t{0.0, 0.0, 0.0};
      double damping_t = 0.0, slip_power = 0.0;
      bool slides = false;
      if constexpr (Tangential::active) {
        const double k_t = tangential_part.stiffness(radius[k], overlap[k], elastic.stiffness_N_per_m);
        const PlainVec3 normal{nx[k], ny[k], nz[k]};
        const PlainVec3 v_t{vx[k], vy[k], vz[k]};
        PlainVec3 spring{sx[k], sy[k], sz[k]};
        tangential_spring::rotate_into_tangent_plane(spring, normal);
        tangential_spring::integrate(spring, v_t, dt);
        // A constant stiffness ratio saves a square root per contact.
        double c_t;
        if constexpr (requires { tangential_part.root_ratio(); })
          c_t = dashpots.tangential.from_root(root_ratio * root_mass_stiffness);
        else
          c_t = dashpots.tangential.coefficient(mass[k], k_t);
        if constexpr (Slider == CoulombSlider::trial_force) {
          f_t = spring * -k_t - v_t * c_t;
          slides = tangential_spring::cap_at_coulomb_limit(f_t, spring, k_t, mu * std::max(f_n, 0.0));
        } else {
          slides = tangential_spring::cap_spring_at_coulomb_limit(f_t, spring, v_t * -c_t, k_t, mu * std::abs(f_n));
        }
        slip_power = slides ? -f_t.dot(v_t) : 0.0;
        damping_t = slides ? 0.0 : c_t * v_t.squaredNorm();
        stored += 0.5 * k_t * spring.squaredNorm();
        sx[k] = spring.x;
        sy[k] = spring.y;
        sz[k] = spring.z;
      }
      fx[k] = f_t.x;
      fy[k] = f_t.y;
      fz[k] = f_t.z;
      energy[k] = stored;
      tangential_damping[k] = damping_t;
      friction[k] = slip_power;
      sliding[k] = slides ? 1.0 : 0.0;
    }
    // No extra torque; a batch built for a law that has one may still hold the arrays.
    for (F f : {F::extra_torque_x, F::extra_torque_y, F::extra_torque_z})
      if (b[f]) std::fill_n(b[f], n, 0.0);
  }

  double stiffness_N_per_m(double effective_radius_m, double overlap_m) const override {
    return normal_.stiffness_N_per_m(effective_radius_m, overlap_m);
  }
  bool produces_torque() const override { return Tangential::active; }
  ContactFieldsUsed fields_used() const override {
    return {.relative_rotation = false, .tangential_spring = Tangential::active, .normal_history = Normal::keeps_history};
  }

 private:
  Normal normal_;
  Tangential tangential_;
  DashpotPair dashpots_;
  double friction_;
  double root_ratio_ = 0.0;  ///< sqrt(k_t / k_n) where the tangential part has one
};

}  // namespace dem
