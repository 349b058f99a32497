#include "dem/simulation/initial_overlaps.h"

#include <algorithm>
#include <sstream>

#include "dem/core/error.h"
#include "dem/neighbour/pair_search.h"

namespace dem {

namespace {
constexpr double rounding_fraction = 1e-6;

/// One overlap, with i an integrated ball and the partner a ball (j) or a wall.
struct Overlap {
  std::uint32_t i = 0, j = 0;
  std::uint32_t wall = ContactRef::no_wall;
  Vec3 normal = Vec3::UnitX();  ///< from the partner towards i
  double overlap_m = 0.0;
  double inverse_mass_i = 0.0, inverse_mass_j = 0.0;
  InitialOverlap info;
};

/// Calls f(Overlap&) for every deep overlap of the current positions.
template <class F>
void for_each_deep_overlap(const Simulation& sim, const SpeedBounds& speeds, F&& f) {
  const ParticleStore& p = sim.particles();
  const InteractionTable& table = sim.interactions();
  auto judge = [&](Overlap& o, int partner_material, double effective_radius_m) {
    const int interaction = table.index(p.material[o.i], partner_material);
    if (interaction < 0) return;  // no law: no force, nothing stored
    const ContactLaw& law = table.law(interaction);
    const double m = 1.0 / (o.inverse_mass_i + o.inverse_mass_j);
    InitialOverlap& info = o.info;
    info.overlap_m = o.overlap_m;
    info.allowed_overlap_m = impact_overlap_m(law, effective_radius_m, m, speeds.impact_speed_m_per_s(info.kind));
    if (!(o.overlap_m > std::max(info.allowed_overlap_m, rounding_fraction * info.smaller_radius_m))) return;
    info.release_speed_m_per_s = std::sqrt(2.0 * contact_elastic_energy_J(law, effective_radius_m, o.overlap_m) / m);
    f(o);
  };

  CellGrid grid;
  std::vector<IndexPair> pairs;
  grid.find_pairs(p, 0.0, pairs);
  for (const IndexPair& pair : pairs) {
    Overlap o;
    const bool swap = p.motion[pair.i] != Motion::integrated;
    o.i = swap ? pair.j : pair.i;
    o.j = swap ? pair.i : pair.j;
    const Vec3 d = p.position_m[o.i] - p.position_m[o.j];
    const double dist = d.norm();
    o.overlap_m = p.radius_m[o.i] + p.radius_m[o.j] - dist;
    if (!(o.overlap_m > 0.0)) continue;
    if (dist > 0.0) o.normal = d / dist;
    o.inverse_mass_i = p.inverse_mass_per_kg(o.i);
    o.inverse_mass_j = p.inverse_mass_per_kg(o.j);
    o.info.particle_a = p.id[o.i];
    o.info.particle_b = p.id[o.j];
    o.info.kind = p.motion[o.j] == Motion::integrated ? ContactKind::ball_ball : ContactKind::ball_blade;
    o.info.smaller_radius_m = std::min(p.radius_m[o.i], p.radius_m[o.j]);
    judge(o, p.material[o.j], p.radius_m[o.i] * p.radius_m[o.j] / (p.radius_m[o.i] + p.radius_m[o.j]));
  }

  std::vector<std::uint32_t> integrated;
  for (std::uint32_t k = 0; k < p.size(); ++k)
    if (p.motion[k] == Motion::integrated) integrated.push_back(k);
  std::vector<WallPoint> nearest(integrated.size());
  for (std::uint32_t w = 0; w < sim.walls().size(); ++w) {
    const Wall& wall = *sim.walls()[w];
    wall.nearest_points(p.position_m, integrated, sim.time_s(), nearest);
    for (std::size_t n = 0; n < integrated.size(); ++n) {
      Overlap o;
      o.i = integrated[n];
      o.wall = w;
      o.overlap_m = p.radius_m[o.i] - nearest[n].distance_m;
      // A centre beyond the wall is a ball outside the domain: check_containment's to report.
      if (!(o.overlap_m > 0.0) || !wall.contains(p.position_m[o.i])) continue;
      o.normal = nearest[n].normal;
      o.inverse_mass_i = p.inverse_mass_per_kg(o.i);
      o.info.particle_a = p.id[o.i];
      o.info.wall = wall.name();
      o.info.kind = ContactKind::ball_wall;
      o.info.smaller_radius_m = p.radius_m[o.i];
      judge(o, wall.material(), p.radius_m[o.i]);
    }
  }
}
}  // namespace

std::string InitialOverlap::describe() const {
  std::ostringstream os;
  os.precision(3);
  if (particle_b >= 0) os << "particles " << particle_a << " and " << particle_b;
  else os << "particle " << particle_a << " and wall " << wall;
  os << " overlap by " << overlap_m << " m (" << 100.0 * overlap_m / smaller_radius_m
     << "% of the radius " << smaller_radius_m << " m); the deepest overlap of an impact at the scene's "
     << to_string(kind) << " speed bound is " << allowed_overlap_m << " m, and the stored energy would part them at "
     << release_speed_m_per_s << " m/s";
  return os.str();
}

std::vector<InitialOverlap> find_deep_overlaps(const Simulation& sim, const SpeedBounds& speeds) {
  std::vector<InitialOverlap> out;
  for_each_deep_overlap(sim, speeds, [&](const Overlap& o) { out.push_back(o.info); });
  std::sort(out.begin(), out.end(), [](const InitialOverlap& a, const InitialOverlap& b) {
    return a.overlap_m / a.smaller_radius_m > b.overlap_m / b.smaller_radius_m;
  });
  return out;
}

int relax_deep_overlaps(Simulation& sim, const SpeedBounds& speeds, int max_sweeps) {
  ParticleStore& p = sim.particles();
  for (int sweep = 0; sweep < max_sweeps; ++sweep) {
    bool moved = false;
    for_each_deep_overlap(sim, speeds, [&](const Overlap& o) {
      // Re-measure: an earlier push in this sweep may have moved either ball.
      double overlap = o.overlap_m;
      Vec3 normal = o.normal;
      if (o.wall == ContactRef::no_wall) {
        const Vec3 d = p.position_m[o.i] - p.position_m[o.j];
        overlap = p.radius_m[o.i] + p.radius_m[o.j] - d.norm();
        if (d.norm() > 0.0) normal = d.normalized();
      }
      if (!(overlap > 0.0)) return;
      const double share_i = o.inverse_mass_i / (o.inverse_mass_i + o.inverse_mass_j);
      p.position_m[o.i] += share_i * overlap * normal;
      if (o.wall == ContactRef::no_wall) p.position_m[o.j] -= (1.0 - share_i) * overlap * normal;
      moved = true;
    });
    if (!moved) return sweep;
  }
  const auto left = find_deep_overlaps(sim, speeds);
  if (left.empty()) return max_sweeps;
  throw InputError("stability.initial_overlaps = \"relax\": " + std::to_string(max_sweeps) +
                   " sweeps did not push the balls apart; " + left.front().describe());
}

}  // namespace dem
