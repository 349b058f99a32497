#include "dem/io/scene_run.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <optional>

#include <fmt/format.h>

#include "dem/accounting/blade_torques.h"
#include "dem/accounting/collision_log.h"
#include "dem/accounting/contact_statistics.h"
#include "dem/accounting/energy_ledger.h"
#include "dem/accounting/layer_velocity_profile.h"
#include "dem/accounting/timestep_error_estimate.h"
#include "dem/core/error.h"
#include "dem/io/csv_table.h"
#include "dem/io/progress_line.h"
#include "dem/io/state_csv.h"
#include "dem/io/vtk_snapshots.h"
#include "dem/simulation/run_guards.h"

namespace dem::io {

using nlohmann::json;

namespace {

json balance_json(const EnergyBalance& b) {
  return {{"start_time_s", b.start_time_s},
          {"end_time_s", b.end_time_s},
          {"stirrer_work_J", b.stirrer_work_J},
          {"gravity_work_J", b.gravity_work_J},
          {"translational_kinetic_change_J", b.translational_kinetic_change_J},
          {"rotational_kinetic_change_J", b.rotational_kinetic_change_J},
          {"elastic_change_J", b.elastic_change_J},
          {"normal_damping_J", b.normal_damping_J},
          {"tangential_damping_J", b.tangential_damping_J},
          {"friction_J", b.friction_J},
          {"contact_work_J", b.contact_work_J},
          {"closure_error_J", b.closure_error_J()},
          {"relative_closure_error", b.relative_closure_error()},
          {"particle_balance_error_J", b.particle_balance_error_J()},
          {"contact_balance_error_J", b.contact_balance_error_J()}};
}

json impact_json(const std::optional<ImpactResponse>& r) {
  if (!r) return nullptr;
  return {{"max_normal_force_N", r->max_normal_force_N},
          {"contact_duration_s", r->contact_duration_s},
          {"restitution", r->restitution}};
}

/// The run's own time-step error estimate (timestep_error_estimate.h, docs/accuracy.md).
json timestep_error_json(const TimestepErrorReport& r) {
  const FastestImpact& f = r.impact;
  return {{"fastest_impact",
           {{"kind", to_string(f.kind)},
            {"time_s", f.time_s},
            {"approach_speed_m_per_s", f.approach_speed_m_per_s},
            {"effective_mass_kg", f.effective_mass_kg},
            {"effective_radius_m", f.effective_radius_m},
            {"contact_time_s", f.contact_time_s}}},
          {"steps_per_contact", r.steps_per_contact},
          {"isolated_impact",
           {{"at_run_step", impact_json(r.at_run_step)},
            {"converged", impact_json(r.converged)},
            {"max_force_relative_error", r.max_force_relative_error()},
            {"contact_duration_relative_error", r.contact_duration_relative_error()},
            {"restitution_error", r.restitution_error()}}}};
}

json histogram_json(const Histogram& h) {
  return {{"edges", h.edges()}, {"counts", h.counts()}, {"underflow", h.underflow()}, {"overflow", h.overflow()}};
}

/// Bin edges halfway between the distinct distances of the blade balls from the axis.
std::vector<double> blade_radius_edges(const Scene& scene, const StirrerAxis& axis) {
  const ParticleStore& p = scene.simulation->particles();
  std::vector<double> r;
  for (const RotatingBody* b : scene.blades)
    for (ParticleId id : b->ball_ids()) r.push_back(axis.radial_distance_m(p.position_m[p.index_of(id)]));
  std::sort(r.begin(), r.end());
  r.erase(std::unique(r.begin(), r.end(), [](double a, double b) { return std::abs(a - b) < 1e-9; }), r.end());
  if (r.size() < 2) return {};
  std::vector<double> edges{std::max(0.0, r[0] - 0.5 * (r[1] - r[0]))};
  for (std::size_t k = 0; k + 1 < r.size(); ++k) edges.push_back(0.5 * (r[k] + r[k + 1]));
  edges.push_back(r.back() + 0.5 * (r.back() - r[r.size() - 2]));
  return edges;
}

/// Layers along the axis: one per blade, bounded halfway between blade centre heights.
std::vector<double> blade_layer_edges(const Scene& scene, const StirrerAxis& axis) {
  const ParticleStore& p = scene.simulation->particles();
  std::vector<double> h;
  for (const RotatingBody* b : scene.blades) {
    double sum = 0.0;
    for (ParticleId id : b->ball_ids()) sum += axis.axial_coordinate_m(p.position_m[p.index_of(id)]);
    h.push_back(sum / b->ball_ids().size());
  }
  std::sort(h.begin(), h.end());
  if (h.size() < 2) return {};
  std::vector<double> edges{std::max(0.0, h[0] - 0.5 * (h[1] - h[0]))};
  for (std::size_t k = 0; k + 1 < h.size(); ++k) edges.push_back(0.5 * (h[k] + h[k + 1]));
  edges.push_back(h.back() + 0.5 * (h.back() - h[h.size() - 2]));
  return edges;
}

class CollisionWriter {
 public:
  CollisionWriter(const std::filesystem::path& path, const Simulation& sim) : out_(path), sim_(sim) {
    if (!out_) throw InputError("cannot write '" + path.string() + "'");
    out_ << "i,j,t_start,t_end,max_overlap,max_normal_force,normal_impact_speed,tangential_impact_speed,"
            "dissipated_energy,kind,complete\n";
  }
  void write(const std::vector<CollisionEvent>& events) {
    for (const CollisionEvent& e : events) {
      const std::string partner = e.wall >= 0 ? sim_.walls()[e.wall]->name() : std::to_string(e.particle_b);
      out_ << fmt::format("{},{},{},{},{},{},{},{},{},{},{}\n", e.particle_a, partner, e.start_time_s, e.end_time_s,
                          e.max_overlap_m, e.max_normal_force_N, e.normal_impact_speed_m_per_s,
                          e.tangential_impact_speed_m_per_s, e.dissipated_J, to_string(e.kind), e.complete ? 1 : 0);
    }
    out_.flush();
  }

 private:
  std::ofstream out_;
  const Simulation& sim_;
};

}  // namespace

std::optional<std::string> thread_wait_warning(const Simulation::ThreadWaits& waits, bool balance_threads_by_time) {
  // On this project's machine the split by estimate lost 12-31% of the passes so when its cores
  // ran at different speeds, and 39-44% while the reference charge fell from its lattice; the
  // split by speed 4-7% (performance-history.md, "Twelfth session").
  if (balance_threads_by_time || waits.barrier_wait_s.empty() || !(waits.force_pass_s > 0.0)) return {};
  const auto longest = std::max_element(waits.barrier_wait_s.begin(), waits.barrier_wait_s.end());
  const double share = *longest / waits.force_pass_s;
  if (share < 0.2) return {};
  return fmt::format(
      "thread {} waited {:.0f}% of the force passes ({:.3g} of {:.3g} s) for the slowest thread: the cores ran at "
      "different speeds, or the split's estimate is off; threads.balance_by_time = true splits by measured speed "
      "(with the same results, bitwise)",
      longest - waits.barrier_wait_s.begin(), 100.0 * share, *longest, waits.force_pass_s);
}

json run_scene(Scene& scene, const RunOptions& options) {
  Simulation& sim = *scene.simulation;
  const ParticleStore& p = sim.particles();
  const OutputSettings& out = scene.output;
  const auto& dir = options.output_directory;
  const std::uint64_t total_steps = scene.steps();  // throws before the output directory is made
  std::filesystem::create_directories(dir);

  const double dt = sim.settings().time_step_s;
  const std::size_t blades = scene.blades.size();
  const StirrerAxis axis = blades ? StirrerAxis::of(*scene.blades.front()) : StirrerAxis{};

  std::vector<std::string> columns{"time_s", "torque_N_m", "power_W"};
  for (std::size_t b = 0; b < blades; ++b) columns.push_back(fmt::format("power_blade{}_W", b));
  for (const char* c : {"kinetic_energy_J", "elastic_energy_J", "pair_contacts", "wall_contacts"}) columns.push_back(c);
  if (out.energy_balance)
    for (const char* c : {"stirrer_work_J", "gravity_work_J", "normal_damping_J", "tangential_damping_J", "friction_J",
                          "closure_error_J"})
      columns.push_back(c);
  CsvTable timeseries(dir / "timeseries.csv", columns);

  EnergyLedger ledger;
  TimestepErrorEstimate timestep_error;
  std::optional<ScopedContactObserver> ledger_in_pass, timestep_error_in_pass;
  if (out.energy_balance) ledger_in_pass.emplace(sim, ledger);
  if (out.timestep_error) timestep_error_in_pass.emplace(sim, timestep_error);
  const SampleSchedule statistics_schedule{static_cast<std::uint64_t>(out.statistics_every_steps),
                                           out.statistics_start_s};
  ContactStatisticsSettings stats_settings;
  stats_settings.schedule = statistics_schedule;
  stats_settings.axis = axis;
  stats_settings.blade_radius_edges_m = blade_radius_edges(scene, axis);
  ContactStatistics statistics(stats_settings);
  std::optional<LayerVelocityProfile> layers;
  if (const auto edges = blade_layer_edges(scene, axis); !edges.empty())
    layers.emplace(LayerVelocitySettings{statistics_schedule, axis, edges});
  std::optional<CollisionLog> collisions;
  std::optional<CollisionWriter> collision_writer;
  if (out.collisions) {
    collisions.emplace();
    collision_writer.emplace(dir / "collisions.csv", sim);
  }
  std::optional<VtkSnapshotSeries> snapshots;
  if (out.snapshot_interval_s > 0.0) {
    snapshots.emplace(dir);
    snapshots->write(p, sim.time_s());
  }

  // Torque and power: per step, averaged over each time-series row and over the statistics window.
  BladeTorques blade_torque_sums(scene.blades);
  std::vector<double> row_power(blades, 0.0), window_power(blades, 0.0), window_torque(blades, 0.0);
  double row_torque = 0.0;
  std::uint64_t row_steps = 0, window_steps = 0;
  double next_row_s = out.timeseries_interval_s, next_snapshot_s = out.snapshot_interval_s;
  json warnings = json::array();
  for (const std::string& w : scene.stability.warnings) warnings.push_back(w);
  RunGuards guards(scene.stability.settings.guards, sim.step_count() + total_steps);  // counted as step_count()
  if (!out.energy_balance)
    warnings.push_back("output.energy_balance = false: no energy ledger, and the run guards do not check for energy "
                       "that appears with no input");
  // The ledger, the time-step error estimate, the statistics and the guards read the contacts in
  // the force pass; only the collision log reads records, of every step. Without it the steps
  // keep none and run as the bare step does (docs/performance.md).
  const ScopedContactObserver statistics_in_pass(sim, statistics), guards_in_pass(sim, guards);
  sim.set_keep_contact_records(out.collisions);

  ProgressLine progress(scene.duration_s);
  using Clock = std::chrono::steady_clock;
  const auto wall_start = Clock::now();
  // The end of the step loop (the steps, their observers, the time-series rows and snapshots):
  // the run less the final state and summary written after it, as LIGGGHTS' "Loop time" is.
  std::optional<Clock::time_point> loop_end;
  auto summary = [&](const std::string& error) {
    const auto now = Clock::now();
    const double wall_s = std::chrono::duration<double>(now - wall_start).count();
    const double loop_s = std::chrono::duration<double>(loop_end.value_or(now) - wall_start).count();
    json s;
    s["scene"] = scene.resolved;
    s["run"] = {{"steps", sim.step_count()},
                {"simulated_time_s", sim.time_s()},
                {"wall_time_s", wall_s},
                {"loop_wall_time_s", loop_s},
                {"particles", p.size()},
                {"integrated_particles", p.integrated_count()},
                {"particle_steps_per_s", wall_s > 0 ? p.size() * double(sim.step_count()) / wall_s : 0.0},
                {"neighbour_rebuilds", sim.neighbours().rebuild_count()},
                {"neighbour_skin_m", sim.neighbour_skin_m()},  // the scene's, or the default picked
                {"threads", sim.threads_used()},
                {"memory_bytes_per_ball",
                 {{"simulation", double(sim.memory_bytes()) / double(p.size())},
                  {"observers", double(ledger.memory_bytes() + timestep_error.memory_bytes() + statistics.memory_bytes() +
                                       guards.memory_bytes() + blade_torque_sums.memory_bytes()) /
                                    double(p.size())}}},
                {"force_pass_on_threads_s", sim.thread_waits().force_pass_s},
                {"barrier_wait_s", sim.thread_waits().barrier_wait_s},
                {"force_passes_with_pool", sim.thread_waits().passes_with_pool},
                {"force_passes_without_pool", sim.thread_waits().passes_without_pool},
                {"light_steps_on_one_thread", sim.thread_waits().light_steps_on_one_thread},
                {"light_steps_on_several_threads", sim.thread_waits().light_steps_on_several},
                {"force_sum_unit_N", sim.force_sum_grid().unit()},
                {"steps_with_inexact_force_sums", sim.steps_with_inexact_sums()},
                {"completed", error.empty()}};
    if (!error.empty()) s["error"] = error;
    if (blades) {
      json per_blade = json::array();
      double torque = 0.0, power = 0.0;
      for (std::size_t b = 0; b < blades; ++b) {
        const double n = window_steps ? double(window_steps) : 1.0;
        per_blade.push_back({{"name", scene.blades[b]->name()},
                             {"mean_torque_N_m", window_torque[b] / n},
                             {"mean_power_W", window_power[b] / n}});
        torque += window_torque[b] / n;
        power += window_power[b] / n;
      }
      s["stirrer"] = {{"name", scene.stirrer_name},
                      {"window_s", {out.statistics_start_s, sim.time_s()}},
                      {"window_steps", window_steps},
                      {"mean_torque_N_m", torque},
                      {"mean_power_W", power},
                      {"blades", per_blade}};
    }
    const ContactCounts& c = statistics.counts();
    const double samples = statistics.samples() ? double(statistics.samples()) : 1.0;
    s["contacts"] = {{"samples", statistics.samples()},
                     {"mean_ball_ball", c.ball_ball / samples},
                     {"mean_ball_blade", c.ball_blade / samples},
                     {"mean_ball_wall", c.ball_wall / samples},
                     {"contacts_per_ball", statistics.mean_contacts_per_ball()},
                     {"mean_normal_force_N", statistics.mean_normal_force_N()},
                     {"mean_tangential_force_N", statistics.mean_tangential_force_N()},
                     {"ratio_of_mean_forces", statistics.mean_normal_force_N() > 0
                                                  ? statistics.mean_tangential_force_N() / statistics.mean_normal_force_N()
                                                  : 0.0},
                     {"mean_force_ratio", statistics.mean_force_ratio()},
                     {"normal_force_histogram_N", histogram_json(statistics.normal_force())},
                     {"tangential_force_histogram_N", histogram_json(statistics.tangential_force())},
                     {"force_ratio_histogram", histogram_json(statistics.force_ratio())}};
    if (const auto& blade = statistics.blade_normal_force()) {
      json bins = json::array();
      for (std::size_t b = 0; b < blade->bins(); ++b)
        bins.push_back({{"radius_from_m", blade->edges()[b]},
                        {"radius_to_m", blade->edges()[b + 1]},
                        {"mean_normal_force_N", blade->mean(b)},
                        {"contacts_per_sample", blade->counts()[b] / samples}});
      s["contacts"]["blade_normal_force_by_radius"] = bins;
    }
    if (layers) {
      json rows = json::array();
      for (std::size_t l = 0; l < layers->layers(); ++l) {
        const LayerVelocity v = layers->layer(l);
        rows.push_back({{"height_from_m", layers->settings().layer_edges_m[l]},
                        {"height_to_m", layers->settings().layer_edges_m[l + 1]},
                        {"ball_samples", v.ball_samples},
                        {"mean_circumferential_m_per_s", v.mean_m_per_s.circumferential},
                        {"mean_radial_m_per_s", v.mean_m_per_s.radial},
                        {"mean_vertical_m_per_s", v.mean_m_per_s.axial},
                        {"rms_circumferential_m_per_s", v.rms_m_per_s.circumferential},
                        {"rms_radial_m_per_s", v.rms_m_per_s.radial},
                        {"rms_vertical_m_per_s", v.rms_m_per_s.axial}});
      }
      s["velocity_by_blade_layer"] = rows;
    }
    if (ledger.started()) s["energy"] = balance_json(ledger.total());
    if (const auto r = timestep_error.report(sim)) s["timestep_error"] = timestep_error_json(*r);
    s["stability"] = scene.stability.to_json();
    s["warnings"] = warnings;
    std::ofstream(dir / "summary.json") << s.dump(2) << "\n";
    return s;
  };
  // What a run leaves behind, whether it ended or a run guard stopped it: the last state and the
  // contact events still open.
  auto finish_outputs = [&] {
    loop_end = Clock::now();
    progress.finish(sim.time_s(), sim.step_count());
    if (out.final_state) write_state_csv(dir / "final_state.csv", p, true);
    if (collisions) {
      collisions->finish();
      collision_writer->write(collisions->take_finished());
    }
  };

  try {
    for (std::uint64_t step = 1; step <= total_steps; ++step) {
      sim.step();
      if (out.energy_balance) ledger.observe(sim);
      guards.check(sim, ledger, step == total_steps);
      statistics.observe(sim);
      if (out.timestep_error) timestep_error.observe(sim);
      if (layers) layers->observe(sim);
      if (collisions) {
        collisions->observe(sim);
        collision_writer->write(collisions->take_finished());
      }
      const std::vector<double>& blade_torques = blade_torque_sums.measure(sim);
      for (std::size_t b = 0; b < blades; ++b) {
        // Drive torque: what the motor supplies, minus the torque of the contact forces on the
        // blade (BladeTorques, on the step's threads); and its power, drive_power_W() without a
        // second sum over the blade's balls.
        const RotatingBody& blade = *scene.blades[b];
        const double torque = -blade_torques[b];
        const double power = blade.schedule().angular_speed_rad_per_s(sim.force_time_s()) * torque;
        row_torque += torque;
        row_power[b] += power;
        if (sim.time_s() >= out.statistics_start_s) {
          window_torque[b] += torque;
          window_power[b] += power;
        }
      }
      ++row_steps;
      if (blades && sim.time_s() >= out.statistics_start_s) ++window_steps;

      const double t = sim.time_s();
      if (t >= next_row_s - 0.5 * dt || step == total_steps) {
        const ContactTotals& totals = sim.contact_totals();
        const EnergyBalance e = ledger.total();
        std::vector<double> row{t, row_torque / row_steps};
        double power = 0.0;
        for (double pw : row_power) power += pw / row_steps;
        row.push_back(power);
        for (double pw : row_power) row.push_back(pw / row_steps);
        for (double v : {sim.kinetic_energy_J(), totals.elastic_energy_J, double(totals.pair_contacts),
                         double(totals.wall_contacts)})
          row.push_back(v);
        if (out.energy_balance)
          for (double v : {e.stirrer_work_J, e.gravity_work_J, e.normal_damping_J, e.tangential_damping_J, e.friction_J,
                           e.closure_error_J()})
            row.push_back(v);
        timeseries.append(row);
        row_torque = 0.0;
        std::fill(row_power.begin(), row_power.end(), 0.0);
        row_steps = 0;
        next_row_s += out.timeseries_interval_s;
      }
      if (snapshots && t >= next_snapshot_s - 0.5 * dt) {
        snapshots->write(p, t);
        next_snapshot_s += out.snapshot_interval_s;
      }
      if (options.show_progress) progress.update(t, sim.step_count());
    }
  } catch (const SimulationError& e) {
    finish_outputs();
    summary(e.what());
    throw;
  }
  finish_outputs();
  if (statistics.samples() == 0) warnings.push_back("no contact statistics sampled: output.statistics_start is after the end");
  if (const auto w = thread_wait_warning(sim.thread_waits(), sim.settings().balance_threads_by_time)) warnings.push_back(*w);
  return summary("");
}

}  // namespace dem::io
