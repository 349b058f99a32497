#pragma once
// What every subcommand reads the same way: one scene file, any number of `--set key.path=value`
// overrides, and options that take a value.
#include <cstddef>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "commands.h"

namespace dem::app {

/// args[k + 1], the value of the option args[k], advancing k past it; throws UsageError naming
/// the option when it has none.
const std::string& option_value(const Arguments& args, std::size_t& k);

struct SceneArguments {
  std::string scene_path;
  std::vector<std::string> overrides;

  /// Takes args[k] as `--set` (with its value) or as the scene file; throws UsageError on any
  /// other option or a second scene file. Call it for what the command's own options left.
  void take(const Arguments& args, std::size_t& k);
  /// The scene file's JSON with the overrides applied; throws UsageError when none was given (and
  /// InputError on a fault in the file or an override).
  nlohmann::json read() const;
};

}  // namespace dem::app
