#include "dem/integrate/integrator.h"

namespace dem {

std::string_view to_string(Integrator integrator) {
  switch (integrator) {
    case Integrator::forward_euler: return "forward_euler";
    case Integrator::symplectic_euler: return "symplectic_euler";
    case Integrator::velocity_verlet: return "velocity_verlet";
  }
  return "?";
}

std::optional<Integrator> integrator_from_string(std::string_view name) {
  for (Integrator i : {Integrator::forward_euler, Integrator::symplectic_euler, Integrator::velocity_verlet})
    if (to_string(i) == name) return i;
  return std::nullopt;
}

int order_of_accuracy(Integrator integrator) { return integrator == Integrator::velocity_verlet ? 2 : 1; }

void kick(ParticleStore& p, double dt_s) {
  const IntegratedArrays a(p);
  for (std::size_t k = 0, n = p.size(); k < n; ++k) {
    if (a.motion[k] != Motion::integrated) continue;
    a.kick_translation(k, dt_s);
    a.kick_rotation(k, dt_s);
  }
}

void drift(ParticleStore& p, double dt_s) {
  const IntegratedArrays a(p);
  for (std::size_t k = 0, n = p.size(); k < n; ++k)
    if (a.motion[k] == Motion::integrated) a.drift(k, dt_s);
}

}  // namespace dem
