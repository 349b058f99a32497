#pragma once
// Scene files: JSON parsed into a ready Simulation, every field checked where it is read
// (see docs/scene-files.md for the schema, field by field, with units).
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "dem/geometry/rotating_body.h"
#include "dem/io/scene_check.h"
#include "dem/simulation/simulation.h"

namespace dem::io {

struct OutputSettings {
  bool final_state = true;
  bool collisions = false;
  /// The energy ledger (summary.json's energy, the time series' energy columns, the run guard's
  /// energy check) and the run's time-step error estimate: each reads every contact of every
  /// step in the force pass, and costs the driver about 0.32 and 0.04 of the bare step's time
  /// (docs/performance-history.md, "Fifteenth and sixteenth sessions"). Only collisions keep the
  /// contact records.
  bool energy_balance = true;
  bool timestep_error = true;
  double timeseries_interval_s = 0.0;  ///< 0: every 1/200 of the duration
  double snapshot_interval_s = 0.0;    ///< 0: no snapshots
  double statistics_start_s = 0.0;     ///< contact statistics and mean power from this time on
  int statistics_every_steps = 10;
};

struct Scene {
  nlohmann::json resolved;  ///< the scene as read, with every default that was used filled in
  std::unique_ptr<Simulation> simulation;
  std::vector<const RotatingBody*> blades;  ///< the stirrer's blades (owned by the simulation)
  std::string stirrer_name;
  double duration_s = 0.0;
  OutputSettings output;
  SceneStability stability;  ///< the pre-run check (scene_check.h), the run guards' settings

  /// The steps of the run, round(duration / dt). Throws InputError naming time.duration when that
  /// is none (a duration shorter than half a step).
  std::uint64_t steps() const;
};

/// What build_scene does when the stability check fails (docs/stability.md).
enum class StabilityPolicy {
  refuse,  ///< throw InputError with the limit and the fix (dem run)
  report,  ///< keep the verdict in Scene::stability only (dem check)
};

/// Reads a JSON file; throws InputError with the path and the parser's message.
nlohmann::json read_json_file(const std::string& path);

/// Applies "key.path=value" to a scene (value parsed as JSON, else taken as a string; array
/// elements by index, "interactions.0.friction"). Throws InputError on a malformed assignment or
/// a path through a non-object.
void apply_override(nlohmann::json& scene, const std::string& assignment);

/// Builds the simulation. Throws InputError naming the JSON path of the first bad value, before
/// any work is done; then checks its stability (time.dt = "auto" takes the step from the check)
/// and, under StabilityPolicy::refuse, throws InputError when the check refuses the scene.
Scene build_scene(nlohmann::json scene, StabilityPolicy policy = StabilityPolicy::refuse);

}  // namespace dem::io
