// dem: the libdem driver. One subcommand per file (commands.h); this file dispatches.
#include <cstdio>
#include <functional>
#include <map>
#include <string>

#include "commands.h"
#include "dem/core/error.h"

namespace {

constexpr const char* usage = R"(usage:
  dem run SCENE.json --out DIR [--set key.path=value ...] [--quiet]
      Runs the scene and writes summary.json, timeseries.csv, final_state.csv,
      collisions.csv (output.collisions) and particles.pvd (output.snapshot_interval) into DIR.
      --set changes one value of the scene, e.g. --set stirrer.rpm=700 --set time.duration=0.02
      --quiet hides the progress line (it is only ever shown on a terminal).
  dem check SCENE.json [--set key.path=value ...] [--json]
      Prints the stability check dem run makes before a run (docs/stability.md): per
      interaction the Hertz, Rayleigh and sqrt(m/k) times, the measured stability limit and
      dt/limit, and the verdict, with the neighbour skin the run takes; exits 2 when dem run
      would refuse the scene. --json prints the "stability" section of summary.json instead.
  dem study SCENE.json --out DIR --dt DT[,DT...] [--integrators NAME[,NAME...]]
            [--reference-dt DT] [--reference-integrator NAME] [--window START,END]
            [--sample-every K] [--ensemble N] [--perturbation M] [--tolerance T]
            [--set key.path=value ...] [--quiet]
      Runs the scene at each time step (s) with each integrator (default: all three) and
      writes the error of its outputs against a reference, with the wall time of each run, to
      DIR/work_precision.csv and DIR/work_precision.md (docs/accuracy.md). The reference is the
      closed form where one exists (two-body impacts), else a run at --reference-dt (default a
      quarter of the smallest step) with --reference-integrator (default velocity_verlet).
      A mill scene (with a stirrer) is judged on statistics over --window, with standard
      errors by blocking (--sample-every K steps, default 10) or over an ensemble of N runs
      whose ball positions are perturbed by up to M metres (default 1e-9).
  dem help
)";

const std::map<std::string, std::function<int(const dem::app::Arguments&)>> commands{
    {"run", dem::app::run_command},
    {"check", dem::app::check_command},
    {"study", dem::app::study_command},
};

}  // namespace

int main(int argc, char** argv) {
  const dem::app::Arguments args(argv + 1, argv + argc);
  if (args.empty() || args[0] == "help" || args[0] == "--help" || args[0] == "-h") {
    std::fputs(usage, args.empty() ? stderr : stdout);
    return args.empty() ? 2 : 0;
  }
  try {
    const auto command = commands.find(args[0]);
    if (command == commands.end()) throw dem::app::UsageError("unknown command '" + args[0] + "'");
    return command->second({args.begin() + 1, args.end()});
  } catch (const dem::app::UsageError& e) {
    std::fprintf(stderr, "dem: error: %s\n%s", e.what(), usage);
    return 2;
  } catch (const dem::InputError& e) {
    std::fprintf(stderr, "dem: error: %s\n", e.what());
    return 2;
  } catch (const dem::SimulationError& e) {
    std::fprintf(stderr, "dem: run stopped: %s\n", e.what());
    return 3;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dem: error: %s\n", e.what());
    return 1;
  }
}
