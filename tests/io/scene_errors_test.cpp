// Scene files: a bad value stops the build before any work, with a message naming its JSON path.
#include <catch2/catch.hpp>

#include "dem/core/error.h"
#include "dem/io/scene.h"

using namespace dem;
using nlohmann::json;

namespace {
json two_balls() {
  return json::parse(R"({
    "time": {"dt": 1e-7, "duration": 1e-4, "integrator": "velocity_verlet"},
    "gravity": [0, 0, -9.81],
    "materials": {"alumina": {"density": 3600, "youngs_modulus": 2e9, "poisson_ratio": 0.25}},
    "interactions": [{"between": ["alumina", "alumina"], "normal": "hertz", "tangential": {"ratio": 0.2},
                      "friction": 0.2, "restitution": 0.5}],
    "particles": [{"id": 0, "material": "alumina", "radius": 0.0015, "position": [0, 0, 0.01],
                   "velocity": [0, 0, -1], "angular_velocity": [0, 0, 0]}],
    "walls": [{"name": "floor", "type": "plane", "point": [0, 0, 0], "normal": [0, 0, 1], "material": "alumina"}],
    "output": {"final_state": true, "collisions": true}})");
}

/// The message build_scene throws after `edit` is applied to the valid scene.
std::string error_after(const std::string& assignment) {
  json scene = two_balls();
  io::apply_override(scene, assignment);
  try {
    io::build_scene(scene);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}
}  // namespace

TEST_CASE("The issue's example scene builds as written", "[io][scene]") {
  io::Scene scene = io::build_scene(two_balls());
  REQUIRE(scene.simulation->particles().size() == 1);
  CHECK(scene.simulation->walls().size() == 1);
  CHECK(scene.duration_s == 1e-4);
  CHECK(scene.output.collisions);
  // A particle without an id gets the next free one.
  json with_auto_id = two_balls();
  with_auto_id["particles"].push_back({{"material", "alumina"}, {"radius", 0.0015}, {"position", {0, 0, 0.02}}});
  const io::Scene auto_id = io::build_scene(with_auto_id);
  REQUIRE(auto_id.simulation->particles().size() == 2);
  CHECK(auto_id.simulation->particles().id[1] == 1);
  // Defaults that were used are written into the resolved scene.
  CHECK(scene.resolved["interactions"][0]["law"] == "spring_dashpot");
  CHECK(scene.resolved["interactions"][0]["tangential_dashpot"] == true);
  CHECK(scene.resolved["interactions"][0]["slider"] == "trial_force");
}

TEST_CASE("Unknown keys, wrong types and bad values are named by their JSON path", "[io][scene]") {
  using Catch::Matchers::Contains;
  CHECK_THAT(error_after("interactions.0.frictoin=0.3"), Contains("interactions[0].frictoin: unknown key"));
  CHECK_THAT(error_after("time.dt=\"small\""), Contains("time.dt = \"small\": expected a number"));
  CHECK_THAT(error_after("time.dt=-1e-7"), Contains("time.dt = -1e-07: must be > 0"));
  CHECK_THAT(error_after("time.integrator=\"rk4\""), Contains("time.integrator = \"rk4\": expected one of"));
  CHECK_THAT(error_after("materials.alumina.poisson_ratio=0.7"), Contains("materials.alumina.poisson_ratio = 0.7"));
  CHECK_THAT(error_after("materials.alumina.youngs_modulus=0"), Contains("materials.alumina.youngs_modulus = 0"));
  CHECK_THAT(error_after("materials.alumina.density=-5"), Contains("materials.alumina.density = -5"));
  CHECK_THAT(error_after("particles.0.radius=0"), Contains("particles[0].radius = 0: must be > 0"));
  CHECK_THAT(error_after("particles.0.material=\"steel\""), Contains("particles[0].material = \"steel\""));
  CHECK_THAT(error_after("particles.0.position=[0, 0]"), Contains("particles[0].position = [0,0]: expected an array of 3"));
  CHECK_THAT(error_after("walls.0.type=\"sphere\""), Contains("walls[0].type = \"sphere\""));
  CHECK_THAT(error_after("walls.0.normal=[0, 0, 0]"), Contains("walls[0].normal"));
  CHECK_THAT(error_after("interactions.0.restitution=1.5"), Contains("interactions[0].restitution = 1.5"));
  CHECK_THAT(error_after("interactions.0.normal=\"linear\""), Contains("interactions[0].kn: is required"));
  CHECK_THAT(error_after("interactions.0.law=\"magic\""), Contains("interactions[0].law = \"magic\""));
  CHECK_THAT(error_after("output.snapshots=true"), Contains("output.snapshots: unknown key"));
  CHECK_THAT(error_after("interactions.0.slider=\"spring\""), Contains("interactions[0].slider = \"spring\": expected one of"));
  json frictionless = two_balls();
  io::apply_override(frictionless, "interactions.0.tangential=\"none\"");
  io::apply_override(frictionless, "interactions.0.slider=\"spring_force\"");
  CHECK_THROWS_WITH(io::build_scene(frictionless), Contains("interactions[0].slider = \"spring_force\": needs a tangential spring"));
  CHECK_THAT(error_after("neighbour.sort_every_rebuilds=-1"), Contains("neighbour.sort_every_rebuilds = -1: must be"));
  CHECK_THAT(error_after("neighbour.sort_every_rebuilds=2.5"),
             Contains("neighbour.sort_every_rebuilds = 2.5: expected an integer"));
  CHECK_THAT(error_after("neighbour.skin=0"), Contains("neighbour.skin = 0: must be > 0"));
  CHECK_THAT(error_after("threads.count=-2"), Contains("threads.count = -2: must be an integer from 0"));
  CHECK_THAT(error_after("threads.count=2000"), Contains("threads.count = 2000: must be"));
  CHECK_THAT(error_after("threads.count=1.5"), Contains("threads.count = 1.5: expected an integer"));
  CHECK_THAT(error_after("threads.balance_by_time=1"), Contains("threads.balance_by_time = 1: expected"));
  CHECK_THAT(error_after("threads.contested_pool_by_time=\"yes\""),
             Contains("threads.contested_pool_by_time = \"yes\": expected"));
  CHECK_THAT(error_after("threads.split=\"fast\""), Contains("threads.split: unknown key"));
  CHECK_THAT(error_after("threads.min_work_per_thread=-5"), Contains("threads.min_work_per_thread = -5: must be"));
}

TEST_CASE("A run takes round(duration / dt) steps, and a duration of no step is refused", "[io][scene]") {
  using Catch::Matchers::Contains;
  CHECK(io::build_scene(two_balls()).steps() == 1000);  // 1e-4 s at 1e-7 s
  json scene = two_balls();
  io::apply_override(scene, "time.duration=0.6e-7");
  CHECK(io::build_scene(scene).steps() == 1);
  // Before, `dem run` wrote its first outputs and then crashed reading a neighbour list that no
  // step had built.
  CHECK_THAT(error_after("time.duration=0.4e-7"),
             Contains("time.duration = 4e-08 s: shorter than half a time step (dt = 1e-07 s)"));
}

TEST_CASE("The thread settings reach the simulation, each optional", "[io][scene]") {
  const io::Scene plain = io::build_scene(two_balls());
  CHECK(plain.simulation->settings().threads == SimulationSettings{}.threads);
  CHECK(plain.simulation->settings().balance_threads_by_time == SimulationSettings{}.balance_threads_by_time);
  json scene = two_balls();
  io::apply_override(scene, "threads.count=3");
  const io::Scene three = io::build_scene(scene);
  CHECK(three.simulation->thread_count() == 3);
  CHECK_FALSE(three.simulation->settings().balance_threads_by_time);
  CHECK(three.resolved["threads"]["balance_by_time"] == false);  // the default used, written back
  CHECK(three.simulation->settings().contested_pool_by_time);
  CHECK(three.resolved["threads"]["contested_pool_by_time"] == true);
  CHECK(three.resolved["threads"]["min_work_per_thread"] == SimulationSettings{}.min_work_per_thread);
  io::apply_override(scene, "threads.balance_by_time=true");
  io::apply_override(scene, "threads.contested_pool_by_time=false");
  io::apply_override(scene, "threads.min_work_per_thread=0");
  io::apply_override(scene, "threads.light_threads_by_time=false");
  const io::Scene timed = io::build_scene(scene);
  CHECK(timed.simulation->settings().balance_threads_by_time);
  CHECK_FALSE(timed.simulation->settings().contested_pool_by_time);
  CHECK(timed.simulation->settings().min_work_per_thread == 0);
  CHECK_FALSE(timed.simulation->settings().light_threads_by_time);
  CHECK(three.simulation->settings().light_threads_by_time);
  CHECK(timed.simulation->thread_count() == 3);
}

TEST_CASE("The neighbour settings reach the simulation, each optional", "[io][scene]") {
  json scene = two_balls();
  io::apply_override(scene, "neighbour.sort_every_rebuilds=3");
  const io::Scene sorted = io::build_scene(scene);
  CHECK(sorted.simulation->settings().spatial_sort_every_rebuilds == 3);
  CHECK(sorted.simulation->settings().skin_m == 0.0);  // 0: the simulation picks 0.4 x the largest radius
  io::apply_override(scene, "neighbour.skin=2e-4");
  const io::Scene both = io::build_scene(scene);
  CHECK(both.simulation->settings().skin_m == 2e-4);
  CHECK(both.simulation->settings().spatial_sort_every_rebuilds == 3);
  json skin_only = two_balls();
  io::apply_override(skin_only, "neighbour.skin=2e-4");
  const io::Scene defaulted = io::build_scene(skin_only);
  CHECK(defaulted.simulation->settings().spatial_sort_every_rebuilds == SimulationSettings{}.spatial_sort_every_rebuilds);
  CHECK(defaulted.resolved["neighbour"]["sort_every_rebuilds"] == SimulationSettings{}.spatial_sort_every_rebuilds);
}

TEST_CASE("Overrides change one value by its path, and reject a path they cannot follow", "[io][scene]") {
  json scene = two_balls();
  io::apply_override(scene, "interactions.0.friction=0.3");
  io::apply_override(scene, "time.integrator=forward_euler");  // a bare word is taken as a string
  CHECK(scene["interactions"][0]["friction"] == 0.3);
  CHECK(scene["time"]["integrator"] == "forward_euler");
  CHECK_THROWS_WITH(io::apply_override(scene, "interactions.5.friction=1"), Catch::Matchers::Contains("out of range"));
  CHECK_THROWS_WITH(io::apply_override(scene, "time.dt.x=1"), Catch::Matchers::Contains("not an object"));
  CHECK_THROWS_WITH(io::apply_override(scene, "novalue"), Catch::Matchers::Contains("expected key.path=value"));
}
