#include "dem/simulation/run_guards.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

#include "dem/core/buffer_room.h"
#include "dem/core/error.h"
#include "dem/simulation/containment.h"

namespace dem {

namespace {
std::string when(const Simulation& sim) {
  std::ostringstream os;
  os.precision(9);
  os << "at t = " << sim.time_s() << " s (step " << sim.step_count() << ")";
  return os.str();
}
}  // namespace

std::size_t RunGuards::memory_bytes() const { return heap_bytes(groups_); }

void RunGuards::start_pass(const Simulation& sim, std::size_t groups) {
  const std::uint64_t step = sim.step_count() + 1;  // the step under way
  keeping_ = due(step, step == last_step_);
  if (!keeping_) return;
  kept_pass_step_ = sim.step_count();
  groups_.assign(groups, GroupOverlap{});
}

void RunGuards::observe_group(const Simulation& sim, const ObservedContactGroup& group) {
  if (!keeping_) return;
  const ParticleStore& p = sim.particles();
  const double* overlap = group.contacts[ContactField::overlap_m];
  for (std::size_t k = 0; k < group.size; ++k) {
    const ContactRef& ref = group.refs[k];
    const double radius =
        ref.wall != ContactRef::no_wall ? p.radius_m[ref.i] : std::min(p.radius_m[ref.i], p.radius_m[ref.j]);
    if (overlap[k] <= settings_.max_overlap_fraction * radius) continue;  // NaN fails it
    groups_[group.index].first = DeepOverlap{ref, overlap[k], radius};
    return;
  }
}

void RunGuards::check_overlaps(const Simulation& sim) const {
  require_pass_of_last_step(sim, kept_pass_step_, groups_.size(), "RunGuards: the guards did not see",
                            "; add them to the simulation (Simulation::add_contact_observer) before the first step, "
                            "and give them the run's last step");
  const ParticleStore& p = sim.particles();
  // The first deep contact in group order: the order of Simulation::for_each_contact.
  for (const GroupOverlap& g : groups_) {
    if (!g.first) continue;
    const auto& [ref, overlap_m, radius] = *g.first;
    const bool wall = ref.wall != ContactRef::no_wall;
    std::ostringstream os;
    os.precision(4);
    os << "particle id " << p.id[ref.i] << " and " << (wall ? "wall " + sim.walls()[ref.wall]->name()
                                                            : "particle id " + std::to_string(p.id[ref.j]))
       << " overlap by " << overlap_m << " m (" << 100.0 * overlap_m / radius << "% of the radius " << radius
       << " m; the guard allows " << 100.0 * settings_.max_overlap_fraction << "%) " << when(sim)
       << ": the time step does not resolve this contact (see dem check; stability.max_overlap_fraction)";
    throw SimulationError(os.str());
  }
}

void check_speeds(const Simulation& sim, double max_speed) {
  const ParticleStore& p = sim.particles();
  const double limit2 = max_speed * max_speed;
  for (std::size_t k = 0; k < p.size(); ++k) {
    if (p.motion[k] != Motion::integrated || p.velocity_m_per_s[k].squaredNorm() <= limit2) continue;
    std::ostringstream os;
    os.precision(4);
    os << "particle id " << p.id[k] << " moves at " << p.velocity_m_per_s[k].norm() << " m/s " << when(sim)
       << ", faster than the guard's " << max_speed
       << " m/s (a scene's: 10 x the fastest impact it was checked for): an overlap released its energy between "
          "two checks (see dem check; stability.check_every_steps)";
    throw SimulationError(os.str());
  }
}

namespace {
double energy_scale_J(const EnergyBalance& b) {
  return b.peak_mechanical_energy_J + std::abs(b.stirrer_work_J) + std::abs(b.gravity_work_J);
}
}  // namespace

bool energy_grew(const EnergyBalance& b, double max_growth) {
  const double created = b.closure_error_J();
  return !(std::isfinite(created) && created <= max_growth * energy_scale_J(b));
}

void throw_energy_growth(const Simulation& sim, const EnergyBalance& b, double max_growth) {
  const double created = b.closure_error_J(), scale = energy_scale_J(b);
  // The fastest balls are where the energy appeared.
  const ParticleStore& p = sim.particles();
  std::vector<std::uint32_t> fastest;
  for (std::uint32_t k = 0; k < p.size(); ++k)
    if (p.motion[k] == Motion::integrated) fastest.push_back(k);
  const std::size_t named = std::min<std::size_t>(3, fastest.size());
  std::partial_sort(fastest.begin(), fastest.begin() + named, fastest.end(), [&](std::uint32_t a, std::uint32_t c) {
    return p.velocity_m_per_s[a].squaredNorm() > p.velocity_m_per_s[c].squaredNorm();
  });
  std::ostringstream os;
  os.precision(4);
  os << "energy grew with no input " << when(sim) << ": " << created << " J appeared beyond the stirrer's ("
     << b.stirrer_work_J << " J) and gravity's (" << b.gravity_work_J << " J) work, more than "
     << 100.0 * max_growth << "% of the energy scale " << scale << " J; fastest balls:";
  for (std::size_t n = 0; n < named; ++n)
    os << (n ? "," : "") << " id " << p.id[fastest[n]] << " (" << p.velocity_m_per_s[fastest[n]].norm() << " m/s)";
  os << " (see dem check; stability.max_energy_growth)";
  throw SimulationError(os.str());
}

void RunGuards::check(const Simulation& sim, const EnergyLedger& ledger, bool last_step) {
  if (!due(sim.step_count(), last_step)) return;
  check_containment(sim);  // first: a lost or non-finite ball is the more specific diagnosis
  check_overlaps(sim);
  if (std::isfinite(settings_.max_speed_m_per_s)) check_speeds(sim, settings_.max_speed_m_per_s);
  if (!ledger.started()) return;
  const EnergyBalance balance = ledger.total();
  const bool grew = energy_grew(balance, settings_.max_energy_growth);
  if (grew && energy_grew_at_last_check_) throw_energy_growth(sim, balance, settings_.max_energy_growth);
  energy_grew_at_last_check_ = grew;
}

}  // namespace dem
