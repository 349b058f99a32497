// The stability check through the driver: `dem check` and `dem run` on refused and accepted
// scenes, a run the guards stop keeps its last state, and a fast ball is stopped by a thin blade
// at the auto step (where a step the check refuses lets it through).
#include <catch2/catch.hpp>

#include <sys/wait.h>

#include "dem/core/error.h"
#include "dem/io/scene_run.h"
#include "dem/io/state_csv.h"
#include "io/output_test_support.h"
#include "io/stability_scenes.h"

using namespace dem;
using Catch::Matchers::Contains;
using nlohmann::json;

namespace {
/// One blade of 5 balls along x at rest (z = 5 mm), and a ball 5 mm in front of its junction
/// x = 1.5 mm flying at it at 50 m/s.
json thin_blade(const std::vector<std::string>& overrides) {
  json s = test::ball_pair({"time.duration=4e-4", "particles.0.position=[0.0015, -0.005, 0.005]",
                            "particles.0.velocity=[0, 50, 0]", "output.collisions=false"});
  s["particles"].erase(1);
  s["stirrer"] = json::parse(R"({"material": "alumina", "ball_radius": 0.0015, "rpm": 0, "axis_point": [0, 0, 0],
                                 "blades": [{"centre_height": 0.005, "balls_along": 5, "rows": 1}]})");
  for (const auto& o : overrides) io::apply_override(s, o);
  return s;
}

std::string write_scene(const test::TempDir& dir, const json& scene) {
  const auto path = dir / "scene.json";
  std::ofstream(path) << scene.dump(2);
  return path.string();
}
}  // namespace

TEST_CASE("dem check prints the limits and the verdict, and dem run refuses what it refuses", "[io][stability][app]") {
  if (std::string(DEM_APP).empty()) return;  // the app is not built
  test::TempDir dir("stability_app");
  const std::string app = DEM_APP;
  const auto [ok, ok_status] = test::run_command(app + " check " DEM_SOURCE_DIR "/examples/stirred_mill.json");
  CHECK(WEXITSTATUS(ok_status) == 0);
  CHECK_THAT(ok, Contains("ball_ball alumina-alumina: impact at 5.06 m/s"));
  CHECK_THAT(ok, Contains("Hertz/linear contact time"));
  CHECK_THAT(ok, Contains("Rayleigh time"));
  CHECK_THAT(ok, Contains("measured stability limit"));
  CHECK_THAT(ok, Contains("dem run accepts this scene"));
  // Under the first line, the neighbour skin: the scene's, or the default it leaves to the run.
  CHECK_THAT(ok, Contains("dt = 2e-06 s\nneighbour skin 0.0006 m (neighbour.skin)\nspeed bounds"));
  const std::string default_skin = write_scene(
      dir, test::ball_pair({"particles.0.radius=0.0025", "particles.1.radius=0.0025", "particles.0.position=[-0.003, 0, 0.005]",
                            "particles.1.position=[0.003, 0, 0.005]"}));
  const auto [pair, pair_status] = test::run_command(app + " check " + default_skin);
  CHECK(WEXITSTATUS(pair_status) == 0);
  CHECK_THAT(pair, Contains("neighbour skin 0.001 m (the default: 0.4 x the largest radius the cells hold)"));

  const std::string stiff = " --set materials.alumina.youngs_modulus=3.8e11 --set materials.pot.youngs_modulus=3.8e11";
  const auto [refused, refused_status] = test::run_command(app + " check " DEM_SOURCE_DIR "/examples/stirred_mill.json" + stiff);
  CHECK(WEXITSTATUS(refused_status) == 2);
  CHECK_THAT(refused, Contains("dem run refuses this scene: time.dt = 2e-06 s is above the stability limit"));
  const auto [as_json, json_status] =
      test::run_command(app + " check --json " DEM_SOURCE_DIR "/examples/stirred_mill.json" + stiff);
  CHECK(WEXITSTATUS(json_status) == 2);
  CHECK(json::parse(as_json)["dt_over_limit"].get<double>() > 1.0);
  const auto [run, run_status] = test::run_command(app + " run " DEM_SOURCE_DIR "/examples/stirred_mill.json --quiet --out " +
                                                   (dir / "out").string() + stiff + " 2>&1");
  CHECK(WEXITSTATUS(run_status) == 2);
  CHECK_THAT(run, Contains("dem: error: time.dt = 2e-06 s is above the stability limit"));
  CHECK_FALSE(std::filesystem::exists(dir / "out" / "summary.json"));  // refused before any work
}

TEST_CASE("A run the energy guard stops names the ball, the time and the step, and keeps the last state",
          "[io][stability][guard]") {
  // Undamped Hertz bouncing on a floor under forward Euler at ~10 steps per contact: every bounce
  // returns about twice its energy. Accepted against the check's advice, the guard stops it.
  json s = test::ball_pair({"time.dt=5e-6", "time.duration=0.2", "gravity=[0, 0, -9.81]",
                            "particles.1.position=[0.01, 0, 0.005]", "stability.accept_unstable_dt=true",
                            "output.collisions=false"});
  s["interactions"][0] = json::parse(R"({"between": ["alumina", "alumina"], "normal": "hertz"})");
  s["walls"] = json::parse(R"([{"name": "floor", "type": "plane", "point": [0, 0, 0.0025], "normal": [0, 0, 1],
                                "material": "alumina"}])");
  test::TempDir dir("stability_guard");
  io::Scene scene = io::build_scene(s);
  CHECK_FALSE(scene.stability.report.stable());
  try {
    io::run_scene(scene, {dir.path(), false});
    FAIL("the run was not stopped");
  } catch (const SimulationError& e) {
    CHECK_THAT(e.what(), Contains("energy grew with no input at t = "));
    CHECK_THAT(e.what(), Contains("fastest balls: id "));
  }
  const json summary = json::parse(test::file_text(dir / "summary.json"));
  CHECK(summary["run"]["completed"] == false);
  CHECK_THAT(summary["error"].get<std::string>(), Contains("energy grew"));
  CHECK(summary["stability"]["dt_over_limit"].get<double>() > 1.0);
  CHECK(read_state_csv(dir / "final_state.csv").size() == 2);
}

TEST_CASE("A 50 m/s ball is stopped by a thin blade at the auto step, and a refused step lets it through",
          "[io][stability][tunnelling]") {
  {
    test::TempDir dir("stability_blade");
    io::Scene scene = io::build_scene(thin_blade({"time.dt=\"auto\""}));
    const json summary = io::run_scene(scene, {dir.path(), false});
    CHECK(summary["run"]["completed"] == true);
    const auto state = read_state_csv(dir / "final_state.csv");
    REQUIRE(state.size() == 1);
    CHECK(state[0].position_m.y() < -0.003);    // still in front of the blade (3 mm: R + R)
    CHECK(state[0].velocity_m_per_s.y() < 0.0);  // and on its way back
  }
  // 10 mm per step jumps over the 6 mm in which the ball and the blade touch.
  const json coarse = thin_blade({"time.dt=2e-4"});
  CHECK_THAT(test::build_error(coarse), Contains("passes through its partner within a step"));
  test::TempDir dir("stability_blade_coarse");
  io::Scene scene = io::build_scene(coarse, io::StabilityPolicy::report);
  io::run_scene(scene, {dir.path(), false});
  CHECK(read_state_csv(dir / "final_state.csv")[0].position_m.y() > 0.003);  // through it, untouched
}
