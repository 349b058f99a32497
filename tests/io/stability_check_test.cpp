// The pre-run stability check on scene files: the reference mill runs at its own step, real
// alumina stiffness at that step is refused with the limit, and "auto" steps keep extreme cases
// (E = 3.8e11 Pa, 3000 rpm, a 50 m/s impact) stable with the energy ledger closing.
#include <catch2/catch.hpp>

#include <fmt/format.h>

#include "dem/contact/hertz_impact.h"
#include "dem/core/error.h"
#include "dem/io/scene_run.h"
#include "dem/io/state_csv.h"
#include "io/output_test_support.h"
#include "io/stability_scenes.h"

using namespace dem;
using Catch::Matchers::Contains;
using nlohmann::json;

namespace {
const std::vector<std::string> real_alumina{"materials.alumina.youngs_modulus=3.8e11",
                                            "materials.pot.youngs_modulus=3.8e11"};

std::vector<std::string> with(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

json run(const json& scene_json, const std::string& tag) {
  test::TempDir dir(tag);
  io::Scene scene = io::build_scene(scene_json);
  return io::run_scene(scene, {dir.path(), false});
}

/// A column of the first row of collisions.csv.
std::string first_collision(const std::filesystem::path& path, const std::string& column) {
  std::ifstream in(path);
  std::string header, row;
  std::getline(in, header);
  std::getline(in, row);
  std::stringstream h(header), r(row);
  for (std::string name, value; std::getline(h, name, ',') && std::getline(r, value, ',');)
    if (name == column) return value;
  return "(no column " + column + ")";
}

/// The energy balance of a finished run: the particles' own balance closes to round-off (the
/// ledger matches the scheme exactly); what is left is the scheme's energy error at the contacts.
void check_particle_balance(const json& energy, double scale_J) {
  INFO(energy.dump());
  CHECK(std::abs(energy["particle_balance_error_J"].get<double>()) < 1e-9 * scale_J);
}
}  // namespace

TEST_CASE("Stability check: the reference mill runs at its own step, and summary.json says how close it is",
          "[io][stability]") {
  const io::Scene scene = io::build_scene(test::reference_mill({"time.duration=2e-5", "output.snapshot_interval=0"}));
  const StabilityReport& r = scene.stability.report;
  REQUIRE(r.cases.size() == 3);  // ball-ball, ball-blade, ball-wall (pot, bottom, lid)
  // Speed bound: free fall from the top ball centre (80.85 mm) to the bottom, plus the blade tip
  // at 300 rpm, 40.5 mm from the axis; a ball-ball impact closes at twice that.
  const double tip = 300.0 * 2.0 * M_PI / 60.0 * 0.0405, ball = std::sqrt(2.0 * 9.81 * 0.08085) + tip;
  CHECK(scene.stability.speeds.prescribed_speed_m_per_s == Approx(tip).epsilon(1e-9));
  CHECK(scene.stability.speeds.ball_speed_m_per_s == Approx(ball).epsilon(1e-6));
  const ImpactCaseReport& pair = r.cases[0];
  CHECK(pair.impact.kind == ContactKind::ball_ball);
  CHECK(pair.impact.impact_speed_m_per_s == Approx(2.0 * ball).epsilon(1e-6));
  const Material alumina = scene.simulation->interactions().materials()[0];
  const double m = scene.simulation->particles().mass_kg.back();
  CHECK(pair.estimates.contact_time_s ==
        Approx(hertz_impact(0.5 * m, 0.75e-3, effective_youngs_modulus_Pa(alumina, alumina), 2.0 * ball).duration_s));
  // The study's scheme is stable at its step, at about a third of the limit.
  CHECK(r.stable());
  CHECK(r.ratio() > 0.2);
  CHECK(r.ratio() < 0.5);
  CHECK(scene.stability.refusal.empty());

  test::TempDir dir("stability_mill");
  io::Scene to_run = io::build_scene(test::reference_mill({"time.duration=2e-5", "output.snapshot_interval=0"}));
  const json summary = io::run_scene(to_run, {dir.path(), false});
  const json& s = summary["stability"];
  CHECK(s["time_step_rule"] == "given");
  CHECK(s["dt_over_limit"].get<double>() == Approx(r.ratio()).epsilon(1e-12));
  CHECK(s["governing_case"] == "ball_ball alumina-alumina");
  CHECK(s["guards"]["max_speed_m_per_s"].get<double>() == Approx(10.0 * 2.0 * ball).epsilon(1e-6));
  CHECK(s["cases"].size() == 3);
  CHECK(s["cases"][0]["dt_over_contact_time"].get<double>() ==
        Approx(2e-6 / pair.estimates.contact_time_s).epsilon(1e-12));
}

TEST_CASE("Stability check: real alumina stiffness at the study's step is refused with the limit and the fix",
          "[io][stability]") {
  const json stiff = test::reference_mill(real_alumina);
  const io::Scene reported = io::build_scene(stiff, io::StabilityPolicy::report);
  const double limit = reported.stability.report.limit_s;
  CHECK(limit < 1e-6);  // omega_max grows as E^(2/5): 190^(2/5) = 8.2 times the study's
  CHECK(reported.stability.report.ratio() > 2.0);
  const std::string e = test::build_error(stiff);
  CHECK_THAT(e, Contains("time.dt = 2e-06 s is above the stability limit " + fmt::format("{:.4g}", limit) + " s"));
  CHECK_THAT(e, Contains("\"dt\": \"auto\""));
  CHECK_THAT(e, Contains(fmt::format("a dt <= {:.4g} s", limit)));
  CHECK_THAT(e, Contains("\"accept_unstable_dt\": true"));

  // Accepted anyway, it explodes: the guards stop it with the balls, the time and the step.
  test::TempDir dir("stability_stiff");
  io::Scene scene =
      io::build_scene(test::small_mill(with(real_alumina, {"stability.accept_unstable_dt=true", "time.duration=0.002"})));
  CHECK_THAT(scene.stability.warnings.front(), Contains("accepted: stability.accept_unstable_dt"));
  try {
    io::run_scene(scene, {dir.path(), false});
    FAIL("the run was not stopped");
  } catch (const SimulationError& error) {
    CHECK_THAT(error.what(), Contains("at t = "));
    CHECK_THAT(error.what(), Contains(" (step "));
    CHECK_THAT(error.what(), Contains("id "));  // the pair, or the fastest balls
  }
  CHECK(std::filesystem::exists(dir / "final_state.csv"));
}

TEST_CASE("Stability check: real alumina stiffness with an auto step runs and stays stable", "[io][stability]") {
  io::Scene scene = io::build_scene(test::small_mill(with(real_alumina, {"time.dt=\"auto\"", "time.duration=0.001"})));
  const StabilityReport& r = scene.stability.report;
  CHECK(scene.stability.auto_time_step);
  // The step is the safety factor times the limit (the limit re-measured at that step agrees
  // within the bisection's 2%).
  CHECK(r.ratio() == Approx(auto_time_step_safety_factor).epsilon(0.03));
  test::TempDir dir("stability_auto");
  const json summary = io::run_scene(scene, {dir.path(), false});
  CHECK(summary["run"]["completed"] == true);
  CHECK(summary["stability"]["time_step_rule"] == "auto");
  const json& energy = summary["energy"];
  check_particle_balance(energy, energy["stirrer_work_J"].get<double>());
  // Forward Euler's first-order energy error at the contacts: 3% of the stirrer's work at this
  // step (docs/stability.md); an unstable run is stopped long before it reaches 50%.
  CHECK(energy["relative_closure_error"].get<double>() < 0.15);
}

TEST_CASE("Stability check: the stirrer at 3000 rpm is stable at the auto step, and the ledger closes at first order",
          "[io][stability]") {
  const json fast = test::small_mill({"stirrer.rpm=3000", "time.dt=\"auto\""});
  io::Scene probe = io::build_scene(fast);
  const double dt = probe.simulation->settings().time_step_s;
  CHECK(dt < 2e-6);  // the blade tip at 12.7 m/s needs a finer step than the study's
  const json at_auto = run(fast, "stability_3000");
  json halved_scene = fast;
  halved_scene["time"]["dt"] = 0.5 * dt;
  const json halved = run(halved_scene, "stability_3000_half");
  for (const json* s : {&at_auto, &halved}) {
    CHECK((*s)["run"]["completed"] == true);
    check_particle_balance((*s)["energy"], (*s)["energy"]["stirrer_work_J"].get<double>());
  }
  const double closure = at_auto["energy"]["relative_closure_error"], closure_half = halved["energy"]["relative_closure_error"];
  INFO("relative closure at dt " << closure << ", at dt/2 " << closure_half);
  CHECK(closure < 0.15);
  CHECK(closure_half < 0.8 * closure);  // first order, through the noise of a chaotic charge
}

TEST_CASE("Stability check: a 50 m/s head-on impact at the auto step", "[io][stability]") {
  const std::vector<std::string> fast_pair{"time.dt=\"auto\"", "time.duration=2e-4", "particles.0.velocity=[25, 0, 0]",
                                           "particles.1.velocity=[-25, 0, 0]"};
  const double m = 3600.0 * 4.0 / 3.0 * M_PI * std::pow(1.5e-3, 3);
  const double energy_J = 0.25 * m * 50.0 * 50.0;  // m*/2 v^2 with m* = m/2

  SECTION("elastic Hertz under velocity Verlet: Johnson's overlap, the speeds exchanged, the ledger at O(dt^2)") {
    json s = test::ball_pair(with(fast_pair, {"time.integrator=velocity_verlet"}));
    s["interactions"][0] = json::parse(R"({"between": ["alumina", "alumina"], "normal": "hertz"})");
    test::TempDir dir("stability_50_elastic");
    io::Scene scene = io::build_scene(s);
    const json summary = io::run_scene(scene, {dir.path(), false});
    const auto state = read_state_csv(dir / "final_state.csv");
    CHECK(state[0].velocity_m_per_s.x() == Approx(-25.0).epsilon(1e-3));
    const double e_star = 2e9 / (2.0 * (1.0 - 0.25 * 0.25));
    const double overlap = std::stod(first_collision(dir / "collisions.csv", "max_overlap"));
    CHECK(overlap == Approx(hertz_impact(0.5 * m, 0.75e-3, e_star, 50.0).max_overlap_m).epsilon(0.01));
    CHECK(overlap / 1.5e-3 < 0.3);  // 22% of the radius: inside the guard
    CHECK(std::abs(summary["energy"]["closure_error_J"].get<double>()) < 1e-3 * energy_J);
  }

  SECTION("the study's law under forward Euler: stable, its ledger error first order in dt") {
    const json s = test::ball_pair(fast_pair);
    io::Scene probe = io::build_scene(s);
    const double dt = probe.simulation->settings().time_step_s;
    json halved_scene = s;
    halved_scene["time"]["dt"] = 0.5 * dt;
    const json at_auto = run(s, "stability_50_study"), halved = run(halved_scene, "stability_50_study_half");
    CHECK(at_auto["run"]["completed"] == true);
    const double closure = at_auto["energy"]["closure_error_J"], closure_half = halved["energy"]["closure_error_J"];
    INFO("closure at dt " << closure << " J, at dt/2 " << closure_half << " J, impact energy " << energy_J << " J");
    CHECK(closure < 0.3 * energy_J);
    CHECK(closure_half / closure > 0.3);  // first order: 0.5 (measured 0.38); second order would be 0.25
    CHECK(closure_half / closure < 0.7);
    check_particle_balance(at_auto["energy"], energy_J);
  }
}
