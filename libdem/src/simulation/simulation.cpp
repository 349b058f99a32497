#include "dem/simulation/simulation.h"

#include <algorithm>
#include <atomic>
#include <bit>
#include <chrono>
#include <cmath>
#include <exception>
#include <optional>
#include <span>
#include <sstream>
#include <string>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "dem/core/buffer_room.h"
#include "dem/core/error.h"
#include "dem/core/independent_iterations.h"
#include "dem/neighbour/cell_radius_bound.h"
#include "dem/simulation/contact_pass_observer.h"

namespace dem {

namespace {
// A wall item holds the candidates of one block of this many particles (plan_work).
constexpr std::uint32_t wall_item_particles = 1024;
// A particle's force sum and moves cost about 5 candidate tests (plan_work's unit).
constexpr std::size_t particle_cost = 5;

int thread_index() {
#ifdef _OPENMP
  return omp_get_thread_num();
#else
  return 0;
#endif
}
int team_size() {
#ifdef _OPENMP
  return omp_get_num_threads();
#else
  return 1;
#endif
}

// Bounds on every component of the loads of a group's contacts, for the next pass's sum grids:
// the force's by |F_n| + |F_t|_1 (the normal is a unit vector), the torque's by
// lever |F_t|_1 + |T_extra|_1 with the lever at most the largest radius. The max of doubles that
// are not negative is the max of their bit patterns as integers, a reduction the compiler runs
// in SIMD lanes (one of doubles it leaves scalar; a max per load in add_loads' loop cost 2% of
// the step).
struct LoadBounds {
  double force_N, torque_N_m;
};
LoadBounds largest_load_bounds(const ContactColumns& columns, std::size_t count, double largest_radius_m) {
  using F = ContactField;
  // max over k of |a| + |b| + |c| (+ |d|)
  auto largest_sum_of_abs = [count](const double* a, const double* b, const double* c, const double* d) {
    std::uint64_t largest = 0;
    for (std::size_t k = 0; k < count; ++k) {
      const double sum = (d ? std::abs(d[k]) : 0.0) + std::abs(a[k]) + std::abs(b[k]) + std::abs(c[k]);
      const auto bits = std::bit_cast<std::uint64_t>(sum);
      largest = bits > largest ? bits : largest;
    }
    return std::bit_cast<double>(largest);
  };
  const double *tx = columns[F::tangential_force_x], *ty = columns[F::tangential_force_y],
               *tz = columns[F::tangential_force_z];
  const double* extra = columns[F::extra_torque_x];
  const double extra_N_m =
      extra ? largest_sum_of_abs(extra, columns[F::extra_torque_y], columns[F::extra_torque_z], nullptr) : 0.0;
  return {largest_sum_of_abs(tx, ty, tz, columns[F::normal_force_N]),
          largest_radius_m * largest_sum_of_abs(tx, ty, tz, nullptr) + extra_N_m};
}

// Hands out the indices 0 .. count - 1 to two takers from the two ends, the one from below the
// lowest left, the other the highest left, until they meet; count when none is left. claims
// holds how many each has taken: from below | from above << 32.
std::uint64_t take_from_end(std::atomic<std::uint64_t>& claims, std::uint64_t count, bool from_below) {
  const std::uint64_t one_above = std::uint64_t{1} << 32;
  for (std::uint64_t seen = claims.load(std::memory_order_relaxed);;) {
    const std::uint64_t taken_below = seen & (one_above - 1), taken_above = seen >> 32;
    if (taken_below + taken_above >= count) return count;
    if (claims.compare_exchange_weak(seen, seen + (from_below ? 1 : one_above), std::memory_order_relaxed))
      return from_below ? taken_below : count - 1 - taken_above;
  }
}

}  // namespace

void Simulation::Group::restart() {
  const std::size_t last = refs.size();
  const std::size_t wanted = last == 0 ? 0 : last + last / 16 + 8;  // no room kept for a group that stays empty
  batch.clear_and_fit(wanted);
  refs.clear();
  history_slot.clear();
  fit_room(refs, wanted);
  fit_room(history_slot, wanted);
}

void Simulation::Group::clear() {
  batch.clear();
  refs.clear();
  history_slot.clear();
}

std::size_t Simulation::Group::memory_bytes() const {
  return batch.memory_bytes() + heap_bytes(refs) + heap_bytes(history_slot);
}

Simulation::Simulation(SimulationSettings settings) : settings_(settings) {
  if (!(settings_.time_step_s > 0.0) || !std::isfinite(settings_.time_step_s))
    throw InputError("time.dt = " + std::to_string(settings_.time_step_s) + ": must be a finite value > 0 s");
  if (settings_.threads < 0) throw InputError("threads = " + std::to_string(settings_.threads) + ": must be >= 0");
  set_contested_items_fraction(settings_.contested_items_fraction);
  has_gravity_ = settings_.gravity_m_per_s2.squaredNorm() > 0.0;
}

void Simulation::set_contested_items_fraction(double fraction) {
  if (!(fraction >= 0.0 && fraction <= 0.5))
    throw InputError("contested_items_fraction = " + std::to_string(fraction) + ": must be in [0, 0.5]");
  settings_.contested_items_fraction = fraction;
}

void Simulation::add_wall(std::unique_ptr<Wall> wall) {
  walls_.push_back(std::move(wall));
  started_ = false;
}

void Simulation::add_contact_observer(ContactPassObserver& observer) {
  if (std::find(contact_observers_.begin(), contact_observers_.end(), &observer) != contact_observers_.end())
    throw InputError("add_contact_observer: this observer is already added");
  contact_observers_.push_back(&observer);
}

void Simulation::remove_contact_observer(ContactPassObserver& observer) {
  std::erase(contact_observers_, &observer);
}

void Simulation::add_motion(std::unique_ptr<PrescribedMotion> motion) {
  motions_.push_back(std::move(motion));
  started_ = false;
}

int Simulation::thread_count() const {
  if (settings_.threads > 0) return settings_.threads;
#ifdef _OPENMP
  return omp_get_max_threads();
#else
  return 1;
#endif
}

bool Simulation::choose_step_threads() {
  // Before the first force pass the contacts are not known yet: the particles alone decide.
  const std::size_t per_thread = settings_.min_work_per_thread;
  const int asked = thread_count();
  if (per_thread == 0 || asked == 1) {
    step_threads_ = asked;
    return false;
  }
  const std::size_t work = work_estimate_ + particle_cost * particles_.size();
  const int by_work = static_cast<int>(std::min<std::size_t>(asked, std::max<std::size_t>(1, work / per_thread)));
  // The scenes the work puts on one thread though they hold at least a thread's worth.
  const bool timed = settings_.light_threads_by_time && work >= per_thread && work < 2 * per_thread;
  step_threads_ = !timed ? by_work : thread_choice_.option() == 1 ? 1 : 2;
  return timed;
}

void Simulation::set_thread_count(int threads) {
  if (threads < 0) throw InputError("threads = " + std::to_string(threads) + ": must be >= 0");
  settings_.threads = threads;
}

double Simulation::neighbour_skin_m() const {
  if (neighbours_) return neighbours_->skin_m();
  if (settings_.skin_m > 0.0) return settings_.skin_m;
  // 0.4 x the largest radius of the balls the cells hold: a few much larger balls, searched on
  // their own, would otherwise widen every ball's reach (cell_radius_bound.h).
  const double r_held = particles_.empty() ? 0.0 : cell_radius_bound_m(particles_.radius_m, ball_bounds(particles_), 0.0);
  return r_held > 0.0 ? 0.4 * r_held : 1e-3;
}

const NeighbourList& Simulation::neighbours() const {
  if (!neighbours_) throw SimulationError("Simulation::neighbours(): no step has run yet; the first step builds the list");
  return *neighbours_;
}

void Simulation::start() {
  particles_.shrink_to_fit();  // filled ball by ball, its arrays held up to twice the room they use
  neighbours_.reset();  // the skin from the balls as they are now
  neighbours_ = std::make_unique<NeighbourList>(neighbour_skin_m());
  pair_item_reach_rebuild_ = wall_items_rebuild_ = ~std::size_t{0};  // a new list counts its rebuilds from zero
  rebuilds_since_sort_ = 0;
  apply_motions();
  rebuild_neighbours();
  if (settings_.integrator == Integrator::velocity_verlet) compute_forces(ThenMove::nothing);
  started_ = true;
}

void Simulation::rebuild_neighbours() {
  ParticleStore& p = particles_;
  // A run that went unstable between two guard checks reaches the grid with non-finite
  // positions, which have no cell: stop it here, naming the ball.
  largest_radius_m_ = 0.0;  // for the torque's sum grid (choose_sum_grids)
  for (std::size_t k = 0; k < p.size(); ++k) {
    largest_radius_m_ = std::max(largest_radius_m_, p.radius_m[k]);
    if (p.position_m[k].allFinite()) continue;
    std::ostringstream os;
    os.precision(9);
    os << "particle id " << p.id[k] << " has a non-finite position at t = " << time_s_ << " s (step "
       << step_count_ + 1 << "), found by the neighbour rebuild: the run went unstable (see dem check)";
    throw SimulationError(os.str());
  }
  const int every = settings_.spatial_sort_every_rebuilds;
  // Reorder only right before a rebuild: the list then matches the new layout, and it carries the
  // histories over by stable id.
  if (every > 0 && p.size() >= settings_.spatial_sort_min_particles &&
      (neighbours_->rebuild_count() == 0 || rebuilds_since_sort_ >= static_cast<std::size_t>(every))) {
    p.reorder(neighbours_->spatial_order(p));
    rebuilds_since_sort_ = 0;
  }
  keep_used_histories();  // before the first build too: it then lays the histories out once
  neighbours_->rebuild(p, walls_, time_s_, threads_for_step());
  ++rebuilds_since_sort_;
  rebuild_due_ = false;
}

void Simulation::apply_motions() {
  if (motions_.empty() && particles_.integrated_count() == particles_.size()) return;
  ParticleStore& p = particles_;
  if (prescribed_layout_ != p.layout_version()) {
    prescribed_.clear();
    for (std::uint32_t k = 0; k < p.size(); ++k)
      if (p.motion[k] == Motion::prescribed) prescribed_.push_back(k);
    prescribed_layout_ = p.layout_version();
  }
  // Prescribed particles are not drifted by the integrator: check their displacement here.
  const bool check = neighbours_ && neighbours_->matches_layout(p);
  auto move_range = [&](std::size_t first, std::size_t last) {
    for (const auto& m : motions_) m->apply_in_range(p, time_s_, first, last);
    if (!check) return false;
    auto k = std::lower_bound(prescribed_.begin(), prescribed_.end(), first);
    for (; k != prescribed_.end() && *k < last; ++k)
      if (neighbours_->moved_too_far(*k, p.position_m[*k])) return true;
    return false;
  };
  // On the threads of the last force pass, each over its shares' regions, as the integrator's
  // move: a blade ball shares its cache lines with the media balls next to it in the store, and
  // one core writing them all made those lines pass between the cores every step (two threads,
  // the bare step from the reference state: 0.979 of the time, the first 0.02 s 0.974;
  // docs/performance-history.md, "Eighteenth session").
  const int threads = threads_for_step(), shares = force_shares();
  bool moved = false;
  if (threads > 1 && regions_cover_store()) {
    std::exception_ptr error;  // a user's motion may throw: kept, and thrown after the region
#pragma omp parallel num_threads(threads) reduction(|| : moved)
    {
      const int t = thread_index(), team = team_size();
      try {
        for (int s = t; s < shares; s += team) moved = move_range(region_start_[s], region_start_[s + 1]) || moved;
      } catch (...) {
#pragma omp critical(dem_motion_error)
        if (!error) error = std::current_exception();
      }
    }
    if (error) std::rethrow_exception(error);
  } else {
    moved = move_range(0, p.size());
  }
  rebuild_due_ = rebuild_due_ || moved;
}

void Simulation::step() {
  const auto step_start = std::chrono::steady_clock::now();
  const bool timed = choose_step_threads();
  if (!started_) start();
  const double dt = settings_.time_step_s;
  if (settings_.integrator == Integrator::velocity_verlet) {
    kick_drift_half();
    time_s_ += dt;
    apply_motions();
    if (rebuild_due_ || !neighbours_->matches_layout(particles_)) rebuild_neighbours();
    compute_forces(ThenMove::half_kick);
  } else {
    // The Euler schemes move after the force sum; a rebuild the move calls for waits for the start
    // of the next step, so that the contacts of the last force evaluation keep their indices.
    if (rebuild_due_ || !neighbours_->matches_layout(particles_)) rebuild_neighbours();
    compute_forces(settings_.integrator == Integrator::symplectic_euler ? ThenMove::kick_drift : ThenMove::drift_kick);
    time_s_ += dt;
    apply_motions();
  }
  ++step_count_;
  if (timed) {
    thread_choice_.record(std::chrono::duration<double>(std::chrono::steady_clock::now() - step_start).count());
    ++(step_threads_ == 1 ? thread_waits_.light_steps_on_one_thread : thread_waits_.light_steps_on_several);
  }
}

void Simulation::kick_drift_half() {
  ParticleStore& p = particles_;
  const std::size_t n = p.size();
  const double dt = settings_.time_step_s, half = 0.5 * dt;
  const bool check = neighbours_->matches_layout(p), spin = has_torque_;
  const NeighbourList& list = *neighbours_;
  // Returns whether particle k has moved too far for the list.
  const IntegratedArrays a(p);
  auto move = [&](std::size_t k) {
    if (a.motion[k] != Motion::integrated) return false;
    a.kick_translation(k, half);
    if (spin) a.kick_rotation(k, half);
    a.drift(k, dt);
    return check && list.moved_too_far(static_cast<std::uint32_t>(k), a.position_m[k]);
  };
  bool moved = !check;
  const int threads = threads_for_step(), shares = force_shares();
  if (threads == 1) {
    for (std::size_t k = 0; k < n; ++k) moved = move(k) || moved;
  } else if (regions_cover_store()) {
    // Each thread moves the regions of the shares it ran in the last force pass (thread t runs
    // shares t, t + team, ...): their particles are in its core's cache, and the next pass runs
    // them there again. Halves by count would send the particles between the two boundaries
    // from core to core twice a step.
#pragma omp parallel num_threads(threads) reduction(|| : moved)
    {
      const int t = thread_index(), team = team_size();
      for (int s = t; s < shares; s += team)
        for (std::size_t k = region_start_[s]; k < region_start_[s + 1]; ++k) moved = move(k) || moved;
    }
  } else {  // no plan for this store yet
#pragma omp parallel for schedule(static) num_threads(threads) reduction(|| : moved)
    for (std::size_t k = 0; k < n; ++k) moved = move(k) || moved;
  }
  rebuild_due_ = rebuild_due_ || moved;
}

void Simulation::refresh_pair_item_reach() {
  if (pair_item_reach_rebuild_ == neighbours_->rebuild_count()) return;
  const std::vector<PairCandidate>& pairs = neighbours_->pairs();
  pair_item_reach_.assign(pair_items_, IndexRange{~std::uint32_t{0}, 0});
  for (std::size_t q = 0; q < pair_items_; ++q)
    for (std::size_t u = items_[q].begin; u < items_[q].end; ++u) {
      // A candidate is stored with i < j.
      pair_item_reach_[q].first = std::min(pair_item_reach_[q].first, pairs[u].i);
      pair_item_reach_[q].last = std::max(pair_item_reach_[q].last, pairs[u].j);
    }
  pair_item_reach_rebuild_ = neighbours_->rebuild_count();
}

void Simulation::plan_work() {
  // Fixed-size chunks of the candidate lists: small enough that the contacts a chunk gathers are
  // still in cache when its law runs, and independent of the number of threads.
  const std::vector<PairCandidate>& pairs = neighbours_->pairs();
  const std::size_t n = particles_.size();
  const std::size_t last_pair_items = pair_items_;  // of the last pass, whose item_totals_ are still here
  // A pair item is one block of the pairs' histories, which only its thread reads and writes.
  const std::size_t candidates_per_item = neighbours_->pair_histories().block_candidates();
  items_.clear();
  for (std::size_t b = 0; b < pairs.size(); b += candidates_per_item)
    items_.push_back({-1, b, std::min(pairs.size(), b + candidates_per_item)});
  pair_items_ = items_.size();
  refresh_pair_item_reach();

  // Estimated cost per pair item, in candidate tests. From the profile of the reference case: a
  // contact (kinematics, law, loads) costs about 12 tests, a wall candidate (nearest point) 5.
  // The contacts of the last pass stand in for this one's, when it had as many pair items.
  constexpr std::size_t contact_cost = 12, wall_candidate_cost = 5;
  std::vector<std::size_t>& cost = item_cost_;
  cost.resize(pair_items_);
  const bool known = last_pair_items == pair_items_ && item_totals_.size() >= pair_items_;
  const bool walls_known = wall_items_rebuild_ == neighbours_->rebuild_count() &&
                           item_totals_.size() == last_pair_items + wall_items_.size();
  refresh_wall_items();
  // An item's region starts at its first particle (the list is in cell order, so it grows along
  // the items; kept non-decreasing where a move since the last sort breaks that).
  std::vector<std::uint32_t>& start = item_first_particle_;
  start.resize(pair_items_);
  for (std::size_t q = 0; q < pair_items_; ++q) {
    cost[q] = items_[q].end - items_[q].begin + (known ? contact_cost * item_totals_[q].pair_contacts : 0);
    start[q] = std::max(pairs[items_[q].begin].i, q == 0 ? 0u : start[q - 1]);
  }
  // A wall item (in the order of its first particle) counts with the pair item whose region holds
  // that particle: its candidates, and its contacts of the last pass while the wall items are
  // those of that pass. (Candidate by candidate, this was a walk over every wall's list at every
  // step, on one thread.)
  const auto& lists = neighbours_->wall_candidates();
  if (pair_items_ > 0)
    for (std::size_t w = 0, q = 0; w < wall_items_.size(); ++w) {
      const WorkItem& item = wall_items_[w];
      const std::uint32_t first = lists[item.wall][item.begin].i;
      while (q + 1 < pair_items_ && start[q + 1] <= first) ++q;
      cost[q] += wall_candidate_cost * (item.end - item.begin) +
                 (walls_known ? contact_cost * item_totals_[last_pair_items + w].wall_contacts : 0);
    }
  std::size_t total = 0;
  for (std::size_t q = 0; q < pair_items_; ++q) total += cost[q];
  work_estimate_ = total;
  // A region's particles are summed and moved on its share's thread before the barrier, except
  // those next to the other regions, which the threads share after it (plan_sums): each item
  // counts the particles of its part of the region in the last pass's early runs, taken as if
  // each share had a thread of its own (so that the split does not depend on the threads).
  std::vector<std::size_t>& early_particles = item_early_particles_;
  early_particles.resize(pair_items_);
  for (std::size_t q = 0, z = 0; q < pair_items_; ++q) {
    const std::size_t first = q == 0 ? 0 : start[q], last = q + 1 < pair_items_ ? start[q + 1] : n;
    std::size_t count = 0;
    for (; z < plan_runs_.size() && plan_runs_[z].last <= first; ++z) {}
    for (std::size_t y = z; y < plan_runs_.size() && plan_runs_[y].first < last; ++y)
      count += std::min(last, plan_runs_[y].last) - std::max(first, plan_runs_[y].first);
    early_particles[q] = count;
    total += particle_cost * count;
  }
  auto split_cost = [&](std::size_t q) { return cost[q] + particle_cost * early_particles[q]; };
  const int shares = force_shares();
  item_split_.assign(shares + 1, pair_items_);
  item_split_[0] = 0;
  std::size_t done = 0;
  int s = 1;
  if (settings_.balance_threads_by_time && share_speed_.size() == std::size_t(shares)) {
    // Each share the part of the work its thread gets through in the time the others take.
    double speed_sum = 0.0;
    for (double v : share_speed_) speed_sum += v;
    double target = double(total) * share_speed_[0] / speed_sum;
    for (std::size_t q = 0; q < pair_items_; ++q) {
      for (; s < shares && double(done) >= target; ++s) {
        item_split_[s] = q;
        target += double(total) * share_speed_[s] / speed_sum;
      }
      done += split_cost(q);
    }
  } else {
    for (std::size_t q = 0; q < pair_items_; ++q) {
      while (s < shares && done * shares >= total * s) item_split_[s++] = q;
      done += split_cost(q);
    }
  }
  region_start_.assign(shares + 1, n);
  region_start_[0] = 0;
  for (int r = 1; r < shares; ++r)
    if (item_split_[r] < pair_items_) region_start_[r] = start[item_split_[r]];
  // Around each cut, a fraction of the items of each share on either side goes to whichever of
  // the two threads comes first (the pass takes them from the two ends): the cut then moves
  // within the step to where the threads' actual speeds put it. The forces are exact sums, so
  // who adds an item's loads changes nothing. (A tenth: two threads 0.966 of the time without,
  // one thread 1.026; a twentieth: 0.956 and 1.018; docs/performance-history.md, "Thirteenth session".
  // None against a twentieth within one run, medians by law: 0.967-0.990 of the time while the
  // cores hand lines over slowly, 0.994-1.005 while fast, 1.011-1.038 while the whole machine
  // runs slow; "Thirty-fourth session".)
  contested_.assign(shares + 1, {0, 0});
  if (contested_claims_.size() < contested_.size())
    contested_claims_ = std::vector<std::atomic<std::uint64_t>>(contested_.size());
  auto pooled = [f = pass_pool_fraction_](std::size_t items) {
    return std::min(items / 2, static_cast<std::size_t>(std::ceil(f * double(items))));
  };
  for (int b = 1; b < shares; ++b) {
    contested_[b] = {item_split_[b] - pooled(item_split_[b] - item_split_[b - 1]),
                     item_split_[b] + pooled(item_split_[b + 1] - item_split_[b])};
    contested_claims_[b].store(0, std::memory_order_relaxed);
  }

  // The wall items, share r taking those whose first particle lies in its region: the contact
  // groups of the walls do not follow the split.
  items_.insert(items_.end(), wall_items_.begin(), wall_items_.end());
  wall_item_split_.assign(shares + 1, items_.size());
  wall_item_split_[0] = pair_items_;
  for (std::size_t q = 0, r = 1; q < wall_items_.size(); ++q) {
    const std::uint32_t first = lists[wall_items_[q].wall][wall_items_[q].begin].i;
    for (; r < std::size_t(shares) && first >= region_start_[r]; ++r) wall_item_split_[r] = pair_items_ + q;
  }
}

void Simulation::refresh_wall_items() {
  // Each wall's list (in index order) cut where it enters another block of wall_item_particles
  // particles and after as many candidates as a pair item holds, all walls' items in the order of
  // their first particle. They, and with them the contact groups of the walls and every sum over them,
  // do not depend on the split: the same on any number of threads and split by measured speed.
  // An item may reach up to a block into the next share's region, whose particles then take its
  // loads in the share's buffer (fit_share_buffers). (Cut at each region's start, as they were
  // before, they followed the split. Cut anew at every step, these cost the two-thread step 1-2%;
  // kept from rebuild to rebuild, nothing measurable, docs/performance-history.md, "Nineteenth session".)
  if (wall_items_rebuild_ == neighbours_->rebuild_count()) return;
  const auto& lists = neighbours_->wall_candidates();
  const std::size_t candidates_per_item = neighbours_->pair_histories().block_candidates();
  wall_items_.clear();
  for (std::size_t w = 0; w < lists.size(); ++w)
    for (std::size_t b = 0; b < lists[w].size();) {
      const std::uint32_t block = lists[w][b].i / wall_item_particles;
      std::size_t e = b + 1;
      while (e < lists[w].size() && e - b < candidates_per_item && lists[w][e].i / wall_item_particles == block) ++e;
      wall_items_.push_back({static_cast<int>(w), b, e});
      b = e;
    }
  auto first_particle = [&](const WorkItem& item) { return lists[item.wall][item.begin].i; };
  std::sort(wall_items_.begin(), wall_items_.end(), [&](const WorkItem& a, const WorkItem& b) {
    const std::uint32_t ia = first_particle(a), ib = first_particle(b);
    return ia != ib ? ia < ib : a.wall < b.wall;
  });
  // Read, not assumed from the lists' order: a write outside a share's window (fit_share_buffers)
  // would corrupt memory.
  wall_item_reach_.assign(wall_items_.size(), IndexRange{~std::uint32_t{0}, 0});
  for (std::size_t q = 0; q < wall_items_.size(); ++q)
    for (std::size_t k = wall_items_[q].begin; k < wall_items_[q].end; ++k) {
      const std::uint32_t i = lists[wall_items_[q].wall][k].i;
      wall_item_reach_[q].first = std::min(wall_item_reach_[q].first, i);
      wall_item_reach_[q].last = std::max(wall_item_reach_[q].last, i);
    }
  wall_items_rebuild_ = neighbours_->rebuild_count();
}

void Simulation::account_waits(double pass_s) {
  double slowest_s = 0.0;
  for (const ThreadState& s : thread_state_) slowest_s = std::max(slowest_s, s.share_s);
  ThreadWaits& w = thread_waits_;
  w.force_pass_s += pass_s;
  if (w.barrier_wait_s.size() < thread_state_.size()) w.barrier_wait_s.resize(thread_state_.size(), 0.0);
  for (std::size_t t = 0; t < thread_state_.size(); ++t) w.barrier_wait_s[t] += slowest_s - thread_state_[t].share_s;
}

void Simulation::update_share_speeds() {
  // Share s ran on thread s (one share per thread), with the contested items it took. Averaged
  // over about the last five steps: one step's times move with the machine's interrupts.
  const std::size_t shares = shares_.size();
  auto speed = [&](std::size_t s) {  // estimated work per second
    double work = thread_state_[s].work_done;
    work += double(particle_cost * (early_run_[s].last - early_run_[s].first));
    return work / std::max(thread_state_[s].share_s, 1e-9);
  };
  double mean = 0.0;
  for (std::size_t s = 0; s < shares; ++s) mean += speed(s) / double(shares);
  if (!(mean > 0.0)) return;
  const bool first = share_speed_.size() != shares;
  share_speed_.resize(shares, 1.0);
  for (std::size_t s = 0; s < shares; ++s)
    share_speed_[s] = first ? speed(s) / mean : 0.8 * share_speed_[s] + 0.2 * speed(s) / mean;
}

void Simulation::choose_sum_grids() {
  // From the last pass's largest loads: they change little from one step to the next, against
  // the grid's 2^16 of headroom. A pass without loads keeps the grid it had.
  if (largest_force_N_ > 0.0) force_grid_ = SumGrid::for_terms_up_to(largest_force_N_);
  if (largest_torque_N_m_ > 0.0) torque_grid_ = SumGrid::for_terms_up_to(largest_torque_N_m_);
  if (force_grid_.unit() > 0.0) return;
  // No load seen yet: 2^8 times the heaviest weight stands in for the largest load. A first
  // impact's force, from one step's overlap, can be 10^4 weights (3 mm alumina onto steel at
  // 0.44 m/s, 1 um: 10 N), and this grid holds loads up to 2^19 weights; its unit, 2^-28 of a
  // weight, serves for one pass. Without gravity there is no scale: the first loads are added as
  // they are, and the pass counts as inexact.
  double weight_N = 0.0;
  const ParticleStore& p = particles_;
  const double g = settings_.gravity_m_per_s2.norm();
  for (std::size_t k = 0; k < p.size(); ++k)
    if (p.motion[k] == Motion::integrated) weight_N = std::max(weight_N, p.mass_kg[k] * g);
  const double first_load_N = std::ldexp(weight_N, 8);
  force_grid_ = SumGrid::for_terms_up_to(first_load_N);
  torque_grid_ = SumGrid::for_terms_up_to(first_load_N * largest_radius_m_);
}

void Simulation::follow_largest_loads() {
  largest_force_N_ = largest_torque_N_m_ = 0.0;
  for (const ForceShare& s : shares_) {
    largest_force_N_ = std::max(largest_force_N_, s.largest_force_N);
    largest_torque_N_m_ = std::max(largest_torque_N_m_, s.largest_torque_N_m);
  }
  if (!force_grid_.exact_for(largest_force_N_) || (has_torque_ && !torque_grid_.exact_for(largest_torque_N_m_)))
    ++steps_with_inexact_sums_;
}

void Simulation::fit_share_buffers() {
  const int shares = force_shares();
  shares_.resize(shares);
  for (int r = 0; r < shares; ++r) {
    ForceShare& share = shares_[r];
    std::size_t first = region_start_[r], last = region_start_[r + 1];
    // Its items, and those it may take at its cuts.
    const std::size_t first_item = r > 0 ? contested_[r].first : 0;
    const std::size_t last_item = r + 1 < shares ? contested_[r + 1].last : pair_items_;
    for (std::size_t q = first_item; q < last_item; ++q) {
      first = std::min<std::size_t>(first, pair_item_reach_[q].first);
      last = std::max<std::size_t>(last, pair_item_reach_[q].last + 1);
    }
    for (std::size_t q = wall_item_split_[r]; q < wall_item_split_[r + 1]; ++q) {
      first = std::min<std::size_t>(first, wall_item_reach_[q - pair_items_].first);
      last = std::max<std::size_t>(last, wall_item_reach_[q - pair_items_].last + 1);
    }
    // Every entry is zero (the sum zeroes what it reads), so the window may move freely.
    share.first_particle = static_cast<std::uint32_t>(first);
    share.window_particles = static_cast<std::uint32_t>(last - first);
    if (share.force_N.size() < last - first) share.force_N.resize(last - first, Vec3::Zero());
    if (!has_torque_) share.torque_N_m.clear();
    else if (share.torque_N_m.size() < last - first) share.torque_N_m.resize(last - first, Vec3::Zero());
  }
}

void Simulation::plan_sums(int threads) {
  // Region r's sum and move run on the thread of share r (r % threads), whose core holds its
  // particles (kick_drift_half moves the same ones). The run that only that thread's shares
  // reach is its early run: a lower share's window covers a prefix of the region, a higher
  // one's a suffix.
  const int shares = force_shares();
  auto find_early_runs = [&](int team, std::vector<ParticleRun>& runs) {
    runs.resize(shares);
    for (int r = 0; r < shares; ++r) {
      std::size_t first = region_start_[r], last = region_start_[r + 1];
      for (int s = 0; s < shares; ++s) {
        const ForceShare& other = shares_[s];
        if (s % team == r % team || other.window_particles == 0) continue;
        if (s < r) first = std::max<std::size_t>(first, other.first_particle + other.window_particles);
        if (s > r) last = std::min<std::size_t>(last, other.first_particle);
      }
      runs[r] = {first, std::max(first, last)};
    }
  };
  find_early_runs(threads, early_run_);
  find_early_runs(shares, plan_runs_);  // for the next plan
  // What lies between two early runs is a late zone, shared by their two threads.
  late_zones_.clear();
  std::size_t at = 0;
  int below = -1;
  for (int r = 0; r < shares; ++r) {
    if (early_run_[r].first == early_run_[r].last) continue;
    if (at < early_run_[r].first) late_zones_.push_back({at, early_run_[r].first, below, r % threads});
    at = early_run_[r].last;
    below = r % threads;
  }
  if (at < particles_.size()) late_zones_.push_back({at, particles_.size(), below, -1});
  if (late_claims_.size() < late_zones_.size()) late_claims_ = std::vector<std::atomic<std::uint64_t>>(late_zones_.size());
  for (std::size_t z = 0; z < late_zones_.size(); ++z) late_claims_[z].store(0, std::memory_order_relaxed);
}

void Simulation::sum_late_zone(ThenMove then, std::size_t zone, int thread, ThreadState& state) {
  const LateZone& z = late_zones_[zone];
  const int below = z.thread_below < 0 ? z.thread_above : z.thread_below;
  const int above = z.thread_above < 0 ? below : z.thread_above;
  if (thread != below && thread != above && !(below < 0 && thread == 0)) return;
  if (below == above) {  // one thread only (or none: thread 0)
    sum_forces(then, z.first, z.last, state);
    return;
  }
  // Two threads take chunks from the two ends, the lower thread from below: each starts with
  // the particles of its own region, and they meet wherever the work splits evenly.
  constexpr std::size_t chunk = 64;
  const std::uint64_t chunks = (z.last - z.first + chunk - 1) / chunk;
  for (std::uint64_t c; (c = take_from_end(late_claims_[zone], chunks, thread == below)) < chunks;)
    sum_forces(then, z.first + c * chunk, std::min<std::size_t>(z.last, z.first + (c + 1) * chunk), state);
}

void Simulation::compute_forces(ThenMove then) {
  ParticleStore& p = particles_;
  const int threads = threads_for_step(), shares = force_shares();
  threads_used_ = threads;
  const std::size_t interactions = interactions_.size();
  const bool choose_pool = settings_.contested_pool_by_time && threads > 1 && settings_.contested_items_fraction > 0.0;
  pass_pool_fraction_ = choose_pool && pool_choice_.option() == 1 ? 0.0 : settings_.contested_items_fraction;
  plan_work();
  records_kept_ = settings_.keep_contact_records;
  auto prepare = [&](Group& g, std::size_t interaction) {
    g.batch.set_relative_rotation(interactions_.law(static_cast<int>(interaction)).fields_used().relative_rotation);
    g.batch.set_time_step_s(settings_.time_step_s);
  };
  // A pass without records leaves the groups as they are (never read: require_contact_records),
  // so that a caller who reads the records every few steps does not allocate them anew each time.
  if (records_kept_) {
    groups_.resize(items_.size() * interactions);
    for (std::size_t gi = 0; gi < groups_.size(); ++gi) {
      prepare(groups_[gi], gi % interactions);
      groups_[gi].restart();
    }
  }
  has_torque_ = false;
  for (std::size_t g = 0; g < interactions; ++g) has_torque_ = has_torque_ || interactions_.law(int(g)).produces_torque();
  keep_used_histories();  // the laws may have changed since the last rebuild
  const GatherPairs gather_pairs = gather_pairs_for(*neighbours_);
  fit_share_buffers();
  plan_sums(threads);
  for (int r = 0; r < shares; ++r) {  // by share, not by thread: the same additions on any number of threads
    ForceShare& share = shares_[r];
    share.direct_first = share.direct_zeroed = static_cast<std::uint32_t>(plan_runs_[r].first);
    share.direct_last = static_cast<std::uint32_t>(plan_runs_[r].last);
  }
  thread_state_.resize(threads);
  for (ThreadState& s : thread_state_) {
    s.moved_too_far = false;
    s.share_s = 0.0;
    s.work_done = 0.0;
    if (records_kept_) continue;  // the scratch groups too are kept for the next pass without records
    s.scratch.resize(interactions);
    for (std::size_t g = 0; g < interactions; ++g) {
      prepare(s.scratch[g], g);
      s.scratch[g].clear();
    }
  }
  item_totals_.assign(items_.size(), ContactTotals{});
  item_thread_.assign(items_.size(), 0);
  finishing_observers_.clear();
  for (ContactPassObserver* o : contact_observers_) {
    o->start_pass(*this, items_.size() * interactions);
    if (o->finishes_in_pass()) finishing_observers_.push_back(o);
  }
  choose_sum_grids();
  for (ForceShare& share : shares_) {
    share.largest_force_N = share.largest_torque_N_m = 0.0;
    share.error = nullptr;
    share.missing_pair = ~std::size_t{0};
    share.missing_wall_particle = ~std::size_t{0};
  }
  bool failed = false;
  auto share_failed = [](const ForceShare& s) {
    return s.error || s.missing_pair != ~std::size_t{0} || s.missing_wall_particle != ~std::size_t{0};
  };
  const bool timed = settings_.balance_threads_by_time && threads == shares;
  // When the observers' finish began: the waits are accounted against the pass without it.
  std::optional<std::chrono::steady_clock::time_point> finish_start;
  auto pass = [&](int t, int team) {
    ThreadState& state = thread_state_[t];
    const auto items_start = std::chrono::steady_clock::now();
    // Each share is a contiguous run of items (the cells of one part of the bed, so a thread
    // writes its own cache lines), of about equal estimated cost: equal numbers of candidates
    // would give one share the dense bottom of a bed and the other its sparse top.
    auto run_pair_item = [&](int s, std::size_t q) {
      ForceShare& share = shares_[s];
      // Just ahead of the item, so that the zeroed lines are still in cache when its loads come.
      zero_direct_loads(share, std::size_t{pair_item_reach_[q].last} + 1);
      (this->*gather_pairs)(q, share, state);
      evaluate_item(q, share, state);
      item_thread_[q] = static_cast<std::uint32_t>(t);
      state.work_done += double(item_cost_[q]);
    };
    for (int s = t; s < shares; s += team) {
      ForceShare& share = shares_[s];
      const std::size_t own_first = s > 0 ? contested_[s].last : 0;
      const std::size_t own_last = s + 1 < shares ? contested_[s + 1].first : pair_items_;
      for (std::size_t q = own_first; q < own_last; ++q) run_pair_item(s, q);
      zero_direct_loads(share, share.direct_last);  // those no pair item reaches (walls only, or none)
      for (std::size_t q = wall_item_split_[s]; q < wall_item_split_[s + 1]; ++q) {
        gather_wall_contacts(q, share, state);
        evaluate_item(q, share, state);
        item_thread_[q] = static_cast<std::uint32_t>(t);
      }
    }
    // The contested items at its shares' cuts, from the end next to its own (plan_work).
    auto take_contested = [&] {
      for (int s = t; s < shares; s += team) {
        auto take = [&](int cut, bool from_below) {
          const std::size_t first = contested_[cut].first, count = contested_[cut].last - first;
          for (std::size_t k; (k = take_from_end(contested_claims_[cut], count, from_below)) < count;)
            run_pair_item(s, first + k);
        };
        if (s + 1 < shares) take(s + 1, true);
        if (s > 0) take(s, false);
      }
    };
    // With one thread the early runs are the whole regions, the contested items' particles
    // included, so those items come first. On several, no early run holds a particle that a
    // contested item reaches (each cut lies between two threads' shares, whose windows both
    // cover its items), so they come last, and the pool evens out the threads' items and early
    // runs together: taken before the early runs, it evened out the items only, and in a phase
    // with slow handoffs thread 0 waited 5-8% of the passes for thread 1's larger early run.
    if (team == 1) take_contested();
    // The particles of the thread's regions that no other thread's share reaches, summed and
    // moved while the others finish their shares (plan_sums).
    bool own_failed = false;
    for (int s = t; s < shares; s += team) own_failed = own_failed || share_failed(shares_[s]);
    if (!own_failed)
      for (int r = t; r < shares; r += team) sum_forces(then, early_run_[r].first, early_run_[r].last, state);
    if (team > 1) take_contested();
    state.share_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - items_start).count();
#pragma omp barrier
#pragma omp single
    for (const ForceShare& s : shares_) failed = failed || share_failed(s);
    // (the single's implied barrier publishes `failed`)
    if (failed) return;
    for (std::size_t z = 0; z < late_zones_.size(); ++z) sum_late_zone(then, z, t, state);
    if (finishing_observers_.empty()) return;
    // The observers' finish (ContactPassObserver::finish_block, finish_group), once every body
    // has moved.
#pragma omp barrier
    if (t == 0) finish_start = std::chrono::steady_clock::now();
    particle_blocks_of_thread(t, team, observer_block_particles, [&](std::size_t b) {
      for (ContactPassObserver* o : finishing_observers_) o->finish_block(*this, b);
    });
#pragma omp single
    list_items_by_thread(team);
    // (the single's implied barrier: every block is done)
    contact_groups_of_thread(t, [&](std::size_t group) {
      for (ContactPassObserver* o : finishing_observers_) o->finish_group(*this, group);
    });
  };
  // One thread: no parallel region at all (starting one costs a team allocation per step).
  if (threads == 1) {
    pass(0, 1);
  } else {
    const auto pass_start = std::chrono::steady_clock::now();
#pragma omp parallel num_threads(threads)
    pass(thread_index(), team_size());
    const auto pass_end = std::chrono::steady_clock::now();
    account_waits(std::chrono::duration<double>(finish_start.value_or(pass_end) - pass_start).count());
    ++(pass_pool_fraction_ > 0.0 ? thread_waits_.passes_with_pool : thread_waits_.passes_without_pool);
    if (choose_pool) pool_choice_.record(std::chrono::duration<double>(pass_end - pass_start).count());
  }
  if (timed) update_share_speeds();
  if (finishing_observers_.empty() || failed) list_items_by_thread(threads);
  follow_largest_loads();
  if (failed)  // the buffers must be zero for the next step
    for (ForceShare& share : shares_) {
      std::fill(share.force_N.begin(), share.force_N.end(), Vec3::Zero());
      std::fill(share.torque_N_m.begin(), share.torque_N_m.end(), Vec3::Zero());
    }

  // Faults in share order: the same report whichever thread met them.
  for (const ForceShare& s : shares_) {
    if (s.error) std::rethrow_exception(s.error);
    if (s.missing_pair != ~std::size_t{0}) {
      const PairCandidate& c = neighbours_->pairs()[s.missing_pair];
      throw InputError("no interaction between materials '" + interactions_.materials()[p.material[c.i]].name +
                       "' and '" + interactions_.materials()[p.material[c.j]].name + "'");
    }
    if (s.missing_wall_particle != ~std::size_t{0})
      throw InputError("no interaction between materials '" +
                       interactions_.materials()[p.material[s.missing_wall_particle]].name + "' and '" +
                       interactions_.materials()[walls_[s.missing_wall]->material()].name + "' (wall " +
                       walls_[s.missing_wall]->name() + ")");
  }
  for (const ThreadState& s : thread_state_) rebuild_due_ = rebuild_due_ || s.moved_too_far;
  totals_valid_ = false;
  force_time_s_ = time_s_;
}

const ContactTotals& Simulation::contact_totals() const {
  if (totals_valid_) return totals_;
  totals_ = ContactTotals{};
  for (const ContactTotals& t : item_totals_) {
    totals_.pair_contacts += t.pair_contacts;
    totals_.wall_contacts += t.wall_contacts;
    totals_.elastic_energy_J += t.elastic_energy_J;
    totals_.normal_damping_power_W += t.normal_damping_power_W;
    totals_.tangential_damping_power_W += t.tangential_damping_power_W;
    totals_.friction_power_W += t.friction_power_W;
  }
  totals_valid_ = true;
  return totals_;
}

void Simulation::require_contact_records() const {
  if (records_kept_) return;
  std::ostringstream os;
  os.precision(9);
  os << "for_each_contact: the force evaluation at t = " << force_time_s_
     << " s kept no contact records (SimulationSettings::keep_contact_records = false); set it, or call "
        "set_keep_contact_records(true), before the step whose contacts are read";
  throw SimulationError(os.str());
}

void Simulation::keep_used_histories() {
  bool springs = false, normal_histories = false;
  for (std::size_t g = 0; g < interactions_.size(); ++g) {
    const ContactFieldsUsed used = interactions_.law(int(g)).fields_used();
    springs = springs || used.tangential_spring;
    normal_histories = normal_histories || used.normal_history;
  }
  neighbours_->keep_history(springs, normal_histories);
}

template <bool Spring, bool Normal>
void Simulation::gather_pair_contacts(std::size_t item, ForceShare& share, ThreadState& state) {
  const ParticleStore& p = particles_;
  const std::vector<PairCandidate>& pairs = neighbours_->pairs();
  PairHistoryBlocks& histories = neighbours_->pair_histories();
  // First the test of every candidate, without a branch on its outcome (a quarter of them touch in
  // the reference mill, unpredictably): the touching ones are listed.
  const WorkItem& work = items_[item];  // the histories' block `item`
  histories.prefetch_head(item);
  std::vector<std::uint32_t>& touch = state.touching_candidates;
  touch.resize(work.end - work.begin);
  std::size_t count = 0;
  {
    const PairCandidate* candidate = pairs.data();
    const double* radius_m = p.radius_m.data();
    const Vec3* position_m = p.position_m.data();
    std::uint32_t* listed = touch.data();
    for (std::size_t u = work.begin, end = work.end; u < end; ++u) {
      const PairCandidate c = candidate[u];
      const double reach = radius_m[c.i] + radius_m[c.j];
      const bool now = (position_m[c.i] - position_m[c.j]).squaredNorm() < reach * reach;
      listed[count] = static_cast<std::uint32_t>(u);
      count += now;
    }
  }
  // Then each touching pair's interaction, and the pairs into their groups, one interaction after
  // the other (in candidate order within each): its particles, and the history it starts from,
  // found by a merge with the block's touching pairs of the last pass (in candidate order too; a
  // contact that begins starts from zero). Last, each group's kinematics in one loop over its new
  // contacts, which the compiler vectorises (built contact by contact here, with a square root and
  // up to four divisions each, the one-thread step from the reference state took 1.02 times as
  // long; docs/performance-history.md, "Twenty-fourth session").
  std::vector<int>& interaction = state.touching_interactions;
  interaction.resize(count);
  std::vector<std::size_t>& per_interaction = state.contacts_per_interaction;
  per_interaction.assign(interactions_.size(), 0);
  // The kinematics (fill_pair_kinematics) gather each contact's partner's velocity, spin and mass,
  // which lie anywhere in two layers of the store's cells: on a large bed, whose data outgrow the
  // caches, they are asked for here, some hundred contacts ahead of that loop, so that the lines
  // are on their way (SimulationSettings::prefetch_partners_min_particles). The partner's
  // position and radius are in cache already: the test above read them. Asking for those too,
  // ahead in the test, or for the lines of the partner's loads, cost more than it won
  // (docs/performance-history.md, "Thirty-first session").
  const bool ask_ahead = p.size() >= settings_.prefetch_partners_min_particles;
  const Vec3 *const velocity_m_per_s = p.velocity_m_per_s.data(), *const spin_rad_per_s = p.angular_velocity_rad_per_s.data();
  const double* const mass_kg = p.mass_kg.data();
  for (std::size_t m = 0; m < count; ++m) {
    const PairCandidate c = pairs[touch[m]];
    if (ask_ahead) {
      __builtin_prefetch(velocity_m_per_s + c.j, 0, 2);
      __builtin_prefetch(spin_rad_per_s + c.j, 0, 2);
      __builtin_prefetch(mass_kg + c.j, 0, 2);
    }
    const int g = interactions_.index(p.material[c.i], p.material[c.j]);
    interaction[m] = g;
    if (g < 0) share.missing_pair = std::min<std::size_t>(share.missing_pair, touch[m]);
    else ++per_interaction[g];
  }
  const std::span<const std::uint32_t> before = histories.touching(item);
  Group* groups = item_groups(item, state);
  std::vector<std::uint32_t>& integrated = state.contact_integrated_ends;
  for (int g = 0; g < static_cast<int>(interactions_.size()); ++g) {
    if (per_interaction[g] == 0) continue;
    Group& group = groups[g];
    const std::size_t first = group.batch.size(), end = first + per_interaction[g];
    group.batch.resize(end);
    group.history_slot.resize(end);
    group.refs.resize(end);
    integrated.resize(end - first);
    const ContactColumns columns = group.batch.columns();
    std::uint32_t* slot = group.history_slot.data();
    ContactRef* refs = group.refs.data();
    std::uint32_t* ends = integrated.data();
    for (std::size_t m = 0, k = first, r = 0; k < end; ++m) {
      if (interaction[m] != g) continue;
      const std::uint32_t u = touch[m];
      while (r < before.size() && before[r] < u) ++r;
      const bool continues = r < before.size() && before[r] == u;
      const PairCandidate c = pairs[u];
      columns.set_history(k, continues ? histories.history_kept<Spring, Normal>(item, r) : ContactHistory{});
      slot[k] = static_cast<std::uint32_t>(m);
      refs[k] = {c.i, c.j, ContactRef::no_wall, 0.0, 0.0};
      ends[k - first] = std::uint32_t{p.motion[c.i] == Motion::integrated} |
                        std::uint32_t{p.motion[c.j] == Motion::integrated} << 1;
      ++k;
    }
    fill_pair_kinematics(group, first, integrated.data());
  }
  // The block's touching pairs are now this pass's: record m is touch[m], whose history
  // evaluate_item stores (a pair without an interaction, which fails the step, keeps zero).
  histories.renew(item, touch.data(), count);
  for (std::size_t m = 0; m < count; ++m)
    if (interaction[m] < 0) histories.set_history_kept<Spring, Normal>(item, m, ContactHistory{});
}

// After gather_pair_contacts' definition: clang 14 leaves the four layouts uninstantiated (an
// undefined reference at link time) when the generic lambda below comes before it.
Simulation::GatherPairs Simulation::gather_pairs_for(const NeighbourList& list) const {
  return list.pair_histories().with_layout([](auto spring, auto normal) -> GatherPairs {
    return &Simulation::gather_pair_contacts<decltype(spring)::value, decltype(normal)::value>;
  });
}

// The operations and their order are those of the contact-by-contact build it replaced (and
// dem_core is built with -ffp-contract=off), so the kinematics are the same, bit for bit.
void Simulation::fill_pair_kinematics(Group& group, std::size_t first, const std::uint32_t* integrated_ends) const {
  using F = ContactField;
  const ParticleStore& p = particles_;
  const ContactColumns b = group.batch.columns();
  ContactRef* refs = group.refs.data();
  const double *x = p.position_m.data()->data(), *v = p.velocity_m_per_s.data()->data(),
               *w = p.angular_velocity_rad_per_s.data()->data();
  const double *radius = p.radius_m.data(), *mass = p.mass_kg.data();
  double *nx = b[F::normal_x], *ny = b[F::normal_y], *nz = b[F::normal_z], *overlap = b[F::overlap_m],
         *rate = b[F::overlap_rate_m_per_s], *tx = b[F::tangential_velocity_x], *ty = b[F::tangential_velocity_y],
         *tz = b[F::tangential_velocity_z], *effective_radius = b[F::effective_radius_m],
         *effective_mass = b[F::effective_mass_kg];
  const std::size_t end = group.batch.size();
  DEM_INDEPENDENT_ITERATIONS
  for (std::size_t k = first; k < end; ++k) {
    const std::size_t i = refs[k].i, j = refs[k].j;
    const double dx = x[3 * i] - x[3 * j], dy = x[3 * i + 1] - x[3 * j + 1], dz = x[3 * i + 2] - x[3 * j + 2];
    const double reach = radius[i] + radius[j];
    const double dist = std::sqrt(dx * dx + dy * dy + dz * dz);
    const double inverse_dist = 1.0 / dist;
    const double n_x = dx * inverse_dist, n_y = dy * inverse_dist, n_z = dz * inverse_dist;
    const double depth = reach - dist;
    const double lever_i = radius[i] - 0.5 * depth, lever_j = radius[j] - 0.5 * depth;
    // Velocity of i relative to j at the contact point x_i - lever_i n = x_j + lever_j n:
    // v_i - v_j - (lever_i w_i + lever_j w_j) x n.
    const double a_x = lever_i * w[3 * i] + lever_j * w[3 * j], a_y = lever_i * w[3 * i + 1] + lever_j * w[3 * j + 1],
                 a_z = lever_i * w[3 * i + 2] + lever_j * w[3 * j + 2];
    const double rel_x = v[3 * i] - v[3 * j] - (a_y * n_z - a_z * n_y);
    const double rel_y = v[3 * i + 1] - v[3 * j + 1] - (a_z * n_x - a_x * n_z);
    const double rel_z = v[3 * i + 2] - v[3 * j + 2] - (a_x * n_y - a_y * n_x);
    const double v_n = rel_x * n_x + rel_y * n_y + rel_z * n_z;
    nx[k] = n_x;
    ny[k] = n_y;
    nz[k] = n_z;
    overlap[k] = depth;
    rate[k] = -v_n;
    tx[k] = rel_x - v_n * n_x;
    ty[k] = rel_y - v_n * n_y;
    tz[k] = rel_z - v_n * n_z;
    effective_radius[k] = radius[i] * radius[j] / reach;
    // ParticleStore::effective_mass_kg, with selects on the ends' flags as doubles (GCC does not
    // vectorise the loop with bool selects, nor with the store's one-byte motions gathered).
    const double free_i = double(integrated_ends[k - first] & 1u), free_j = double(integrated_ends[k - first] >> 1);
    const double inverse_i = free_i != 0.0 ? 1.0 / mass[i] : 0.0, inverse_j = free_j != 0.0 ? 1.0 / mass[j] : 0.0;
    effective_mass[k] =
        free_i + free_j == 2.0 ? mass[i] * mass[j] / (mass[i] + mass[j]) : 1.0 / (inverse_i + inverse_j);
    refs[k].lever_i_m = lever_i;
    refs[k].lever_j_m = lever_j;
  }
  if (double *rx = b[F::relative_angular_velocity_x], *ry = b[F::relative_angular_velocity_y],
      *rz = b[F::relative_angular_velocity_z];
      rx)
    for (std::size_t k = first; k < end; ++k) {
      const std::size_t i = refs[k].i, j = refs[k].j;
      rx[k] = w[3 * i] - w[3 * j];
      ry[k] = w[3 * i + 1] - w[3 * j + 1];
      rz[k] = w[3 * i + 2] - w[3 * j + 2];
    }
}

void Simulation::gather_wall_contacts(std::size_t item, ForceShare& share, ThreadState& state) {
  const ParticleStore& p = particles_;
  const WorkItem& work = items_[item];
  const auto w = static_cast<std::size_t>(work.wall);
  std::vector<WallCandidate>& list = neighbours_->wall_candidates()[w];
  state.wall_indices.resize(work.end - work.begin);
  for (std::size_t k = work.begin; k < work.end; ++k) state.wall_indices[k - work.begin] = list[k].i;
  state.wall_points.resize(state.wall_indices.size());
  try {
    walls_[w]->nearest_points(p.position_m, state.wall_indices, time_s_, state.wall_points);
  } catch (...) {
    if (!share.error) share.error = std::current_exception();
    return;
  }
  const int wall_material = walls_[w]->material();
  for (std::size_t k = work.begin; k < work.end; ++k) {
    WallCandidate& c = list[k];
    const WallPoint& wp = state.wall_points[k - work.begin];
    const double overlap = p.radius_m[c.i] - wp.distance_m;
    if (overlap <= 0.0) {
      if (c.touching) {
        c.touching = false;
        c.history = ContactHistory{};
      }
      continue;
    }
    const int g = interactions_.index(p.material[c.i], wall_material);
    if (g < 0) {
      if (share.missing_wall_particle == ~std::size_t{0}) {
        share.missing_wall = w;
        share.missing_wall_particle = c.i;
      }
      continue;
    }
    c.touching = true;
    ContactKinematics kin;
    kin.normal = wp.normal;
    kin.overlap_m = overlap;
    const double lever_i = p.radius_m[c.i] - 0.5 * overlap;
    const Vec3 v_rel = p.velocity_m_per_s[c.i] - lever_i * p.angular_velocity_rad_per_s[c.i].cross(wp.normal) -
                       wp.velocity_m_per_s;
    const double v_n = v_rel.dot(wp.normal);
    kin.overlap_rate_m_per_s = -v_n;
    kin.tangential_velocity_m_per_s = v_rel - v_n * wp.normal;
    kin.relative_angular_velocity_rad_per_s = p.angular_velocity_rad_per_s[c.i];
    kin.effective_radius_m = p.radius_m[c.i];
    kin.effective_mass_kg = p.mass_kg[c.i];
    Group& group = item_groups(item, state)[g];
    group.batch.append(kin, c.history);
    group.history_slot.push_back(static_cast<std::uint32_t>(k));
    group.refs.push_back({c.i, 0, static_cast<std::uint32_t>(w), lever_i, 0.0});
  }
}

void Simulation::list_items_by_thread(int threads) {
  thread_items_start_.assign(threads + 1, 0);
  for (std::uint32_t t : item_thread_) ++thread_items_start_[t + 1];
  for (int t = 0; t < threads; ++t) thread_items_start_[t + 1] += thread_items_start_[t];
  items_by_thread_.resize(item_thread_.size());
  std::vector<std::size_t> next(thread_items_start_.begin(), thread_items_start_.end() - 1);
  for (std::size_t q = 0; q < item_thread_.size(); ++q) items_by_thread_[next[item_thread_[q]]++] = static_cast<std::uint32_t>(q);
}

void Simulation::evaluate_item(std::size_t item, ForceShare& share, ThreadState& state) {
  Group* groups = item_groups(item, state);
  ContactTotals& tally = item_totals_[item];
  for (std::size_t g = 0; g < interactions_.size(); ++g) {
    Group& group = groups[g];
    if (group.batch.size() == 0) continue;
    try {
      interactions_.law(static_cast<int>(g)).evaluate(group.batch);
    } catch (...) {
      if (!share.error) share.error = std::current_exception();
      group.batch.clear_results();
    }
    const ContactColumns columns = group.batch.columns();
    if (item < pair_items_) {
      neighbours_->pair_histories().store(item, columns, group.history_slot);
    } else {
      std::vector<WallCandidate>& list = neighbours_->wall_candidates()[static_cast<std::size_t>(items_[item].wall)];
      for (std::size_t k = 0; k < group.batch.size(); ++k) list[group.history_slot[k]].history = columns.history(k);
    }
    add_loads(group, share);
    using F = ContactField;
    (item < pair_items_ ? tally.pair_contacts : tally.wall_contacts) += group.batch.size();
    for (std::size_t k = 0; k < group.batch.size(); ++k) {
      tally.elastic_energy_J += columns[F::elastic_energy_J][k];
      tally.normal_damping_power_W += columns[F::normal_damping_power_W][k];
      tally.tangential_damping_power_W += columns[F::tangential_damping_power_W][k];
      tally.friction_power_W += columns[F::friction_power_W][k];
    }
    const LoadBounds bounds = largest_load_bounds(columns, group.batch.size(), largest_radius_m_);
    share.largest_force_N = std::max(share.largest_force_N, bounds.force_N);
    share.largest_torque_N_m = std::max(share.largest_torque_N_m, bounds.torque_N_m);
    for (ContactPassObserver* o : contact_observers_)
      o->observe_group(*this, {group_index(item, static_cast<int>(g)), static_cast<int>(g), group.refs.data(), columns,
                               group.batch.size()});
    if (!records_kept_) group.clear();
  }
}

void Simulation::zero_direct_loads(ForceShare& share, std::size_t last) {
  const std::size_t from = share.direct_zeroed, to = std::min<std::size_t>(last, share.direct_last);
  if (to <= from) return;
  std::fill(particles_.force_N.begin() + from, particles_.force_N.begin() + to, Vec3::Zero());
  if (has_torque_) std::fill(particles_.torque_N_m.begin() + from, particles_.torque_N_m.begin() + to, Vec3::Zero());
  share.direct_zeroed = static_cast<std::uint32_t>(to);
}

void Simulation::add_loads(const Group& group, ForceShare& share) {
  // Particle k's loads go to the store (a direct particle of the share) or to the share's buffer.
  const std::uint32_t first = share.first_particle;  // the buffers hold particles first, first + 1, ...
  const std::uint32_t direct_first = share.direct_first, direct_count = share.direct_last - share.direct_first;
  auto force_of = [&, force = share.force_N.data(), store = particles_.force_N.data()](std::uint32_t k) -> Vec3& {
    return k - direct_first < direct_count ? store[k] : force[k - first];
  };
  auto torque_of = [&, torque = share.torque_N_m.data(), store = particles_.torque_N_m.data()](std::uint32_t k) -> Vec3& {
    return k - direct_first < direct_count ? store[k] : torque[k - first];
  };
  // Each load on the step's grid (SumGrid): then a particle's sum is exact, the same bits in
  // whatever order and grouping its contacts were added, so the split of the work may follow
  // the threads' speed and any number of threads gives the same run.
  const SumGrid force_grid = force_grid_, torque_grid = torque_grid_;
  using F = ContactField;
  const ContactColumns b = group.batch.columns();
  for (std::size_t k = 0; k < group.refs.size(); ++k) {
    const ContactRef& ref = group.refs[k];
    const Vec3 normal(b[F::normal_x][k], b[F::normal_y][k], b[F::normal_z][k]);
    const Vec3 tangential(b[F::tangential_force_x][k], b[F::tangential_force_y][k], b[F::tangential_force_z][k]);
    const Vec3 f = force_grid.round(Vec3(b[F::normal_force_N][k] * normal + tangential));
    const bool pair = ref.wall == ContactRef::no_wall;
    force_of(ref.i) += f;
    if (pair) force_of(ref.j) -= f;
    if (!has_torque_) continue;
    // The force acts at the contact point: torque = lever x F with lever = -lever_i n on i.
    const Vec3 n_cross_ft = normal.cross(tangential);
    const Vec3 extra = b[F::extra_torque_x] ? Vec3(b[F::extra_torque_x][k], b[F::extra_torque_y][k], b[F::extra_torque_z][k])
                                            : Vec3::Zero();
    const Vec3 torque_i = torque_grid.round(Vec3(-ref.lever_i_m * n_cross_ft + extra));
    torque_of(ref.i) += torque_i;
    if (!pair) continue;
    const Vec3 torque_j = torque_grid.round(Vec3(-ref.lever_j_m * n_cross_ft - extra));
    torque_of(ref.j) += torque_j;
  }
}

void Simulation::sum_forces(ThenMove then, std::size_t first, std::size_t last, ThreadState& state) {
  if (first >= last) return;
  ParticleStore& p = particles_;
  // The shares that reach the run, in share order (the others hold nothing for it).
  ForceShare* share_first = shares_.data() + shares_.size();
  ForceShare* share_last = shares_.data();
  for (ForceShare& share : shares_)
    if (share.first_particle < last && share.first_particle + share.window_particles > first) {
      share_first = std::min(share_first, &share);
      share_last = &share + 1;
    }
  const NeighbourList& list = *neighbours_;
  const double dt = settings_.time_step_s;
  const Vec3 gravity = settings_.gravity_m_per_s2;
  const bool torque = has_torque_;
  // The shares' direct runs are disjoint and in index order: the one that may hold k is the
  // first whose run ends after it.
  const ForceShare* direct = share_first;
  const IntegratedArrays a(p);
  for (std::size_t k = first; k < last; ++k) {
    const bool integrated = a.motion[k] == Motion::integrated;
    Vec3 load = Vec3::Zero(), moment = Vec3::Zero();
    while (direct < share_last && direct->direct_last <= k) ++direct;
    if (direct < share_last && direct->direct_first <= k) {
      // Only this share reached k, and it added into the store.
      load = a.force_N[k];
      if (torque) moment = a.torque_N_m[k];
    } else {
      // The shares' parts, exact on the step's grid (add_loads); each buffer is left at zero.
      for (ForceShare* share_at = share_first; share_at < share_last; ++share_at) {
        ForceShare& share = *share_at;
        const std::size_t e = k - share.first_particle;  // wraps past the end below the window
        if (e >= share.window_particles) continue;
        load += share.force_N[e];
        share.force_N[e].setZero();
        if (!torque) continue;
        moment += share.torque_N_m[e];
        share.torque_N_m[e].setZero();
      }
    }
    // The weight last, once, off the grid: the same one rounding whoever added the contacts.
    a.force_N[k] = (has_gravity_ && integrated) ? Vec3(a.mass_kg[k] * gravity + load) : load;
    a.torque_N_m[k] = moment;
    if (!integrated) continue;
    switch (then) {
      case ThenMove::nothing: break;
      case ThenMove::half_kick:
        a.kick_translation(k, 0.5 * dt);
        if (torque) a.kick_rotation(k, 0.5 * dt);
        break;
      case ThenMove::kick_drift:
        a.kick_translation(k, dt);
        if (torque) a.kick_rotation(k, dt);
        a.drift(k, dt);
        break;
      case ThenMove::drift_kick:
        a.drift(k, dt);
        a.kick_translation(k, dt);
        if (torque) a.kick_rotation(k, dt);
        break;
    }
    if ((then == ThenMove::kick_drift || then == ThenMove::drift_kick) &&
        list.moved_too_far(static_cast<std::uint32_t>(k), a.position_m[k]))
      state.moved_too_far = true;
  }
}

double Simulation::kinetic_energy_J() const {
  const ParticleStore& p = particles_;
  double e = 0.0;
  for (std::size_t k = 0; k < p.size(); ++k)
    if (p.motion[k] == Motion::integrated)
      e += 0.5 * (p.mass_kg[k] * p.velocity_m_per_s[k].squaredNorm() +
                  p.moment_of_inertia_kg_m2[k] * p.angular_velocity_rad_per_s[k].squaredNorm());
  return e;
}

double Simulation::gravitational_energy_J() const {
  const ParticleStore& p = particles_;
  double e = 0.0;
  for (std::size_t k = 0; k < p.size(); ++k)
    if (p.motion[k] == Motion::integrated) e -= p.mass_kg[k] * settings_.gravity_m_per_s2.dot(p.position_m[k]);
  return e;
}

std::size_t Simulation::memory_bytes() const {
  std::size_t bytes = particles_.memory_bytes() + (neighbours_ ? neighbours_->memory_bytes() : 0) + heap_bytes(groups_) +
                      heap_bytes(shares_) + heap_bytes(prescribed_) + heap_bytes(item_totals_) +
                      heap_bytes(pair_item_reach_) + heap_bytes(wall_item_reach_) + heap_bytes(item_cost_) +
                      heap_bytes(item_first_particle_) + heap_bytes(item_early_particles_) + heap_bytes(share_speed_) +
                      heap_bytes(early_run_) + heap_bytes(plan_runs_) + heap_bytes(late_zones_) + heap_bytes(late_claims_) +
                      heap_bytes(contested_) + heap_bytes(contested_claims_) + heap_bytes(item_thread_) +
                      heap_bytes(items_by_thread_) + heap_bytes(thread_items_start_) +
                      heap_bytes(thread_waits_.barrier_wait_s) + heap_bytes(finishing_observers_);
  for (const ForceShare& s : shares_) bytes += heap_bytes(s.force_N) + heap_bytes(s.torque_N_m);
  for (const Group& g : groups_) bytes += g.memory_bytes();
  for (const ThreadState& s : thread_state_) {
    bytes += heap_bytes(s.touching_candidates) + heap_bytes(s.touching_interactions) +
             heap_bytes(s.contacts_per_interaction) + heap_bytes(s.contact_integrated_ends) + heap_bytes(s.wall_indices) +
             heap_bytes(s.wall_points) + heap_bytes(s.scratch);
    for (const Group& g : s.scratch) bytes += g.memory_bytes();
  }
  return bytes;
}

}  // namespace dem
