#pragma once
// The driver's subcommands: each takes the arguments after its name and returns the exit status
// (0 ok, 2 bad input, 3 the run stopped). Errors are thrown as UsageError (the command line),
// dem::InputError (the scene) and dem::SimulationError (the run).
#include <string>
#include <vector>

#include "dem/core/error.h"

namespace dem::app {

using Arguments = std::vector<std::string>;

/// A fault in the command line (an unknown option, a missing value, no scene file): main prints
/// the usage after its message. A fault in the scene is named without it, so that its message
/// stays the last thing printed.
class UsageError : public InputError {
 public:
  using InputError::InputError;
};

int run_command(const Arguments& args);
int check_command(const Arguments& args);
int study_command(const Arguments& args);

}  // namespace dem::app
