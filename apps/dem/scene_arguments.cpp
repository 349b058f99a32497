#include "scene_arguments.h"

#include "dem/core/error.h"
#include "dem/io/scene.h"

namespace dem::app {

const std::string& option_value(const Arguments& args, std::size_t& k) {
  if (k + 1 >= args.size()) throw UsageError(args[k] + " needs a value");
  return args[++k];
}

void SceneArguments::take(const Arguments& args, std::size_t& k) {
  const std::string& a = args[k];
  if (a == "--set")
    overrides.push_back(option_value(args, k));
  else if (!a.empty() && a[0] == '-')
    throw UsageError("unknown option '" + a + "'");
  else if (scene_path.empty())
    scene_path = a;
  else
    throw UsageError("more than one scene file given ('" + scene_path + "', '" + a + "')");
}

nlohmann::json SceneArguments::read() const {
  if (scene_path.empty()) throw UsageError("no scene file given");
  nlohmann::json scene = io::read_json_file(scene_path);
  for (const std::string& o : overrides) io::apply_override(scene, o);
  return scene;
}

}  // namespace dem::app
