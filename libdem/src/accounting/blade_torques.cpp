#include "dem/accounting/blade_torques.h"

#include <algorithm>
#include <utility>

#include "dem/core/buffer_room.h"

namespace dem {

BladeTorques::BladeTorques(std::vector<const RotatingBody*> blades)
    : blades_(std::move(blades)), torques_N_m_(blades_.size(), 0.0) {}

const std::vector<double>& BladeTorques::measure(const Simulation& sim) {
  if (blades_.empty()) return torques_N_m_;  // no parallel region for a scene without blades
  const ParticleStore& p = sim.particles();
  if (layout_ != p.layout_version()) {
    balls_.clear();
    for (std::uint32_t b = 0; b < blades_.size(); ++b)
      for (ParticleId id : blades_[b]->ball_ids()) balls_.push_back({p.index_of(id), b});
    std::sort(balls_.begin(), balls_.end(), [](const BladeBall& x, const BladeBall& y) { return x.index < y.index; });
    layout_ = p.layout_version();
  }
  const std::size_t block = Simulation::observer_block_particles, blades = blades_.size();
  block_torques_N_m_.assign(blades * ((p.size() + block - 1) / block), 0.0);
  sim.for_each_particle_block_on_threads(block, [&](std::size_t b) {
    auto below = [](std::size_t k) { return [k](const BladeBall& ball) { return ball.index < k; }; };
    const auto first = std::partition_point(balls_.begin(), balls_.end(), below(b * block));
    const auto last = std::partition_point(first, balls_.end(), below((b + 1) * block));
    double* torque = block_torques_N_m_.data() + b * blades;
    for (auto ball = first; ball != last; ++ball)
      torque[ball->blade] += blades_[ball->blade]->ball_torque_about_axis_N_m(p, ball->index);
  });
  std::fill(torques_N_m_.begin(), torques_N_m_.end(), 0.0);
  for (std::size_t e = 0; e < block_torques_N_m_.size(); ++e) torques_N_m_[e % blades] += block_torques_N_m_[e];
  return torques_N_m_;
}

std::size_t BladeTorques::memory_bytes() const {
  return heap_bytes(blades_) + heap_bytes(balls_) + heap_bytes(block_torques_N_m_) + heap_bytes(torques_N_m_);
}

}  // namespace dem
