#include "dem/simulation/stability.h"

#include <algorithm>
#include <array>
#include <limits>

#include "dem/contact/dashpot.h"
#include "dem/contact/hertz_impact.h"
#include "dem/geometry/plane_wall.h"

namespace dem {

namespace {
constexpr double infinity = std::numeric_limits<double>::infinity();

/// Lends a scene's law to a two-body test simulation (laws are stateless; histories live in the
/// neighbour list), so that every law, a user's too, is checked with its own code.
class BorrowedLaw final : public ContactLaw {
 public:
  explicit BorrowedLaw(const ContactLaw& law) : law_(law) {}
  void evaluate(ContactBatch& batch) const override { law_.evaluate(batch); }
  bool produces_torque() const override { return law_.produces_torque(); }
  ContactFieldsUsed fields_used() const override { return law_.fields_used(); }
  double stiffness_N_per_m(double effective_radius_m, double overlap_m) const override {
    return law_.stiffness_N_per_m(effective_radius_m, overlap_m);
  }

 private:
  const ContactLaw& law_;
};

double sphere_mass_kg(const Material& m, double radius_m) {
  return m.density_kg_per_m3 * 4.0 / 3.0 * M_PI * radius_m * radius_m * radius_m;
}

bool built_in(const ContactLawSpec& spec) { return spec.law == "spring_dashpot"; }

/// Friction the oblique impact needs to be meaningful: a tangential spring with a slider.
bool has_tangential_force(const ContactLawSpec& spec) {
  if (!built_in(spec)) return true;  // unknown: check it
  return spec.tangential.model != TangentialModel::none && spec.friction_coefficient > 0.0;
}

/// Rayleigh-wave time for a sphere, pi R sqrt(rho/G) / (0.1631 nu + 0.8766)
/// (Li, Xu & Thornton 2005, Powder Technol. 160, 219, eq. 12).
double rayleigh_time_s(const Material& m, double radius_m) {
  return M_PI * radius_m * std::sqrt(m.density_kg_per_m3 / m.shear_modulus_Pa()) /
         (0.1631 * m.poisson_ratio + 0.8766);
}

double contact_time_scale_s(const ImpactCase& c, const ContactLaw& law) {
  const double overlap = impact_overlap_m(law, c.effective_radius_m, c.effective_mass_kg, c.impact_speed_m_per_s);
  const double k = law.stiffness_N_per_m(c.effective_radius_m, overlap);
  return M_PI * std::sqrt(c.effective_mass_kg / k) + 4.0 * overlap / c.impact_speed_m_per_s;
}

struct RunResult {
  double normal_energy_ratio = 0.0, tangential_energy_ratio = 0.0, max_overlap_fraction = 0.0;
  bool separated = false;
};

/// One impact of the case at normal speed v_n and tangential speed v_t, the surfaces `phase` x v_n dt
/// apart at the start. The ball (a) comes from -x towards its partner at +x; a ball partner moves
/// the other way so that the centre of mass rests, a blade ball stays at rest, a wall is the plane
/// x = 0.
RunResult run_impact(const ImpactCase& c, const InteractionTable& table, Integrator integrator, double dt,
                     double v_n, double v_t, double phase) {
  SimulationSettings settings;
  settings.time_step_s = dt;
  settings.integrator = integrator;
  Simulation sim(settings);
  InteractionTable& t = sim.interactions();
  const Material& mat_a = table.materials()[c.material_a];
  const Material& mat_b = table.materials()[c.material_b];
  const int a = t.add_material(mat_a);
  const int b = c.material_b == c.material_a ? a : t.add_material(mat_b);
  t.set(a, b, std::make_unique<BorrowedLaw>(table.law(c.interaction)), table.spec(c.interaction));

  const double m_a = sphere_mass_kg(mat_a, c.radius_a_m);
  ParticleSpec ball{0, a, c.radius_a_m, mat_a.density_kg_per_m3, {-c.radius_a_m - phase * v_n * dt, 0, 0}};
  double smaller_radius = c.radius_a_m;
  if (c.kind == ContactKind::ball_wall) {
    ball.velocity_m_per_s = {v_n, v_t, 0};
    sim.particles().add(ball);
    sim.add_wall(std::make_unique<PlaneWall>("wall", b, Vec3::Zero(), -Vec3::UnitX()));
  } else {
    ParticleSpec partner{1, b, c.radius_b_m, mat_b.density_kg_per_m3, {c.radius_b_m, 0, 0}};
    smaller_radius = std::min(smaller_radius, c.radius_b_m);
    if (c.kind == ContactKind::ball_blade) {
      partner.motion = Motion::prescribed;
      ball.velocity_m_per_s = {v_n, v_t, 0};
    } else {
      const double m_b = sphere_mass_kg(mat_b, c.radius_b_m);
      const double share_a = m_b / (m_a + m_b);
      ball.velocity_m_per_s = Vec3(v_n, v_t, 0) * share_a;
      partner.velocity_m_per_s = -Vec3(v_n, v_t, 0) * (1.0 - share_a);
    }
    sim.particles().add(ball);
    sim.particles().add(partner);
  }

  const ParticleStore& p = sim.particles();
  auto normal_speed = [&] {
    return p.velocity_m_per_s[0].x() - (p.size() > 1 ? p.velocity_m_per_s[1].x() : 0.0);
  };
  auto tangential_energy = [&] {
    double e = 0.0;
    for (std::size_t k = 0; k < p.size(); ++k) {
      if (p.motion[k] != Motion::integrated) continue;
      const Vec3& v = p.velocity_m_per_s[k];
      e += 0.5 * (p.mass_kg[k] * (v.y() * v.y() + v.z() * v.z()) +
                  p.moment_of_inertia_kg_m2[k] * p.angular_velocity_rad_per_s[k].squaredNorm());
    }
    return e;
  };
  const double normal_before = 0.5 * c.effective_mass_kg * v_n * v_n;
  const double tangential_before = tangential_energy();

  const double scale_s = contact_time_scale_s(c, table.law(c.interaction));
  const auto max_steps = static_cast<std::size_t>(std::min(2.0e6, std::ceil(20.0 * scale_s / dt) + 20.0));
  RunResult r;
  bool touched = false;
  double max_overlap = 0.0;
  for (std::size_t s = 0; s < max_steps; ++s) {
    sim.step();
    bool touching = false;
    sim.for_each_contact([&](const ContactRef&, const ContactKinematics& k, const ContactResult&) {
      touching = true;
      max_overlap = std::max(max_overlap, std::isfinite(k.overlap_m) ? k.overlap_m : infinity);
    });
    if (!p.velocity_m_per_s[0].allFinite() || !p.position_m[0].allFinite()) {
      max_overlap = infinity;
      break;
    }
    if (touched && !touching) {
      r.separated = true;
      break;
    }
    touched = touched || touching;
  }
  // A ball that never touched, or ended up beyond its partner, went through it in a step.
  const double gap = p.size() > 1 ? p.position_m[1].x() - p.position_m[0].x() : -p.position_m[0].x();
  if (!touched || !(gap > 0.0)) max_overlap = infinity;
  r.max_overlap_fraction = max_overlap / smaller_radius;
  const double stored = r.separated ? 0.0 : sim.contact_totals().elastic_energy_J;
  const double v_after = normal_speed();
  r.normal_energy_ratio = (0.5 * c.effective_mass_kg * v_after * v_after + stored) / normal_before;
  r.tangential_energy_ratio = tangential_before > 0.0 ? (tangential_energy() + stored) / tangential_before : NAN;
  return r;
}
}  // namespace

double SpeedBounds::impact_speed_m_per_s(ContactKind kind) const {
  switch (kind) {
    case ContactKind::ball_ball:
      return 2.0 * ball_speed_m_per_s;
    case ContactKind::ball_blade:
      return ball_speed_m_per_s + prescribed_speed_m_per_s;
    case ContactKind::ball_wall:
      return ball_speed_m_per_s;
  }
  return ball_speed_m_per_s;
}

SpeedBounds speed_bounds(const Simulation& sim, double prescribed_surface_speed_m_per_s) {
  const ParticleStore& p = sim.particles();
  double v0 = 0.0;
  for (std::size_t k = 0; k < p.size(); ++k)
    if (p.motion[k] == Motion::integrated) v0 = std::max(v0, p.velocity_m_per_s[k].norm());
  double fall = 0.0;
  const Vec3& g = sim.settings().gravity_m_per_s2;
  if (g.norm() > 0.0 && !p.empty()) {
    const Vec3 up = -g.normalized();
    std::uint32_t top = 0;
    double bottom = infinity;
    for (std::uint32_t k = 0; k < p.size(); ++k) {
      if (p.motion[k] == Motion::integrated && up.dot(p.position_m[k]) > up.dot(p.position_m[top])) top = k;
      bottom = std::min(bottom, up.dot(p.position_m[k]));
    }
    const std::array<std::uint32_t, 1> index{top};
    for (const auto& w : sim.walls()) {
      std::array<WallPoint, 1> nearest;
      w->nearest_points(p.position_m, index, sim.time_s(), nearest);
      bottom = std::min(bottom, up.dot(p.position_m[top] - nearest[0].distance_m * nearest[0].normal));
    }
    fall = std::sqrt(2.0 * g.norm() * std::max(0.0, up.dot(p.position_m[top]) - bottom));
  }
  return {v0 + fall + prescribed_surface_speed_m_per_s, prescribed_surface_speed_m_per_s};
}

std::string ImpactCase::label(const InteractionTable& table) const {
  std::string s = std::string(to_string(kind)) + " " + table.materials()[material_a].name + "-" +
                  table.materials()[material_b].name;
  if (!walls.empty()) s += " (" + walls + ")";
  return s;
}

std::vector<ImpactCase> impact_cases(const Simulation& sim, const SpeedBounds& speeds) {
  const ParticleStore& p = sim.particles();
  const InteractionTable& table = sim.interactions();
  const std::size_t materials = table.materials().size();
  // Smallest ball of each material and motion: t_c, sqrt(m/k) and the Rayleigh time all grow with R.
  std::vector<double> integrated(materials, 0.0), prescribed(materials, 0.0);
  std::vector<std::size_t> integrated_count(materials, 0);
  for (std::size_t k = 0; k < p.size(); ++k) {
    double& r = (p.motion[k] == Motion::integrated ? integrated : prescribed)[p.material[k]];
    r = r > 0.0 ? std::min(r, p.radius_m[k]) : p.radius_m[k];
    if (p.motion[k] == Motion::integrated) ++integrated_count[p.material[k]];
  }
  std::vector<std::pair<int, std::string>> wall_materials;
  for (const auto& w : sim.walls()) {
    auto it = std::find_if(wall_materials.begin(), wall_materials.end(),
                           [&](const auto& e) { return e.first == w->material(); });
    if (it == wall_materials.end()) wall_materials.emplace_back(w->material(), w->name());
    else it->second += ", " + w->name();
  }

  std::vector<ImpactCase> cases;
  auto add = [&](ContactKind kind, int a, int b, double r_b, const std::string& walls) {
    const int interaction = table.index(a, b);
    if (interaction < 0) return;
    ImpactCase c;
    c.interaction = interaction;
    c.kind = kind;
    c.material_a = a;
    c.material_b = b;
    c.radius_a_m = integrated[a];
    c.radius_b_m = r_b;
    c.walls = walls;
    c.impact_speed_m_per_s = speeds.impact_speed_m_per_s(kind);
    const double m_a = sphere_mass_kg(table.materials()[a], c.radius_a_m);
    if (kind == ContactKind::ball_ball) {
      const double m_b = sphere_mass_kg(table.materials()[b], r_b);
      c.effective_mass_kg = m_a * m_b / (m_a + m_b);
      c.effective_radius_m = c.radius_a_m * r_b / (c.radius_a_m + r_b);
    } else {
      c.effective_mass_kg = m_a;
      c.effective_radius_m = kind == ContactKind::ball_wall ? c.radius_a_m : c.radius_a_m * r_b / (c.radius_a_m + r_b);
    }
    cases.push_back(c);
  };
  for (std::size_t a = 0; a < materials; ++a) {
    if (integrated[a] == 0.0) continue;
    const int ia = static_cast<int>(a);
    for (std::size_t b = a; b < materials; ++b)
      if (integrated_count[b] > (b == a ? 1u : 0u)) add(ContactKind::ball_ball, ia, static_cast<int>(b), integrated[b], "");
    for (std::size_t b = 0; b < materials; ++b)
      if (prescribed[b] > 0.0) add(ContactKind::ball_blade, ia, static_cast<int>(b), prescribed[b], "");
    for (const auto& [w, names] : wall_materials) add(ContactKind::ball_wall, ia, w, 0.0, names);
  }
  return cases;
}

double contact_elastic_energy_J(const ContactLaw& law, double effective_radius_m, double overlap_m) {
  if (!(overlap_m > 0.0)) return 0.0;
  // W = int_0^delta (delta - x) k(x) dx with x = delta s^2: the Hertz integrand (1 - s^2) s^2 and
  // the linear one (1 - s^2) s are polynomials, integrated exactly.
  static constexpr std::array<double, 8> node{-0.9602898564975363, -0.7966664774136267, -0.5255324099163290,
                                              -0.1834346424956498, 0.1834346424956498,  0.5255324099163290,
                                              0.7966664774136267,  0.9602898564975363};
  static constexpr std::array<double, 8> weight{0.1012285362903763, 0.2223810344533745, 0.3137066458778873,
                                                0.3626837833783620, 0.3626837833783620, 0.3137066458778873,
                                                0.2223810344533745, 0.1012285362903763};
  double sum = 0.0;
  for (std::size_t q = 0; q < node.size(); ++q) {
    const double s = 0.5 * (node[q] + 1.0);
    const double x = overlap_m * s * s;
    sum += 0.5 * weight[q] * (overlap_m - x) * law.stiffness_N_per_m(effective_radius_m, x) * 2.0 * overlap_m * s;
  }
  return sum;
}

double impact_overlap_m(const ContactLaw& law, double effective_radius_m, double effective_mass_kg,
                        double impact_speed_m_per_s) {
  const double energy = 0.5 * effective_mass_kg * impact_speed_m_per_s * impact_speed_m_per_s;
  if (!(energy > 0.0)) return 0.0;
  double lo = 0.0, hi = 1e-9 * effective_radius_m;
  while (contact_elastic_energy_J(law, effective_radius_m, hi) < energy) {
    lo = hi;
    hi *= 2.0;
    if (hi > 1e6 * effective_radius_m) return infinity;  // a law that does not stiffen enough to stop it
  }
  for (int it = 0; it < 200 && hi - lo > 1e-14 * hi; ++it) {
    const double mid = 0.5 * (lo + hi);
    (contact_elastic_energy_J(law, effective_radius_m, mid) < energy ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

double oscillator_stability_limit(Integrator integrator, double zeta) {
  if (integrator == Integrator::forward_euler) {
    // Eigenvalues 1 + omega dt (-zeta +- sqrt(zeta^2 - 1)) must lie in the unit circle.
    return zeta <= 1.0 ? 2.0 * zeta : 2.0 * (zeta - std::sqrt(zeta * zeta - 1.0));
  }
  // Kick-drift with the dashpot at the velocity of the kick: trace 2 - a^2 - 2 zeta a and
  // determinant 1 - 2 zeta a; Jury's condition |trace| < 1 + det gives a^2 + 4 zeta a < 4.
  return 2.0 * (std::sqrt(1.0 + zeta * zeta) - zeta);
}

StabilityEstimates estimate(const ImpactCase& c, const InteractionTable& table, Integrator integrator) {
  const ContactLaw& law = table.law(c.interaction);
  const ContactLawSpec& spec = table.spec(c.interaction);
  const Material& mat_a = table.materials()[c.material_a];
  const Material& mat_b = table.materials()[c.material_b];
  StabilityEstimates e;
  e.max_overlap_m = impact_overlap_m(law, c.effective_radius_m, c.effective_mass_kg, c.impact_speed_m_per_s);
  e.max_stiffness_N_per_m = law.stiffness_N_per_m(c.effective_radius_m, e.max_overlap_m);
  e.oscillator_time_s = e.max_stiffness_N_per_m > 0.0 ? std::sqrt(c.effective_mass_kg / e.max_stiffness_N_per_m) : infinity;
  e.contact_time_s = NAN;
  e.damping_ratio = NAN;
  if (built_in(spec)) {
    if (spec.normal.model == NormalModel::linear)
      e.contact_time_s = M_PI * e.oscillator_time_s;
    else if (c.impact_speed_m_per_s > 0.0)
      e.contact_time_s = hertz_impact(c.effective_mass_kg, c.effective_radius_m,
                                      effective_youngs_modulus_Pa(mat_a, mat_b), c.impact_speed_m_per_s)
                             .duration_s;
    if (e.max_stiffness_N_per_m > 0.0) {
      const double k = e.max_stiffness_N_per_m, m = c.effective_mass_kg;
      e.damping_ratio = make_dashpots(spec).normal.coefficient(m, k) / (2.0 * std::sqrt(m * k));
    }
  }
  e.rayleigh_time_s = rayleigh_time_s(mat_a, c.radius_a_m);
  if (c.kind != ContactKind::ball_wall)
    e.rayleigh_time_s = std::min(e.rayleigh_time_s, rayleigh_time_s(mat_b, c.radius_b_m));
  e.oscillator_limit_s = oscillator_stability_limit(integrator, e.damping_ratio) * e.oscillator_time_s;
  return e;
}

bool ImpactOutcome::stable(const StabilityCriteria& criteria) const {
  const double most = 1.0 + criteria.energy_tolerance;
  return normal_energy_ratio <= most && (std::isnan(tangential_energy_ratio) || tangential_energy_ratio <= most) &&
         max_overlap_fraction <= criteria.max_overlap_fraction;
}

ImpactOutcome stability_impact(const ImpactCase& c, const InteractionTable& table, Integrator integrator,
                             double time_step_s) {
  ImpactOutcome out;
  out.time_step_s = time_step_s;
  const double v = c.impact_speed_m_per_s;
  out.tangential_energy_ratio = NAN;
  const ContactLawSpec& spec = table.spec(c.interaction);
  // Steep enough to stick (v_t / v_n = mu, well inside the sticking range 3.5 mu (1 + e) of a
  // sphere), so that the tangential spring carries the load rather than the slider.
  const double angle = std::atan(built_in(spec) ? std::min(spec.friction_coefficient, 1.0) : 1.0);
  auto worst = [&](const RunResult& r) {
    out.normal_energy_ratio = std::max(out.normal_energy_ratio, r.normal_energy_ratio);
    out.max_overlap_fraction = std::max(out.max_overlap_fraction, r.max_overlap_fraction);
    out.separated = out.separated && r.separated;
    // NaN-propagating maximum: a non-finite ratio must not be hidden by a finite one.
    if (!(r.normal_energy_ratio == r.normal_energy_ratio)) out.normal_energy_ratio = NAN;
  };
  out.separated = true;
  // Where the contact starts between two steps changes the energy error of a coarse step (most
  // for the linear spring, whose force jumps on): the worst of four phases counts.
  for (double phase : {0.0, 0.25, 0.5, 0.75}) {
    worst(run_impact(c, table, integrator, time_step_s, v, 0.0, phase));
    if (!has_tangential_force(spec)) continue;
    const RunResult oblique =
        run_impact(c, table, integrator, time_step_s, v * std::cos(angle), v * std::sin(angle), phase);
    worst(oblique);
    out.tangential_energy_ratio = std::isnan(out.tangential_energy_ratio)
                                      ? oblique.tangential_energy_ratio
                                      : std::max(out.tangential_energy_ratio, oblique.tangential_energy_ratio);
  }
  return out;
}

double measured_stability_limit_s(const ImpactCase& c, const InteractionTable& table, Integrator integrator,
                                  const StabilityCriteria& criteria) {
  if (!(c.impact_speed_m_per_s > 0.0)) return infinity;
  const StabilityEstimates e = estimate(c, table, integrator);
  const double t0 = e.oscillator_time_s;
  if (!std::isfinite(t0) || !std::isfinite(e.max_overlap_m)) return 0.0;
  auto stable = [&](double dt) { return stability_impact(c, table, integrator, dt).stable(criteria); };
  // Near its edge the energy error of a coarse step rises and falls with dt (where the contact
  // ends between two steps): scanning up from a resolved step finds the first loss of stability,
  // which a bisection from an arbitrary start would not.
  const double first = 0.01 * t0, last = 64.0 * t0, factor = 1.15;
  double lo = first, hi = first;
  if (stable(first)) {
    for (hi = first * factor; stable(hi); hi *= factor) {
      lo = hi;
      if (hi > last) return hi;
    }
  } else {
    for (lo = 0.5 * first; !stable(lo); lo *= 0.5) {
      hi = lo;
      if (lo < 1e-5 * t0) return 0.0;
    }
  }
  while (hi > 1.02 * lo) {
    const double mid = std::sqrt(lo * hi);
    (stable(mid) ? lo : hi) = mid;
  }
  return lo;
}

StabilityReport check_stability(const Simulation& sim, const SpeedBounds& speeds, const StabilityCriteria& criteria) {
  StabilityReport report;
  report.time_step_s = sim.settings().time_step_s;
  report.integrator = sim.settings().integrator;
  report.criteria = criteria;
  report.limit_s = infinity;
  const InteractionTable& table = sim.interactions();
  for (const ImpactCase& c : impact_cases(sim, speeds)) {
    ImpactCaseReport r;
    r.impact = c;
    r.estimates = estimate(c, table, report.integrator);
    r.limit_s = measured_stability_limit_s(c, table, report.integrator, criteria);
    if (c.impact_speed_m_per_s > 0.0) {
      r.at_time_step = stability_impact(c, table, report.integrator, report.time_step_s);
      // dt -> 0: limit/50 resolves every impact (a step the scene already has that fine is used as is).
      const double reference = std::isfinite(r.limit_s) ? std::min(report.time_step_s, r.limit_s / 50.0)
                                                        : report.time_step_s / 50.0;
      if (reference > 0.0) r.converged = stability_impact(c, table, report.integrator, reference);
    }
    if (r.limit_s < report.limit_s) {
      report.limit_s = r.limit_s;
      report.governing = report.cases.size();
    }
    report.cases.push_back(r);
  }
  return report;
}

}  // namespace dem
