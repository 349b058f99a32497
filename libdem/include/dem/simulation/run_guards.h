#pragma once
// Guards that stop a run going unstable, checked every few steps (docs/stability.md): a ball
// lost or not finite (check_containment), an overlap deeper than a fraction of the radius (or not
// finite), a ball far faster than the scene can make it, and energy that appears with no input.
// Each throws SimulationError naming the particles, the time and the step; the driver writes the
// last state out. The overlap check reads the contacts in the force pass of the steps it checks
// (a ContactPassObserver): no contact records.
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

#include "dem/accounting/energy_ledger.h"
#include "dem/simulation/contact_pass_observer.h"
#include "dem/simulation/simulation.h"

namespace dem {

struct RunGuardSettings {
  double max_overlap_fraction = 0.3;  ///< of the smaller radius of the contact
  double max_energy_growth = 0.5;     ///< energy created / (peak mechanical energy + |W_stirrer| + |W_gravity|)
  double max_speed_m_per_s = INFINITY;  ///< an integrated ball faster than this (scenes: 10 x the speed bound)
  std::uint64_t every_steps = 50;  ///< the cadence of the former containment check: the mill's cost is unchanged
};

/// Throws when an integrated ball moves faster than max_speed: the aftermath of an overlap that
/// released its energy between two checks, which leaves the balance closed and the overlap gone.
void check_speeds(const Simulation& simulation, double max_speed_m_per_s);

/// Whether the balance's closure error, energy that appeared beyond the stirrer's and gravity's
/// work, exceeds max_energy_growth times the energy scale (or is not finite).
bool energy_grew(const EnergyBalance& balance, double max_energy_growth);
/// Throws the energy-growth error, naming the fastest balls.
[[noreturn]] void throw_energy_growth(const Simulation& simulation, const EnergyBalance& balance,
                                      double max_energy_growth);

class RunGuards final : public ContactPassObserver {
 public:
  static constexpr std::uint64_t no_last_step = std::numeric_limits<std::uint64_t>::max();
  /// last_step: the run's last step (counted from 1), which check() checks too, so the overlap
  /// check keeps its force pass.
  explicit RunGuards(RunGuardSettings settings, std::uint64_t last_step = no_last_step)
      : settings_(settings), last_step_(last_step) {}
  const RunGuardSettings& settings() const { return settings_; }
  /// Add the guards to the simulation before the first step (Simulation::add_contact_observer)
  /// and call this after every step (after the ledger's observe()): runs check_containment, the
  /// overlap check (a contact deeper than max_overlap_fraction of its smaller radius, or not
  /// finite, named by its pair: ids, or the id and the wall) and the checks above on the first
  /// step (a ball that starts outside the domain is named before the wall flings it back), every
  /// settings().every_steps steps and on the last step. Energy growth must be seen at two checks
  /// in a row: a contact that starts within a step stores energy one step before the explicit
  /// schemes book the work that compressed it, which at the first impact of a run at rest is
  /// briefly all the energy there is. Throws SimulationError, also when the guards did not see
  /// the force pass of a step they check (not added, or last_step not given).
  void check(const Simulation& simulation, const EnergyLedger& ledger, bool last_step);
  /// Whether check() checks after step `step` (counted from 1).
  bool due(std::uint64_t step, bool last_step) const {
    return last_step || step == 1 || step % settings_.every_steps == 0;
  }
  /// The force pass's part (ContactPassObserver): each group's first deep overlap, on due steps.
  void start_pass(const Simulation& simulation, std::size_t groups) override;
  void observe_group(const Simulation& simulation, const ObservedContactGroup& group) override;
  /// Heap bytes of its buffers (one slot per contact group).
  std::size_t memory_bytes() const;

 private:
  void check_overlaps(const Simulation& simulation) const;

  RunGuardSettings settings_;
  std::uint64_t last_step_;
  bool energy_grew_at_last_check_ = false;
  struct DeepOverlap {
    ContactRef ref;
    double overlap_m, radius_m;
  };
  /// By contact group of the last pass kept (on cache lines of their own: threads).
  struct alignas(64) GroupOverlap {
    std::optional<DeepOverlap> first;
  };
  std::vector<GroupOverlap> groups_;
  std::optional<std::uint64_t> kept_pass_step_;  ///< step_count() during the last pass kept
  bool keeping_ = false;                         ///< whether the pass under way is kept
};

}  // namespace dem
