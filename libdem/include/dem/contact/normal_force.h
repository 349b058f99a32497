#pragma once
// Elastic normal force models. Each returns the force, the tangent stiffness dF/d(delta)
// (which the dashpots and the tangential spring scale with) and the stored energy.
#include <algorithm>
#include <cmath>

#include "dem/contact/contact_state.h"

namespace dem {

struct NormalElastic {
  double force_N;
  double stiffness_N_per_m;  ///< tangent stiffness dF/d(delta)
  double energy_J;
};

/// Hertz: F = 4/3 E* sqrt(R*) delta^1.5 (Johnson 1985, eq. 4.23); dF/d(delta) = 2 E* sqrt(R* delta).
struct HertzNormal {
  double effective_modulus_Pa;

  static constexpr bool keeps_history = false;  ///< the force follows from the overlap alone

  NormalElastic elastic(double effective_radius_m, double overlap_m) const {
    const double stiffness = stiffness_N_per_m(effective_radius_m, overlap_m);
    const double force = stiffness * overlap_m * (2.0 / 3.0);
    return {force, stiffness, 0.4 * force * overlap_m};
  }
  double stiffness_N_per_m(double effective_radius_m, double overlap_m) const {
    return 2.0 * effective_modulus_Pa * std::sqrt(effective_radius_m * overlap_m);
  }
};

/// Incremental Hertz (the source study): F_{n+1} = F_n + k_n(delta_{n+1}) (delta_{n+1} - delta_n),
/// kept in the contact history and clipped at zero; it drifts from the total form by O(dt). The
/// stored energy is the total form's. A type of its own, not a flag: a run-time branch in the law's
/// loop would stop it from vectorising.
struct IncrementalHertzNormal {
  HertzNormal hertz;
  static constexpr bool keeps_history = true;  ///< ContactHistory::normal_force_N and overlap_m

  NormalElastic elastic(double effective_radius_m, double overlap_m, double& history_force_N,
                        double& history_overlap_m) const {
    const NormalElastic total = hertz.elastic(effective_radius_m, overlap_m);
    const double force = std::max(0.0, history_force_N + total.stiffness_N_per_m * (overlap_m - history_overlap_m));
    history_force_N = force;
    history_overlap_m = overlap_m;
    return {force, total.stiffness_N_per_m, total.energy_J};
  }
  double stiffness_N_per_m(double effective_radius_m, double overlap_m) const {
    return hertz.stiffness_N_per_m(effective_radius_m, overlap_m);
  }
};

/// Linear spring: F = k_n delta.
struct LinearNormal {
  double stiffness_N_per_m_;
  static constexpr bool keeps_history = false;

  NormalElastic elastic(double, double overlap_m) const {
    return {stiffness_N_per_m_ * overlap_m, stiffness_N_per_m_, 0.5 * stiffness_N_per_m_ * overlap_m * overlap_m};
  }
  double stiffness_N_per_m(double, double) const { return stiffness_N_per_m_; }
};

}  // namespace dem
