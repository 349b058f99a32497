#include "dem/accounting/collision_log.h"

#include <algorithm>
#include <functional>
#include <limits>
#include <string>
#include <tuple>

#include "dem/core/error.h"

namespace dem {

std::size_t CollisionLog::KeyHash::operator()(const Key& k) const {
  std::size_t h = std::hash<ParticleId>{}(k.a);
  h ^= std::hash<ParticleId>{}(k.b) + 0x9e3779b97f4a7c15ull + (h << 6) + (h >> 2);
  h ^= std::hash<int>{}(k.wall) + 0x9e3779b97f4a7c15ull + (h << 6) + (h >> 2);
  return h;
}

void CollisionLog::observe(const Simulation& sim) {
  if (sim.step_count() == 0) return;
  const bool continuous = last_step_.has_value();
  if (continuous && sim.step_count() != *last_step_ + 1)
    throw SimulationError("CollisionLog: observe() must follow every step; last observed step " +
                          std::to_string(*last_step_) + ", now step " + std::to_string(sim.step_count()));
  last_step_ = sim.step_count();
  time_step_s_ = sim.settings().time_step_s;
  const double dt = time_step_s_, t = sim.force_time_s();
  const std::uint64_t step = sim.step_count();
  const ParticleStore& p = sim.particles();

  sim.for_each_contact([&](const ContactRef& ref, const ContactKinematics& k, const ContactResult& r) {
    const bool wall = ref.wall != ContactRef::no_wall;
    const ParticleId id_i = p.id[ref.i], id_j = wall ? -1 : p.id[ref.j];
    const Key key =
        wall ? Key{id_i, -1, static_cast<int>(ref.wall)} : Key{std::min(id_i, id_j), std::max(id_i, id_j), -1};
    auto [it, first_touch] = open_.try_emplace(key);
    Open& o = it->second;
    CollisionEvent& e = o.event;
    if (first_touch) {
      e.kind = contact_kind(p, ref);
      e.particle_a = key.a;
      e.particle_b = key.b;
      e.wall = key.wall;
      // First touch: the overlap extrapolated back to zero with its rate, within the last step.
      // At the first observation the previous step was not seen: the event started in it only
      // if that extrapolation says so, else it was already under way (as is one at rest or
      // parting, whose overlap does not grow: one step's round-off must not make it new).
      const double back = k.overlap_rate_m_per_s > 0.0 ? k.overlap_m / k.overlap_rate_m_per_s
                                                       : std::numeric_limits<double>::infinity();
      e.complete = continuous || back <= dt;
      e.start_time_s = t - (e.complete ? std::min(back, dt) : 0.0);
      e.normal_impact_speed_m_per_s = k.overlap_rate_m_per_s;
      e.tangential_impact_speed_m_per_s = k.tangential_velocity_m_per_s.norm();
    }
    e.max_overlap_m = std::max(e.max_overlap_m, k.overlap_m);
    e.max_normal_force_N = std::max(e.max_normal_force_N, r.normal_force_N);
    // Each force evaluation's power acts for one step: for the Euler schemes over [t, t + dt];
    // for velocity Verlet the trapezoidal rule over a whole event, whose power is zero before
    // and after it, gives the same sum dt * sum(P).
    e.dissipated_J += dt * (r.normal_damping_power_W + r.tangential_damping_power_W + r.friction_power_W);
    o.last_step = step;
    o.last_time_s = t;
    o.last_overlap_m = k.overlap_m;
    o.last_overlap_rate_m_per_s = k.overlap_rate_m_per_s;
  });

  closing_.clear();
  for (auto it = open_.begin(); it != open_.end();) {
    if (it->second.last_step == step) {
      ++it;
      continue;
    }
    close(it->second, it->second.event.complete);
    it = open_.erase(it);
  }
  append_closing();
}

void CollisionLog::close(Open& o, bool complete) {
  CollisionEvent& e = o.event;
  const double separating = -o.last_overlap_rate_m_per_s;
  const double ahead = complete && separating > 0.0 ? std::min(o.last_overlap_m / separating, time_step_s_) : 0.0;
  e.end_time_s = o.last_time_s + ahead;
  e.complete = complete;
  closing_.push_back(e);
}

void CollisionLog::finish() {
  closing_.clear();
  for (auto& [key, o] : open_) close(o, false);
  open_.clear();
  append_closing();
}

void CollisionLog::append_closing() {
  std::sort(closing_.begin(), closing_.end(), [](const CollisionEvent& x, const CollisionEvent& y) {
    return std::tie(x.end_time_s, x.particle_a, x.particle_b, x.wall) <
           std::tie(y.end_time_s, y.particle_a, y.particle_b, y.wall);
  });
  finished_.insert(finished_.end(), closing_.begin(), closing_.end());
}

std::vector<CollisionEvent> CollisionLog::take_finished() {
  std::vector<CollisionEvent> out;
  out.swap(finished_);
  return out;
}

}  // namespace dem
