// dem check SCENE.json [--set key.path=value ...] [--json]
#include <cstdio>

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
  const std::string out = as_json ? scene.stability.to_json().dump(2) + "\n" : scene_args.scene_path + ": " + scene.stability.text();
  std::fputs(out.c_str(), stdout);
  return scene.stability.refusal.empty() ? 0 : 2;
}

}  // namespace dem::app
