#pragma once
// The extension point for contact laws. A law is called once per batch of contacts (one
// virtual call per interaction per step); ContactLawBase runs the loop over the batch and
// calls the subclass's per-contact function statically, so the compiler inlines it. (The
// built-in SpringDashpotLaw runs its own loop over the batch's arrays, which vectorises.)
#include <cstddef>

#include "dem/contact/contact_batch.h"

namespace dem {

/// The optional parts of a contact's data that only some laws need (ContactLaw::fields_used).
struct ContactFieldsUsed {
  bool relative_rotation = true;  ///< relative angular velocity and extra torque (rolling, twisting)
  bool tangential_spring = true;  ///< ContactHistory::tangential_displacement_m
  bool normal_history = true;     ///< ContactHistory::normal_force_N and overlap_m (an incremental normal force)
  bool operator==(const ContactFieldsUsed&) const = default;
};

class ContactLaw {
 public:
  virtual ~ContactLaw() = default;
  /// Fills the result fields of every contact of the batch, updating its history fields.
  /// The simulation may call it on different batches from several threads at once: a law keeps
  /// its per-contact state in the histories, never in itself.
  virtual void evaluate(ContactBatch& batch) const = 0;
  /// Whether a contact can get a tangential force or an extra torque. A scene whose laws all
  /// return false skips the torque sums and the spin update.
  virtual bool produces_torque() const { return true; }
  /// Which optional parts of a contact the law reads or writes. A law without rolling or twisting
  /// terms saves six arrays (48 B) per contact of its batches; they then read as zero, in
  /// for_each_contact too. A history part that no law of a scene uses is not kept between steps:
  /// the neighbour list stores 24 B (spring) and 16 B (normal force and overlap) less per
  /// candidate pair, and the law sees it as zero at every step.
  virtual ContactFieldsUsed fields_used() const { return {}; }
  /// Largest contact stiffness the law reaches at the given overlap (N/m); for stability checks.
  virtual double stiffness_N_per_m(double effective_radius_m, double overlap_m) const = 0;
};

/// Derive as `class MyLaw : public ContactLawBase<MyLaw>` and provide
///   ContactResult evaluate_contact(const ContactKinematics&, ContactHistory&) const;
///   double stiffness_N_per_m(double effective_radius_m, double overlap_m) const override;
template <class Derived>
class ContactLawBase : public ContactLaw {
 public:
  void evaluate(ContactBatch& batch) const final {
    const Derived& law = static_cast<const Derived&>(*this);
    const std::size_t n = batch.size();
    const ContactColumns columns = batch.columns();
    for (std::size_t k = 0; k < n; ++k) {
      ContactHistory history = columns.history(k);
      const ContactResult result = law.evaluate_contact(columns.kinematics(k), history);
      columns.set_history(k, history);
      columns.set_result(k, result);
    }
  }
};

}  // namespace dem
