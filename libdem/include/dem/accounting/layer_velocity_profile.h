#pragma once
// Velocity of the media balls per blade layer (bins of the coordinate along the stirrer axis),
// split into radial, circumferential and axial components about the axis, averaged over samples.
#include <cstdint>
#include <vector>

#include "dem/accounting/sample_schedule.h"
#include "dem/accounting/stirrer_axis.h"
#include "dem/simulation/simulation.h"

namespace dem {

struct LayerVelocitySettings {
  SampleSchedule schedule;
  StirrerAxis axis;
  /// Edges of the layers along the axis, measured from the axis point (at least two).
  std::vector<double> layer_edges_m;
};

/// Mean and root mean square of each component over the ball samples of one layer (m/s).
struct LayerVelocity {
  std::uint64_t ball_samples = 0;
  CylindricalComponents mean_m_per_s, rms_m_per_s;
};

class LayerVelocityProfile {
 public:
  /// Throws InputError naming the field on bad edges or schedule.
  explicit LayerVelocityProfile(LayerVelocitySettings settings);

  void observe(const Simulation& sim) {
    if (settings_.schedule.due(sim)) sample(sim);
  }
  /// Adds every integrated ball inside a layer; a ball exactly on the axis has no radial
  /// direction and is left out.
  void sample(const Simulation& sim);
  void clear();

  const LayerVelocitySettings& settings() const { return settings_; }
  std::uint64_t samples() const { return samples_; }
  std::size_t layers() const { return sums_.size(); }
  LayerVelocity layer(std::size_t index) const;

 private:
  struct Sums {
    std::uint64_t n = 0;
    Vec3 sum = Vec3::Zero(), sum_of_squares = Vec3::Zero();  ///< (radial, circumferential, axial)
  };
  LayerVelocitySettings settings_;
  std::uint64_t samples_ = 0;
  std::vector<Sums> sums_;
  std::vector<Sums> block_sums_;  ///< scratch of sample: by block of particles, then layer
};

}  // namespace dem
