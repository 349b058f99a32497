// The bundled stirred-mill example is the reference case of shared/reference/stirred-mill-case.md.
#include <catch2/catch.hpp>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "dem/core/error.h"
#include "dem/io/scene.h"
#include "dem/neighbour/pair_search.h"

using namespace dem;

namespace {
io::Scene mill() { return io::build_scene(io::read_json_file(DEM_SOURCE_DIR "/examples/stirred_mill.json")); }

/// The message build_scene throws for the mill example with `assignment` (and `also`) applied.
std::string mill_error_after(const std::string& assignment, const std::string& also = "") {
  nlohmann::json scene = io::read_json_file(DEM_SOURCE_DIR "/examples/stirred_mill.json");
  io::apply_override(scene, assignment);
  if (!also.empty()) io::apply_override(scene, also);
  try {
    io::build_scene(scene, io::StabilityPolicy::report);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}
}  // namespace

TEST_CASE("Mill example: a stirrer ball that starts across a wall is refused and named before any check", "[io][mill]") {
  using Catch::Matchers::Contains;
  // Blade 0's first ball is centred at x = -39 mm, z = 9 mm, 12 mm inside the pot of radius 51 mm.
  CHECK_THAT(mill_error_after("stirrer.ball_radius=1.0015"),
             Contains("stirrer.ball_radius = 1.0015: ball 0 of stirrer.blades[0], centred at (-0.039, 0, 0.009) m, "
                      "reaches 0.9895 m across wall 'pot' at the start"));
  // 40 balls along: the arm reaches 19.5 x 3 mm = 58.5 mm from the axis, 7.5 mm beyond the pot.
  CHECK_THAT(mill_error_after("stirrer.blades.2.balls_along=40"),
             Contains("ball 0 of stirrer.blades[2], centred at (-0.0585, 0, 0.045) m, reaches 0.009 m across wall 'pot'"));
  // The lowest row 3 mm below a centre at 4 mm: 1.5 mm above the bottom, 0.5 mm across it.
  CHECK_THAT(mill_error_after("stirrer.blades.0.centre_height=0.004"),
             Contains("ball 0 of stirrer.blades[0], centred at (-0.039, 0, 0.001) m, reaches 0.0005 m across wall 'bottom'"));
  // Touching a wall is allowed: the lowest row's balls then rest on the bottom.
  CHECK(mill_error_after("stirrer.blades.0.centre_height=0.0045") == "(no error)");
}

TEST_CASE("Mill example: a stirrer that turns a blade across a wall is refused, naming the turn", "[io][mill]") {
  using Catch::Matchers::Contains;
  // The axis 12.7 mm off the pot's, at 45 degrees: at the start the arms' ends lie 48.8 mm from
  // the pot's axis (their balls reach 50.3 mm, inside its 51 mm), but an arm pointing away from
  // the pot's axis reaches 12.7 + 39 + 1.5 = 53.2 mm. Blade 0's end at x > 0 turns past the line
  // where it crosses (1.5 mm inside: cos(45 deg - turn) > 0.773) at a turn of 5.6 degrees.
  const std::string turned = mill_error_after("stirrer.axis_point=[0.009, 0.009, 0]");
  CHECK_THAT(turned, Contains("stirrer.blades[0]: ball 26, centred at (0.048, 0.009, 0.009) m at the start, reaches"));
  CHECK_THAT(turned, Contains("across wall 'pot' when the stirrer has turned 5."));
  CHECK_THAT(turned, Contains("degrees about stirrer.axis_point = (0.009, 0.009, 0); a blade must turn inside the walls"));
  // Turning clockwise, blade 1's end at y > 0 (ball 26 again, its lowest row at 27 mm) is the
  // first to cross, at the same turn.
  const std::string clockwise = mill_error_after("stirrer.axis_point=[0.009, 0.009, 0]", "stirrer.rpm=-300");
  CHECK_THAT(clockwise, Contains("stirrer.blades[1]: ball 26, centred at (0.009, 0.048, 0.027) m at the start"));
  CHECK_THAT(clockwise, Contains("across wall 'pot' when the stirrer has turned 5."));
  // At rest only the start counts, and there every ball is inside.
  CHECK(mill_error_after("stirrer.axis_point=[0.009, 0.009, 0]", "stirrer.rpm=0") == "(no error)");
  // 10 mm off the axis along x, every arm's balls stay inside at every angle (at most 50.5 mm).
  CHECK(mill_error_after("stirrer.axis_point=[0.01, 0, 0]") == "(no error)");
}

TEST_CASE("Mill example: a lattice whose balls would overlap their neighbours is refused and named", "[io][mill]") {
  using Catch::Matchers::Contains;
  CHECK_THAT(mill_error_after("generators.0.radius=5.0015"),
             Contains("generators[0].radius = 5.0015: is more than half the pitch (0.0033 m): each ball would overlap "
                      "its lattice neighbours"));
  CHECK_THAT(mill_error_after("generators.0.radius=0.0017"), Contains("generators[0].radius = 0.0017: is more than half"));
  // Half the pitch: neighbours touch, which is allowed.
  CHECK(mill_error_after("generators.0.radius=0.00165") == "(no error)");
}

TEST_CASE("Mill example: the case's blades, charge and contact law", "[io][mill]") {
  io::Scene scene = mill();
  const ParticleStore& p = scene.simulation->particles();
  REQUIRE(p.size() == 16736 + 4 * 81);
  CHECK(p.integrated_count() == 16736);
  REQUIRE(scene.blades.size() == 4);
  // Blade ball centres: s = (i - 13) 3 mm, tips at 39 mm + 1.5 mm = 40.5 mm, rows z_c -3, 0, +3 mm.
  double max_radius = 0.0, min_z = 1.0, max_z = 0.0;
  for (std::size_t k = 0; k < p.size(); ++k) {
    if (p.motion[k] != Motion::prescribed) continue;
    max_radius = std::max(max_radius, std::hypot(p.position_m[k].x(), p.position_m[k].y()));
    min_z = std::min(min_z, p.position_m[k].z());
    max_z = std::max(max_z, p.position_m[k].z());
  }
  CHECK(max_radius + 1.5e-3 == Approx(40.5e-3).epsilon(1e-12));
  CHECK(min_z == Approx(9e-3).epsilon(1e-12));
  CHECK(max_z == Approx(69e-3).epsilon(1e-12));
  // Charge: 25 layers, the top one at 80.85 mm; no ball touches another, a blade or a wall.
  double top = 0.0;
  for (std::size_t k = 0; k < p.size(); ++k)
    if (p.motion[k] == Motion::integrated) top = std::max(top, p.position_m[k].z());
  CHECK(top == Approx(80.85e-3).epsilon(1e-9));
  std::vector<IndexPair> touching;
  find_pairs_brute_force(p, 0.0, touching);
  CHECK(touching.empty());
  CHECK(scene.simulation->settings().time_step_s == 2e-6);
  CHECK(scene.simulation->settings().integrator == Integrator::forward_euler);
  CHECK(scene.duration_s == 0.2);
  CHECK(scene.blades[0]->schedule().speed_rpm == 300);
}

TEST_CASE("Mill example: the charge equals the shared LIGGGHTS generator's, site by site", "[io][mill]") {
  const std::filesystem::path generator = DEM_SOURCE_DIR "/../shared/bench/liggghts/gen_mill.py";
  if (!std::filesystem::exists(generator) || std::system("python3 -c pass") != 0) {
    WARN("shared/bench/liggghts/gen_mill.py or python3 is not available: comparison not run");
    return;
  }
  const std::filesystem::path data = std::filesystem::temp_directory_path() / "dem_mill_reference.data";
  REQUIRE(std::system(("python3 '" + generator.string() + "' '" + data.string() + "' 2>/dev/null").c_str()) == 0);
  // Atoms section: "id type diameter density x y z", blade balls first, as libdem adds them.
  std::ifstream in(data);
  std::string line;
  while (std::getline(in, line) && line != "Atoms") {}
  std::getline(in, line);
  io::Scene scene = mill();
  const ParticleStore& p = scene.simulation->particles();
  std::size_t k = 0;
  double worst = 0.0;
  long id, type;
  double diameter, density, x, y, z;
  while (in >> id >> type >> diameter >> density >> x >> y >> z) {
    REQUIRE(k < p.size());
    CHECK((type == 2) == (p.motion[k] == Motion::prescribed));
    worst = std::max(worst, (p.position_m[k] - Vec3(x, y, z)).cwiseAbs().maxCoeff());
    ++k;
  }
  CHECK(k == p.size());
  CHECK(worst < 1e-9);  // the data file prints 9 significant digits
  std::filesystem::remove(data);
}
