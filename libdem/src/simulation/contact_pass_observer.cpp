#include "dem/simulation/contact_pass_observer.h"

#include <string>

#include "dem/core/error.h"

namespace dem {

void require_pass_of_last_step(const Simulation& sim, const std::optional<std::uint64_t>& pass_step,
                               std::size_t groups, std::string_view missed, std::string_view remedy) {
  if (pass_step && *pass_step + 1 == sim.step_count() && groups == sim.contact_group_count()) return;
  throw SimulationError(std::string(missed) + " the force pass of step " + std::to_string(sim.step_count()) +
                        std::string(remedy));
}

}  // namespace dem
