// dem check SCENE.json [--set key.path=value ...] [--json]
#include <cstdio>
#include <string>

#include <fmt/format.h>

#include "commands.h"
#include "scene_arguments.h"
#include "dem/core/error.h"
#include "dem/io/scene.h"

namespace dem::app {

int check_command(const Arguments& args) {
  SceneArguments scene_args;
  bool as_json = false;
  for (std::size_t k = 0; k < args.size(); ++k) {
    if (args[k] == "--json")
      as_json = true;
    else
      scene_args.take(args, k);
  }
  nlohmann::json scene_json = scene_args.read();
  const io::Scene scene = io::build_scene(std::move(scene_json), io::StabilityPolicy::report);
  std::string out;
  if (as_json) {
    out = scene.stability.to_json().dump(2) + "\n";
  } else {
    // Under the first line (the integrator and dt): the skin the run will take, which the scene
    // may leave to the default.
    out = scene_args.scene_path + ": " + scene.stability.text();
    const Simulation& sim = *scene.simulation;
    const std::string skin = fmt::format("neighbour skin {:.4g} m ({})\n", sim.neighbour_skin_m(),
                                         sim.settings().skin_m > 0.0 ? "neighbour.skin"
                                                                     : "the default: 0.4 x the largest radius the cells hold");
    out.insert(out.find('\n') + 1, skin);
  }
  std::fputs(out.c_str(), stdout);
  return scene.stability.refusal.empty() ? 0 : 2;
}

}  // namespace dem::app
