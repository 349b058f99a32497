#pragma once
// A rigid body made of balls (a stirrer blade, a whole stirrer) turning about a fixed axis at a
// prescribed speed. Its balls are moved by the motion, never integrated; the contact forces on
// them give the torque the drive must supply.
#include <cstdint>
#include <string>
#include <vector>

#include "dem/particles/prescribed_motion.h"

namespace dem {

struct RotationSchedule {
  double speed_rpm = 0.0;       ///< final speed, > 0 counter-clockwise about the axis
  double ramp_time_s = 0.0;     ///< 0: full speed from t = 0; else linear ramp from rest

  double angular_speed_rad_per_s(double time_s) const;
  /// Angle turned since t = 0, the integral of the angular speed.
  double angle_rad(double time_s) const;
};

class RotatingBody final : public PrescribedMotion {
 public:
  /// `ball_ids` are stable ids of prescribed particles already in `particles`; their current
  /// positions are the body's pose at angle 0. Throws InputError on an unknown id, a particle that
  /// is not prescribed, or a zero axis.
  RotatingBody(std::string name, const ParticleStore& particles, std::vector<ParticleId> ball_ids,
               const Vec3& axis_point_m, const Vec3& axis_direction, RotationSchedule schedule);

  void apply(ParticleStore& particles, double time_s) const override;
  void apply_in_range(ParticleStore& particles, double time_s, std::size_t first_index,
                      std::size_t last_index) const override;

  const std::string& name() const { return name_; }
  const std::vector<ParticleId>& ball_ids() const { return ball_ids_; }
  const Vec3& axis_point_m() const { return axis_point_m_; }
  const Vec3& axis_direction() const { return axis_; }
  const RotationSchedule& schedule() const { return schedule_; }

  /// Torque about the axis of the forces and torques now acting on the body's balls (N m).
  double torque_about_axis_N_m(const ParticleStore& particles) const;
  /// The same of one ball at dense index k (one of the body's).
  double ball_torque_about_axis_N_m(const ParticleStore& particles, std::uint32_t k) const {
    return ((particles.position_m[k] - axis_point_m_).cross(particles.force_N[k]) + particles.torque_N_m[k]).dot(axis_);
  }
  /// Power the drive supplies to keep the speed, P = -omega T (W; > 0 when the media resist).
  double drive_power_W(const ParticleStore& particles, double time_s) const;

 private:
  std::string name_;
  std::vector<ParticleId> ball_ids_;
  std::vector<Vec3> reference_offset_m_;  ///< ball centre minus axis point, at angle 0
  Vec3 axis_point_m_, axis_;
  RotationSchedule schedule_;
};

}  // namespace dem
