#include "dem/accounting/layer_velocity_profile.h"

#include <algorithm>

#include "dem/accounting/histogram.h"

namespace dem {

LayerVelocityProfile::LayerVelocityProfile(LayerVelocitySettings settings) : settings_(std::move(settings)) {
  validate(settings_.schedule, "layer_velocity.schedule");
  validate_edges("layer_velocity.layers", settings_.layer_edges_m);
  sums_.resize(settings_.layer_edges_m.size() - 1);
}

namespace {
// The sample's sums run on the last force pass's threads, by blocks of particles fixed by the
// store, each block's sums apart and then added in block order: the same on any number of threads.
constexpr std::size_t particles_per_block = Simulation::observer_block_particles;
}  // namespace

void LayerVelocityProfile::sample(const Simulation& sim) {
  const ParticleStore& p = sim.particles();
  const StirrerAxis& axis = settings_.axis;
  const std::size_t layers = sums_.size();
  block_sums_.assign(layers * ((p.size() + particles_per_block - 1) / particles_per_block), Sums{});
  sim.for_each_particle_block_on_threads(particles_per_block, [&](std::size_t b) {
    Sums* block = block_sums_.data() + b * layers;
    for (std::size_t k = b * particles_per_block, end = std::min(p.size(), k + particles_per_block); k < end; ++k) {
      if (p.motion[k] != Motion::integrated) continue;
      const std::optional<std::size_t> layer =
          bin_index(settings_.layer_edges_m, axis.axial_coordinate_m(p.position_m[k]));
      if (!layer) continue;
      const std::optional<CylindricalComponents> c = axis.components(p.position_m[k], p.velocity_m_per_s[k]);
      if (!c) continue;
      const Vec3 v(c->radial, c->circumferential, c->axial);
      Sums& s = block[*layer];
      ++s.n;
      s.sum += v;
      s.sum_of_squares += v.cwiseProduct(v);
    }
  });
  for (std::size_t e = 0; e < block_sums_.size(); ++e) {
    Sums& s = sums_[e % layers];
    s.n += block_sums_[e].n;
    s.sum += block_sums_[e].sum;
    s.sum_of_squares += block_sums_[e].sum_of_squares;
  }
  ++samples_;
}

void LayerVelocityProfile::clear() {
  samples_ = 0;
  for (Sums& s : sums_) s = Sums{};
}

LayerVelocity LayerVelocityProfile::layer(std::size_t index) const {
  const Sums& s = sums_.at(index);
  LayerVelocity out;
  out.ball_samples = s.n;
  if (s.n == 0) return out;
  const Vec3 mean = s.sum / static_cast<double>(s.n);
  const Vec3 rms = (s.sum_of_squares / static_cast<double>(s.n)).cwiseSqrt();
  out.mean_m_per_s = {mean.x(), mean.y(), mean.z()};
  out.rms_m_per_s = {rms.x(), rms.y(), rms.z()};
  return out;
}

}  // namespace dem
