#include "dem/particles/particle_store.h"

#include <cmath>
#include <sstream>

#include "dem/core/error.h"

namespace dem {

namespace {
// Gathers into scratch and swaps: scratch then holds the array's old storage, which the next
// array of the same type reuses, so a reorder allocates once per element type, not per array.
template <class T>
void permute(std::vector<T>& values, const std::vector<std::uint32_t>& order, std::vector<T>& scratch) {
  scratch.resize(values.size());
  for (std::size_t k = 0; k < order.size(); ++k) scratch[k] = values[order[k]];
  values.swap(scratch);
}
template <class T, class... More>
void permute_arrays(const std::vector<std::uint32_t>& order, std::vector<T>& first, More&... more) {
  std::vector<T> scratch;
  permute(first, order, scratch);
  (permute(more, order, scratch), ...);
}
}  // namespace

std::uint32_t ParticleStore::add(const ParticleSpec& spec) {
  const ParticleId pid = spec.id < 0 ? next_id_ : spec.id;
  auto fail = [&](const char* field, double value) {
    std::ostringstream os;
    os << "particle " << pid << ": " << field << " = " << value << " must be a finite value > 0";
    throw InputError(os.str());
  };
  if (!(spec.radius_m > 0.0) || !std::isfinite(spec.radius_m)) fail("radius", spec.radius_m);
  if (!(spec.density_kg_per_m3 > 0.0) || !std::isfinite(spec.density_kg_per_m3))
    fail("density", spec.density_kg_per_m3);
  if (index_of_id_.contains(pid)) {
    std::ostringstream os;
    os << "particle id " << pid << " is used twice";
    throw InputError(os.str());
  }
  const auto index = static_cast<std::uint32_t>(id.size());
  const double r = spec.radius_m;
  const double m = spec.density_kg_per_m3 * 4.0 / 3.0 * M_PI * r * r * r;
  id.push_back(pid);
  material.push_back(spec.material);
  motion.push_back(spec.motion);
  radius_m.push_back(r);
  mass_kg.push_back(m);
  moment_of_inertia_kg_m2.push_back(0.4 * m * r * r);
  position_m.push_back(spec.position_m);
  velocity_m_per_s.push_back(spec.velocity_m_per_s);
  angular_velocity_rad_per_s.push_back(spec.angular_velocity_rad_per_s);
  force_N.push_back(Vec3::Zero());
  torque_N_m.push_back(Vec3::Zero());
  index_of_id_.insert(pid, index);
  if (pid >= next_id_) next_id_ = pid + 1;
  ++layout_version_;
  return index;
}

void ParticleStore::reorder(const std::vector<std::uint32_t>& order) {
  permute_arrays(order, id);
  permute_arrays(order, material);
  permute_arrays(order, motion);
  permute_arrays(order, radius_m, mass_kg, moment_of_inertia_kg_m2);
  permute_arrays(order, position_m, velocity_m_per_s, angular_velocity_rad_per_s, force_N, torque_N_m);
  for (std::uint32_t k = 0; k < id.size(); ++k) index_of_id_.move(id[k], k);
  ++layout_version_;
}

std::size_t ParticleStore::integrated_count() const {
  std::size_t n = 0;
  for (Motion m : motion) n += (m == Motion::integrated);
  return n;
}

std::size_t ParticleStore::memory_bytes() const {
  auto bytes = [](const auto& v) { return v.capacity() * sizeof(v[0]); };
  return bytes(id) + bytes(material) + bytes(motion) + bytes(radius_m) + bytes(mass_kg) + bytes(moment_of_inertia_kg_m2) +
         bytes(position_m) + bytes(velocity_m_per_s) + bytes(angular_velocity_rad_per_s) + bytes(force_N) +
         bytes(torque_N_m) + index_of_id_.memory_bytes();
}

void ParticleStore::shrink_to_fit() {
  auto shrink = [](auto&... arrays) { (arrays.shrink_to_fit(), ...); };
  shrink(id, material, motion, radius_m, mass_kg, moment_of_inertia_kg_m2, position_m, velocity_m_per_s,
         angular_velocity_rad_per_s, force_N, torque_N_m);
  index_of_id_.shrink_to_fit();
}

}  // namespace dem
