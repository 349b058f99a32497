#pragma once
// A user-defined law, written here outside the library the way a user would: the built-in linear
// spring with a restitution dashpot and no tangential force, typed again as user code, so that its
// speed can be held against SpringDashpotLaw<LinearNormal, NoTangential> doing the same arithmetic.
#include <cmath>
#include <memory>

#include "dem/contact/contact_law.h"
#include "dem/contact/contact_law_registry.h"
#include "dem/contact/restitution.h"
#include "dem/core/error.h"

namespace dem::bench {

inline constexpr const char* user_linear_name = "user_linear";

class UserLinearLaw : public ContactLawBase<UserLinearLaw> {
 public:
  UserLinearLaw(double stiffness_N_per_m, double damping_factor)
      : stiffness_N_per_m_(stiffness_N_per_m), damping_factor_(damping_factor) {}

  ContactResult evaluate_contact(const ContactKinematics& c, ContactHistory&) const {
    ContactResult r;
    // c_n = 2 zeta sqrt(m* k_n), zeta from the restitution (damped linear oscillator).
    const double c_n = damping_factor_ * std::sqrt(c.effective_mass_kg * stiffness_N_per_m_);
    r.normal_force_N = stiffness_N_per_m_ * c.overlap_m + c_n * c.overlap_rate_m_per_s;
    r.normal_damping_power_W = c_n * c.overlap_rate_m_per_s * c.overlap_rate_m_per_s;
    r.elastic_energy_J = 0.5 * stiffness_N_per_m_ * c.overlap_m * c.overlap_m;
    return r;
  }
  double stiffness_N_per_m(double, double) const override { return stiffness_N_per_m_; }

 private:
  double stiffness_N_per_m_;
  double damping_factor_;
};

/// Adds "user_linear" (spec.normal.stiffness_N_per_m, spec.damping.restitution) to the global registry.
inline void register_user_linear_law() {
  ContactLawRegistry& registry = ContactLawRegistry::global();
  if (registry.contains(user_linear_name)) return;
  registry.add(user_linear_name, [](const ContactLawSpec& spec) -> std::unique_ptr<ContactLaw> {
    if (spec.damping.rule != DampingRule::restitution)
      throw InputError("contact law 'user_linear': damping.rule must be restitution");
    return std::make_unique<UserLinearLaw>(spec.normal.stiffness_N_per_m,
                                           2.0 * linear_damping_ratio_for_restitution(spec.damping.restitution));
  });
}

}  // namespace dem::bench
