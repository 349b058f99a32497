#include "dem/simulation/faster_of_two.h"

#include <algorithm>
#include <stdexcept>

namespace dem {

namespace {
double median(std::vector<double> v) {
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}
}  // namespace

FasterOfTwo::FasterOfTwo(std::size_t trial_runs, std::size_t exploit_runs)
    : trial_runs_(trial_runs), exploit_runs_(exploit_runs) {
  if (trial_runs == 0) throw std::invalid_argument("FasterOfTwo: trial_runs must be > 0");
}

int FasterOfTwo::option() const {
  switch (phase_) {
    case Phase::first_arm: return first_;
    case Phase::second_arm: return 1 - first_;
    case Phase::exploit: break;
  }
  return chosen_;
}

void FasterOfTwo::record(double seconds) {
  const int used = option();
  ++runs_[used];
  ++in_phase_;
  if (phase_ == Phase::exploit) {
    if (in_phase_ < exploit_runs_) return;
    phase_ = Phase::first_arm;
    first_ = 1 - first_;
    in_phase_ = 0;
    return;
  }
  arm_s_[used].push_back(seconds);
  if (in_phase_ < trial_runs_) return;
  in_phase_ = 0;
  if (phase_ == Phase::first_arm) {
    phase_ = Phase::second_arm;
    return;
  }
  // A tie keeps option 0.
  chosen_ = median(arm_s_[1]) < median(arm_s_[0]) ? 1 : 0;
  arm_s_[0].clear();
  arm_s_[1].clear();
  phase_ = exploit_runs_ > 0 ? Phase::exploit : Phase::first_arm;
  if (phase_ == Phase::first_arm) first_ = 1 - first_;
}

}  // namespace dem
