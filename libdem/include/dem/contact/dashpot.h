#pragma once
// Viscous dashpots: c = factor * sqrt(m* k) + coefficient, for the normal and tangential
// directions, so that restitution-based, explicit and the study's eta = 2 sqrt(m k) damping are
// one expression with different numbers.
#include <cmath>

#include "dem/contact/contact_law_spec.h"

namespace dem {

struct Dashpot {
  double factor = 0.0;                     ///< multiplies sqrt(m* k)
  double coefficient_N_s_per_m = 0.0;      ///< constant part
  double coefficient(double effective_mass_kg, double stiffness_N_per_m) const {
    return from_root(std::sqrt(effective_mass_kg * stiffness_N_per_m));
  }
  /// The same from sqrt(m* k), for a law that has it already.
  double from_root(double root_mass_stiffness) const { return factor * root_mass_stiffness + coefficient_N_s_per_m; }
};

struct DashpotPair {
  Dashpot normal, tangential;
};

/// The dashpots the spec asks for (restitution converted by the law's own closed form or ODE).
DashpotPair make_dashpots(const ContactLawSpec& spec);

}  // namespace dem
