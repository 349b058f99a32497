// Every `dem run` summary carries the run's own time-step error estimate. On a scene that is a
// single head-on impact, touching half-way through a step, the replayed impact is that impact:
// its restitution at the run's step is the one the run itself ends with, and its converged
// replay is the Hertz closed form.
#include <catch2/catch.hpp>

#include "dem/contact/hertz_impact.h"
#include "dem/io/scene.h"
#include "dem/io/scene_run.h"
#include "dem/io/state_csv.h"
#include "io/output_test_support.h"

using namespace dem;
using nlohmann::json;

TEST_CASE("dem run: the summary's timestep_error replays the run's fastest impact", "[io][run][study]") {
  // 2 m/s head-on, forward Euler at 2e-6 s; the gap 2 um closes half-way through the first step.
  json s = json::parse(R"({
    "time": {"dt": 2e-6, "duration": 1e-4, "integrator": "forward_euler"},
    "materials": {"alumina": {"density": 3600, "youngs_modulus": 2e9, "poisson_ratio": 0.25}},
    "interactions": [{"between": ["alumina", "alumina"], "normal": "hertz"}],
    "particles": [{"id": 0, "material": "alumina", "radius": 0.0015, "position": [-0.001501, 0, 0], "velocity": [1, 0, 0]},
                  {"id": 1, "material": "alumina", "radius": 0.0015, "position": [0.001501, 0, 0], "velocity": [-1, 0, 0]}]})");
  test::TempDir dir("run_estimate");
  io::Scene scene = io::build_scene(s, io::StabilityPolicy::report);
  const double mass = scene.simulation->particles().mass_kg[0];
  const Material m = scene.simulation->interactions().materials()[0];
  const HertzImpact ref = hertz_impact(0.5 * mass, 0.75e-3, effective_youngs_modulus_Pa(m, m), 2.0);
  const json summary = io::run_scene(scene, {dir.path(), false});
  REQUIRE(summary.contains("timestep_error"));
  const json& e = summary["timestep_error"];
  CHECK(e["fastest_impact"]["kind"] == "ball_ball");
  CHECK(e["fastest_impact"]["approach_speed_m_per_s"].get<double>() == Approx(2.0).epsilon(1e-12));
  CHECK(e["fastest_impact"]["contact_time_s"].get<double>() == Approx(ref.duration_s).epsilon(1e-12));
  CHECK(e["steps_per_contact"].get<double>() == Approx(ref.duration_s / 2e-6).epsilon(1e-12));

  const auto state = read_state_csv(dir / "final_state.csv");
  const double e_run = (state[1].velocity_m_per_s.x() - state[0].velocity_m_per_s.x()) / 2.0;
  const json& impact = e["isolated_impact"];
  CHECK(impact["at_run_step"]["restitution"].get<double>() == Approx(e_run).epsilon(1e-9));
  CHECK(e_run > 1.2);  // forward Euler at t_c / 19 creates energy
  CHECK(impact["converged"]["restitution"].get<double>() == Approx(1.0).epsilon(1e-5));
  CHECK(impact["converged"]["max_normal_force_N"].get<double>() == Approx(ref.max_force_N).epsilon(1e-5));
  CHECK(impact["restitution_error"].get<double>() == Approx(e_run - 1.0).epsilon(1e-4));
}
