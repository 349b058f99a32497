#pragma once
// Energy balance of a run, as an observer: it is added to the simulation before the first step
// (Simulation::add_contact_observer), which hands it each force pass's contacts, and after every
// Simulation::step() the caller passes the simulation to observe(); nothing runs in a scene that
// does not use it, and it needs no contact records (SimulationSettings::keep_contact_records).
//
//   d(KE_trans) + d(KE_rot) + d(E_elastic) = W_stirrer + W_gravity - D_normal - D_tangential - D_friction
//
// W_stirrer is the work the prescribed balls (the stirrer) do on the media: minus the power of
// the contact forces and torques acting on them, -sum(F.v + T.omega); for a rigid rotor this is
// RotatingBody::drive_power_W. W_gravity = integral of sum m g.v over the integrated particles.
// E_elastic is ContactTotals'; the dissipation powers are the law's, taken at the relative
// velocities the scheme moves the bodies with (see energy_ledger.cpp).
//
// The closure error splits in two through W_contact, the work of the contact forces on all the
// bodies they touch (sum over contacts of F.v_rel at the contact point, plus any extra torque
// times the relative spin):
//   particle balance error = dKE - (W_stirrer + W_gravity + W_contact): the ledger's quadrature
//     against the integrator's kicks; zero to round-off for the Euler schemes, O(dt^3) per step
//     for Verlet (see energy_ledger.cpp).
//   contact balance error = dE_el + D + W_contact: work the contacts absorbed that they neither
//     store nor report as dissipated. It holds the scheme's own energy error (forward Euler's
//     gain; an incremental Hertz force still non-zero when the overlap ends) and whatever a law's
//     powers leave out (a tangential spring whose stiffness changes with the overlap, a spring
//     truncated by the Coulomb cap or dropped when the contact ends).
#include <cstdint>
#include <optional>
#include <vector>

#include "dem/core/vector.h"
#include "dem/simulation/contact_pass_observer.h"
#include "dem/simulation/simulation.h"

namespace dem {

/// Energy flows and changes over one stretch of time (J).
struct EnergyBalance {
  double start_time_s = 0.0, end_time_s = 0.0;
  double stirrer_work_J = 0.0, gravity_work_J = 0.0;
  double contact_work_J = 0.0;  ///< work of the contact forces on the bodies (< 0: the contacts absorb)
  double translational_kinetic_change_J = 0.0, rotational_kinetic_change_J = 0.0, elastic_change_J = 0.0;
  double normal_damping_J = 0.0, tangential_damping_J = 0.0, friction_J = 0.0;
  /// Largest KE + E_elastic of a sample in the stretch: the energy scale without a stirrer.
  double peak_mechanical_energy_J = 0.0;

  double dissipated_J() const { return normal_damping_J + tangential_damping_J + friction_J; }
  /// (dKE + dE_el) - (W_stirrer + W_gravity - D) = particle_balance_error_J() + contact_balance_error_J().
  double closure_error_J() const;
  /// dKE - (W_stirrer + W_gravity + W_contact).
  double particle_balance_error_J() const;
  /// dE_el + D + W_contact.
  double contact_balance_error_J() const;
  /// |W_stirrer| when the stirrer did work, else the peak mechanical energy.
  double reference_energy_J() const;
  /// |closure_error_J()| / reference_energy_J() (0 when both are 0).
  double relative_closure_error() const;
  /// The two parts, relative to reference_energy_J() like relative_closure_error().
  double relative_particle_balance_error() const;
  double relative_contact_balance_error() const;
};

class EnergyLedger final : public ContactPassObserver {
 public:
  /// Call after every step. Observations before the first step are ignored (no force has been
  /// evaluated yet); throws SimulationError when steps were skipped since the last observation,
  /// or when the ledger did not see the step's force pass (it was not added to the simulation).
  void observe(const Simulation& sim);

  /// The force pass's part (ContactPassObserver): each group's powers at the law's velocities
  /// and what the half kicks' terms need of each contact; at the pass's end (finish_block,
  /// finish_group) the sums over the bodies and the half kicks' terms, which observe() adds up.
  void start_pass(const Simulation& sim, std::size_t groups) override;
  void observe_group(const Simulation& sim, const ObservedContactGroup& group) override;
  bool finishes_in_pass() const override { return true; }
  void finish_block(const Simulation& sim, std::size_t block) override;
  void finish_group(const Simulation& sim, std::size_t group) override;
  /// Heap bytes of its buffers: the kick terms (52 B per contact), the half kicks (24 B per body)
  /// and the per-group sums.
  std::size_t memory_bytes() const;

  /// Whether the balance has a start (the first sample is taken one step later for Euler schemes).
  bool started() const { return first_.has_value(); }
  /// Balance from the first sample to the latest one.
  EnergyBalance total() const;
  /// Balance since the last close_interval() (or the first sample).
  EnergyBalance current_interval() const;
  /// Returns current_interval() and starts the next interval at the latest sample.
  EnergyBalance close_interval();

 private:
  /// Energies and powers at one force evaluation time.
  struct Sample {
    double time_s = 0.0;
    double translational_J = 0.0, rotational_J = 0.0, elastic_J = 0.0;
    double stirrer_W = 0.0, gravity_W = 0.0, contact_W = 0.0;
    double normal_damping_W = 0.0, tangential_damping_W = 0.0, friction_W = 0.0;
  };
  /// Running integrals of the powers, and the state they belong to.
  struct Mark {
    Sample sample;
    double stirrer_J = 0.0, gravity_J = 0.0, contact_J = 0.0;
    double normal_damping_J = 0.0, tangential_damping_J = 0.0, friction_J = 0.0;
    double peak_J = 0.0;
  };

  /// A sample's sums over one block of particles (finish_block), and over one group of contacts
  /// (finish_group).
  struct ParticleSums {
    double translational_J = 0.0, rotational_J = 0.0, gravity_W = 0.0;
    double contact_kick_W = 0.0;  ///< power of the contact loads at the half kicks
    double stirrer_W = 0.0;       ///< of the block's prescribed balls
  };
  struct ContactSums {
    double contact_W = 0.0, normal_damping_W = 0.0, tangential_damping_W = 0.0, friction_W = 0.0;
  };
  /// What each contact's dissipation powers add per unit of its bodies' half kicks (the powers
  /// are linear in them; energy_ledger.cpp), column by column, so that observe_group writes them
  /// and finish_group reads them in SIMD lanes (packed in a struct per contact, the driver from
  /// the reference mill's dense state took 1.026 times as long on one thread and 1.020 on two;
  /// docs/performance-history.md, "Twenty-eighth session"). In single precision: 52 B per
  /// contact travel through memory, against 96 in double, and over 1,000 steps of the reference
  /// mill the ledger's terms moved by at most 3.7e-11 of themselves (the kick terms are a
  /// correction; docs/performance-history.md, "Fifteenth and sixteenth sessions").
  enum KickColumn : std::size_t {
    lever_i_m, lever_j_m,
    normal_x, normal_y, normal_z,
    tangent_x_m_per_s, tangent_y_m_per_s, tangent_z_m_per_s,  ///< the tangential velocity, less any part along the normal
    normal_damping_N,                                          ///< normal damping power / overlap rate
    tangential_damping_N_s_per_m, friction_N_s_per_m,          ///< those powers / |v_t|^2
    kick_columns
  };
  /// A contact group's sums and terms, from the pass; on cache lines of its own (threads).
  struct alignas(64) GroupPart {
    ContactSums at_law_velocities;
    /// This pass's contacts' bodies, i then j, `room` each (j = the store's size, a body with no
    /// kick, for a wall contact), and their terms, kick_columns columns of `room`; kept between
    /// passes.
    std::vector<std::uint32_t> bodies;
    std::vector<float> terms;
    std::size_t room = 0, count = 0;
    float* column(KickColumn c) { return terms.data() + c * room; }
    const float* column(KickColumn c) const { return terms.data() + c * room; }
  };

  std::optional<Sample> take_sample(const Simulation& sim);
  EnergyBalance balance_since(const Mark& start, double peak_J) const;

  std::optional<std::uint64_t> last_step_;
  // State after the previous step (KE, gravity power): for the Euler schemes the forces of the
  // next step are evaluated on exactly that state.
  bool have_previous_state_ = false;
  double previous_translational_J_ = 0.0, previous_rotational_J_ = 0.0, previous_gravity_W_ = 0.0;
  // The store's prescribed balls by index, and the layout (ParticleStore::layout_version()) they
  // were found in.
  std::vector<std::uint32_t> prescribed_index_;
  std::uint64_t prescribed_layout_ = ~std::uint64_t{0};
  std::vector<ParticleSums> particle_sums_;  ///< by block, of the last pass (finish_block)
  /// Each body's half kicks at the last pass's end, and a last one of zero (GroupPart::bodies).
  std::vector<Eigen::Vector3f> velocity_kick_m_per_s_, spin_kick_rad_per_s_;
  std::vector<GroupPart> groups_;            ///< by contact group of the last force pass
  std::vector<ContactSums> contact_sums_;    ///< by contact group, of the last pass (finish_group)
  std::optional<std::uint64_t> pass_step_;   ///< step_count() during the last force pass seen

  std::optional<Mark> first_, interval_;
  Mark now_;
  double interval_peak_J_ = 0.0;
};

}  // namespace dem
