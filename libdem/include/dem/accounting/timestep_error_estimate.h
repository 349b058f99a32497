#pragma once
// How far to trust a run's time step, cheaply: an observer finds the impact with the shortest
// contact time the run saw (the fastest approach, weighed by the contact's m*, R* and E*), and
// the estimate then replays that impact alone, head-on, with the same contact law, at the run's
// dt and integrator and at a converged step (velocity Verlet, t_c / 2000), and reports the
// difference. It is the error of one isolated collision, not of a statistic of the whole run
// (docs/accuracy.md relates the two for the stirred mill).
#include <cstdint>
#include <optional>
#include <vector>

#include "dem/accounting/contact_kind.h"
#include "dem/accounting/impact_response.h"
#include "dem/integrate/integrator.h"
#include "dem/simulation/contact_pass_observer.h"
#include "dem/simulation/simulation.h"

namespace dem {

/// The contact of a run with the shortest estimated contact time.
struct FastestImpact {
  int interaction = -1;  ///< index into the simulation's InteractionTable
  ContactKind kind = ContactKind::ball_ball;
  double time_s = 0.0;  ///< force time at which its approach speed was sampled
  double approach_speed_m_per_s = 0.0;  ///< largest d(delta)/dt sampled for it
  double effective_mass_kg = 0.0, effective_radius_m = 0.0, effective_modulus_Pa = 0.0;
  /// Elastic contact time at that speed: Hertz (hertz_impact()) or, for a linear law, the
  /// half period pi sqrt(m* / k).
  double contact_time_s = 0.0;
};

struct TimestepErrorReport {
  double time_step_s = 0.0;
  Integrator integrator = Integrator::velocity_verlet;
  FastestImpact impact;
  double steps_per_contact = 0.0;  ///< impact.contact_time_s / time_step_s
  /// The isolated head-on impact: nothing when the law cannot be rebuilt from its spec (a law
  /// set by hand, not from the registry) or when the bodies did not part within 50 t_c.
  std::optional<ImpactResponse> at_run_step, converged;
  static constexpr double converged_steps_per_contact = 2000.0;

  /// (run - converged) / converged of the peak force and of the contact duration; the
  /// restitution's difference run - converged (absolute: a converged e may be 0). NaN without both.
  double max_force_relative_error() const;
  double contact_duration_relative_error() const;
  double restitution_error() const;
};

class TimestepErrorEstimate final : public ContactPassObserver {
 public:
  /// Add the estimate to the simulation before the first step (Simulation::add_contact_observer)
  /// and call this after every step (the approach speed of an impact is largest at first touch).
  /// Throws SimulationError when it did not see the step's force pass.
  void observe(const Simulation& sim);
  /// The force pass's part (ContactPassObserver): each contact group's best candidate.
  void start_pass(const Simulation& sim, std::size_t groups) override;
  void observe_group(const Simulation& sim, const ObservedContactGroup& group) override;
  /// Heap bytes of its buffers (a candidate per contact group and per interaction).
  std::size_t memory_bytes() const;
  /// The contact with the shortest contact time so far, nothing before any approaching contact.
  std::optional<FastestImpact> fastest(const Simulation& sim) const;
  /// The report for the fastest impact (runs the two isolated impacts: a few thousand steps of
  /// two particles); nothing before any approaching contact.
  std::optional<TimestepErrorReport> report(const Simulation& sim) const;

 private:
  /// Per interaction, the contact whose key orders its contact time: Hertz t_c is proportional
  /// to (m*^2 / (E*^2 R* v))^(1/5) and E* is fixed per interaction, so key = m*^2 / (R* v); a
  /// linear law's t_c depends on m* alone. The key is kept as a fraction, compared crosswise
  /// (no division per contact); a receding contact's denominator is 0.
  struct Candidate {
    double key_numerator = 1.0, key_denominator = 0.0;  ///< 1 / 0: larger than any key
    FastestImpact impact;
    bool has_smaller_key_than(const Candidate& other) const {
      return key_numerator * other.key_denominator < other.key_numerator * key_denominator;
    }
  };
  std::vector<std::optional<Candidate>> candidates_;        ///< by interaction, over the run
  /// By contact group of the last force pass (on cache lines of their own: threads).
  struct alignas(64) GroupCandidate {
    std::optional<Candidate> candidate;
  };
  std::vector<GroupCandidate> group_candidates_;
  std::optional<std::uint64_t> pass_step_;  ///< step_count() during the last force pass seen
};

}  // namespace dem
