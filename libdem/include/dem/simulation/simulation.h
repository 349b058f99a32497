#pragma once
// Wires particles, interactions, walls, prescribed motions and the neighbour list into one time
// step. Per step: the candidate pairs and wall candidates, in work items of 2,048 (1,024 in a
// short list), build a batch of touching contacts per item and interaction, each law evaluates
// its batches (one virtual call per batch) and the item adds the contacts' forces and torques
// into its share's buffer (or, for a particle no other share reaches, straight into the store);
// every particle then sums the shares, fused with the integrator's update. Only what the scene
// has is run: no wall, no torque (frictionless laws), no prescribed-motion or no gravity code runs
// in a scene without them.
//
// Threads (OpenMP): the items form max(2, threads) shares of contiguous items (one region of the
// store each), each with its own force buffer over the particles it reaches. Every contact's
// force and torques are rounded onto a grid of one power of two (force_sum_grid, 2^-37 to 2^-34
// of the largest load) on which these sums are exact, so a particle's force does not depend on the
// order or grouping of its contacts: a run's trajectory is bitwise the same on any number of
// threads and with the split by measured speed (SimulationSettings::balance_threads_by_time)
// (tests/unit/threads_determinism_test). The work items are fixed chunks of the candidate lists,
// whatever the split, and so are the contact groups: sums over the contacts (contact_totals, what
// observers add over the groups) are bitwise the same too. The pair items next to each cut
// between two shares go to whichever of their two threads comes first, so the cut follows the
// threads' speed within the step. At a neighbour rebuild the simulation may reorder the
// particle store into cell order (spatial sort, SimulationSettings::spatial_sort_*): hold stable
// ids, not dense indices, across steps.
#include <algorithm>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <memory>
#include <type_traits>
#include <vector>

#include "dem/contact/contact_law.h"
#include "dem/contact/interaction_table.h"
#include "dem/core/sum_grid.h"
#include "dem/geometry/wall.h"
#include "dem/integrate/integrator.h"
#include "dem/neighbour/neighbour_list.h"
#include "dem/particles/particle_store.h"
#include "dem/particles/prescribed_motion.h"
#include "dem/simulation/faster_of_two.h"

namespace dem {

class ContactPassObserver;

struct SimulationSettings {
  double time_step_s = 1e-6;
  Integrator integrator = Integrator::velocity_verlet;
  Vec3 gravity_m_per_s2 = Vec3::Zero();
  /// Neighbour skin; 0 picks 0.4 x the largest radius of the balls the cells hold (the largest
  /// radius, unless a few much larger balls are searched on their own: cell_radius_bound.h).
  double skin_m = 0.0;
  int threads = 0;      ///< threads of the step; 0: OpenMP's default (OMP_NUM_THREADS, else all cores)
  /// Below this much estimated work per thread the step runs on fewer threads (0: always on
  /// `threads`; scene file `threads.min_work_per_thread`). The unit is one candidate pair's test:
  /// a contact counts 12, a particle 5. Where two threads pay depends on how fast this VM's cores
  /// pass cache lines: the scaled mill of 2,000 balls (about 31,000) took 0.78 of one thread's time
  /// on two in one phase and 1.37 in another, five minutes apart; that of 6,000 (about 102,000)
  /// 0.58 and 0.73 (docs/performance.md, "A scene pays only for what it uses").
  std::size_t min_work_per_thread = 30000;
  /// A scene of min_work_per_thread to twice that much estimated work in all, which the work
  /// alone puts on one thread, on several threads: time whole steps on two threads and on one in
  /// turn, in short trials, and use the faster until the next trial (FasterOfTwo: 100 steps each
  /// way, then 2,000). There a second thread gains or loses as the cores pass cache lines fast or
  /// slowly. Every result is the same, bitwise, either way. False: one thread.
  bool light_threads_by_time = true;
  /// Split the force pass between the threads by their measured speed over the last steps, not
  /// by estimated work alone, so that on cores of different speeds they finish together. The run
  /// is still bitwise that of one thread, contact totals and observers' sums included (the forces
  /// are sums on a grid, exact in any order; the work items and contact groups do not follow the
  /// split). False: the split is by estimated work.
  bool balance_threads_by_time = false;
  /// Around each cut between two threads' shares of the force pass, this fraction of the pair
  /// items of each share next to it (rounded up, at most half) goes to whichever of the two
  /// threads comes first, so that the cut moves within the step to where the threads' actual
  /// speeds put it (0: none; at most 0.5). The run is the same, bitwise, whatever the fraction.
  double contested_items_fraction = 0.05;
  /// On several threads, run the force pass with that pool and without it in turn, in short
  /// trials, and use whichever is faster until the next trial (FasterOfTwo: trials of 100 passes
  /// each way, then 2,000 passes). The pool pays while the cores' speeds change from step to step
  /// and costs while lines pass slowly between them (its items widen both threads' windows);
  /// neither wins in every phase of a machine. The run is the same, bitwise, either way. False:
  /// always the pool.
  bool contested_pool_by_time = true;
  /// Reorder the store into cell order at every this many neighbour rebuilds (0: never) ...
  int spatial_sort_every_rebuilds = 10;
  /// ... when it holds at least this many particles (smaller stores fit in cache anyway).
  std::size_t spatial_sort_min_particles = 4096;
  /// The force pass asks for each contact's partner's velocity, spin and mass ahead of the
  /// kinematics (a prefetch; the run is the same, bit for bit) when the store holds at least
  /// this many particles (0: always). On the scaled mill it took 500,000 balls to 0.871 of the
  /// one-thread time and 150,024 to 0.979; from 2,000 to 50,000 balls, whose data the caches
  /// hold, it cost up to 2% (docs/performance.md, "Cost against the number of balls").
  std::size_t prefetch_partners_min_particles = 100000;
  /// Keep every contact of the last force evaluation (kinematics, history, result: about 230 B
  /// each) for for_each_contact. With false, each thread evaluates its contacts in one scratch
  /// batch reused work item after work item, so they are never written back to memory, and only
  /// contact_totals() remains: for runs that read no per-contact data after the step, or read it
  /// in the pass (ContactPassObserver: the energy ledger, the time-step error estimate, the
  /// contact statistics, the run guards) (docs/performance.md, "Contact records"). Records are a
  /// choice per force evaluation: a pass without them keeps the memory of the last records for
  /// the next pass that keeps them (a caller that reads them every few steps does not allocate
  /// them anew each time).
  bool keep_contact_records = true;
};

/// Identifies one touching contact of the last force evaluation.
struct ContactRef {
  static constexpr std::uint32_t no_wall = 0xffffffffu;
  std::uint32_t i;        ///< dense index of the particle the force acts on
  std::uint32_t j;        ///< dense index of the partner particle (when wall == no_wall)
  std::uint32_t wall;     ///< wall index, or no_wall
  double lever_i_m;       ///< distance from the centre of i to the contact point
  double lever_j_m;       ///< same for j (0 for a wall)
};

/// Sums over all contacts of the last force evaluation.
struct ContactTotals {
  std::size_t pair_contacts = 0, wall_contacts = 0;
  double elastic_energy_J = 0.0;
  double normal_damping_power_W = 0.0, tangential_damping_power_W = 0.0, friction_power_W = 0.0;
};

class Simulation {
 public:
  explicit Simulation(SimulationSettings settings);

  ParticleStore& particles() { return particles_; }
  const ParticleStore& particles() const { return particles_; }
  InteractionTable& interactions() { return interactions_; }
  const InteractionTable& interactions() const { return interactions_; }
  const SimulationSettings& settings() const { return settings_; }

  void add_wall(std::unique_ptr<Wall> wall);
  const std::vector<std::unique_ptr<Wall>>& walls() const { return walls_; }
  void add_motion(std::unique_ptr<PrescribedMotion> motion);

  /// Threads the step may use (settings().threads, or OpenMP's default; 1 without OpenMP).
  int thread_count() const;
  void set_thread_count(int threads);
  /// Threads the last force pass ran on: at most thread_count(), fewer when the scene gives a
  /// thread too little work to pay for a parallel region (results do not depend on it).
  int threads_used() const { return threads_used_; }
  /// Takes effect at the next force evaluation (see SimulationSettings::balance_threads_by_time).
  void set_balance_threads_by_time(bool balance) { settings_.balance_threads_by_time = balance; }
  /// Takes effect at the next force evaluation (see SimulationSettings::keep_contact_records).
  void set_keep_contact_records(bool keep) { settings_.keep_contact_records = keep; }
  /// Takes effect at the next force evaluation (see SimulationSettings::contested_items_fraction).
  void set_contested_items_fraction(double fraction);
  /// Takes effect at the next force evaluation (see SimulationSettings::contested_pool_by_time).
  void set_contested_pool_by_time(bool choose) { settings_.contested_pool_by_time = choose; }

  /// Advances one step of settings().time_step_s. Throws InputError or SimulationError on a fault
  /// (no interaction for a touching pair, a wall that fails); the particles are then left part-way
  /// through the step.
  void step();
  double time_s() const { return time_s_; }
  std::uint64_t step_count() const { return step_count_; }
  /// Time at which the last contact forces were evaluated (t_n for the Euler schemes, t_n+1 for Verlet).
  double force_time_s() const { return force_time_s_; }

  /// Summed on first use after each force evaluation, work item after work item (the same order
  /// whatever the number of threads); kept with or without contact records.
  const ContactTotals& contact_totals() const;
  /// The neighbour list, built by the first step; throws SimulationError before that step.
  const NeighbourList& neighbours() const;
  /// The neighbour skin the run takes: SimulationSettings::skin_m, or for 0 the default, picked
  /// from the balls added so far (the list's own once the run has started).
  double neighbour_skin_m() const;

  /// Calls f(const ContactRef&, const ContactKinematics&, const ContactResult&) for every
  /// touching contact of the last force evaluation. Throws SimulationError when that evaluation
  /// kept no contact records (SimulationSettings::keep_contact_records).
  template <class F>
  void for_each_contact(F&& f) const {
    require_contact_records();
    for (std::size_t g = 0; g < contact_group_count(); ++g) for_each_contact_in_group(g, f);
  }
  /// The contacts of the last force evaluation come in groups (work item by work item, then
  /// interaction; the same groups on any number of threads), 0 .. contact_group_count() - 1,
  /// with or without records: for loops that share the groups out between threads and add each
  /// group's sums in group order, so that their result does not depend on the threads, and for
  /// the groups a ContactPassObserver sees.
  std::size_t contact_group_count() const { return items_.size() * interactions_.size(); }
  /// The interaction (InteractionTable index) of every contact of a group.
  int contact_group_interaction(std::size_t group) const {
    return static_cast<int>(group % interactions_.size());
  }
  /// Calls part(b) for every block b of `block` particles (indices b * block up to (b + 1) *
  /// block), on the last force pass's threads, each block on the thread that moved the region
  /// holding its first particle. part may write only what belongs to its block.
  /// observer_block_particles is the block of the library's observers (the energy ledger, the
  /// layer velocities, the blades' torques): one split of the store for all of them.
  static constexpr std::size_t observer_block_particles = 1024;
  template <class Part>
  void for_each_particle_block_on_threads(std::size_t block, Part&& part) const {
    const std::size_t n = particles_.size(), blocks = (n + block - 1) / block;
    const int threads = threads_used_;
    if (threads <= 1 || blocks <= 1) {
      for (std::size_t b = 0; b < blocks; ++b) part(b);
      return;
    }
#ifdef _OPENMP
#pragma omp parallel for schedule(static, 1) num_threads(threads)
#endif
    for (int t = 0; t < threads; ++t) particle_blocks_of_thread(t, threads, block, part);
  }
  /// Calls part(group) once for every group, on the last force pass's threads (OpenMP), each
  /// group on the thread that evaluated its contacts, whose core still holds much of them:
  /// for observers that keep a result per group and add them in group order (the same on any
  /// number of threads). part may write only what belongs to its group, or, called as
  /// part(group, slot), also what belongs to its slot: 0 .. contact_group_slots() - 1, one run of
  /// groups each, never two at once (for integer tallies, added in any order). (The driver with
  /// every output on two threads took 1.09 times as long with the groups split evenly by count,
  /// 1.3 times with them handed out in turn; docs/performance-history.md, "Fourteenth session".)
  template <class Part>
  void for_each_contact_group_on_threads(Part&& part) const {
    const int slots = contact_group_slots();
    auto call = [&](std::size_t group, int slot) {
      if constexpr (std::is_invocable_v<Part&, std::size_t, int>) part(group, slot);
      else part(group);
    };
    if (slots == 1) {
      for (std::size_t g = 0; g < contact_group_count(); ++g) call(g, 0);
      return;
    }
#ifdef _OPENMP
#pragma omp parallel for schedule(static, 1) num_threads(slots)
#endif
    for (int t = 0; t < slots; ++t) contact_groups_of_thread(t, [&](std::size_t group) { call(group, t); });
  }
  /// The slots of for_each_contact_group_on_threads: the last force pass's threads (at least 1).
  int contact_group_slots() const { return std::max(1, static_cast<int>(thread_items_start_.size()) - 1); }
  /// The records of one group (throws as for_each_contact does without them).
  template <class F>
  void for_each_contact_in_group(std::size_t group, F&& f) const {
    require_contact_records();
    const Group& g = groups_[group];
    const ContactColumns columns = g.batch.columns();
    for (std::size_t k = 0; k < g.refs.size(); ++k) f(g.refs[k], columns.kinematics(k), columns.result(k));
  }

  /// Hands every force pass's groups of contacts to the observer, from the next pass on (see
  /// contact_pass_observer.h). The simulation does not own it: it must outlive the steps, or be
  /// removed first. Adding one twice is refused (InputError).
  void add_contact_observer(ContactPassObserver& observer);
  void remove_contact_observer(ContactPassObserver& observer);

  /// Kinetic energy (translation + rotation) of the integrated particles.
  double kinetic_energy_J() const;
  /// Potential energy of the integrated particles in gravity, -sum m g.x.
  double gravitational_energy_J() const;

  /// Heap bytes held by the simulation's particles, neighbour list and contact batches.
  std::size_t memory_bytes() const;

  /// How the force passes run on several threads spent their time, summed since construction.
  struct ThreadWaits {
    double force_pass_s = 0.0;  ///< wall time of those passes, up to the observers' finish (ContactPassObserver)
    /// By thread: how long it waited at the pass's barrier for the slowest thread (the time it
    /// took for its items and early sums less the slowest thread's). A large share of
    /// force_pass_s says the cores run at different speeds, or the split's estimate is off;
    /// SimulationSettings::balance_threads_by_time follows the threads' measured speed instead.
    std::vector<double> barrier_wait_s;
    /// Of those passes, how many ran with the pool of contested items and how many without it
    /// (SimulationSettings::contested_pool_by_time).
    std::uint64_t passes_with_pool = 0, passes_without_pool = 0;
    /// Steps timed on one thread and on several (SimulationSettings::light_threads_by_time).
    std::uint64_t light_steps_on_one_thread = 0, light_steps_on_several = 0;
  };
  const ThreadWaits& thread_waits() const { return thread_waits_; }

  /// The grids the last force pass rounded each contact's force and torques onto (SumGrid): their
  /// unit is a power of two, 2^-37 to 2^-36 of a bound on the pass before's largest load
  /// component (|F_n| + |F_t|_1 for the force, at most 3.5 times the component), so a particle's
  /// sum is exact and the run the same, bitwise, on any number of threads and any split of the
  /// work. Each load's rounding error is at most half a unit.
  const SumGrid& force_sum_grid() const { return force_grid_; }
  const SumGrid& torque_sum_grid() const { return torque_grid_; }
  /// Force passes whose loads outgrew the grid (a load about 2^10 times the last pass's
  /// largest, or the first loads of a scene without gravity): their sums rounded as usual, and
  /// may differ in the last bits with the split. Zero in the runs the tests and benchmarks make.
  std::size_t steps_with_inexact_sums() const { return steps_with_inexact_sums_; }

 private:
  /// The touching contacts of one work item (a chunk of candidates) and one interaction; in
  /// groups_ by item, then interaction, whatever the number of threads. On cache lines of its
  /// own: every contact appended writes its sizes, and two threads' scratch groups would
  /// otherwise share the line where their allocations meet.
  struct alignas(64) Group {
    ContactBatch batch;
    std::vector<ContactRef> refs;
    /// Where each contact's history lives between steps: its record in the item's block of the
    /// neighbour list's pair_histories(), or its index in the item's wall's wall_candidates().
    /// The batch holds a copy for the law, written back after it.
    std::vector<std::uint32_t> history_slot;
    /// Empties the group for a new step, its capacity fitted to the contacts of the last one.
    void restart();
    /// Empties the group, keeping its capacity (a scratch group, between two items).
    void clear();
    std::size_t memory_bytes() const;
  };
  /// The forces and torques that one share of the work items puts on the particles. The items are
  /// split into force_shares() runs, each with its own buffer, and a particle's force is the sum
  /// of the shares: exact, as every load is on the pass's grid (force_sum_grid), so the same
  /// whichever shares hold which loads. A share's items are the pairs of one region of the store
  /// (cell order: one part of the bed), the contested pair items at its cuts (which either of
  /// the two threads may take), and the wall candidates of its particles, so its buffer covers
  /// only the particles these items reach (a region and the cells next to it), not the whole
  /// store. Zero between
  /// steps. On cache lines of its own, as Group: its thread writes direct_zeroed at every item.
  struct alignas(64) ForceShare {
    std::vector<Vec3> force_N, torque_N_m;  ///< of particles first_particle, first_particle + 1, ...
    std::uint32_t first_particle = 0;
    /// The window's length: the particles the buffers cover this pass. The buffers only grow
    /// (their entries past it are zero), so a window that moves with the split at every step is
    /// not filled with zeros anew each time.
    std::uint32_t window_particles = 0;
    /// Particles [direct_first, direct_last) of the region, which no other share reaches, take
    /// their loads in the store's force_N and torque_N_m directly, not in the buffers: the sum
    /// then reads them in place (the same additions, from zero, as in a buffer). The share
    /// zeroes them just ahead of its items, up to direct_zeroed.
    std::uint32_t direct_first = 0, direct_last = 0, direct_zeroed = 0;
    /// What the share's items found. No exception may leave a parallel region, so a share keeps
    /// its first one and the step rethrows the first share's afterwards.
    std::exception_ptr error;
    /// Bounds on the components of the loads the share added this pass (for the next grids).
    double largest_force_N = 0.0, largest_torque_N_m = 0.0;
    std::size_t missing_pair = ~std::size_t{0};  ///< a touching pair without an interaction
    std::size_t missing_wall = 0, missing_wall_particle = ~std::size_t{0};
  };
  /// What follows the force sum for each integrated particle.
  enum class ThenMove { nothing, half_kick, kick_drift, drift_kick };

  /// One thread's scratch in the force pass, and whether a particle it moved left the skin. On
  /// cache lines of its own, as Group: the threads' states lie next to each other.
  struct alignas(64) ThreadState {
    bool moved_too_far = false;
    double share_s = 0.0;  ///< seconds of the last pass's items and early runs
    double work_done = 0.0;  ///< estimated cost of the pair items it ran in the last pass
    std::vector<std::uint32_t> touching_candidates;  ///< scratch of gather_pair_contacts
    std::vector<int> touching_interactions;          ///< the same, their interactions (-1: none)
    std::vector<std::size_t> contacts_per_interaction;  ///< of the current item
    /// Of one group's new contacts: bit 0 set when i is integrated, bit 1 when j is.
    std::vector<std::uint32_t> contact_integrated_ends;
    std::vector<std::uint32_t> wall_indices;
    std::vector<WallPoint> wall_points;
    /// Without contact records: the groups of the thread's current item, one per interaction.
    std::vector<Group> scratch;
  };

  /// The threads of the step under way, set by choose_step_threads.
  int threads_for_step() const { return step_threads_; }
  /// Sets the step's threads: thread_count(), fewer for a light scene, by the estimated work of
  /// the last force pass's contacts and of the particles, or by time (light_threads_by_time);
  /// results do not depend on it. Returns whether the step is to be timed for that choice.
  bool choose_step_threads();
  void start();
  void rebuild_neighbours();
  /// Tells the neighbour list which history parts the scene's laws use (ContactLaw::fields_used).
  void keep_used_histories();
  void apply_motions();
  void kick_drift_half();
  void compute_forces(ThenMove then);
  /// A chunk of a candidate list: pairs()[begin, end), or wall_candidates()[wall][begin, end).
  struct WorkItem {
    int wall;  ///< -1: pairs
    std::size_t begin, end;
  };
  /// Cuts the pair candidates into items, splits them into force_shares() contiguous runs of
  /// about equal estimated cost (candidates, and the contacts of the last step, with the wall
  /// items that start at their particles), and gives each share the wall items that start in its
  /// region.
  void plan_work();
  /// The lowest and highest particle index of each pair item, kept until the next rebuild.
  void refresh_pair_item_reach();
  /// The wall items and their reach, kept until the next rebuild.
  void refresh_wall_items();
  /// Adds a pass on several threads, of pass_s seconds, to thread_waits_.
  void account_waits(double pass_s);
  /// With balance_threads_by_time: the threads' speeds in the last pass, into share_speed_.
  void update_share_speeds();
  /// The pass's grids, from the last pass's largest loads (or the heaviest weight at first).
  void choose_sum_grids();
  /// The pass's largest loads, and whether they outgrew the pass's grids.
  void follow_largest_loads();
  /// Sizes each share's buffer to the particles its items reach.
  void fit_share_buffers();
  /// Splits the sum of the particles into each region's early run and the late zones between them.
  void plan_sums(int threads);
  /// Sums and moves what the thread takes of a late zone (after all shares are done).
  void sum_late_zone(ThenMove then, std::size_t zone, int thread, ThreadState& state);
  /// The groups an item fills, one per interaction: its records, or the thread's scratch.
  Group* item_groups(std::size_t item, ThreadState& state) {
    return records_kept_ ? &groups_[group_index(item, 0)] : state.scratch.data();
  }
  /// The touching pairs of a pair item into its groups. One instantiation per layout of the
  /// neighbour list's histories (the parts it keeps), chosen once per step (gather_pairs_for).
  template <bool Spring, bool Normal>
  void gather_pair_contacts(std::size_t item, ForceShare& share, ThreadState& state);
  using GatherPairs = void (Simulation::*)(std::size_t, ForceShare&, ThreadState&);
  /// The kinematics of the group's contacts from `first` on, and their levers, from their
  /// particles (ContactRef::i, j; integrated_ends as ThreadState::contact_integrated_ends); the
  /// batch holds their histories already.
  void fill_pair_kinematics(Group& group, std::size_t first, const std::uint32_t* integrated_ends) const;
  GatherPairs gather_pairs_for(const NeighbourList& list) const;
  void gather_wall_contacts(std::size_t item, ForceShare& share, ThreadState& state);
  /// Runs the laws on the item's groups, writes the histories back, adds the loads and tallies
  /// the item's totals.
  void evaluate_item(std::size_t item, ForceShare& share, ThreadState& state);
  /// items_by_thread_ and thread_items_start_ from item_thread_ (for_each_contact_group_on_threads).
  void list_items_by_thread(int threads);
  /// The blocks of `block` particles that thread t of `team` takes (for_each_particle_block_on_threads,
  /// the pass's finish stage): those whose first particle lies in a region it moved (shares t,
  /// t + team, ...), or every team-th block when the last pass's regions do not cover the store.
  template <class Part>
  void particle_blocks_of_thread(int t, int team, std::size_t block, Part&& part) const {
    const std::size_t n = particles_.size(), blocks = (n + block - 1) / block;
    const int shares = static_cast<int>(region_start_.size()) - 1;
    if (shares < team || region_start_.back() != n) {
      for (std::size_t b = t; b < blocks; b += team) part(b);
      return;
    }
    for (int s = t; s < shares; s += team)
      for (std::size_t b = (region_start_[s] + block - 1) / block; b * block < region_start_[s + 1]; ++b) part(b);
  }
  /// The contact groups of the items thread t evaluated (list_items_by_thread).
  template <class Part>
  void contact_groups_of_thread(int t, Part&& part) const {
    for (std::size_t k = thread_items_start_[t]; k < thread_items_start_[t + 1]; ++k)
      for (std::size_t g = 0; g < interactions_.size(); ++g) part(group_index(items_by_thread_[k], static_cast<int>(g)));
  }
  void require_contact_records() const;
  /// Adds the forces and torques of a group's evaluated contacts to a share's buffer (or, for
  /// its direct particles, to the store).
  void add_loads(const Group& group, ForceShare& share);
  /// Zeroes the share's direct particles' loads in the store up to particle `last` (exclusive).
  void zero_direct_loads(ForceShare& share, std::size_t last);
  /// Sums the shares of particles [first, last), then moves them.
  void sum_forces(ThenMove then, std::size_t first, std::size_t last, ThreadState& state);
  /// Runs of items, each with its buffer: at least two, so that one thread and two add the same way.
  int force_shares() const { return std::max(2, thread_count()); }
  /// Whether the last force pass's regions (region_start_) are those of force_shares() shares
  /// over the whole store, so that the moves can run on the threads that ran them.
  bool regions_cover_store() const {
    return region_start_.size() == std::size_t(force_shares()) + 1 && region_start_.back() == particles_.size();
  }
  std::size_t group_index(std::size_t item, int interaction) const { return item * interactions_.size() + interaction; }

  SimulationSettings settings_;
  ParticleStore particles_;
  InteractionTable interactions_;
  std::vector<std::unique_ptr<Wall>> walls_;
  std::vector<std::unique_ptr<PrescribedMotion>> motions_;
  std::vector<ContactPassObserver*> contact_observers_;
  std::vector<ContactPassObserver*> finishing_observers_;  ///< this pass's with finishes_in_pass()
  std::unique_ptr<NeighbourList> neighbours_;
  std::vector<Group> groups_;
  std::vector<ForceShare> shares_;
  std::vector<ThreadState> thread_state_;
  std::vector<std::uint32_t> prescribed_;    ///< dense indices of the prescribed particles
  std::uint64_t prescribed_layout_ = ~std::uint64_t{0};
  mutable ContactTotals totals_;
  mutable bool totals_valid_ = false;
  double time_s_ = 0.0, force_time_s_ = 0.0;
  std::uint64_t step_count_ = 0;
  std::size_t rebuilds_since_sort_ = 0;
  std::vector<WorkItem> items_;
  std::size_t pair_items_ = 0;  ///< items_[0, pair_items_) are pair chunks, the rest wall chunks
  std::vector<ContactTotals> item_totals_;   ///< by item, of the last force pass (the next plan's estimate)
  struct IndexRange {
    std::uint32_t first, last;  ///< particles [first, last]
  };
  std::vector<IndexRange> pair_item_reach_;  ///< by pair item, for the list of rebuild pair_item_reach_rebuild_
  std::size_t pair_item_reach_rebuild_ = ~std::size_t{0};
  std::vector<WorkItem> wall_items_;  ///< of the list of rebuild wall_items_rebuild_ (plan_work)
  std::vector<IndexRange> wall_item_reach_;  ///< by wall item: the particles of its candidates
  std::size_t wall_items_rebuild_ = ~std::size_t{0};
  std::vector<std::size_t> item_split_;      ///< share s has items_[item_split_[s], item_split_[s + 1]) ...
  std::vector<std::size_t> wall_item_split_;  ///< ... and the wall items that start in its region here
  std::vector<std::uint32_t> item_thread_;     ///< the thread that evaluated each item in the last pass
  /// The items by that thread, in the order of items_: thread t's are
  /// items_by_thread_[thread_items_start_[t] .. thread_items_start_[t + 1]).
  std::vector<std::uint32_t> items_by_thread_;
  std::vector<std::size_t> thread_items_start_;
  std::vector<std::size_t> region_start_;     ///< share s's region: particles [region_start_[s], region_start_[s + 1])
  std::vector<std::size_t> item_cost_;          ///< of the last plan, by pair item (its candidates, contacts, wall candidates)
  /// With balance_threads_by_time, by share: estimated work per second of the thread that ran
  /// it, averaged over the last steps (mean 1); empty until a pass has run on force_shares() threads.
  std::vector<double> share_speed_;
  std::vector<std::uint32_t> item_first_particle_;  ///< scratch of plan_work
  std::vector<std::size_t> item_early_particles_;   ///< scratch of plan_work: an item's particles in plan_runs_
  struct ParticleRun {
    std::size_t first, last;  ///< particles [first, last)
  };
  std::vector<ParticleRun> early_run_;  ///< by share: the part of its region summed before the barrier
  std::vector<ParticleRun> plan_runs_;  ///< the same with a thread per share, for the next plan_work
  /// Particles [first, last) between two early runs, summed after the barrier by the threads of
  /// the regions below and above (-1: none).
  struct LateZone {
    std::size_t first, last;
    int thread_below, thread_above;
  };
  std::vector<LateZone> late_zones_;
  struct ItemRange {
    std::size_t first, last;  ///< items [first, last)
  };
  /// By cut b (1 .. shares - 1, between shares b - 1 and b): the items either thread may take.
  std::vector<ItemRange> contested_;
  double pass_pool_fraction_ = 0.0;  ///< the contested fraction of this pass (contested_pool_by_time)
  FasterOfTwo pool_choice_{100, 2000};  ///< option 0: the pool, 1: none
  FasterOfTwo thread_choice_{100, 2000};  ///< light steps; option 0: several threads, 1: one
  int step_threads_ = 1;
  std::vector<std::atomic<std::uint64_t>> contested_claims_;  ///< by cut: taken from below | from above << 32
  std::vector<std::atomic<std::uint64_t>> late_claims_;  ///< by late zone: chunks taken from below | from above << 32
  std::size_t work_estimate_ = 0;  ///< the last plan's estimated cost of all pair items (walls included)
  int threads_used_ = 1;
  bool started_ = false;
  bool records_kept_ = true;  ///< whether the last force evaluation kept its contacts in groups_ (true before any)
  bool has_gravity_ = false;
  bool has_torque_ = true;
  bool rebuild_due_ = false;
  ThreadWaits thread_waits_;
  SumGrid force_grid_, torque_grid_;  ///< of the last force pass (add_loads)
  double largest_force_N_ = 0.0, largest_torque_N_m_ = 0.0;  ///< bounds on the last pass's load components
  double largest_radius_m_ = 0.0;  ///< at the last neighbour rebuild
  std::size_t steps_with_inexact_sums_ = 0;
};

}  // namespace dem
