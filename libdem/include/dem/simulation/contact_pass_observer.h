#pragma once
// The extension point for observers that read every step's contacts: the force pass hands them
// each group of contacts (one work item and one interaction) right after its law has run, on the
// thread that evaluated it, while the group is still in that core's cache. Such an observer needs
// no contact records (SimulationSettings::keep_contact_records), which cost the pass about a
// tenth of its time and the reader a second trip through memory (docs/performance-history.md,
// "Fifteenth and sixteenth sessions"). One virtual call per group, none per contact.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string_view>

#include "dem/contact/contact_batch.h"
#include "dem/simulation/simulation.h"

namespace dem {

/// One evaluated group of contacts, as the force pass holds it.
struct ObservedContactGroup {
  /// The group's index among the pass's groups, 0 .. Simulation::contact_group_count() - 1: the
  /// same on any number of threads, so that per-group results added in group order are too.
  std::size_t index;
  int interaction;          ///< InteractionTable index of all its contacts
  const ContactRef* refs;   ///< refs[0 .. size)
  ContactColumns contacts;  ///< kinematics, histories and the law's results
  std::size_t size;
};

class ContactPassObserver {
 public:
  virtual ~ContactPassObserver() = default;
  /// Before a force pass, on the calling thread: the pass will have `groups` groups.
  virtual void start_pass(const Simulation& sim, std::size_t groups) = 0;
  /// Once for each group that has contacts, possibly from several threads at once: it may write
  /// only what belongs to group.index. The particle store is read-only meanwhile; forces and
  /// torques are being summed.
  virtual void observe_group(const Simulation& sim, const ObservedContactGroup& group) = 0;

  /// Whether the observer finishes its work in the pass (finish_block, finish_group). Asked once
  /// per pass; a pass with no such observer runs no extra stage.
  virtual bool finishes_in_pass() const { return false; }
  /// After the pass has summed every load and moved every body, still on its threads (no parallel
  /// region of the observer's own, whose start and join cost 3-6 us each on two threads, and the
  /// bodies still in the cache of the core that moved them): finish_block(sim, b) for every block
  /// b of Simulation::observer_block_particles particles, as Simulation::for_each_particle_block_on_threads
  /// hands them out; then, once every block is done, finish_group(sim, g) for every contact
  /// group, as Simulation::for_each_contact_group_on_threads does. Each may write only what
  /// belongs to its block or group, and must not throw (it runs in the pass's parallel region);
  /// the store is read-only meanwhile. Not called for a pass that failed (the step throws).
  virtual void finish_block(const Simulation& /*sim*/, std::size_t /*block*/) {}
  virtual void finish_group(const Simulation& /*sim*/, std::size_t /*group*/) {}
};

/// For an observer's after-step read: throws SimulationError "<missed> the force pass of step
/// N<remedy>" unless its last pass, begun at step_count() == pass_step over `groups` groups, is
/// the pass of the step the simulation has just made.
void require_pass_of_last_step(const Simulation& sim, const std::optional<std::uint64_t>& pass_step,
                               std::size_t groups, std::string_view missed, std::string_view remedy);

/// Adds an observer to a simulation for the scope's lifetime (declare it after both).
class ScopedContactObserver {
 public:
  ScopedContactObserver(Simulation& sim, ContactPassObserver& observer) : sim_(sim), observer_(observer) {
    sim_.add_contact_observer(observer_);
  }
  ~ScopedContactObserver() { sim_.remove_contact_observer(observer_); }
  ScopedContactObserver(const ScopedContactObserver&) = delete;
  ScopedContactObserver& operator=(const ScopedContactObserver&) = delete;

 private:
  Simulation& sim_;
  ContactPassObserver& observer_;
};

}  // namespace dem
