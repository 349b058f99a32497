// dem run SCENE.json --out DIR [--set key.path=value ...] [--quiet]
#include <cstdio>

#include <fmt/format.h>

#include "commands.h"
#include "scene_arguments.h"
#include "dem/core/error.h"
#include "dem/io/scene.h"
#include "dem/io/scene_run.h"

namespace dem::app {

int run_command(const Arguments& args) {
  SceneArguments scene_args;
  std::string out_dir;
  bool quiet = false;
  for (std::size_t k = 0; k < args.size(); ++k) {
    if (args[k] == "--out")
      out_dir = option_value(args, k);
    else if (args[k] == "--quiet")
      quiet = true;
    else
      scene_args.take(args, k);
  }
  nlohmann::json scene_json = scene_args.read();
  if (out_dir.empty()) throw UsageError("no output directory given (--out DIR)");
  io::Scene scene = io::build_scene(std::move(scene_json));
  const nlohmann::json summary = io::run_scene(scene, {out_dir, !quiet});
  std::string line = fmt::format("dem: wrote {}", out_dir);
  if (summary.contains("stirrer"))
    line += fmt::format("; mean power {:.4g} W over {:.4g}-{:.4g} s", summary["stirrer"]["mean_power_W"].get<double>(),
                        summary["stirrer"]["window_s"][0].get<double>(), summary["stirrer"]["window_s"][1].get<double>());
  if (summary.contains("energy"))
    line += fmt::format("; energy closure {:.2e}", summary["energy"]["relative_closure_error"].get<double>());
  std::fprintf(stderr, "%s\n", line.c_str());
  for (const auto& warning : summary["warnings"]) std::fprintf(stderr, "dem: warning: %s\n", warning.get<std::string>().c_str());
  return 0;
}

}  // namespace dem::app
