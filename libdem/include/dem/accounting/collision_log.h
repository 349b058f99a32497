#pragma once
// One row per contact event, from first touch to separation, as an observer: after every
// Simulation::step() the caller passes the simulation to observe(). Events are keyed by the
// partners' stable ids (and wall index), so they survive neighbour rebuilds and reordering.
#include <cstdint>
#include <optional>
#include <unordered_map>
#include <vector>

#include "dem/accounting/contact_kind.h"
#include "dem/simulation/simulation.h"

namespace dem {

struct CollisionEvent {
  ContactKind kind = ContactKind::ball_ball;
  ParticleId particle_a = -1;  ///< stable id; the lower one of a pair
  ParticleId particle_b = -1;  ///< stable id of the partner, -1 against a wall
  int wall = -1;               ///< index into Simulation::walls(), -1 for a pair
  /// First touch and separation, each placed between force evaluations by extrapolating the
  /// overlap linearly with its rate (to within one step of the sample).
  double start_time_s = 0.0, end_time_s = 0.0;
  double max_overlap_m = 0.0, max_normal_force_N = 0.0;  ///< largest sampled values
  /// At the first sampled touch: approach speed d(delta)/dt and tangential slip speed.
  double normal_impact_speed_m_per_s = 0.0, tangential_impact_speed_m_per_s = 0.0;
  double dissipated_J = 0.0;  ///< normal and tangential damping and friction over the event
  /// False when the event was already under way at the first observation (its overlap
  /// extrapolates to a first touch before the previous step, or does not grow) or still open
  /// at finish().
  bool complete = true;

  double duration_s() const { return end_time_s - start_time_s; }
};

class CollisionLog {
 public:
  /// Call after every step. Observations before the first step are ignored; throws
  /// SimulationError when steps were skipped since the last observation.
  void observe(const Simulation& sim);
  /// Closes every open event at the latest sample, marked incomplete (at the end of a run).
  void finish();

  /// Events that have ended, in order of separation (ties by partner ids).
  const std::vector<CollisionEvent>& finished() const { return finished_; }
  /// Moves the ended events out, for writing them as they come.
  std::vector<CollisionEvent> take_finished();
  std::size_t open_count() const { return open_.size(); }

 private:
  struct Key {
    ParticleId a, b;
    int wall;
    bool operator==(const Key&) const = default;
  };
  struct KeyHash {
    std::size_t operator()(const Key& k) const;
  };
  struct Open {
    CollisionEvent event;
    std::uint64_t last_step = 0;
    double last_time_s = 0.0, last_overlap_m = 0.0, last_overlap_rate_m_per_s = 0.0;
  };
  void close(Open& open, bool complete);
  void append_closing();  ///< sorts closing_ (by end time, then partners) onto finished_

  std::optional<std::uint64_t> last_step_;
  double time_step_s_ = 0.0;
  std::unordered_map<Key, Open, KeyHash> open_;
  std::vector<CollisionEvent> finished_;
  std::vector<CollisionEvent> closing_;
};

}  // namespace dem
