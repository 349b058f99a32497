#pragma once
// Picks the faster of two ways of doing a task that repeats (the force pass with and without its
// pool of contested items) from their measured times, while the task runs: a trial of
// `trial_runs` runs with each option in turn (the order swapped from trial to trial), then
// `exploit_runs` runs with the one whose median run was shorter, then a trial again. A machine's
// speed moves over minutes; two adjacent trials see the same machine, and the medians ignore the
// odd run an interrupt stretched. Which option runs changes only the time, never a result.
#include <cstddef>
#include <vector>

namespace dem {

class FasterOfTwo {
 public:
  /// Throws std::invalid_argument unless trial_runs > 0.
  FasterOfTwo(std::size_t trial_runs, std::size_t exploit_runs);

  /// The option (0 or 1) the next run is to use. The first trial starts with 0.
  int option() const;
  /// The last run, made with option(), took `seconds`.
  void record(double seconds);

  /// Runs made with each option so far.
  std::size_t runs_with(int option) const { return runs_[option]; }
  /// The option the last trial chose (0 before any).
  int chosen() const { return chosen_; }

 private:
  enum class Phase { first_arm, second_arm, exploit };
  std::size_t trial_runs_, exploit_runs_;
  Phase phase_ = Phase::first_arm;
  int first_ = 0;  ///< the option of this trial's first arm
  int chosen_ = 0;
  std::size_t in_phase_ = 0;
  std::vector<double> arm_s_[2];  ///< this trial's run times by option
  std::size_t runs_[2] = {0, 0};
};

}  // namespace dem
