#include "dem/io/scene_check.h"

#include <fmt/format.h>

#include "dem/core/error.h"

namespace dem::io {

using nlohmann::json;

StabilitySettings read_stability_settings(JsonReader& root) {
  StabilitySettings s;
  JsonReader r(root.raw("stability", json::object()), "stability");
  s.accept_unstable_dt = r.boolean("accept_unstable_dt", false);
  s.initial_overlaps = r.choice("initial_overlaps", {"refuse", "relax"}, "refuse") == "relax"
                           ? InitialOverlapPolicy::relax
                           : InitialOverlapPolicy::refuse;
  s.criteria.energy_tolerance = r.positive("energy_tolerance", s.criteria.energy_tolerance);
  s.criteria.max_overlap_fraction = r.positive("max_overlap_fraction", s.criteria.max_overlap_fraction);
  if (s.criteria.max_overlap_fraction > 1.0) r.fail("max_overlap_fraction", "must be <= 1");
  s.guards.max_overlap_fraction = s.criteria.max_overlap_fraction;
  s.guards.max_energy_growth = r.positive("max_energy_growth", s.guards.max_energy_growth);
  const long long every = r.integer("check_every_steps", static_cast<long long>(s.guards.every_steps));
  if (every < 1) r.fail("check_every_steps", "must be >= 1");
  s.guards.every_steps = static_cast<std::uint64_t>(every);
  r.finish();
  return s;
}

double blade_surface_speed_m_per_s(const std::vector<const RotatingBody*>& blades, const ParticleStore& p) {
  double fastest = 0.0;
  for (const RotatingBody* b : blades) {
    const double omega = std::abs(b->schedule().speed_rpm) * 2.0 * M_PI / 60.0;
    for (ParticleId id : b->ball_ids()) {
      const std::uint32_t k = p.index_of(id);
      const Vec3 offset = p.position_m[k] - b->axis_point_m();
      const double r_axis = (offset - offset.dot(b->axis_direction()) * b->axis_direction()).norm();
      fastest = std::max(fastest, omega * (r_axis + p.radius_m[k]));
    }
  }
  return fastest;
}

double auto_time_step_s(const Simulation& sim, const std::vector<const RotatingBody*>& blades,
                        const StabilitySettings& settings) {
  const SpeedBounds speeds = speed_bounds(sim, blade_surface_speed_m_per_s(blades, sim.particles()));
  const StabilityReport report = check_stability(sim, speeds, settings.criteria);
  if (!std::isfinite(report.limit_s))
    throw InputError("time.dt = \"auto\": nothing in the scene moves (no initial velocity, gravity or stirrer), so "
                     "there is no impact to size the step from; give a number");
  if (!(report.limit_s > 0.0)) {
    const ImpactCaseReport& c = report.cases[report.governing];
    throw InputError(fmt::format(
        "time.dt = \"auto\": no time step is stable for {} at the impact speed bound {:.3g} m/s: even a resolved "
        "impact overlaps by {:.3g} m, more than stability.max_overlap_fraction = {} of the radius",
        c.impact.label(sim.interactions()), c.impact.impact_speed_m_per_s, c.estimates.max_overlap_m,
        settings.criteria.max_overlap_fraction));
  }
  return auto_time_step_safety_factor * report.limit_s;
}

namespace {

constexpr double speed_guard_factor = 10.0;

std::string verdict_of_impact(const ImpactOutcome& o, const StabilityCriteria& criteria) {
  if (!(o.max_overlap_fraction <= criteria.max_overlap_fraction))
    return std::isfinite(o.max_overlap_fraction)
               ? fmt::format("overlaps by {:.3g}% of the radius", 100.0 * o.max_overlap_fraction)
               : "passes through its partner within a step";
  const double gain = std::max(o.normal_energy_ratio, std::isnan(o.tangential_energy_ratio) ? 0.0 : o.tangential_energy_ratio);
  return fmt::format("rebounds with {:.3g} times its energy", gain);
}

json outcome_json(const ImpactOutcome& o) {
  return {{"time_step_s", o.time_step_s},
          {"normal_energy_ratio", o.normal_energy_ratio},
          {"tangential_energy_ratio", o.tangential_energy_ratio},
          {"max_overlap_fraction", o.max_overlap_fraction},
          {"separated", o.separated}};
}

/// A finite number, or null (JSON has no NaN or infinity).
json number(double x) { return std::isfinite(x) ? json(x) : json(nullptr); }

}  // namespace

SceneStability check_scene_stability(Simulation& sim, const std::vector<const RotatingBody*>& blades,
                                     const StabilitySettings& settings, bool auto_time_step) {
  SceneStability s;
  s.settings = settings;
  s.auto_time_step = auto_time_step;
  s.speeds = speed_bounds(sim, blade_surface_speed_m_per_s(blades, sim.particles()));
  // A ball at 10 x the fastest impact the scene can produce (100 x its energy) is an explosion.
  const double fastest = s.speeds.impact_speed_m_per_s(ContactKind::ball_ball);
  if (fastest > 0.0) s.settings.guards.max_speed_m_per_s = speed_guard_factor * fastest;

  s.initial_overlaps = find_deep_overlaps(sim, s.speeds);
  if (!s.initial_overlaps.empty()) {
    if (settings.initial_overlaps == InitialOverlapPolicy::relax) {
      s.relax_sweeps = relax_deep_overlaps(sim, s.speeds);
      s.warnings.push_back(fmt::format("{} deep initial overlaps pushed apart in {} sweeps (stability.initial_overlaps "
                                       "= \"relax\"); the deepest: {}",
                                       s.initial_overlaps.size(), s.relax_sweeps, s.initial_overlaps.front().describe()));
    } else {
      std::string list;
      for (std::size_t k = 0; k < std::min<std::size_t>(3, s.initial_overlaps.size()); ++k)
        list += (k ? "; " : "") + s.initial_overlaps[k].describe();
      s.refusal = fmt::format("{} deep initial overlaps: {}. Fix: place the balls apart, or set \"stability\": "
                              "{{\"initial_overlaps\": \"relax\"}} to push them apart before the run",
                              s.initial_overlaps.size(), list);
    }
  }

  s.report = check_stability(sim, s.speeds, settings.criteria);
  const InteractionTable& table = sim.interactions();
  for (const ImpactCaseReport& c : s.report.cases) s.case_labels.push_back(c.impact.label(table));
  const double dt = s.report.time_step_s;
  const double tol = settings.criteria.energy_tolerance;
  if (!s.report.stable()) {
    const ImpactCaseReport& c = s.report.cases[s.report.governing];
    const std::string why = fmt::format(
        "time.dt = {:.4g} s is above the stability limit {:.4g} s (dt/limit = {:.3g}) of {} at the impact speed "
        "bound {:.3g} m/s: a two-body impact at this dt with {} {}",
        dt, s.report.limit_s, s.report.ratio(), s.case_labels[s.report.governing], c.impact.impact_speed_m_per_s,
        to_string(s.report.integrator), verdict_of_impact(c.at_time_step, settings.criteria));
    if (settings.accept_unstable_dt) {
      s.warnings.push_back(why + " (accepted: stability.accept_unstable_dt)");
    } else {
      const std::string fix = fmt::format(
          ". Fix: \"dt\": \"auto\" ({} x limit = {:.3g} s), or a dt <= {:.4g} s; or \"stability\": "
          "{{\"accept_unstable_dt\": true}} to run anyway. `dem check` lists the limits of every interaction",
          auto_time_step_safety_factor, auto_time_step_safety_factor * s.report.limit_s, s.report.limit_s);
      s.refusal = s.refusal.empty() ? why + fix : s.refusal + "; and " + why + fix;
    }
  }
  for (std::size_t k = 0; k < s.report.cases.size(); ++k) {
    const ImpactCaseReport& c = s.report.cases[k];
    const double error = std::abs(c.at_time_step.normal_energy_ratio - c.converged.normal_energy_ratio);
    if (c.at_time_step.stable(settings.criteria) && error > tol)
      s.warnings.push_back(fmt::format(
          "{} at {:.3g} m/s: the rebound energy ratio is {:.3g} at dt = {:.3g} s against {:.3g} at dt -> 0 ({})",
          s.case_labels[k], c.impact.impact_speed_m_per_s, c.at_time_step.normal_energy_ratio, dt,
          c.converged.normal_energy_ratio, to_string(s.report.integrator)));
  }
  return s;
}

json SceneStability::to_json() const {
  json cases = json::array();
  for (std::size_t k = 0; k < report.cases.size(); ++k) {
    const ImpactCaseReport& c = report.cases[k];
    const StabilityEstimates& e = c.estimates;
    const double dt = report.time_step_s;
    cases.push_back({{"case", case_labels[k]},
                     {"interaction", c.impact.interaction},
                     {"kind", to_string(c.impact.kind)},
                     {"impact_speed_m_per_s", c.impact.impact_speed_m_per_s},
                     {"effective_mass_kg", c.impact.effective_mass_kg},
                     {"effective_radius_m", c.impact.effective_radius_m},
                     {"max_overlap_m", number(e.max_overlap_m)},
                     {"max_stiffness_N_per_m", number(e.max_stiffness_N_per_m)},
                     {"damping_ratio", number(e.damping_ratio)},
                     {"contact_time_s", number(e.contact_time_s)},
                     {"rayleigh_time_s", number(e.rayleigh_time_s)},
                     {"oscillator_time_s", number(e.oscillator_time_s)},
                     {"oscillator_limit_s", number(e.oscillator_limit_s)},
                     {"limit_s", number(c.limit_s)},
                     {"dt_over_contact_time", number(dt / e.contact_time_s)},
                     {"dt_over_rayleigh_time", number(dt / e.rayleigh_time_s)},
                     {"dt_over_oscillator_time", number(dt / e.oscillator_time_s)},
                     {"dt_over_oscillator_limit", number(dt / e.oscillator_limit_s)},
                     {"dt_over_limit", number(dt / c.limit_s)},
                     {"at_time_step", outcome_json(c.at_time_step)},
                     {"converged", outcome_json(c.converged)}});
  }
  json overlaps = json::array();
  for (const InitialOverlap& o : initial_overlaps) overlaps.push_back(o.describe());
  return {{"time_step_s", report.time_step_s},
          {"time_step_rule", auto_time_step ? "auto" : "given"},
          {"safety_factor", auto_time_step ? json(auto_time_step_safety_factor) : json(nullptr)},
          {"integrator", to_string(report.integrator)},
          {"limit_s", number(report.limit_s)},
          {"dt_over_limit", number(report.ratio())},
          {"governing_case", report.cases.empty() ? json(nullptr) : json(case_labels[report.governing])},
          {"stable", report.stable()},
          {"accept_unstable_dt", settings.accept_unstable_dt},
          {"speed_bounds", {{"ball_m_per_s", speeds.ball_speed_m_per_s}, {"blade_surface_m_per_s", speeds.prescribed_speed_m_per_s}}},
          {"criteria", {{"energy_tolerance", settings.criteria.energy_tolerance},
                        {"max_overlap_fraction", settings.criteria.max_overlap_fraction}}},
          {"guards", {{"max_overlap_fraction", settings.guards.max_overlap_fraction},
                      {"max_energy_growth", settings.guards.max_energy_growth},
                      {"max_speed_m_per_s", number(settings.guards.max_speed_m_per_s)},
                      {"check_every_steps", settings.guards.every_steps}}},
          {"initial_overlaps", {{"policy", settings.initial_overlaps == InitialOverlapPolicy::relax ? "relax" : "refuse"},
                                {"deep", overlaps},
                                {"relax_sweeps", relax_sweeps}}},
          {"cases", cases},
          {"warnings", warnings},
          {"refusal", refusal.empty() ? json(nullptr) : json(refusal)}};
}

std::string SceneStability::text() const {
  const double dt = report.time_step_s;
  std::string out = fmt::format("{}, dt = {:.4g} s{}\n", to_string(report.integrator), dt,
                                auto_time_step ? fmt::format(" (auto: {} x limit)", auto_time_step_safety_factor) : "");
  out += fmt::format("speed bounds: balls {:.3g} m/s, blade surface {:.3g} m/s\n", speeds.ball_speed_m_per_s,
                     speeds.prescribed_speed_m_per_s);
  auto row = [&](const char* name, double t) {
    return std::isfinite(t) ? fmt::format("    {:<28} {:>10.4g} s   dt/t = {:.3g}\n", name, t, dt / t)
                            : fmt::format("    {:<28} {:>10}\n", name, "-");
  };
  for (std::size_t k = 0; k < report.cases.size(); ++k) {
    const ImpactCaseReport& c = report.cases[k];
    const StabilityEstimates& e = c.estimates;
    out += fmt::format("  {}: impact at {:.3g} m/s, m* = {:.3g} kg, R* = {:.3g} m, zeta = {:.3g}\n", case_labels[k],
                       c.impact.impact_speed_m_per_s, c.impact.effective_mass_kg, c.impact.effective_radius_m,
                       e.damping_ratio);
    out += row("Hertz/linear contact time", e.contact_time_s);
    out += row("Rayleigh time", e.rayleigh_time_s);
    out += row("sqrt(m*/k_max)", e.oscillator_time_s);
    out += row("oscillator stability bound", e.oscillator_limit_s);
    out += row("measured stability limit", c.limit_s);
    const ImpactOutcome& a = c.at_time_step;
    const ImpactOutcome& z = c.converged;
    out += fmt::format("    impact at dt: normal energy ratio {:.3g} ({:.3g} at dt -> 0), tangential {:.3g} ({:.3g}), "
                       "deepest overlap {:.3g}% of the radius\n",
                       a.normal_energy_ratio, z.normal_energy_ratio, a.tangential_energy_ratio,
                       z.tangential_energy_ratio, 100.0 * a.max_overlap_fraction);
  }
  if (!report.cases.empty())
    out += fmt::format("stability limit {:.4g} s ({}), dt/limit = {:.3g}; auto would take {:.4g} s\n", report.limit_s,
                       case_labels[report.governing], report.ratio(),
                       auto_time_step_safety_factor * report.limit_s);
  for (const std::string& w : warnings) out += "warning: " + w + "\n";
  out += refusal.empty() ? "dem run accepts this scene\n" : "dem run refuses this scene: " + refusal + "\n";
  return out;
}

}  // namespace dem::io
