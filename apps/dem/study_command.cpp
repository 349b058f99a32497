// dem study SCENE.json --out DIR --dt DT[,DT...] [--integrators NAME[,NAME...]] [--reference-dt DT]
//   [--reference-integrator NAME] [--window START,END] [--sample-every K] [--ensemble N]
//   [--perturbation M] [--tolerance T] [--set key.path=value ...] [--quiet]
#include <cmath>
#include <cstdio>
#include <sstream>

#include <fmt/format.h>

#include "commands.h"
#include "scene_arguments.h"
#include "dem/core/error.h"
#include "dem/io/scene.h"
#include "dem/io/study.h"
#include "dem/io/study_report.h"

namespace dem::app {

namespace {
std::vector<std::string> split_list(const std::string& flag, const std::string& text) {
  std::vector<std::string> items;
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, ',');) {
    if (item.empty()) throw UsageError(flag + " '" + text + "': empty item in the list");
    items.push_back(item);
  }
  if (items.empty()) throw UsageError(flag + " needs at least one value");
  return items;
}

double number(const std::string& flag, const std::string& text) {
  std::size_t used = 0;
  double v = 0.0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || text.empty()) throw UsageError(flag + " '" + text + "' is not a number");
  return v;
}

int whole_number(const std::string& flag, const std::string& text) {
  const double v = number(flag, text);
  if (v != std::floor(v) || v < 0 || v > 1e9) throw UsageError(flag + " '" + text + "' is not a whole number");
  return static_cast<int>(v);
}

Integrator integrator(const std::string& flag, const std::string& name) {
  const auto i = integrator_from_string(name);
  if (!i) throw UsageError(flag + " '" + name + "': expected forward_euler, symplectic_euler or velocity_verlet");
  return *i;
}
}  // namespace

int study_command(const Arguments& args) {
  SceneArguments scene_args;
  std::string out_dir;
  io::StudySettings settings;
  settings.integrators = {Integrator::forward_euler, Integrator::symplectic_euler, Integrator::velocity_verlet};
  bool quiet = false;
  for (std::size_t k = 0; k < args.size(); ++k) {
    const std::string& a = args[k];
    if (a == "--out") {
      out_dir = option_value(args, k);
    } else if (a == "--dt") {
      settings.time_steps_s.clear();
      for (const std::string& v : split_list(a, option_value(args, k))) settings.time_steps_s.push_back(number(a, v));
    } else if (a == "--integrators") {
      settings.integrators.clear();
      for (const std::string& v : split_list(a, option_value(args, k))) settings.integrators.push_back(integrator(a, v));
    } else if (a == "--reference-dt") {
      settings.reference_time_step_s = number(a, option_value(args, k));
    } else if (a == "--reference-integrator") {
      settings.reference_integrator = integrator(a, option_value(args, k));
    } else if (a == "--window") {
      const auto w = split_list(a, option_value(args, k));
      if (w.size() != 2) throw UsageError("--window expects START,END in seconds");
      settings.window.start_s = number(a, w[0]);
      settings.window.end_s = number(a, w[1]);
    } else if (a == "--sample-every") {
      settings.window.sample_every_steps = whole_number(a, option_value(args, k));
    } else if (a == "--ensemble") {
      settings.ensemble_members = whole_number(a, option_value(args, k));
    } else if (a == "--perturbation") {
      settings.perturbation_m = number(a, option_value(args, k));
    } else if (a == "--tolerance") {
      settings.tolerance = number(a, option_value(args, k));
    } else if (a == "--quiet") {
      quiet = true;
    } else {
      scene_args.take(args, k);
    }
  }
  nlohmann::json scene = scene_args.read();
  if (out_dir.empty()) throw UsageError("no output directory given (--out DIR)");
  if (scene.contains("stirrer") && settings.window.end_s == 0.0)
    throw UsageError("a mill scene needs --window START,END (seconds)");

  const io::StudyResult result = io::run_study(scene, settings, [&](const std::string& line) {
    if (!quiet) std::fprintf(stderr, "dem study: %s\n", line.c_str());
  });
  std::filesystem::create_directories(out_dir);
  const std::filesystem::path dir(out_dir);
  io::write_study_csv(dir / "work_precision.csv", result);
  io::write_study_markdown(dir / "work_precision.md", result);
  std::fprintf(stderr, "dem: wrote %s/work_precision.csv and work_precision.md; plot with docs/scripts/work_precision.py\n",
               out_dir.c_str());
  return 0;
}

}  // namespace dem::app
