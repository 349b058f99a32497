#pragma once
// Time-step stability of a scene's contacts, checked before a run (docs/stability.md).
//
// Every interaction is reduced to the kinds of contact it can have (ball-ball, ball-blade,
// ball-wall), each at its worst: the smallest balls of its materials, hit at the highest impact
// speed the scene can reach (SpeedBounds). For each such ImpactCase:
// - closed-form estimates: the Hertz contact time, the Rayleigh time, sqrt(m*/k) at the deepest
//   overlap and the linear oscillator's stability bound for the integrator;
// - a measured limit: two-body impacts with the scene's own law and integrator (a head-on one,
//   and an oblique one when the law has friction), bisected on dt. A dt is stable when neither
//   impact gains more than `energy_tolerance` of its normal or of its tangential energy and the
//   overlap stays below `max_overlap_fraction` of the smaller radius.
// The scene's limit is the smallest measured limit; dt / limit > 1 is unstable.
#include <cmath>
#include <string>
#include <vector>

#include "dem/accounting/contact_kind.h"
#include "dem/simulation/simulation.h"

namespace dem {

/// The fastest the scene's bodies can move, which bounds every impact speed.
struct SpeedBounds {
  double ball_speed_m_per_s = 0.0;        ///< fastest an integrated ball can move
  double prescribed_speed_m_per_s = 0.0;  ///< fastest surface point of a prescribed ball (blade tip)

  /// ball-ball: two balls head-on, 2 v_ball; ball-blade: v_ball + v_tip; ball-wall: v_ball.
  double impact_speed_m_per_s(ContactKind kind) const;
};

/// v_ball = max |v_0| + sqrt(2 |g| H) + v_tip: the fastest initial speed, free fall over the
/// height H from the highest ball centre to the lowest wall point or centre below it, and what a
/// blade whose surface moves at v_tip (given by the caller, who knows the motions) can hand on.
SpeedBounds speed_bounds(const Simulation& simulation, double prescribed_surface_speed_m_per_s);

/// What makes a two-body impact count as stable.
struct StabilityCriteria {
  double energy_tolerance = 0.05;     ///< rebound energy may exceed the impact energy by this fraction
  double max_overlap_fraction = 0.3;  ///< of the smaller radius
};

/// One kind of contact of one interaction, at its worst.
struct ImpactCase {
  int interaction = -1;
  ContactKind kind = ContactKind::ball_ball;
  int material_a = -1, material_b = -1;  ///< a: the integrated ball's; b: the partner's (ball, blade or wall)
  double radius_a_m = 0.0, radius_b_m = 0.0;  ///< smallest of each material; radius_b_m = 0 for a wall
  std::string walls;                          ///< names of the walls (ball_wall only)
  double impact_speed_m_per_s = 0.0;
  double effective_mass_kg = 0.0, effective_radius_m = 0.0;

  std::string label(const InteractionTable& table) const;  ///< "ball_ball alumina-alumina"
};

/// The kinds of contact the scene's particles, walls and interactions can produce.
std::vector<ImpactCase> impact_cases(const Simulation& simulation, const SpeedBounds& speeds);

/// Elastic energy a contact stores at an overlap, W = int_0^delta F, F = int_0^delta k, from the
/// law's stiffness_N_per_m (8-point Gauss-Legendre in sqrt(delta): exact for Hertz and linear).
double contact_elastic_energy_J(const ContactLaw& law, double effective_radius_m, double overlap_m);
/// Deepest overlap of an undamped impact at speed v: W(delta) = m* v^2 / 2.
double impact_overlap_m(const ContactLaw& law, double effective_radius_m, double effective_mass_kg,
                        double impact_speed_m_per_s);

/// Largest omega dt for which the integrator is stable on x'' + 2 zeta omega x' + omega^2 x = 0
/// with the dashpot taken at the velocity the scheme evaluates forces with (docs/stability.md):
/// forward Euler 2 zeta (zeta <= 1), 2 (zeta - sqrt(zeta^2 - 1)) (zeta > 1), 0 undamped;
/// symplectic Euler and velocity Verlet (which here is leapfrog) 2 (sqrt(1 + zeta^2) - zeta).
double oscillator_stability_limit(Integrator integrator, double damping_ratio);

/// Closed-form time scales of an impact case (NaN when they do not apply).
struct StabilityEstimates {
  double max_overlap_m = 0.0;          ///< undamped impact at the case's speed
  double max_stiffness_N_per_m = 0.0;  ///< law stiffness at that overlap
  double oscillator_time_s = 0.0;      ///< sqrt(m*/k_max)
  double contact_time_s = 0.0;         ///< Hertz: Johnson's t_c; linear: pi sqrt(m*/k); other laws: NaN
  double rayleigh_time_s = 0.0;        ///< pi R sqrt(rho/G) / (0.1631 nu + 0.8766), smaller of the two balls
  double damping_ratio = 0.0;          ///< zeta of the normal dashpot at k_max (built-in law; else NaN)
  double oscillator_limit_s = 0.0;     ///< oscillator_stability_limit(integrator, zeta) * oscillator_time_s
};

StabilityEstimates estimate(const ImpactCase& c, const InteractionTable& table, Integrator integrator);

/// What a two-body impact did at one dt.
struct ImpactOutcome {
  double time_step_s = 0.0;
  double normal_energy_ratio = 0.0;      ///< rebound / impact normal kinetic energy, e_n^2
  double tangential_energy_ratio = 0.0;  ///< oblique impact: tangential + rotational after / tangential before; NaN without friction
  double max_overlap_fraction = 0.0;     ///< deepest overlap / smaller radius
  bool separated = false;                ///< the bodies parted (else the energies include the stored elastic energy)

  bool stable(const StabilityCriteria& criteria) const;
};

/// Runs the case's impacts (head-on, and oblique at atan(min(mu, 1)) when the law has friction)
/// with its own law and the integrator at dt.
ImpactOutcome stability_impact(const ImpactCase& c, const InteractionTable& table, Integrator integrator,
                             double time_step_s);

/// Largest stable dt of a case: the first unstable dt of a scan up from 0.01 sqrt(m*/k_max) in
/// steps of 15% (halving below it if even that is unstable), refined by bisection to 2%.
/// Infinity when the case cannot be checked (no impact speed), 0 when even a resolved impact
/// fails the criteria (an overlap above the allowed fraction at the impact speed).
double measured_stability_limit_s(const ImpactCase& c, const InteractionTable& table, Integrator integrator,
                                  const StabilityCriteria& criteria);

struct ImpactCaseReport {
  ImpactCase impact;
  StabilityEstimates estimates;
  double limit_s = 0.0;       ///< measured
  ImpactOutcome at_time_step;  ///< the impact at the scene's dt
  ImpactOutcome converged;     ///< the impact at min(dt, limit/50): the dt -> 0 reference
};

struct StabilityReport {
  double time_step_s = 0.0;
  Integrator integrator = Integrator::velocity_verlet;
  StabilityCriteria criteria;
  std::vector<ImpactCaseReport> cases;
  double limit_s = 0.0;          ///< smallest measured limit (infinity without cases)
  std::size_t governing = 0;     ///< case with that limit

  double ratio() const { return limit_s > 0.0 ? time_step_s / limit_s : INFINITY; }
  bool stable() const { return ratio() <= 1.0; }
};

/// dt = "auto" takes this fraction of the measured limit (docs/stability.md: why 0.25).
inline constexpr double auto_time_step_safety_factor = 0.25;

/// Checks every impact case of the simulation at its time step.
StabilityReport check_stability(const Simulation& simulation, const SpeedBounds& speeds,
                                const StabilityCriteria& criteria = {});

}  // namespace dem
