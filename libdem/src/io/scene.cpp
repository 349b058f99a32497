#include "dem/io/scene.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numeric>
#include <optional>

#include <fmt/format.h>

#include "dem/contact/contact_law_registry.h"
#include "dem/core/error.h"
#include "dem/geometry/cylinder_wall.h"
#include "dem/geometry/paddle_blade.h"
#include "dem/geometry/plane_wall.h"
#include "dem/io/json_reader.h"
#include "dem/particles/lattice_fill.h"

namespace dem::io {

using nlohmann::json;

json read_json_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError("cannot open scene file '" + path + "'");
  try {
    return json::parse(in);
  } catch (const json::parse_error& e) {
    throw InputError("scene file '" + path + "' is not valid JSON: " + e.what());
  }
}

void apply_override(json& scene, const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError("--set '" + assignment + "': expected key.path=value");
  const std::string path = assignment.substr(0, eq), text = assignment.substr(eq + 1);
  json value;
  try {
    value = json::parse(text);
  } catch (const json::parse_error&) {
    value = text;
  }
  json* node = &scene;
  std::size_t start = 0;
  while (true) {
    const auto dot = path.find('.', start);
    const std::string key = path.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    if (key.empty()) throw InputError("--set '" + assignment + "': empty key in the path");
    json* next;
    if (node->is_array()) {
      std::size_t index = 0;
      try {
        index = std::stoul(key);
      } catch (const std::exception&) {
        throw InputError("--set '" + assignment + "': '" + key + "' is not an index into an array");
      }
      if (index >= node->size()) throw InputError("--set '" + assignment + "': index " + key + " is out of range");
      next = &(*node)[index];
    } else if (node->is_object() || node->is_null()) {
      next = &(*node)[key];
    } else {
      throw InputError("--set '" + assignment + "': '" + key + "' is below a value that is not an object");
    }
    if (dot == std::string::npos) {
      *next = value;
      return;
    }
    node = next;
    start = dot + 1;
  }
}

namespace {

struct Builder {
  Scene scene;
  Simulation* sim = nullptr;
  std::vector<Vec3> prescribed_centres;  // obstacles for generators
  // The stirrer's balls: prescribed_centres[blade_first_ball[b], next blade's) is blade b's.
  double stirrer_ball_radius_m = 0.0;
  Vec3 stirrer_axis_point_m = Vec3::Zero();
  double stirrer_rpm = 0.0;
  std::vector<std::size_t> blade_first_ball;

  int material(JsonReader& r, const std::string& key) {
    const std::string name = r.string(key);
    const int m = sim->interactions().find_material(name);
    if (m < 0) r.fail(key, "names no material of the scene's \"materials\"");
    return m;
  }

  void read_materials(JsonReader& root) {
    JsonReader materials = root.object("materials");
    json& all = root.raw("materials");
    for (auto it = all.begin(); it != all.end(); ++it) {
      JsonReader m = materials.object(it.key());
      Material mat{it.key(), m.number("density"), m.number("youngs_modulus"), m.number("poisson_ratio")};
      m.finish();
      sim->interactions().add_material(mat);
    }
    materials.finish();
    if (sim->interactions().materials().empty()) root.fail("materials", "must define at least one material");
  }

  void read_interaction(json& value, const std::string& path) {
    JsonReader r(value, path);
    json& between = r.raw("between");
    if (!between.is_array() || between.size() != 2 || !between[0].is_string() || !between[1].is_string())
      r.fail("between", "expected two material names");
    int ab[2];
    for (int k = 0; k < 2; ++k) {
      ab[k] = sim->interactions().find_material(between[k].get<std::string>());
      if (ab[k] < 0) r.fail("between", "names a material that is not defined: " + between[k].dump());
    }
    ContactLawSpec spec;
    spec.law = r.string("law", "spring_dashpot");
    if (!ContactLawRegistry::global().contains(spec.law)) {
      std::string known;
      for (const auto& n : ContactLawRegistry::global().names()) known += (known.empty() ? "" : ", ") + n;
      r.fail("law", "is not a registered contact law (known: " + known + ")");
    }
    const std::string normal = r.choice("normal", {"hertz", "linear"}, "hertz");
    spec.normal.model = normal == "linear" ? NormalModel::linear : NormalModel::hertz;
    if (spec.normal.model == NormalModel::linear) spec.normal.stiffness_N_per_m = r.positive("kn");
    spec.normal.incremental = r.boolean("incremental", false);
    if (spec.normal.incremental && spec.normal.model != NormalModel::hertz)
      r.fail("incremental", "only the Hertz law has an incremental form");
    json& tangential = r.raw("tangential", "none");
    if (tangential.is_string()) {
      const std::string t = tangential.get<std::string>();
      if (t == "none") spec.tangential.model = TangentialModel::none;
      else if (t == "mindlin") spec.tangential.model = TangentialModel::mindlin;
      else r.fail("tangential", "expected \"none\", \"mindlin\" or {\"ratio\": r}");
    } else {
      JsonReader t(tangential, r.path_of("tangential"));
      spec.tangential.model = TangentialModel::linear_ratio;
      spec.tangential.stiffness_ratio = t.positive("ratio");
      t.finish();
    }
    if (spec.tangential.model == TangentialModel::none) {
      if (r.has("slider")) r.fail("slider", "needs a tangential spring");
    } else if (r.choice("slider", {"trial_force", "spring_force"}, "trial_force") == "spring_force") {
      spec.tangential.slider = CoulombSlider::spring_force;
    }
    spec.friction_coefficient = r.positive("friction", 0.0, true);
    if (r.has("restitution") && r.has("damping"))
      r.fail("damping", "give either \"restitution\" or \"damping\", not both");
    if (r.has("restitution")) {
      spec.damping.rule = DampingRule::restitution;
      spec.damping.restitution = r.number("restitution");
      if (!(spec.damping.restitution > 0.0 && spec.damping.restitution <= 1.0))
        r.fail("restitution", "must lie in (0, 1]");
    } else if (r.has("damping")) {
      JsonReader d = r.object("damping");
      const std::string rule = d.choice("rule", {"none", "study", "coefficients"});
      if (rule == "study") {
        spec.damping.rule = DampingRule::study;
        spec.damping.study_normal_dashpot_uses_ks = d.boolean("normal_uses_ks", false);
        if (spec.damping.study_normal_dashpot_uses_ks && spec.tangential.model != TangentialModel::linear_ratio)
          d.fail("normal_uses_ks", "needs \"tangential\": {\"ratio\": r}");
      } else if (rule == "coefficients") {
        spec.damping.rule = DampingRule::coefficients;
        spec.damping.normal_coefficient_N_s_per_m = d.positive("normal", true);
        spec.damping.tangential_coefficient_N_s_per_m = d.positive("tangential", 0.0, true);
      }
      d.finish();
    }
    spec.damping.tangential_dashpot = r.boolean("tangential_dashpot", true);
    if (r.has("parameters")) {
      JsonReader p = r.object("parameters");
      json& all = r.raw("parameters");
      for (auto it = all.begin(); it != all.end(); ++it) spec.parameters[it.key()] = p.number(it.key());
      p.finish();
    }
    r.finish();
    try {
      sim->interactions().set(ab[0], ab[1], spec);
    } catch (const InputError& e) {
      throw InputError(path + ": " + e.what());
    }
  }

  void read_particle(json& value, const std::string& path) {
    JsonReader r(value, path);
    ParticleSpec s;
    if (r.has("id")) {
      s.id = r.integer("id");
      if (s.id < 0) r.fail("id", "must be >= 0");
    }
    s.material = material(r, "material");
    s.radius_m = r.positive("radius");
    s.density_kg_per_m3 = sim->interactions().materials()[s.material].density_kg_per_m3;
    s.position_m = r.vector3("position");
    s.velocity_m_per_s = r.vector3("velocity", Vec3::Zero());
    s.angular_velocity_rad_per_s = r.vector3("angular_velocity", Vec3::Zero());
    r.finish();
    if (sim->particles().contains(s.id)) r.fail("id", "is used twice");
    sim->particles().add(s);
  }

  void read_stirrer(JsonReader& root) {
    JsonReader r = root.object("stirrer");
    scene.stirrer_name = r.string("name", "stirrer");
    const int mat = material(r, "material");
    const double radius = r.positive("ball_radius");
    stirrer_ball_radius_m = radius;
    const Vec3 axis_point = r.vector3("axis_point", Vec3::Zero());
    RotationSchedule schedule{r.number("rpm"), r.positive("ramp_time", 0.0, true)};
    stirrer_axis_point_m = axis_point;
    stirrer_rpm = schedule.speed_rpm;
    const double density = sim->interactions().materials()[mat].density_kg_per_m3;
    int b = 0;
    for (auto& [value, path] : r.array("blades")) {
      JsonReader br(*value, path);
      PaddleBlade blade;
      blade.centre_height_m = br.number("centre_height");
      blade.angle_rad = br.number("angle_deg", 0.0) * M_PI / 180.0;
      blade.balls_along = static_cast<int>(br.integer("balls_along", 27));
      blade.rows = static_cast<int>(br.integer("rows", 3));
      blade.pitch_m = br.positive("pitch", 2.0 * radius);
      br.finish();
      blade_first_ball.push_back(prescribed_centres.size());
      std::vector<ParticleId> ids;
      for (const Vec3& c : paddle_ball_centres(blade, axis_point)) {
        ParticleSpec s;
        s.material = mat;
        s.radius_m = radius;
        s.density_kg_per_m3 = density;
        s.position_m = c;
        s.motion = Motion::prescribed;
        ids.push_back(sim->particles().id[sim->particles().add(s)]);
        prescribed_centres.push_back(c);
      }
      auto body = std::make_unique<RotatingBody>(scene.stirrer_name + ".blade" + std::to_string(b++), sim->particles(),
                                                 ids, axis_point, Vec3::UnitZ(), schedule);
      scene.blades.push_back(body.get());
      sim->add_motion(std::move(body));
    }
    r.finish();
  }

  // A blade passes through a wall unhindered (walls push only integrated balls), so a ball that
  // starts across one is a mistake, most often in stirrer.ball_radius, and so is one that turns
  // across one (a stirrer off the pot's axis, an arm too long for it). Checked before the
  // stability check, whose message such a scene would only confuse.
  void check_blades_inside_walls() const {
    const std::size_t n = prescribed_centres.size();
    if (n == 0) return;
    // The turn is sampled so finely that no ball moves more than a tenth of its radius from one
    // angle to the next (at most 3,600 angles); a stirrer at rest only at its start.
    double reach_m = 0.0;
    for (const Vec3& c : prescribed_centres)
      reach_m = std::max(reach_m, (c - stirrer_axis_point_m).head<2>().norm());
    const int angles = stirrer_rpm == 0.0 ? 1
                                          : static_cast<int>(std::clamp(
                                                std::ceil(2.0 * M_PI * reach_m / (0.1 * stirrer_ball_radius_m)), 1.0, 3600.0));
    std::vector<std::uint32_t> balls(n);
    std::iota(balls.begin(), balls.end(), 0u);
    std::vector<Vec3> turned(n);
    std::vector<WallPoint> nearest(n);
    for (int a = 0; a < angles; ++a) {
      const double turn_rad = std::copysign(2.0 * M_PI * a / angles, stirrer_rpm);
      const Eigen::Matrix3d rotation = Eigen::AngleAxisd(turn_rad, Vec3::UnitZ()).toRotationMatrix();
      for (std::size_t k = 0; k < n; ++k)
        turned[k] = stirrer_axis_point_m + rotation * (prescribed_centres[k] - stirrer_axis_point_m);
      for (const auto& wall : sim->walls()) {
        wall->nearest_points(turned, balls, 0.0, nearest);
        for (std::size_t k = 0; k < n; ++k) {
          const double across_m = stirrer_ball_radius_m - nearest[k].distance_m;
          if (!(across_m > 1e-9 * stirrer_ball_radius_m)) continue;  // touching is allowed
          const auto blade =
              std::upper_bound(blade_first_ball.begin(), blade_first_ball.end(), k) - blade_first_ball.begin() - 1;
          const std::size_t ball = k - blade_first_ball[blade];
          const Vec3& c = prescribed_centres[k];
          if (a == 0)
            throw InputError(fmt::format(
                "stirrer.ball_radius = {:g}: ball {} of stirrer.blades[{}], centred at ({:g}, {:g}, {:g}) m, reaches {:g} "
                "m across wall '{}' at the start; a blade must turn inside the walls",
                stirrer_ball_radius_m, ball, blade, c.x(), c.y(), c.z(), across_m, wall->name()));
          const Vec3& o = stirrer_axis_point_m;
          throw InputError(fmt::format(
              "stirrer.blades[{}]: ball {}, centred at ({:g}, {:g}, {:g}) m at the start, reaches {:g} m across wall '{}' "
              "when the stirrer has turned {:.3g} degrees about stirrer.axis_point = ({:g}, {:g}, {:g}); a blade must turn "
              "inside the walls",
              blade, ball, c.x(), c.y(), c.z(), across_m, wall->name(), std::abs(turn_rad) * 180.0 / M_PI, o.x(), o.y(),
              o.z()));
        }
      }
    }
  }

  void read_generator(json& value, const std::string& path) {
    JsonReader r(value, path);
    r.choice("type", {"lattice"});
    const int mat = material(r, "material");
    const double radius = r.positive("radius");
    LatticeFill f;
    f.pitch_m = r.positive("pitch");
    // Wider balls would overlap their lattice neighbours, which the stability check refuses only
    // after listing every pair of its cells, as wide as the largest ball (the fuzzer's radius of
    // 5 m in a bed of 14,000: 351 s and 13 GB).
    if (radius > 0.5 * f.pitch_m)
      r.fail("radius", fmt::format("is more than half the pitch ({:g} m): each ball would overlap its lattice neighbours",
                                   f.pitch_m));
    f.origin_m = r.vector3("origin");
    f.count = static_cast<std::size_t>(r.integer("count"));
    f.obstacle_clearance_m = r.positive("clearance_from_stirrer", 0.0, true);
    JsonReader region = r.object("region");
    const std::string shape = region.choice("type", {"cylinder", "box"});
    if (shape == "cylinder") {
      f.region.shape = LatticeRegion::Shape::cylinder;
      f.region.centre_m = region.vector3("centre", Vec3::Zero());
      f.region.radius_m = region.positive("radius");
      f.region.z_max_m = region.number("z_max");
    } else {
      f.region.shape = LatticeRegion::Shape::box;
      f.region.box_low_m = region.vector3("low");
      f.region.box_high_m = region.vector3("high");
    }
    region.finish();
    const Vec3 velocity = r.vector3("velocity", Vec3::Zero());
    r.finish();
    std::vector<Vec3> sites;
    try {
      sites = fill_lattice(f, prescribed_centres);
    } catch (const InputError& e) {
      throw InputError(path + ": " + e.what());
    }
    const double density = sim->interactions().materials()[mat].density_kg_per_m3;
    for (const Vec3& x : sites) {
      ParticleSpec s;
      s.material = mat;
      s.radius_m = radius;
      s.density_kg_per_m3 = density;
      s.position_m = x;
      s.velocity_m_per_s = velocity;
      sim->particles().add(s);
    }
  }

  void read_wall(json& value, const std::string& path) {
    JsonReader r(value, path);
    const std::string name = r.string("name");
    const std::string type = r.choice("type", {"plane", "cylinder"});
    const int mat = material(r, "material");
    if (type == "plane") {
      const Vec3 point = r.vector3("point"), normal = r.vector3("normal");
      if (!(normal.norm() > 0.0)) r.fail("normal", "must not be the zero vector");
      sim->add_wall(std::make_unique<PlaneWall>(name, mat, point, normal));
    } else {
      const Vec3 axis_point = r.vector3("axis_point", Vec3::Zero());
      const double radius = r.positive("radius");
      sim->add_wall(std::make_unique<CylinderWall>(name, mat, axis_point, radius));
    }
    r.finish();
  }

  void read_output(JsonReader& root) {
    JsonReader r(root.raw("output", json::object()), "output");
    OutputSettings& o = scene.output;
    o.final_state = r.boolean("final_state", true);
    o.collisions = r.boolean("collisions", false);
    o.energy_balance = r.boolean("energy_balance", true);
    o.timestep_error = r.boolean("timestep_error", true);
    o.timeseries_interval_s = r.positive("timeseries_interval", scene.duration_s / 200.0);
    o.snapshot_interval_s = r.positive("snapshot_interval", 0.0, true);
    o.statistics_start_s = r.positive("statistics_start", 0.5 * scene.duration_s, true);
    o.statistics_every_steps = static_cast<int>(r.integer("statistics_every_steps", 10));
    if (o.statistics_every_steps < 1) r.fail("statistics_every_steps", "must be >= 1");
    r.finish();
  }
};

}  // namespace

namespace {

/// The scene as written; `time_step_s` replaces a time.dt of "auto".
Scene build(json input, std::optional<double> time_step_s) {
  Builder b;
  b.scene.resolved = std::move(input);
  JsonReader root(b.scene.resolved, "");

  root.string("description", "");
  JsonReader time = root.object("time");
  SimulationSettings settings;
  if (time.has("dt") && time.raw("dt").is_string()) {
    if (time.raw("dt") != "auto") time.fail("dt", "expected a number > 0 s or \"auto\"");
    b.scene.stability.auto_time_step = true;
    // Before the step is known: the check measures its own impacts and never steps this one.
    settings.time_step_s = time_step_s.value_or(1.0);
  } else {
    settings.time_step_s = time.positive("dt");
  }
  b.scene.duration_s = time.positive("duration");
  const std::string integrator =
      time.choice("integrator", {"forward_euler", "symplectic_euler", "velocity_verlet"}, "velocity_verlet");
  settings.integrator = *integrator_from_string(integrator);
  time.finish();
  settings.gravity_m_per_s2 = root.vector3("gravity", Vec3::Zero());
  if (root.has("neighbour")) {
    JsonReader n = root.object("neighbour");
    if (n.has("skin")) settings.skin_m = n.positive("skin");
    const long long sort_every = n.integer("sort_every_rebuilds", settings.spatial_sort_every_rebuilds);
    if (sort_every < 0 || sort_every > 1'000'000) n.fail("sort_every_rebuilds", "must be an integer from 0 (never) to 1000000");
    settings.spatial_sort_every_rebuilds = static_cast<int>(sort_every);
    n.finish();
  }
  if (root.has("threads")) {
    JsonReader t = root.object("threads");
    const long long count = t.integer("count", settings.threads);
    if (count < 0 || count > 1024) t.fail("count", "must be an integer from 0 (OMP_NUM_THREADS, else all cores) to 1024");
    settings.threads = static_cast<int>(count);
    settings.balance_threads_by_time = t.boolean("balance_by_time", settings.balance_threads_by_time);
    settings.contested_pool_by_time = t.boolean("contested_pool_by_time", settings.contested_pool_by_time);
    const long long min_work = t.integer("min_work_per_thread", static_cast<long long>(settings.min_work_per_thread));
    if (min_work < 0) t.fail("min_work_per_thread", "must be an integer >= 0 (0: every thread at every size)");
    settings.min_work_per_thread = static_cast<std::size_t>(min_work);
    settings.light_threads_by_time = t.boolean("light_threads_by_time", settings.light_threads_by_time);
    t.finish();
  }
  b.scene.simulation = std::make_unique<Simulation>(settings);
  b.sim = b.scene.simulation.get();

  b.read_materials(root);
  for (auto& [value, path] : root.array("interactions")) b.read_interaction(*value, path);
  if (root.has("particles"))
    for (auto& [value, path] : root.array("particles")) b.read_particle(*value, path);
  if (root.has("stirrer")) b.read_stirrer(root);
  if (root.has("generators"))
    for (auto& [value, path] : root.array("generators")) b.read_generator(*value, path);
  if (root.has("walls"))
    for (auto& [value, path] : root.array("walls")) b.read_wall(*value, path);
  b.check_blades_inside_walls();
  b.read_output(root);
  b.scene.stability.settings = read_stability_settings(root);
  root.finish();
  if (b.sim->particles().integrated_count() == 0) throw InputError("scene: has no integrated particle");
  return std::move(b.scene);
}

}  // namespace

std::uint64_t Scene::steps() const {
  const double dt = simulation->settings().time_step_s;
  const auto steps = static_cast<std::uint64_t>(std::llround(duration_s / dt));
  if (steps == 0)
    throw InputError(fmt::format("time.duration = {:g} s: shorter than half a time step (dt = {:g} s), so the run "
                                 "would take no step", duration_s, dt));
  return steps;
}

Scene build_scene(json input, StabilityPolicy policy) {
  Scene scene = build(input, std::nullopt);
  if (scene.stability.auto_time_step)
    scene = build(std::move(input), auto_time_step_s(*scene.simulation, scene.blades, scene.stability.settings));
  scene.steps();  // refused here, before the stability check's work and any output
  scene.stability = check_scene_stability(*scene.simulation, scene.blades, scene.stability.settings,
                                          scene.stability.auto_time_step);
  if (policy == StabilityPolicy::refuse && !scene.stability.refusal.empty()) throw InputError(scene.stability.refusal);
  return scene;
}

}  // namespace dem::io
