#include "dem/accounting/contact_statistics.h"

#include "dem/core/buffer_room.h"

namespace dem {

double ContactCounts::per_ball(std::size_t media_balls) const {
  return media_balls == 0 ? 0.0 : static_cast<double>(2 * ball_ball + ball_blade + ball_wall) / media_balls;
}

namespace {
void add(ContactCounts& counts, ContactKind kind) {
  switch (kind) {
    case ContactKind::ball_ball:
      ++counts.ball_ball;
      break;
    case ContactKind::ball_blade:
      ++counts.ball_blade;
      break;
    case ContactKind::ball_wall:
      ++counts.ball_wall;
      break;
  }
}
}  // namespace

ContactCounts count_contacts(const Simulation& sim) {
  ContactCounts counts;
  const ParticleStore& p = sim.particles();
  sim.for_each_contact([&](const ContactRef& ref, const ContactKinematics&, const ContactResult&) {
    add(counts, contact_kind(p, ref));
  });
  return counts;
}

ContactStatistics::ContactStatistics(ContactStatisticsSettings settings)
    : settings_(std::move(settings)),
      normal_force_("contact_statistics.normal_force", settings_.normal_force_edges_N),
      tangential_force_("contact_statistics.tangential_force", settings_.tangential_force_edges_N),
      force_ratio_("contact_statistics.force_ratio", settings_.force_ratio_edges) {
  validate(settings_.schedule, "contact_statistics.schedule");
  if (!settings_.blade_radius_edges_m.empty())
    blade_normal_force_.emplace("contact_statistics.blade_radius", settings_.blade_radius_edges_m);
}

std::size_t ContactStatistics::memory_bytes() const {
  std::size_t bytes = heap_bytes(groups_) + heap_bytes(group_sums_) + heap_bytes(slot_tallies_);
  for (const GroupForces& g : groups_) bytes += heap_bytes(g.contacts) + heap_bytes(g.blade_contacts);
  for (const SlotTallies& t : slot_tallies_)
    bytes += heap_bytes(t.normal.counts) + heap_bytes(t.tangential.counts) + heap_bytes(t.ratio.counts);
  auto histogram_bytes = [](const Histogram& h) { return heap_bytes(h.edges()) + heap_bytes(h.counts()) + heap_bytes(h.sums()); };
  bytes += histogram_bytes(normal_force_) + histogram_bytes(tangential_force_) + histogram_bytes(force_ratio_);
  if (blade_normal_force_) bytes += histogram_bytes(*blade_normal_force_);
  return bytes;
}

void ContactStatistics::start_pass(const Simulation& sim, std::size_t groups) {
  // The step under way ends at step_count() + 1, one time step after the pass's clock: keep
  // every pass the schedule may sample (a superset, whatever the round-off of the window's bounds).
  const SampleSchedule& s = settings_.schedule;
  const double t = sim.time_s(), dt = sim.settings().time_step_s;
  keeping_ = (sim.step_count() + 1) % s.every_steps == 0 && t + 2.0 * dt >= s.start_time_s && t <= s.end_time_s;
  if (!keeping_) return;
  kept_pass_step_ = sim.step_count();
  groups_.resize(groups);
  // A group without contacts is not observed in the pass: it must hold none of an earlier pass's.
  for (GroupForces& g : groups_) {
    g.count = 0;
    g.blade_contacts.clear();
  }
}

void ContactStatistics::observe_group(const Simulation& sim, const ObservedContactGroup& group) {
  if (!keeping_) return;
  const ParticleStore& p = sim.particles();
  using F = ContactField;
  const double *normal = group.contacts[F::normal_force_N], *tx = group.contacts[F::tangential_force_x],
               *ty = group.contacts[F::tangential_force_y], *tz = group.contacts[F::tangential_force_z];
  GroupForces& g = groups_[group.index];
  fit_room_with_headroom(g.contacts, group.size);  // as the ledger's kick terms
  if (g.contacts.size() < group.size) g.contacts.resize(group.size);
  g.blade_contacts.clear();
  for (std::size_t k = 0; k < group.size; ++k) {
    const ContactRef& ref = group.refs[k];
    const ContactKind kind = contact_kind(p, ref);
    const std::uint32_t blade = p.motion[ref.i] == Motion::prescribed ? ref.i : ref.j;
    g.contacts[k] = {normal[k], Vec3(tx[k], ty[k], tz[k]).norm(), blade, kind};
    if (kind == ContactKind::ball_blade && blade_normal_force_) g.blade_contacts.push_back(static_cast<std::uint32_t>(k));
  }
  g.count = group.size;
}

void ContactStatistics::sample(const Simulation& sim) {
  require_pass_of_last_step(sim, kept_pass_step_, groups_.size(), "ContactStatistics: the statistics did not keep",
                            " (they keep the steps their schedule may sample); add them to the simulation "
                            "(Simulation::add_contact_observer) before the first step");
  const ParticleStore& p = sim.particles();
  // Each group on the thread that evaluated it: its force sums apart, added in group order below,
  // so the same on any number of threads; the histograms' counts, integers, into the thread's
  // own tallies. (On one thread, this loop over every contact took 2% of the two-thread driver's
  // time while the other thread waited; docs/performance-history.md, "Twentieth session".)
  group_sums_.assign(groups_.size(), GroupSums{});
  if (slot_tallies_.size() != std::size_t(sim.contact_group_slots()))
    slot_tallies_.assign(sim.contact_group_slots(), {normal_force_.empty_tally(), tangential_force_.empty_tally(),
                                                     force_ratio_.empty_tally()});
  sim.for_each_contact_group_on_threads([&](std::size_t group, int slot) {
    const GroupForces& g = groups_[group];
    SlotTallies& t = slot_tallies_[slot];
    GroupSums s;
    for (std::size_t k = 0; k < g.count; ++k) {
      const ContactForces& c = g.contacts[k];
      ForceSums& sums = s.by_kind[static_cast<std::size_t>(c.kind)];
      ++sums.contacts;
      sums.normal_N += c.normal_N;
      sums.tangential_N += c.tangential_N;
      normal_force_.count(c.normal_N, t.normal);
      tangential_force_.count(c.tangential_N, t.tangential);
      if (c.normal_N > 0.0) {
        const double ratio = c.tangential_N / c.normal_N;
        force_ratio_.count(ratio, t.ratio);
        s.ratio_sum += ratio;
        ++s.ratio_contacts;
      }
    }
    group_sums_[group] = s;
  });
  for (SlotTallies& t : slot_tallies_) {
    normal_force_.add(t.normal);
    tangential_force_.add(t.tangential);
    force_ratio_.add(t.ratio);
    t.normal.clear();
    t.tangential.clear();
    t.ratio.clear();
  }
  ContactCounts counts;
  for (std::size_t group = 0; group < groups_.size(); ++group) {
    const GroupSums& s = group_sums_[group];
    for (std::size_t kind = 0; kind < by_kind_.size(); ++kind) {
      by_kind_[kind].contacts += s.by_kind[kind].contacts;
      by_kind_[kind].normal_N += s.by_kind[kind].normal_N;
      by_kind_[kind].tangential_N += s.by_kind[kind].tangential_N;
    }
    counts.ball_ball += s.by_kind[static_cast<std::size_t>(ContactKind::ball_ball)].contacts;
    counts.ball_blade += s.by_kind[static_cast<std::size_t>(ContactKind::ball_blade)].contacts;
    counts.ball_wall += s.by_kind[static_cast<std::size_t>(ContactKind::ball_wall)].contacts;
    ratio_sum_ += s.ratio_sum;
    ratio_contacts_ += s.ratio_contacts;
    // The blade profile's sums in contact order: a few hundred contacts.
    if (blade_normal_force_)
      for (std::uint32_t k : groups_[group].blade_contacts) {
        const ContactForces& c = groups_[group].contacts[k];
        blade_normal_force_->add(settings_.axis.radial_distance_m(p.position_m[c.blade_ball]), c.normal_N);
      }
  }
  counts_ += counts;
  contacts_per_ball_sum_ += counts.per_ball(p.integrated_count());
  ++samples_;
}

void ContactStatistics::clear() {
  samples_ = 0;
  counts_ = {};
  contacts_per_ball_sum_ = 0.0;
  by_kind_ = {};
  ratio_contacts_ = 0;
  ratio_sum_ = 0.0;
  normal_force_.clear();
  tangential_force_.clear();
  force_ratio_.clear();
  if (blade_normal_force_) blade_normal_force_->clear();
}

double ContactStatistics::mean_contacts_per_ball() const { return samples_ ? contacts_per_ball_sum_ / samples_ : 0.0; }

ContactStatistics::ForceSums ContactStatistics::all_kinds() const {
  ForceSums all;
  for (const ForceSums& s : by_kind_) {
    all.contacts += s.contacts;
    all.normal_N += s.normal_N;
    all.tangential_N += s.tangential_N;
  }
  return all;
}

double ContactStatistics::mean_normal_force_N() const { return all_kinds().mean_normal_N(); }
double ContactStatistics::mean_tangential_force_N() const { return all_kinds().mean_tangential_N(); }
double ContactStatistics::mean_normal_force_N(ContactKind kind) const {
  return by_kind_[static_cast<std::size_t>(kind)].mean_normal_N();
}
double ContactStatistics::mean_tangential_force_N(ContactKind kind) const {
  return by_kind_[static_cast<std::size_t>(kind)].mean_tangential_N();
}
double ContactStatistics::mean_force_ratio() const { return ratio_contacts_ ? ratio_sum_ / ratio_contacts_ : 0.0; }

}  // namespace dem
