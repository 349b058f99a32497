#pragma once
// Contact statistics of the stirred-mill case, averaged over sampled force evaluations: counts
// by kind, contacts per ball, mean and distribution of the normal and tangential force and of
// their ratio, and the normal force on the blade balls against their distance from the axis.
// The statistics read the contacts in the force pass (a ContactPassObserver), so a run that
// samples them needs no contact records.
#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "dem/accounting/contact_kind.h"
#include "dem/accounting/histogram.h"
#include "dem/accounting/sample_schedule.h"
#include "dem/accounting/stirrer_axis.h"
#include "dem/simulation/contact_pass_observer.h"
#include "dem/simulation/simulation.h"

namespace dem {

/// Contacts by kind (of one force evaluation, or summed over samples).
struct ContactCounts {
  std::uint64_t ball_ball = 0, ball_blade = 0, ball_wall = 0;

  std::uint64_t total() const { return ball_ball + ball_blade + ball_wall; }
  ContactCounts& operator+=(const ContactCounts& o) {
    ball_ball += o.ball_ball;
    ball_blade += o.ball_blade;
    ball_wall += o.ball_wall;
    return *this;
  }
  /// The case's "contacts per ball": each ball-ball contact counts for both balls, each
  /// ball-blade or ball-wall contact once, divided by the number of media balls (0 without any).
  double per_ball(std::size_t media_balls) const;
};

/// Contacts of the simulation's last force evaluation (from its contact records).
ContactCounts count_contacts(const Simulation& sim);

struct ContactStatisticsSettings {
  SampleSchedule schedule;
  std::vector<double> normal_force_edges_N = log_edges(1e-5, 1e2, 70);
  std::vector<double> tangential_force_edges_N = log_edges(1e-5, 1e2, 70);
  std::vector<double> force_ratio_edges = linear_edges(0.0, 1.0, 50);  ///< |F_t| / F_n
  StirrerAxis axis;
  /// Bins of the blade ball's distance from the axis; empty: no blade profile.
  std::vector<double> blade_radius_edges_m;
};

class ContactStatistics final : public ContactPassObserver {
 public:
  /// Throws InputError naming the field on bad edges or schedule.
  explicit ContactStatistics(ContactStatisticsSettings settings);

  /// Add the statistics to the simulation before the first step (Simulation::add_contact_observer)
  /// and call this after every step: samples the step's force pass when the schedule says so.
  void observe(const Simulation& sim) {
    if (settings_.schedule.due(sim)) sample(sim);
  }
  /// Samples the last step's force pass, which the statistics keep for every step whose count is
  /// a multiple of schedule.every_steps and that may end inside the window. Throws
  /// SimulationError when they did not keep it.
  void sample(const Simulation& sim);
  void clear();
  /// The force pass's part (ContactPassObserver): each group's contacts, on the steps above.
  void start_pass(const Simulation& sim, std::size_t groups) override;
  void observe_group(const Simulation& sim, const ObservedContactGroup& group) override;
  /// Heap bytes of its buffers (24 B per contact of the passes kept) and histograms.
  std::size_t memory_bytes() const;

  const ContactStatisticsSettings& settings() const { return settings_; }
  std::uint64_t samples() const { return samples_; }
  /// Counts summed over the samples (divide by samples() for the mean number).
  const ContactCounts& counts() const { return counts_; }
  /// Mean over the samples of the contacts per ball.
  double mean_contacts_per_ball() const;

  /// Means over every sampled contact of the media (all kinds), or of one kind.
  double mean_normal_force_N() const;
  double mean_tangential_force_N() const;
  double mean_normal_force_N(ContactKind kind) const;
  double mean_tangential_force_N(ContactKind kind) const;
  /// Mean of |F_t| / F_n over the contacts with F_n > 0 (the ratio of the means is
  /// mean_tangential_force_N() / mean_normal_force_N()).
  double mean_force_ratio() const;

  /// Distributions over every sampled contact: F_n (signed: a dashpot can make it tensile,
  /// which lands in the underflow), |F_t|, and |F_t| / F_n where F_n > 0.
  const Histogram& normal_force() const { return normal_force_; }
  const Histogram& tangential_force() const { return tangential_force_; }
  const Histogram& force_ratio() const { return force_ratio_; }
  /// Ball-blade contacts binned by the blade ball's distance from the axis, summing F_n:
  /// mean(b) is the mean normal force per contact, sums()[b] / samples() the load per sample.
  /// Empty when the settings give no blade_radius_edges_m.
  const std::optional<Histogram>& blade_normal_force() const { return blade_normal_force_; }

 private:
  struct ForceSums {
    std::uint64_t contacts = 0;
    double normal_N = 0.0, tangential_N = 0.0;
    double mean_normal_N() const { return contacts ? normal_N / contacts : 0.0; }
    double mean_tangential_N() const { return contacts ? tangential_N / contacts : 0.0; }
  };
  ForceSums all_kinds() const;
  /// What a sample needs of one contact, kept in the pass (24 B, against a record's 232).
  struct ContactForces {
    double normal_N, tangential_N;
    std::uint32_t blade_ball;  ///< the blade's ball of a ball-blade contact
    ContactKind kind;
  };
  /// By contact group of the last force pass kept (on cache lines of their own: threads).
  struct alignas(64) GroupForces {
    std::vector<ContactForces> contacts;  ///< [0, count) hold the pass's; kept between passes
    std::size_t count = 0;
    std::vector<std::uint32_t> blade_contacts;  ///< the ball-blade ones among [0, count), for the blade profile
  };
  std::vector<GroupForces> groups_;
  /// A sample's sums over one group (sample), added in group order.
  struct GroupSums {
    std::array<ForceSums, 3> by_kind{};
    double ratio_sum = 0.0;
    std::uint64_t ratio_contacts = 0;
  };
  std::vector<GroupSums> group_sums_;
  /// A sample's counts of the three distributions by slot of the groups' threads
  /// (Simulation::for_each_contact_group_on_threads), added to them at its end.
  struct alignas(64) SlotTallies {
    HistogramTally normal, tangential, ratio;
  };
  std::vector<SlotTallies> slot_tallies_;
  std::optional<std::uint64_t> kept_pass_step_;  ///< step_count() during the last pass kept
  bool keeping_ = false;                         ///< whether the pass under way is kept

  ContactStatisticsSettings settings_;
  std::uint64_t samples_ = 0;
  ContactCounts counts_;
  double contacts_per_ball_sum_ = 0.0;
  std::array<ForceSums, 3> by_kind_{};
  std::uint64_t ratio_contacts_ = 0;
  double ratio_sum_ = 0.0;
  Histogram normal_force_, tangential_force_, force_ratio_;
  std::optional<Histogram> blade_normal_force_;
};

}  // namespace dem
