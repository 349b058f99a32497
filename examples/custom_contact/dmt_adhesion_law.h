#pragma once
// A contact law written outside libdem: Hertz repulsion with the built-in viscous dashpot, plus
// the constant adhesive pull of the DMT model (Derjaguin, Muller & Toporov 1975, J. Colloid
// Interface Sci. 53, 314):
//   F_n = 4/3 E* sqrt(R*) delta^1.5 + c_n d(delta)/dt - F_adh,   F_adh = 4 pi gamma R*,
// acting while the surfaces touch (delta > 0); gamma is the surface energy (work of adhesion / 2).
// No tangential force. Registered under the name "dmt_adhesion".
#include <memory>
#include <numbers>

#include "dem/contact/contact_law.h"
#include "dem/contact/contact_law_registry.h"
#include "dem/contact/dashpot.h"
#include "dem/contact/normal_force.h"

namespace custom_contact {

inline constexpr const char* dmt_adhesion_name = "dmt_adhesion";

class DmtAdhesionLaw : public dem::ContactLawBase<DmtAdhesionLaw> {
 public:
  DmtAdhesionLaw(dem::HertzNormal hertz, dem::Dashpot normal_dashpot, double surface_energy_J_per_m2)
      : hertz_(hertz), dashpot_(normal_dashpot), surface_energy_J_per_m2_(surface_energy_J_per_m2) {}

  /// F_adh = 4 pi gamma R* (DMT 1975).
  double adhesion_force_N(double effective_radius_m) const {
    return 4.0 * std::numbers::pi * surface_energy_J_per_m2_ * effective_radius_m;
  }

  // Called by ContactLawBase::evaluate for every contact of a batch; inlined there.
  dem::ContactResult evaluate_contact(const dem::ContactKinematics& c, dem::ContactHistory&) const {
    dem::ContactResult r;
    const dem::NormalElastic elastic = hertz_.elastic(c.effective_radius_m, c.overlap_m);
    const double c_n = dashpot_.coefficient(c.effective_mass_kg, elastic.stiffness_N_per_m);
    const double pull_N = adhesion_force_N(c.effective_radius_m);
    r.normal_force_N = elastic.force_N + c_n * c.overlap_rate_m_per_s - pull_N;
    r.normal_damping_power_W = c_n * c.overlap_rate_m_per_s * c.overlap_rate_m_per_s;
    // The pull is the conservative potential -F_adh delta; it is counted with the springs so that
    // kinetic + contact energy stays closed.
    r.elastic_energy_J = elastic.energy_J - pull_N * c.overlap_m;
    return r;
  }

  double stiffness_N_per_m(double effective_radius_m, double overlap_m) const override {
    return hertz_.stiffness_N_per_m(effective_radius_m, overlap_m);
  }
  // No tangential force, so no torque; no history and no rotation terms, so no arrays for them.
  bool produces_torque() const override { return false; }
  dem::ContactFieldsUsed fields_used() const override {
    return {.relative_rotation = false, .tangential_spring = false, .normal_history = false};
  }

 private:
  dem::HertzNormal hertz_;
  dem::Dashpot dashpot_;
  double surface_energy_J_per_m2_;
};

/// Builds the law from a spec: E* from the two materials, the normal dashpot from spec.damping
/// exactly as the built-in Hertz law sets it, gamma from spec.parameters["surface_energy_J_per_m2"].
/// Throws dem::InputError for a missing or negative surface energy, or a spec asking for a
/// tangential force or a non-Hertz normal force, which this law does not have.
std::unique_ptr<dem::ContactLaw> make_dmt_adhesion_law(const dem::ContactLawSpec& spec);

/// Adds "dmt_adhesion" to the registry; calling it again is a no-op.
void register_dmt_adhesion_law(dem::ContactLawRegistry& registry = dem::ContactLawRegistry::global());

}  // namespace custom_contact
