#include "dem/geometry/rotating_body.h"

#include <cmath>

#include "dem/core/error.h"

namespace dem {

double RotationSchedule::angular_speed_rad_per_s(double t) const {
  const double omega = speed_rpm * 2.0 * M_PI / 60.0;
  return (ramp_time_s > 0.0 && t < ramp_time_s) ? omega * t / ramp_time_s : omega;
}

double RotationSchedule::angle_rad(double t) const {
  const double omega = speed_rpm * 2.0 * M_PI / 60.0;
  if (ramp_time_s <= 0.0) return omega * t;
  return t < ramp_time_s ? 0.5 * omega * t * t / ramp_time_s : omega * (t - 0.5 * ramp_time_s);
}

RotatingBody::RotatingBody(std::string name, const ParticleStore& particles, std::vector<ParticleId> ball_ids,
                           const Vec3& axis_point_m, const Vec3& axis_direction, RotationSchedule schedule)
    : name_(std::move(name)), ball_ids_(std::move(ball_ids)), axis_point_m_(axis_point_m), schedule_(schedule) {
  if (!(axis_direction.norm() > 0.0)) throw InputError(name_ + ".axis: must not be the zero vector");
  axis_ = axis_direction.normalized();
  for (ParticleId id : ball_ids_) {
    if (!particles.contains(id)) throw InputError(name_ + ": ball id " + std::to_string(id) + " does not exist");
    const std::uint32_t k = particles.index_of(id);
    if (particles.motion[k] != Motion::prescribed)
      throw InputError(name_ + ": ball id " + std::to_string(id) + " is integrated, not prescribed");
    reference_offset_m_.push_back(particles.position_m[k] - axis_point_m_);
  }
}

void RotatingBody::apply(ParticleStore& particles, double t) const { apply_in_range(particles, t, 0, particles.size()); }

void RotatingBody::apply_in_range(ParticleStore& particles, double t, std::size_t first_index,
                                  std::size_t last_index) const {
  const Eigen::AngleAxisd rotation(schedule_.angle_rad(t), axis_);
  const Eigen::Matrix3d r = rotation.toRotationMatrix();
  const Vec3 omega = schedule_.angular_speed_rad_per_s(t) * axis_;
  for (std::size_t b = 0; b < ball_ids_.size(); ++b) {
    const std::uint32_t k = particles.index_of(ball_ids_[b]);
    if (k < first_index || k >= last_index) continue;
    const Vec3 offset = r * reference_offset_m_[b];
    particles.position_m[k] = axis_point_m_ + offset;
    particles.velocity_m_per_s[k] = omega.cross(offset);
    particles.angular_velocity_rad_per_s[k] = omega;
  }
}

double RotatingBody::torque_about_axis_N_m(const ParticleStore& particles) const {
  double torque = 0.0;
  for (ParticleId id : ball_ids_) torque += ball_torque_about_axis_N_m(particles, particles.index_of(id));
  return torque;
}

double RotatingBody::drive_power_W(const ParticleStore& particles, double t) const {
  return -schedule_.angular_speed_rad_per_s(t) * torque_about_axis_N_m(particles);
}

}  // namespace dem
