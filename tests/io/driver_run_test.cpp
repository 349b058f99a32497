// `dem run` end to end: scene files through the driver give the unit tests' physics, the mill's
// outputs are complete, and a run never loses a ball silently.
#include <catch2/catch.hpp>

#include <cmath>
#include <map>

#include "dem/contact/hertz_impact.h"
#include "dem/core/error.h"
#include "dem/io/csv_table.h"
#include "dem/io/scene.h"
#include "dem/io/scene_run.h"
#include "dem/io/state_csv.h"
#include "io/output_test_support.h"

using namespace dem;
using nlohmann::json;

namespace {
constexpr double ball_radius = 1.5e-3, impact_speed = 2.0;

/// Two equal alumina balls meeting head-on at 2 m/s, no gravity, written as a scene file.
json head_on_scene() {
  return json::parse(R"({
    "time": {"dt": 5e-8, "duration": 6e-5, "integrator": "velocity_verlet"},
    "materials": {"alumina": {"density": 3600, "youngs_modulus": 2e9, "poisson_ratio": 0.25}},
    "interactions": [{"between": ["alumina", "alumina"], "normal": "hertz"}],
    "particles": [{"id": 0, "material": "alumina", "radius": 0.0015, "position": [-0.0015001, 0, 0], "velocity": [1, 0, 0]},
                  {"id": 1, "material": "alumina", "radius": 0.0015, "position": [0.0015001, 0, 0], "velocity": [-1, 0, 0]}],
    "output": {"collisions": true}})");
}

/// collisions.csv rows as column name -> text.
std::vector<std::map<std::string, std::string>> read_collisions(const std::filesystem::path& path) {
  auto split = [](const std::string& line) {
    std::vector<std::string> out;
    std::stringstream in(line);
    for (std::string field; std::getline(in, field, ',');) out.push_back(field);
    return out;
  };
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  const auto header = split(line);
  std::vector<std::map<std::string, std::string>> rows;
  while (std::getline(in, line)) {
    const auto fields = split(line);
    REQUIRE(fields.size() == header.size());
    std::map<std::string, std::string> row;
    for (std::size_t k = 0; k < fields.size(); ++k) row[header[k]] = fields[k];
    rows.push_back(row);
  }
  return rows;
}

io::Scene mill(const std::vector<std::string>& overrides) {
  json s = io::read_json_file(DEM_SOURCE_DIR "/examples/stirred_mill.json");
  for (const auto& o : overrides) io::apply_override(s, o);
  return io::build_scene(s);
}
}  // namespace

TEST_CASE("dem run: a head-on Hertz impact from a scene file matches the closed form", "[io][run]") {
  test::TempDir dir("run_hertz");
  io::Scene scene = io::build_scene(head_on_scene());
  const Material m = scene.simulation->interactions().materials()[0];
  const double mass = scene.simulation->particles().mass_kg[0];
  const HertzImpact ref = hertz_impact(0.5 * mass, 0.5 * ball_radius, effective_youngs_modulus_Pa(m, m), impact_speed);
  REQUIRE(5e-8 < ref.duration_s / 200);  // the unit test's resolution
  const json summary = io::run_scene(scene, {dir.path(), false});
  // The scene sets no skin: the summary names the default the list was built with, 0.4 radii.
  CHECK(summary["run"]["neighbour_skin_m"].get<double>() == Approx(0.4 * ball_radius).epsilon(1e-12));

  const auto events = read_collisions(dir / "collisions.csv");
  REQUIRE(events.size() == 1);
  const auto& e = events[0];
  CHECK(e.at("i") == "0");
  CHECK(e.at("j") == "1");
  CHECK(e.at("kind") == "ball_ball");
  CHECK(std::stod(e.at("max_overlap")) == Approx(ref.max_overlap_m).epsilon(5e-3));
  CHECK(std::stod(e.at("max_normal_force")) == Approx(ref.max_force_N).epsilon(5e-3));
  CHECK(std::stod(e.at("t_end")) - std::stod(e.at("t_start")) == Approx(ref.duration_s).epsilon(5e-3));
  CHECK(std::stod(e.at("normal_impact_speed")) == Approx(impact_speed).epsilon(1e-3));
  // Elastic: the balls leave with their approach speeds exchanged.
  const auto state = read_state_csv(dir / "final_state.csv");
  REQUIRE(state.size() == 2);
  CHECK(state[0].velocity_m_per_s.x() == Approx(-1.0).epsilon(1e-4));
  CHECK(state[1].velocity_m_per_s.x() == Approx(1.0).epsilon(1e-4));
}

TEST_CASE("dem run: restitution from a scene file is the requested one", "[io][run]") {
  for (double e : {0.3, 0.8}) {
    test::TempDir dir("run_restitution");
    json s = head_on_scene();
    s["interactions"][0]["restitution"] = e;
    s["time"]["duration"] = 8e-5;  // a damped Hertz contact lasts longer than an elastic one
    io::Scene scene = io::build_scene(s);
    io::run_scene(scene, {dir.path(), false});
    const auto state = read_state_csv(dir / "final_state.csv");
    const double rebound = state[1].velocity_m_per_s.x() - state[0].velocity_m_per_s.x();
    CHECK(rebound / impact_speed == Approx(e).epsilon(1e-2));
  }
}

TEST_CASE("dem run: the mill's short run writes every output", "[io][run][mill]") {
  test::TempDir dir("run_mill");
  io::Scene scene = mill({"time.duration=0.004", "output.snapshot_interval=0.002", "output.collisions=true"});
  const json summary = io::run_scene(scene, {dir.path(), false});

  CHECK(summary["run"]["steps"] == 2000);
  CHECK(summary["run"]["completed"] == true);
  CHECK(summary["run"]["neighbour_skin_m"] == 0.0006);  // the scene's neighbour.skin
  CHECK(summary["run"]["threads"] == scene.simulation->threads_used());
  CHECK(summary["run"]["threads"] >= 1);
  CHECK(summary["run"]["threads"] <= scene.simulation->thread_count());
  CHECK(summary["run"]["force_pass_on_threads_s"] == scene.simulation->thread_waits().force_pass_s);
  // The step loop's time is part of the run's, which adds the final state and the summary; the
  // force passes run within it.
  CHECK(summary["run"]["loop_wall_time_s"].get<double>() > 0.0);
  CHECK(summary["run"]["loop_wall_time_s"].get<double>() < summary["run"]["wall_time_s"].get<double>());
  CHECK(summary["run"]["force_pass_on_threads_s"].get<double>() <= summary["run"]["loop_wall_time_s"].get<double>());
  CHECK(summary["run"]["barrier_wait_s"].size() == scene.simulation->thread_waits().barrier_wait_s.size());
  // Each pass on several threads ran with the pool or without it; those on one thread are not counted.
  const std::uint64_t pooled = summary["run"]["force_passes_with_pool"], unpooled = summary["run"]["force_passes_without_pool"];
  CHECK(pooled == scene.simulation->thread_waits().passes_with_pool);
  CHECK(unpooled == scene.simulation->thread_waits().passes_without_pool);
  CHECK(summary["run"]["light_steps_on_one_thread"] == scene.simulation->thread_waits().light_steps_on_one_thread);
  CHECK(summary["run"]["light_steps_on_several_threads"] == scene.simulation->thread_waits().light_steps_on_several);
  CHECK(pooled + unpooled <= 2000);
  CHECK((pooled + unpooled > 0) == (summary["run"]["force_pass_on_threads_s"].get<double>() > 0.0));
  // The reference case's loads fit their grids from the first pass on (exact force sums), at a
  // unit far below any force of the run (the weight of a ball is 5.5e-4 N).
  CHECK(summary["run"]["steps_with_inexact_force_sums"] == 0);
  // Heap bytes per ball: the simulation's own, and the observers', which hold at least the
  // ledger's 52 B kick term for every contact of the last pass.
  const double balls = double(scene.simulation->particles().size());
  const ContactTotals& last_pass = scene.simulation->contact_totals();
  CHECK(summary["run"]["memory_bytes_per_ball"]["simulation"] == double(scene.simulation->memory_bytes()) / balls);
  CHECK(summary["run"]["memory_bytes_per_ball"]["observers"].get<double>() * balls >=
        52.0 * double(last_pass.pair_contacts + last_pass.wall_contacts));
  CHECK(last_pass.pair_contacts > 500);  // the falling charge, 4 ms in
  CHECK(summary["run"]["force_sum_unit_N"] == scene.simulation->force_sum_grid().unit());
  CHECK(summary["run"]["force_sum_unit_N"] > 0.0);
  CHECK(summary["run"]["force_sum_unit_N"] < 1e-9);
  CHECK(summary["scene"]["stirrer"]["rpm"] == 300);
  CHECK(summary["stirrer"]["blades"].size() == 4);
  // The blades push the falling charge: the drive supplies power, and the window mean is the
  // mean of the per-blade means.
  const double power = summary["stirrer"]["mean_power_W"];
  CHECK(power > 0.0);
  double per_blade = 0.0;
  for (const auto& b : summary["stirrer"]["blades"]) per_blade += b["mean_power_W"].get<double>();
  CHECK(per_blade == Approx(power).epsilon(1e-12));
  CHECK(summary["contacts"]["samples"].get<int>() > 0);
  // Every blade contact of a sample lands in one radial bin of the blade profile, once.
  const double blade_contacts = summary["contacts"]["mean_ball_blade"];
  double in_profile = 0.0;
  for (const auto& bin : summary["contacts"]["blade_normal_force_by_radius"]) in_profile += bin["contacts_per_sample"].get<double>();
  CHECK(blade_contacts > 10.0);
  CHECK(in_profile == Approx(blade_contacts).epsilon(1e-12));
  CHECK(summary["energy"]["stirrer_work_J"].get<double>() > 0.0);

  const CsvData ts = read_csv(dir / "timeseries.csv");
  REQUIRE(ts.rows.size() == 4);  // output.timeseries_interval = 1 ms
  const auto t = ts.column("time_s");
  CHECK(t.back() == Approx(0.004).epsilon(1e-9));
  // Power is the drive torque times the angular speed, row by row.
  const auto torque = ts.column("torque_N_m"), p = ts.column("power_W");
  for (std::size_t k = 0; k < t.size(); ++k) CHECK(p[k] == Approx(torque[k] * 300 * 2 * M_PI / 60).epsilon(1e-9).margin(1e-12));

  const auto state = read_state_csv(dir / "final_state.csv");
  CHECK(state.size() == 16736);
  CHECK(test::file_text(dir / "final_state.csv").rfind("id,x,y,z,vx,vy,vz,wx,wy,wz\n", 0) == 0);
  CHECK(test::file_text(dir / "collisions.csv").rfind("i,j,t_start,t_end,max_overlap,max_normal_force", 0) == 0);
  CHECK(std::filesystem::exists(dir / "particles.pvd"));
  CHECK(std::filesystem::exists(dir / "particles" / "particles_000002.vtp"));
}

TEST_CASE("dem run: without the energy ledger and the time-step estimate, the rest of the outputs is unchanged",
          "[io][run][mill]") {
  // Those two read every step's contacts; without them the driver keeps the contact records only
  // on the steps the statistics sample and the guards check, and the run must not notice.
  test::TempDir full_dir("run_mill_full"), light_dir("run_mill_light");
  const std::vector<std::string> common{"time.duration=0.002", "output.snapshot_interval=0",
                                        "output.statistics_every_steps=7", "stability.check_every_steps=30"};
  io::Scene full = mill(common);
  std::vector<std::string> off = common;
  off.push_back("output.energy_balance=false");
  off.push_back("output.timestep_error=false");
  io::Scene light = mill(off);
  const json a = io::run_scene(full, {full_dir.path(), false});
  const json b = io::run_scene(light, {light_dir.path(), false});

  CHECK(a.contains("energy"));
  CHECK(a.contains("timestep_error"));
  CHECK_FALSE(b.contains("energy"));
  CHECK_FALSE(b.contains("timestep_error"));
  CHECK(b["scene"]["output"]["energy_balance"] == false);
  bool warned = false;
  for (const auto& w : b["warnings"]) warned = warned || w.get<std::string>().find("output.energy_balance") != std::string::npos;
  CHECK(warned);
  REQUIRE(a["contacts"]["samples"].get<int>() > 10);
  CHECK(b["contacts"] == a["contacts"]);
  CHECK(b["stirrer"] == a["stirrer"]);
  CHECK(b["velocity_by_blade_layer"] == a["velocity_by_blade_layer"]);
  CHECK(test::file_text(light_dir / "final_state.csv") == test::file_text(full_dir / "final_state.csv"));

  const CsvData ta = read_csv(full_dir / "timeseries.csv"), tb = read_csv(light_dir / "timeseries.csv");
  CHECK(ta.column("stirrer_work_J").size() == ta.rows.size());
  CHECK_THROWS_AS(tb.column("stirrer_work_J"), InputError);
  REQUIRE(tb.rows.size() == ta.rows.size());
  CHECK(tb.column("power_W") == ta.column("power_W"));
  CHECK(tb.column("pair_contacts") == ta.column("pair_contacts"));
}

TEST_CASE("dem run: no ball is lost or outside the pot after 0.05 s at 900 rpm", "[io][run][mill][slow]") {
  test::TempDir dir("run_900");
  io::Scene scene = mill({"stirrer.rpm=900", "time.duration=0.05", "output.snapshot_interval=0"});
  const json summary = io::run_scene(scene, {dir.path(), false});
  CHECK(summary["run"]["completed"] == true);
  const auto state = read_state_csv(dir / "final_state.csv");
  REQUIRE(state.size() == 16736);
  double max_radius = 0.0, min_z = 1.0, max_z = 0.0;
  for (const StateRow& r : state) {
    max_radius = std::max(max_radius, std::hypot(r.position_m.x(), r.position_m.y()));
    min_z = std::min(min_z, r.position_m.z());
    max_z = std::max(max_z, r.position_m.z());
  }
  // Centres stay inside the pot (a ball may press into a wall by a small overlap only).
  CHECK(max_radius < 0.051 - 0.9 * ball_radius);
  CHECK(min_z > 0.9 * ball_radius);
  CHECK(max_z < 0.135 - 0.9 * ball_radius);
}

TEST_CASE("dem run: a ball outside the domain stops the run with its id and keeps the state", "[io][run]") {
  test::TempDir dir("run_lost");
  json s = head_on_scene();
  s["particles"].push_back(json::parse(R"({"id": 7, "material": "alumina", "radius": 0.0015,
                                          "position": [0, 0.01, 0.01], "velocity": [0, 0, -1]})"));
  s["walls"] = json::parse(R"([{"name": "floor", "type": "plane", "point": [0, 0, -0.002], "normal": [0, 0, 1],
                                "material": "alumina"}])");
  io::Scene scene = io::build_scene(s);
  // Ball 7 is moved far below the floor after the scene was checked, as if it had tunnelled.
  ParticleStore& p = scene.simulation->particles();
  p.position_m[p.index_of(7)] = Vec3(0, 0.01, -1.0);
  try {
    io::run_scene(scene, {dir.path(), false});
    FAIL("the run did not stop");
  } catch (const SimulationError& e) {
    const std::string what = e.what();
    CHECK_THAT(what, Catch::Matchers::Contains("particle id 7 left the domain through wall floor"));
    CHECK_THAT(what, Catch::Matchers::Contains("position ["));
  }
  const json summary = json::parse(test::file_text(dir / "summary.json"));
  CHECK(summary["run"]["completed"] == false);
  CHECK_THAT(summary["error"].get<std::string>(), Catch::Matchers::Contains("particle id 7"));
  CHECK(read_state_csv(dir / "final_state.csv").size() == 3);
}

TEST_CASE("dem run: a thread that waited a fifth of the force passes is warned about", "[io][run]") {
  using Catch::Matchers::Contains;
  const Simulation::ThreadWaits uneven{10.0, {0.1, 3.0}};
  const auto warning = io::thread_wait_warning(uneven, false);
  REQUIRE(warning);
  CHECK_THAT(*warning, Contains("thread 1 waited 30% of the force passes (3 of 10 s)"));
  CHECK_THAT(*warning, Contains("threads.balance_by_time = true"));
  CHECK_FALSE(io::thread_wait_warning(Simulation::ThreadWaits{10.0, {0.1, 1.9}}, false));  // 19%
  CHECK_FALSE(io::thread_wait_warning(uneven, true));  // already split by measured speed
  CHECK_FALSE(io::thread_wait_warning(Simulation::ThreadWaits{}, false));  // one thread: no passes on several
}
