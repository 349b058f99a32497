#pragma once
// Runs a scene to its duration and writes its outputs (see docs/outputs.md):
// summary.json, timeseries.csv, final_state.csv, collisions.csv (when asked) and snapshots.
#include <filesystem>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "dem/io/scene.h"

namespace dem::io {

struct RunOptions {
  std::filesystem::path output_directory;
  bool show_progress = true;  ///< the updating progress line (only ever drawn on a terminal)
};

/// Runs the scene and returns the summary it also writes to summary.json. When the run fails
/// (a ball lost, a NaN), the last state and a summary with the error are written first and the
/// SimulationError is rethrown.
nlohmann::json run_scene(Scene& scene, const RunOptions& options);

/// The summary's warning when a run split by estimated work (not balance_threads_by_time) had a
/// thread wait at least a fifth of its force passes for the slowest (Simulation::thread_waits),
/// or nothing.
std::optional<std::string> thread_wait_warning(const Simulation::ThreadWaits& waits, bool balance_threads_by_time);

}  // namespace dem::io
