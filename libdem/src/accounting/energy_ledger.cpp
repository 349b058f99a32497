#include "dem/accounting/energy_ledger.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string>
#include <utility>

#include "dem/core/buffer_room.h"
#include "dem/core/error.h"
#include "dem/core/independent_iterations.h"

namespace dem {

double EnergyBalance::closure_error_J() const {
  const double change = translational_kinetic_change_J + rotational_kinetic_change_J + elastic_change_J;
  return change - (stirrer_work_J + gravity_work_J - dissipated_J());
}

double EnergyBalance::particle_balance_error_J() const {
  const double change = translational_kinetic_change_J + rotational_kinetic_change_J;
  return change - (stirrer_work_J + gravity_work_J + contact_work_J);
}

double EnergyBalance::contact_balance_error_J() const { return elastic_change_J + dissipated_J() + contact_work_J; }

double EnergyBalance::reference_energy_J() const {
  return stirrer_work_J != 0.0 ? std::abs(stirrer_work_J) : peak_mechanical_energy_J;
}

namespace {
double relative(double error_J, double reference_J) { return error_J == 0.0 ? 0.0 : std::abs(error_J) / reference_J; }

// The sample's sums run on the threads of the force pass, at its end, in parts fixed by the store
// and the contact groups, not by the threads: blocks of this many particles, each summed in index
// order, each on the thread that moved it (ContactPassObserver::finish_block; split evenly by
// count instead, two threads' driver took 1.006 times as long: the blocks between the halves'
// boundary and the regions' were read from the other core), and the contact groups (each on the
// thread that evaluated it, finish_group), then the parts' sums in order. So the ledger is the
// same on any number of threads.
constexpr std::size_t particles_per_block = Simulation::observer_block_particles;
}  // namespace

double EnergyBalance::relative_closure_error() const { return relative(closure_error_J(), reference_energy_J()); }
double EnergyBalance::relative_particle_balance_error() const {
  return relative(particle_balance_error_J(), reference_energy_J());
}
double EnergyBalance::relative_contact_balance_error() const {
  return relative(contact_balance_error_J(), reference_energy_J());
}

// Time quadrature. A sample holds the energies and powers at one force evaluation time
// (Simulation::force_time_s()); the powers are integrated between consecutive samples with the
// rule of the integrator, so that the ledger and the scheme agree to the scheme's own order:
// - velocity Verlet evaluates the forces at t_n+1, after the drift, and its last half kick
//   brings the velocities to t_n+1 as well: every observation is a complete sample at t_n+1.
//   The scheme changes each particle's kinetic energy by dt (F_n + F_n+1)/2 . (v_n + v_n+1)/2,
//   which the trapezoidal rule dt (P_n + P_n+1)/2 matches to O(dt^3) per step.
// - the Euler schemes evaluate F_n on the state at t_n and apply it over the whole step, so the
//   work of the step is dt F_n . (v_n + v_n+1)/2: exactly the kinetic energy the kick gives
//   (v_n+1 - v_n = F_n dt / m in both). At the end of the pass the store holds x, v at t_n+1 but
//   forces and contact totals at t_n (and the blade balls still at t_n: the motions move them
//   after the pass); the sample at t_n joins those totals with the kinetic energy and gravity
//   power kept from the previous sample (the state the forces were evaluated on), and the work
//   of the step is dt P(t_n) (left-point rule). The first observation only keeps that state, so
//   the balance starts one step later.
// The contact power F . v_rel takes the velocities in the kinematics (those the forces were
// evaluated with: v_n+1/2 for Verlet, v_n for Euler) plus the half kick F dt / 2m (and
// T dt / 2I) of the forces in the store: v_n+1 for Verlet, (v_n + v_n+1)/2 for Euler, as above.
// Blade balls are not kicked: their velocity at the force time is prescribed.
//
// The sums are taken at the end of the force pass, on its threads (finish_block, finish_group),
// and observe() adds them up.
void EnergyLedger::start_pass(const Simulation& sim, std::size_t groups) {
  const ParticleStore& p = sim.particles();
  pass_step_ = sim.step_count();
  groups_.resize(groups);
  for (GroupPart& part : groups_) {
    part.at_law_velocities = ContactSums{};
    part.count = 0;
  }
  // The prescribed balls are looked for again only when the store's layout changes (a reorder
  // or an added ball): a scan of every ball's motion took a tenth of the sample's time.
  if (prescribed_layout_ != p.layout_version()) {
    prescribed_index_.clear();
    for (std::uint32_t k = 0; k < p.size(); ++k)
      if (p.motion[k] == Motion::prescribed) prescribed_index_.push_back(k);
    prescribed_layout_ = p.layout_version();
  }
  particle_sums_.assign((p.size() + particles_per_block - 1) / particles_per_block, ParticleSums{});
  // Each body's half kick, once: the contacts' terms (finish_group) read them, with no division.
  velocity_kick_m_per_s_.resize(p.size() + 1);
  spin_kick_rad_per_s_.resize(p.size() + 1);
  velocity_kick_m_per_s_.back() = spin_kick_rad_per_s_.back() = Eigen::Vector3f::Zero();
  contact_sums_.assign(groups, ContactSums{});
}

void EnergyLedger::finish_block(const Simulation& sim, std::size_t b) {
  const ParticleStore& p = sim.particles();
  const Vec3& g = sim.settings().gravity_m_per_s2;
  const double half_dt = 0.5 * sim.settings().time_step_s;
  const std::size_t block_first = b * particles_per_block;
  const std::size_t block_end = std::min(p.size(), block_first + particles_per_block);
  // The block's prescribed balls.
  const std::uint32_t *const all_first = prescribed_index_.data(), *const all_end = all_first + prescribed_index_.size();
  const std::uint32_t* const prescribed_first = std::lower_bound(all_first, all_end, block_first);
  const std::uint32_t* const prescribed_end = std::lower_bound(prescribed_first, all_end, block_end);
  // The arrays as local pointers: Eigen's vector stores of the kicks may alias anything, and
  // made the loop load every array's start again after each of them (docs/performance-history.md,
  // "Twenty-fourth session").
  const double *const mass = p.mass_kg.data(), *const inertia = p.moment_of_inertia_kg_m2.data();
  const double *const velocity = p.velocity_m_per_s.data()->data(), *const spin = p.angular_velocity_rad_per_s.data()->data(),
               *const force = p.force_N.data()->data(), *const torque = p.torque_N_m.data()->data();
  float *const velocity_kick = velocity_kick_m_per_s_.data()->data(), *const spin_kick = spin_kick_rad_per_s_.data()->data();
  const double gx = g.x(), gy = g.y(), gz = g.z();
  // By runs of bodies, as observe_group: first every body's terms as if it were integrated, in
  // plain doubles, so that the compiler vectorises the loop, divisions and all (GCC does not
  // with the store's one-byte motions read in it); then the run's prescribed balls' terms set
  // to zero; then the terms added in index order: the sums of the loop body by body, bit for bit
  // (docs/performance-history.md, "Twenty-fifth session": the driver 0.985 of the time).
  constexpr std::size_t run = 128;
  double translational[run], rotational[run], gravity[run], kick[run];
  const std::uint32_t* prescribed = prescribed_first;
  ParticleSums s;  // in locals: in particle_sums_ every kick stored made the next body reload them (aliasing)
  for (std::size_t first = block_first; first < block_end; first += run) {
    const std::size_t count = std::min(run, block_end - first);
    DEM_INDEPENDENT_ITERATIONS
    for (std::size_t q = 0; q < count; ++q) {
      const std::size_t k = first + q;
      const double m = mass[k], v_x = velocity[3 * k], v_y = velocity[3 * k + 1], v_z = velocity[3 * k + 2];
      const double w_x = spin[3 * k], w_y = spin[3 * k + 1], w_z = spin[3 * k + 2];
      const double f_x = force[3 * k], f_y = force[3 * k + 1], f_z = force[3 * k + 2];
      const double t_x = torque[3 * k], t_y = torque[3 * k + 1], t_z = torque[3 * k + 2];
      translational[q] = 0.5 * m * (v_x * v_x + v_y * v_y + v_z * v_z);
      rotational[q] = 0.5 * inertia[k] * (w_x * w_x + w_y * w_y + w_z * w_z);
      gravity[q] = m * (gx * v_x + gy * v_y + gz * v_z);
      const double per_mass = half_dt / m, per_inertia = half_dt / inertia[k];
      const double dv_x = f_x * per_mass, dv_y = f_y * per_mass, dv_z = f_z * per_mass;
      const double dw_x = t_x * per_inertia, dw_y = t_y * per_inertia, dw_z = t_z * per_inertia;
      kick[q] = ((f_x - m * gx) * dv_x + (f_y - m * gy) * dv_y + (f_z - m * gz) * dv_z) +
                (t_x * dw_x + t_y * dw_y + t_z * dw_z);
      velocity_kick[3 * k] = float(dv_x), velocity_kick[3 * k + 1] = float(dv_y), velocity_kick[3 * k + 2] = float(dv_z);
      spin_kick[3 * k] = float(dw_x), spin_kick[3 * k + 1] = float(dw_y), spin_kick[3 * k + 2] = float(dw_z);
    }
    for (; prescribed < prescribed_end && *prescribed < first + count; ++prescribed) {
      const std::size_t q = *prescribed - first;
      translational[q] = rotational[q] = gravity[q] = kick[q] = 0.0;
      std::fill_n(velocity_kick + 3 * *prescribed, 3, 0.0f);
      std::fill_n(spin_kick + 3 * *prescribed, 3, 0.0f);
    }
    for (std::size_t q = 0; q < count; ++q) {
      s.translational_J += translational[q];
      s.rotational_J += rotational[q];
      s.gravity_W += gravity[q];
      s.contact_kick_W += kick[q];
    }
  }
  // Power the media receive from the stirrer: minus that of the contact loads on its balls, at
  // the velocities the forces were evaluated with, which are the pass's (velocity Verlet moves
  // the blades before the pass, the Euler schemes after it). Here, on the thread that summed
  // their loads: read on one thread, with the driver's blade torques, they took about 2% of the
  // two-thread driver's time (docs/performance-history.md, "Twentieth session").
  for (const std::uint32_t* k = prescribed_first; k < prescribed_end; ++k)
    s.stirrer_W -= p.force_N[*k].dot(p.velocity_m_per_s[*k]) + p.torque_N_m[*k].dot(p.angular_velocity_rad_per_s[*k]);
  particle_sums_[b] = s;
}

// The half kicks' terms of the dissipation powers, contact by contact (observe_group). Those of
// the contact power are the loads' power on each body at its half kick, (F - m g) . dv + T . dw,
// summed over the bodies (finish_block).
void EnergyLedger::finish_group(const Simulation& /*sim*/, std::size_t group) {
  const GroupPart& part = groups_[group];
  const std::uint32_t *const body_i = part.bodies.data(), *const body_j = body_i + part.room;
  const float *const lever_i = part.column(lever_i_m), *const lever_j = part.column(lever_j_m);
  const float *const nx = part.column(normal_x), *const ny = part.column(normal_y), *const nz = part.column(normal_z);
  const float *const ux = part.column(tangent_x_m_per_s), *const uy = part.column(tangent_y_m_per_s),
              *const uz = part.column(tangent_z_m_per_s);
  const float *const normal_coefficient = part.column(normal_damping_N),
              *const tangential_coefficient = part.column(tangential_damping_N_s_per_m),
              *const friction_coefficient = part.column(friction_N_s_per_m);
  const float *const dv = velocity_kick_m_per_s_.data()->data(), *const dw = spin_kick_rad_per_s_.data()->data();
  // Summed in SIMD lanes: the same on any number of threads (a group's terms are fixed), though
  // not across builds of other vector widths.
  double normal = 0.0, tangential = 0.0, friction = 0.0;
#pragma omp simd reduction(+ : normal, tangential, friction)
  for (std::size_t k = 0; k < part.count; ++k) {
    const std::size_t i = 3 * std::size_t{body_i[k]}, j = 3 * std::size_t{body_j[k]};
    const double dv_x = double(dv[i] - dv[j]), dv_y = double(dv[i + 1] - dv[j + 1]), dv_z = double(dv[i + 2] - dv[j + 2]);
    const double l_i = lever_i[k], l_j = lever_j[k];
    const double lever_dw_x = l_i * double(dw[i]) + l_j * double(dw[j]);
    const double lever_dw_y = l_i * double(dw[i + 1]) + l_j * double(dw[j + 1]);
    const double lever_dw_z = l_i * double(dw[i + 2]) + l_j * double(dw[j + 2]);
    const double n_x = nx[k], n_y = ny[k], n_z = nz[k], u_x = ux[k], u_y = uy[k], u_z = uz[k];
    normal -= normal_coefficient[k] * (dv_x * n_x + dv_y * n_y + dv_z * n_z);
    // lever_dw . (n x u)
    const double spin_slip = lever_dw_x * (n_y * u_z - n_z * u_y) + lever_dw_y * (n_z * u_x - n_x * u_z) +
                             lever_dw_z * (n_x * u_y - n_y * u_x);
    const double slip = dv_x * u_x + dv_y * u_y + dv_z * u_z - spin_slip;
    tangential += tangential_coefficient[k] * slip;
    friction += friction_coefficient[k] * slip;
  }
  ContactSums s = part.at_law_velocities;
  s.normal_damping_W += normal;
  s.tangential_damping_W += tangential;
  s.friction_W += friction;
  contact_sums_[group] = s;
}

std::optional<EnergyLedger::Sample> EnergyLedger::take_sample(const Simulation& sim) {
  require_pass_of_last_step(sim, pass_step_, groups_.size(), "EnergyLedger: the ledger did not see",
                            "; add it to the simulation (Simulation::add_contact_observer) before the first step");
  const bool verlet = sim.settings().integrator == Integrator::velocity_verlet;
  const bool complete = verlet || have_previous_state_;
  // The parts' sums in order: the same on any number of threads.
  double translational = 0.0, rotational = 0.0, gravity_power = 0.0, contact_power = 0.0, stirrer_power = 0.0;
  for (const ParticleSums& s : particle_sums_) {
    translational += s.translational_J;
    rotational += s.rotational_J;
    gravity_power += s.gravity_W;
    contact_power += s.contact_kick_W;
    stirrer_power += s.stirrer_W;
  }
  double normal_damping_power = 0.0, tangential_damping_power = 0.0, friction_power = 0.0;
  for (const ContactSums& s : contact_sums_) {
    contact_power += s.contact_W;
    normal_damping_power += s.normal_damping_W;
    tangential_damping_power += s.tangential_damping_W;
    friction_power += s.friction_W;
  }

  const ContactTotals& c = sim.contact_totals();
  Sample s;
  s.contact_W = contact_power;
  s.time_s = sim.force_time_s();
  s.elastic_J = c.elastic_energy_J;
  s.normal_damping_W = normal_damping_power;
  s.tangential_damping_W = tangential_damping_power;
  s.friction_W = friction_power;
  s.stirrer_W = stirrer_power;
  if (verlet) {
    s.translational_J = translational;
    s.rotational_J = rotational;
    s.gravity_W = gravity_power;
  } else if (complete) {
    s.translational_J = previous_translational_J_;
    s.rotational_J = previous_rotational_J_;
    s.gravity_W = 0.5 * (previous_gravity_W_ + gravity_power);
  }
  previous_translational_J_ = translational;
  previous_rotational_J_ = rotational;
  previous_gravity_W_ = gravity_power;
  have_previous_state_ = true;
  if (!complete) return std::nullopt;
  return s;
}

std::size_t EnergyLedger::memory_bytes() const {
  std::size_t bytes = heap_bytes(prescribed_index_) + heap_bytes(particle_sums_) + heap_bytes(velocity_kick_m_per_s_) +
                      heap_bytes(spin_kick_rad_per_s_) + heap_bytes(groups_) + heap_bytes(contact_sums_);
  for (const GroupPart& part : groups_) bytes += heap_bytes(part.bodies) + heap_bytes(part.terms);
  return bytes;
}

// The law reports its dissipation at the velocities it was evaluated with; the scheme moves the
// bodies with v_rel = v_law + (dv_i - dv_j) - (lever_i dw_i + lever_j dw_j) x n, the half kicks
// of finish_block added. A dissipative force is along its own velocity (a dashpot) or against the
// slip (Coulomb), so its power at v_rel is the law's power scaled by the projection of v_rel on
// the law's velocity: the dissipation the scheme applies, to the order of the contact work.
// (Reference mill, 10 ms, closure error in % of the stirrer work: with the law's velocities 7.3
// velocity Verlet, 12.8 forward Euler; so 1.1 and 6.2; whole runs in docs/stirred-mill.md.)
// The scale is linear in the half kicks, which are known only once the pass has summed every
// force: here the part at the law's velocities, and each contact's coefficients of the kicks,
// P_n / rate along n and P_t / |v_t|^2 along u = v_t - (n . v_t) n, since
//   -v_rel . n / rate = -v_law . n / rate - (dv_i - dv_j) . n / rate
//   (v_rel - (v_rel . n) n) . v_t / |v_t|^2 = v_rel . u / |v_t|^2
//     = (v_law . u + (dv_i - dv_j) . u - (lever_i dw_i + lever_j dw_j) . (n x u)) / |v_t|^2.
void EnergyLedger::observe_group(const Simulation& sim, const ObservedContactGroup& group) {
  using F = ContactField;
  const ContactColumns& c = group.contacts;
  const double *nx = c[F::normal_x], *ny = c[F::normal_y], *nz = c[F::normal_z], *rate = c[F::overlap_rate_m_per_s];
  const double *vx = c[F::tangential_velocity_x], *vy = c[F::tangential_velocity_y], *vz = c[F::tangential_velocity_z];
  const double *fn = c[F::normal_force_N], *fx = c[F::tangential_force_x], *fy = c[F::tangential_force_y],
               *fz = c[F::tangential_force_z];
  const double *normal_damping = c[F::normal_damping_power_W], *tangential_damping = c[F::tangential_damping_power_W],
               *friction = c[F::friction_power_W];
  const auto no_kick = static_cast<std::uint32_t>(sim.particles().size());
  GroupPart& part = groups_[group.index];
  // Room for this pass's contacts, and not over 1.25 times more: a group's contacts move to
  // others at the rebuilds, and a buffer grown by doubling kept twice the terms (the reference
  // mill's driver held 2.1 MB of room for 1.0 MB of terms).
  if (needs_refit(part.room, group.size)) {
    part.room = group.size + group.size / 16;
    std::vector<std::uint32_t>(2 * part.room).swap(part.bodies);
    std::vector<float>(kick_columns * part.room).swap(part.terms);
  }
  part.count = group.size;
  std::uint32_t *const body_i = part.bodies.data(), *const body_j = body_i + part.room;
  float *const lever_i = part.column(lever_i_m), *const lever_j = part.column(lever_j_m);
  float *const n_out_x = part.column(normal_x), *const n_out_y = part.column(normal_y),
              *const n_out_z = part.column(normal_z);
  float *const u_out_x = part.column(tangent_x_m_per_s), *const u_out_y = part.column(tangent_y_m_per_s),
              *const u_out_z = part.column(tangent_z_m_per_s);
  float *const normal_coefficient = part.column(normal_damping_N),
              *const tangential_coefficient = part.column(tangential_damping_N_s_per_m),
              *const friction_coefficient = part.column(friction_N_s_per_m);
  ContactSums s;  // in locals: in the group's part, every term stored made the next contact reload them
  // By runs of contacts: first the powers and the terms in plain doubles over the columns, with
  // selects, not branches, for a zero rate or slip, so that the compiler vectorises the loop,
  // divisions and all; then the powers added in contact order, and the bodies and levers copied.
  constexpr std::size_t run = 128;
  double contact_power[run], normal_power[run], tangential_power[run], friction_power[run];
  for (std::size_t first = 0; first < group.size; first += run) {
    const std::size_t count = std::min(run, group.size - first);
    DEM_INDEPENDENT_ITERATIONS
    for (std::size_t q = 0; q < count; ++q) {
      const std::size_t k = first + q;
      const double n_x = nx[k], n_y = ny[k], n_z = nz[k], r = rate[k], t_x = vx[k], t_y = vy[k], t_z = vz[k];
      const double law_x = t_x - r * n_x, law_y = t_y - r * n_y, law_z = t_z - r * n_z;  // v_law
      contact_power[q] = (fn[k] * n_x + fx[k]) * law_x + (fn[k] * n_y + fy[k]) * law_y + (fn[k] * n_z + fz[k]) * law_z;
      const bool approaching_or_parting = r != 0.0;
      const double c_n = approaching_or_parting ? normal_damping[k] / (approaching_or_parting ? r : 1.0) : 0.0;
      normal_power[q] = -c_n * (law_x * n_x + law_y * n_y + law_z * n_z);
      const double v_t2 = t_x * t_x + t_y * t_y + t_z * t_z;
      const bool slipping = v_t2 > 0.0;
      const double per_v_t2 = slipping ? 1.0 / (slipping ? v_t2 : 1.0) : 0.0;
      const double t_n = t_x * n_x + t_y * n_y + t_z * n_z;
      const double u_x = t_x - t_n * n_x, u_y = t_y - t_n * n_y, u_z = t_z - t_n * n_z;
      const double along = law_x * u_x + law_y * u_y + law_z * u_z;
      const double c_t = tangential_damping[k] * per_v_t2, c_f = friction[k] * per_v_t2;
      tangential_power[q] = c_t * along;
      friction_power[q] = c_f * along;
      n_out_x[k] = float(n_x), n_out_y[k] = float(n_y), n_out_z[k] = float(n_z);
      u_out_x[k] = float(u_x), u_out_y[k] = float(u_y), u_out_z[k] = float(u_z);
      normal_coefficient[k] = float(c_n), tangential_coefficient[k] = float(c_t), friction_coefficient[k] = float(c_f);
    }
    for (std::size_t q = 0; q < count; ++q) {
      s.contact_W += contact_power[q];
      s.normal_damping_W += normal_power[q];
      s.tangential_damping_W += tangential_power[q];
      s.friction_W += friction_power[q];
      const std::size_t k = first + q;
      const ContactRef& ref = group.refs[k];
      body_i[k] = ref.i;
      body_j[k] = ref.wall == ContactRef::no_wall ? ref.j : no_kick;
      lever_i[k] = float(ref.lever_i_m);
      lever_j[k] = float(ref.lever_j_m);
    }
  }
  // A law's extra torque (rolling, twisting) at the law's relative spin; the built-in laws have none.
  if (const double* tx = c[F::extra_torque_x]) {
    const double *ty = c[F::extra_torque_y], *tz = c[F::extra_torque_z];
    const double *wx = c[F::relative_angular_velocity_x], *wy = c[F::relative_angular_velocity_y],
                 *wz = c[F::relative_angular_velocity_z];
    if (wx)
      for (std::size_t k = 0; k < group.size; ++k) s.contact_W += tx[k] * wx[k] + ty[k] * wy[k] + tz[k] * wz[k];
  }
  part.at_law_velocities = s;
}

void EnergyLedger::observe(const Simulation& sim) {
  if (sim.step_count() == 0) return;
  if (last_step_ && sim.step_count() != *last_step_ + 1)
    throw SimulationError("EnergyLedger: observe() must follow every step; last observed step " +
                          std::to_string(*last_step_) + ", now step " + std::to_string(sim.step_count()));
  last_step_ = sim.step_count();
  const std::optional<Sample> sample = take_sample(sim);
  if (!sample) return;
  const Sample& s = *sample;
  const double mechanical = s.translational_J + s.rotational_J + s.elastic_J;
  if (!first_) {
    now_ = Mark{s};
    now_.peak_J = mechanical;
    first_ = now_;
    interval_ = now_;
    interval_peak_J_ = mechanical;
    return;
  }
  const double dt = sim.settings().time_step_s;
  const Sample& a = now_.sample;
  const bool verlet = sim.settings().integrator == Integrator::velocity_verlet;
  auto integral = [&](double Sample::*power) { return verlet ? 0.5 * dt * (a.*power + s.*power) : dt * (a.*power); };
  now_.stirrer_J += integral(&Sample::stirrer_W);
  now_.gravity_J += integral(&Sample::gravity_W);
  now_.contact_J += integral(&Sample::contact_W);
  now_.normal_damping_J += integral(&Sample::normal_damping_W);
  now_.tangential_damping_J += integral(&Sample::tangential_damping_W);
  now_.friction_J += integral(&Sample::friction_W);
  now_.sample = s;
  now_.peak_J = std::max(now_.peak_J, mechanical);
  interval_peak_J_ = std::max(interval_peak_J_, mechanical);
}

EnergyBalance EnergyLedger::balance_since(const Mark& start, double peak_J) const {
  EnergyBalance b;
  if (!first_) return b;
  const Sample& a = start.sample;
  const Sample& z = now_.sample;
  b.start_time_s = a.time_s;
  b.end_time_s = z.time_s;
  b.stirrer_work_J = now_.stirrer_J - start.stirrer_J;
  b.gravity_work_J = now_.gravity_J - start.gravity_J;
  b.contact_work_J = now_.contact_J - start.contact_J;
  b.translational_kinetic_change_J = z.translational_J - a.translational_J;
  b.rotational_kinetic_change_J = z.rotational_J - a.rotational_J;
  b.elastic_change_J = z.elastic_J - a.elastic_J;
  b.normal_damping_J = now_.normal_damping_J - start.normal_damping_J;
  b.tangential_damping_J = now_.tangential_damping_J - start.tangential_damping_J;
  b.friction_J = now_.friction_J - start.friction_J;
  b.peak_mechanical_energy_J = peak_J;
  return b;
}

EnergyBalance EnergyLedger::total() const { return first_ ? balance_since(*first_, now_.peak_J) : EnergyBalance{}; }

EnergyBalance EnergyLedger::current_interval() const {
  return interval_ ? balance_since(*interval_, interval_peak_J_) : EnergyBalance{};
}

EnergyBalance EnergyLedger::close_interval() {
  const EnergyBalance b = current_interval();
  if (first_) {
    interval_ = now_;
    interval_peak_J_ = now_.sample.translational_J + now_.sample.rotational_J + now_.sample.elastic_J;
  }
  return b;
}

}  // namespace dem
