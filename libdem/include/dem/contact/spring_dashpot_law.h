#pragma once
// The built-in law: an elastic normal force with a viscous dashpot, and optionally a tangential
// spring-dashpot with a Coulomb slider. Composed from small parts; one instantiation per
// (normal, tangential) pair, chosen once when the interaction is built.
#include <algorithm>
#include <cmath>

#include "dem/contact/contact_law.h"
#include "dem/contact/dashpot.h"
#include "dem/contact/normal_force.h"
#include "dem/contact/tangential_spring.h"
#include "dem/contact/tangential_stiffness.h"

namespace dem {

template <class Normal, class Tangential>
class SpringDashpotLaw : public ContactLawBase<SpringDashpotLaw<Normal, Tangential>> {
 public:
  SpringDashpotLaw(Normal normal, Tangential tangential, DashpotPair dashpots, double friction)
      : normal_(normal), tangential_(tangential), dashpots_(dashpots), friction_(friction) {
    if constexpr (requires { tangential_.root_ratio(); }) root_ratio_ = tangential_.root_ratio();
  }

  ContactResult evaluate_contact(const ContactKinematics& c, ContactHistory& h) const {
    ContactResult r;
    const NormalElastic elastic = normal_.elastic(c, h);
    const double root_mass_stiffness = std::sqrt(c.effective_mass_kg * elastic.stiffness_N_per_m);
    const double c_n = dashpots_.normal.from_root(root_mass_stiffness);
    r.normal_force_N = elastic.force_N + c_n * c.overlap_rate_m_per_s;
    r.normal_damping_power_W = c_n * c.overlap_rate_m_per_s * c.overlap_rate_m_per_s;
    r.elastic_energy_J = elastic.energy_J;
    if constexpr (Tangential::active) {
      const double k_t = tangential_.stiffness(c, elastic.stiffness_N_per_m);
      const Vec3& v_t = c.tangential_velocity_m_per_s;
      Vec3& spring = h.tangential_displacement_m;
      tangential_spring::rotate_into_tangent_plane(spring, c.normal);
      tangential_spring::integrate(spring, v_t, c.time_step_s);
      // A constant stiffness ratio saves a square root per contact.
      double c_t;
      if constexpr (requires { tangential_.root_ratio(); })
        c_t = dashpots_.tangential.from_root(root_ratio_ * root_mass_stiffness);
      else
        c_t = dashpots_.tangential.coefficient(c.effective_mass_kg, k_t);
      r.tangential_force_N = -k_t * spring - c_t * v_t;
      const double limit = friction_ * std::max(r.normal_force_N, 0.0);
      r.sliding = tangential_spring::cap_at_coulomb_limit(r.tangential_force_N, spring, k_t, limit);
      if (r.sliding)
        r.friction_power_W = -r.tangential_force_N.dot(v_t);
      else
        r.tangential_damping_power_W = c_t * v_t.squaredNorm();
      r.elastic_energy_J += 0.5 * k_t * spring.squaredNorm();
    }
    return r;
  }

  double stiffness_N_per_m(double effective_radius_m, double overlap_m) const override {
    return normal_.stiffness_N_per_m(effective_radius_m, overlap_m);
  }
  bool produces_torque() const override { return Tangential::active; }

 private:
  Normal normal_;
  Tangential tangential_;
  DashpotPair dashpots_;
  double friction_;
  double root_ratio_ = 0.0;  ///< sqrt(k_t / k_n) where the tangential part has one
};

}  // namespace dem
