#pragma once
// Guards that stop a run going unstable, checked every few steps (docs/stability.md): a ball
// lost or not finite (check_containment), an overlap deeper than a fraction of the radius (or not
// finite), a ball far faster than the scene can make it, and energy that appears with no input.
// Each throws SimulationError naming the particles, the time and the step; the driver writes the
// last state out.
#include <cmath>
#include <cstdint>

#include "dem/accounting/energy_ledger.h"
#include "dem/simulation/simulation.h"

namespace dem {

struct RunGuardSettings {
  double max_overlap_fraction = 0.3;  ///< of the smaller radius of the contact
  double max_energy_growth = 0.5;     ///< energy created / (peak mechanical energy + |W_stirrer| + |W_gravity|)
  double max_speed_m_per_s = INFINITY;  ///< an integrated ball faster than this (scenes: 10 x the speed bound)
  std::uint64_t every_steps = 50;  ///< the cadence of the former containment check: the mill's cost is unchanged
};

/// Throws when a contact of the last force evaluation overlaps by more than the fraction of its
/// smaller radius, naming the pair (ids, or the id and the wall).
void check_overlaps(const Simulation& simulation, double max_overlap_fraction);

/// Throws when an integrated ball moves faster than max_speed: the aftermath of an overlap that
/// released its energy between two checks, which leaves the balance closed and the overlap gone.
void check_speeds(const Simulation& simulation, double max_speed_m_per_s);

/// Whether the balance's closure error, energy that appeared beyond the stirrer's and gravity's
/// work, exceeds max_energy_growth times the energy scale (or is not finite).
bool energy_grew(const EnergyBalance& balance, double max_energy_growth);
/// Throws the energy-growth error, naming the fastest balls.
[[noreturn]] void throw_energy_growth(const Simulation& simulation, const EnergyBalance& balance,
                                      double max_energy_growth);

class RunGuards {
 public:
  explicit RunGuards(RunGuardSettings settings) : settings_(settings) {}
  const RunGuardSettings& settings() const { return settings_; }
  /// Call after every step (after the ledger's observe()): runs check_containment and the checks
  /// above on the first step (a ball that starts outside the domain is named before the wall
  /// flings it back), every settings().every_steps steps and on the last step. Energy
  /// growth must be seen at two checks in a row: a contact that starts within a step stores
  /// energy one step before the explicit schemes book the work that compressed it, which at the
  /// first impact of a run at rest is briefly all the energy there is.
  void check(const Simulation& simulation, const EnergyLedger& ledger, bool last_step);
  /// Whether check() checks after step `step` (counted from 1): the contact records must be kept
  /// for that step (SimulationSettings::keep_contact_records).
  bool due(std::uint64_t step, bool last_step) const {
    return last_step || step == 1 || step % settings_.every_steps == 0;
  }

 private:
  RunGuardSettings settings_;
  bool energy_grew_at_last_check_ = false;
};

}  // namespace dem
