#pragma once
// Typed description of the contact law of one interaction (pair of materials), from which the
// registry builds the law.
#include <map>
#include <optional>
#include <string>

#include "dem/particles/material.h"

namespace dem {

enum class NormalModel { hertz, linear };
enum class TangentialModel { none, linear_ratio, mindlin };
/// Which force the Coulomb slider tests against mu F_n (contact-laws/tangential.md, step 3):
/// trial_force: spring and dashpot together, against mu max(F_n, 0) (the study's rule);
/// spring_force: the spring alone, against mu |F_n|, the dashpot added while the contact sticks
/// (LIGGGHTS 3.8's `tangential history`).
enum class CoulombSlider { trial_force, spring_force };
/// How the dashpots are set: none; from a coefficient of restitution; explicit coefficients;
/// or the source study's rule eta = 2 sqrt(m k).
enum class DampingRule { none, restitution, coefficients, study };

struct NormalSpec {
  NormalModel model = NormalModel::hertz;
  double stiffness_N_per_m = 0.0;  ///< linear law only
  bool incremental = false;        ///< Hertz only: force increments with the tangent stiffness (the study)
};

struct TangentialSpec {
  TangentialModel model = TangentialModel::none;
  double stiffness_ratio = 0.0;  ///< linear_ratio: k_t = ratio * k_n (the study: 1/5)
  CoulombSlider slider = CoulombSlider::trial_force;
};

struct DampingSpec {
  DampingRule rule = DampingRule::none;
  double restitution = 1.0;                        ///< DampingRule::restitution
  double normal_coefficient_N_s_per_m = 0.0;       ///< DampingRule::coefficients
  double tangential_coefficient_N_s_per_m = 0.0;   ///< DampingRule::coefficients
  bool tangential_dashpot = true;                  ///< false: no tangential dashpot at all
  /// DampingRule::study: the study's table writes eta_n = 2 sqrt(m k_s); true reproduces that
  /// reading, false (default) uses its equation eta_n = 2 sqrt(m k_n).
  bool study_normal_dashpot_uses_ks = false;
};

struct ContactLawSpec {
  std::string law = "spring_dashpot";  ///< name in the ContactLawRegistry
  Material material_a, material_b;
  NormalSpec normal;
  TangentialSpec tangential;
  DampingSpec damping;
  double friction_coefficient = 0.0;
  /// Named parameters of a user law (SI units, the name should carry the unit).
  std::map<std::string, double> parameters;

  /// A named parameter of a user law; throws InputError naming it when it is missing.
  double parameter(const std::string& name) const;
};

/// Throws InputError naming the field when a value of the spec is not physical.
void validate(const ContactLawSpec& spec);

}  // namespace dem
