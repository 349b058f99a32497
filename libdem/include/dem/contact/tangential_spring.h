#pragma once
// The tangential spring with a Coulomb slider, in three named steps (Cundall & Strack 1979;
// the rotation as in LAMMPS pair granular / Luding 2008, sec. 2.3). Written without branches
// that the compiler cannot turn into selects, so a loop over contacts vectorises.
#include <cmath>

#include "dem/core/plain_vec3.h"

namespace dem::tangential_spring {

/// Step 1: project the accumulated displacement onto the current tangent plane, keeping its length,
/// so the spring follows the rotating contact frame.
inline void rotate_into_tangent_plane(PlainVec3& displacement_m, const PlainVec3& normal) {
  const double length2 = displacement_m.squaredNorm();
  displacement_m -= normal * normal.dot(displacement_m);
  const double projected2 = displacement_m.squaredNorm();
  // One square root and one division (this runs for every contact, every step).
  if (projected2 > 0.0) displacement_m *= std::sqrt(length2 / projected2);
}

/// Step 2: integrate the tangential relative velocity over the step.
inline void integrate(PlainVec3& displacement_m, const PlainVec3& tangential_velocity_m_per_s, double dt_s) {
  displacement_m += tangential_velocity_m_per_s * dt_s;
}

/// Step 3: cap the trial force |F_t| <= mu F_n. While sliding the spring is truncated so that it
/// alone carries the limit force and the dashpot force is zero (the study's rule).
/// Returns true when the contact slides.
inline bool cap_at_coulomb_limit(PlainVec3& force_N, PlainVec3& displacement_m, double stiffness_N_per_m,
                                 double limit_N) {
  // Squared magnitudes: the test needs no square root.
  const double magnitude2 = force_N.squaredNorm();
  const bool slides = magnitude2 > limit_N * limit_N;
  if (slides) {
    const double magnitude = std::sqrt(magnitude2);
    if (stiffness_N_per_m > 0.0) {
      // One division for both: s = -F_trial mu F_n / (|F_trial| k), F = -k s.
      const double spring_scale = limit_N / (magnitude * stiffness_N_per_m);
      displacement_m = force_N * -spring_scale;
      force_N *= spring_scale * stiffness_N_per_m;
    } else {
      force_N *= limit_N / magnitude;
    }
  }
  return slides;
}

/// Step 3 by the other rule (LIGGGHTS 3.8, tangential_model_history.h): only the spring force
/// F_s = -k xi is held to |F_s| <= limit. While the contact slides the spring is truncated to carry
/// the limit force alone; while it sticks the force is F_s + the dashpot's, which may exceed the
/// limit. Returns true when the contact slides.
inline bool cap_spring_at_coulomb_limit(PlainVec3& force_N, PlainVec3& displacement_m,
                                        const PlainVec3& dashpot_force_N, double stiffness_N_per_m, double limit_N) {
  const PlainVec3 spring_force = displacement_m * -stiffness_N_per_m;
  const double magnitude2 = spring_force.squaredNorm();
  // A spring of no force never slides (limit_N >= 0), so the scale divides by a non-zero magnitude.
  const bool slides = magnitude2 > limit_N * limit_N;
  const double scale = slides ? limit_N / std::sqrt(magnitude2) : 1.0;
  displacement_m *= scale;
  force_N = slides ? spring_force * scale : spring_force + dashpot_force_N;
  return slides;
}

}  // namespace dem::tangential_spring
