#pragma once
// Tangential spring stiffness models, each called as
// stiffness(effective_radius_m, overlap_m, normal_stiffness_N_per_m).
#include <cmath>

namespace dem {

/// No tangential force at all: the law skips the tangential update.
struct NoTangential {
  static constexpr bool active = false;
  double stiffness(double, double, double) const { return 0.0; }
};

/// k_t = ratio * k_n, with k_n the normal tangent stiffness (the study: ratio = 1/5).
struct RatioTangential {
  static constexpr bool active = true;
  double ratio;
  double stiffness(double, double, double normal_stiffness_N_per_m) const {
    return ratio * normal_stiffness_N_per_m;
  }
  /// sqrt(k_t / k_n): the law takes the tangential dashpot's sqrt(m* k_t) from the normal one's.
  double root_ratio() const { return std::sqrt(ratio); }
};

/// Mindlin no-slip stiffness k_t = 8 G* sqrt(R* delta) (Mindlin 1949; Di Renzo & Di Maio 2004, eq. 9).
struct MindlinTangential {
  static constexpr bool active = true;
  double effective_shear_modulus_Pa;
  double stiffness(double effective_radius_m, double overlap_m, double) const {
    return 8.0 * effective_shear_modulus_Pa * std::sqrt(effective_radius_m * overlap_m);
  }
};

}  // namespace dem
