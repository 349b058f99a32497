#pragma once
// The contacts one law evaluates in one pass, as a structure of arrays: one array per quantity
// (normal x, normal y, ..., overlap, ...), so that the law's loop over the contacts loads and
// stores whole vectors of them and the compiler can vectorise it.
#include <algorithm>
#include <cstddef>
#include <memory>

#include "dem/contact/contact_state.h"

namespace dem {

/// The arrays of a batch.
enum class ContactField : std::size_t {
  normal_x, normal_y, normal_z,
  overlap_m, overlap_rate_m_per_s,
  tangential_velocity_x, tangential_velocity_y, tangential_velocity_z,
  relative_angular_velocity_x, relative_angular_velocity_y, relative_angular_velocity_z,
  effective_radius_m, effective_mass_kg,
  spring_x, spring_y, spring_z, history_normal_force_N, history_overlap_m,
  normal_force_N,
  tangential_force_x, tangential_force_y, tangential_force_z,
  extra_torque_x, extra_torque_y, extra_torque_z,
  elastic_energy_J, normal_damping_power_W, tangential_damping_power_W, friction_power_W,
  sliding,  ///< 1 while the contact slides, else 0
  count
};

/// Whether a batch holds the relative angular velocity and the extra torque (six arrays, 48 B per
/// contact): only for laws that read the one or return the other (ContactLaw::fields_used).
inline bool is_relative_rotation_field(ContactField f) {
  return (f >= ContactField::relative_angular_velocity_x && f <= ContactField::relative_angular_velocity_z) ||
         (f >= ContactField::extra_torque_x && f <= ContactField::extra_torque_z);
}

/// The start of each array of a batch, copied by value into a law's loop: its pointers then stay
/// in registers (stores into the arrays cannot change them), and whole contacts are read and
/// written as the structs of contact_state.h. An array the batch does not hold is null; it reads
/// as zero.
struct ContactColumns {
  using F = ContactField;
  double* start[static_cast<std::size_t>(F::count)];
  double time_step_s;

  double* operator[](F f) const { return start[static_cast<std::size_t>(f)]; }
  ContactKinematics kinematics(std::size_t k) const;
  ContactHistory history(std::size_t k) const;
  ContactResult result(std::size_t k) const;
  void set_kinematics(std::size_t k, const ContactKinematics& c) const;
  void set_history(std::size_t k, const ContactHistory& h) const;
  void set_result(std::size_t k, const ContactResult& r) const;
};

class ContactBatch {
 public:
  using F = ContactField;
  static constexpr std::size_t field_count = static_cast<std::size_t>(F::count);

  ContactBatch() = default;
  ContactBatch(const ContactBatch& other);
  ContactBatch& operator=(const ContactBatch& other);
  ContactBatch(ContactBatch&&) noexcept = default;
  ContactBatch& operator=(ContactBatch&&) noexcept = default;

  /// Of every contact of the batch.
  double time_step_s() const { return columns_.time_step_s; }
  void set_time_step_s(double dt_s) { columns_.time_step_s = dt_s; }

  std::size_t size() const { return size_; }
  void clear() { size_ = 0; }
  /// Room for `contacts` without a reallocation (keeps the contacts held).
  void reserve(std::size_t contacts);
  /// Empties the batch and gives it room for `contacts`, reallocating only when it has less or
  /// more than 1.25 times as much.
  void clear_and_fit(std::size_t contacts);
  /// With false, the batch holds no relative angular velocity and no extra torque (they read as
  /// zero). Changing it empties the batch.
  void set_relative_rotation(bool held);
  /// Adds a contact (kinematics and the history it starts from; time_step_s is the batch's).
  void append(const ContactKinematics& kinematics, const ContactHistory& history) {
    resize(size_ + 1);
    columns_.set_kinematics(size_ - 1, kinematics);
    columns_.set_history(size_ - 1, history);
  }
  /// Holds `contacts` contacts, the ones added unset: the caller writes them through columns()
  /// (the force pass fills a run of contacts at once, in a vectorised loop).
  void resize(std::size_t contacts) {
    if (contacts > capacity_) reserve(std::max(contacts, capacity_ == 0 ? std::size_t{16} : 2 * capacity_));
    size_ = contacts;
  }

  /// The array of field f (null when the batch does not hold it).
  double* operator[](F f) const { return columns_[f]; }
  /// Valid until the batch next grows (append, reserve) or changes what it holds.
  const ContactColumns& columns() const { return columns_; }

  ContactKinematics kinematics(std::size_t k) const { return columns().kinematics(k); }
  ContactHistory history(std::size_t k) const { return columns().history(k); }
  ContactResult result(std::size_t k) const { return columns().result(k); }
  /// Zero results for every contact (a law that threw leaves its batch so).
  void clear_results();

  std::size_t memory_bytes() const { return capacity_ * held_fields() * sizeof(double); }

 private:
  std::size_t held_fields() const { return relative_rotation_ ? field_count : field_count - 6; }
  /// Points columns_ into data_ (after every allocation).
  void point_columns();

  std::unique_ptr<double[]> data_;  ///< the held fields in order, each over capacity_ contacts
  std::size_t size_ = 0, capacity_ = 0;
  bool relative_rotation_ = true;
  ContactColumns columns_{};  ///< kept, not rebuilt per call: append() runs once per contact
};

inline ContactKinematics ContactColumns::kinematics(std::size_t k) const {
  const ContactColumns& b = *this;
  ContactKinematics c;
  c.normal = Vec3(b[F::normal_x][k], b[F::normal_y][k], b[F::normal_z][k]);
  c.overlap_m = b[F::overlap_m][k];
  c.overlap_rate_m_per_s = b[F::overlap_rate_m_per_s][k];
  c.tangential_velocity_m_per_s =
      Vec3(b[F::tangential_velocity_x][k], b[F::tangential_velocity_y][k], b[F::tangential_velocity_z][k]);
  if (b[F::relative_angular_velocity_x])
    c.relative_angular_velocity_rad_per_s = Vec3(b[F::relative_angular_velocity_x][k],
                                                 b[F::relative_angular_velocity_y][k],
                                                 b[F::relative_angular_velocity_z][k]);
  c.effective_radius_m = b[F::effective_radius_m][k];
  c.effective_mass_kg = b[F::effective_mass_kg][k];
  c.time_step_s = time_step_s;
  return c;
}

inline ContactHistory ContactColumns::history(std::size_t k) const {
  const ContactColumns& b = *this;
  ContactHistory h;
  h.tangential_displacement_m = Vec3(b[F::spring_x][k], b[F::spring_y][k], b[F::spring_z][k]);
  h.normal_force_N = b[F::history_normal_force_N][k];
  h.overlap_m = b[F::history_overlap_m][k];
  return h;
}

inline ContactResult ContactColumns::result(std::size_t k) const {
  const ContactColumns& b = *this;
  ContactResult r;
  r.normal_force_N = b[F::normal_force_N][k];
  r.tangential_force_N = Vec3(b[F::tangential_force_x][k], b[F::tangential_force_y][k], b[F::tangential_force_z][k]);
  if (b[F::extra_torque_x])
    r.extra_torque_on_i_N_m = Vec3(b[F::extra_torque_x][k], b[F::extra_torque_y][k], b[F::extra_torque_z][k]);
  r.elastic_energy_J = b[F::elastic_energy_J][k];
  r.normal_damping_power_W = b[F::normal_damping_power_W][k];
  r.tangential_damping_power_W = b[F::tangential_damping_power_W][k];
  r.friction_power_W = b[F::friction_power_W][k];
  r.sliding = b[F::sliding][k] != 0.0;
  return r;
}

inline void ContactColumns::set_kinematics(std::size_t k, const ContactKinematics& c) const {
  const ContactColumns& b = *this;
  b[F::normal_x][k] = c.normal.x();
  b[F::normal_y][k] = c.normal.y();
  b[F::normal_z][k] = c.normal.z();
  b[F::overlap_m][k] = c.overlap_m;
  b[F::overlap_rate_m_per_s][k] = c.overlap_rate_m_per_s;
  b[F::tangential_velocity_x][k] = c.tangential_velocity_m_per_s.x();
  b[F::tangential_velocity_y][k] = c.tangential_velocity_m_per_s.y();
  b[F::tangential_velocity_z][k] = c.tangential_velocity_m_per_s.z();
  if (b[F::relative_angular_velocity_x]) {
    b[F::relative_angular_velocity_x][k] = c.relative_angular_velocity_rad_per_s.x();
    b[F::relative_angular_velocity_y][k] = c.relative_angular_velocity_rad_per_s.y();
    b[F::relative_angular_velocity_z][k] = c.relative_angular_velocity_rad_per_s.z();
  }
  b[F::effective_radius_m][k] = c.effective_radius_m;
  b[F::effective_mass_kg][k] = c.effective_mass_kg;
}

inline void ContactColumns::set_history(std::size_t k, const ContactHistory& h) const {
  const ContactColumns& b = *this;
  b[F::spring_x][k] = h.tangential_displacement_m.x();
  b[F::spring_y][k] = h.tangential_displacement_m.y();
  b[F::spring_z][k] = h.tangential_displacement_m.z();
  b[F::history_normal_force_N][k] = h.normal_force_N;
  b[F::history_overlap_m][k] = h.overlap_m;
}

inline void ContactColumns::set_result(std::size_t k, const ContactResult& r) const {
  const ContactColumns& b = *this;
  b[F::normal_force_N][k] = r.normal_force_N;
  b[F::tangential_force_x][k] = r.tangential_force_N.x();
  b[F::tangential_force_y][k] = r.tangential_force_N.y();
  b[F::tangential_force_z][k] = r.tangential_force_N.z();
  if (b[F::extra_torque_x]) {
    b[F::extra_torque_x][k] = r.extra_torque_on_i_N_m.x();
    b[F::extra_torque_y][k] = r.extra_torque_on_i_N_m.y();
    b[F::extra_torque_z][k] = r.extra_torque_on_i_N_m.z();
  }
  b[F::elastic_energy_J][k] = r.elastic_energy_J;
  b[F::normal_damping_power_W][k] = r.normal_damping_power_W;
  b[F::tangential_damping_power_W][k] = r.tangential_damping_power_W;
  b[F::friction_power_W][k] = r.friction_power_W;
  b[F::sliding][k] = r.sliding ? 1.0 : 0.0;
}

}  // namespace dem
