#include "dem/contact/contact_law_registry.h"

#include "dem/contact/spring_dashpot_law.h"
#include "dem/core/error.h"

namespace dem {

namespace {
template <class Normal, class Tangential>
std::unique_ptr<ContactLaw> with_slider(const ContactLawSpec& s, Normal normal, Tangential tangential) {
  const DashpotPair dashpots = make_dashpots(s);
  const double mu = s.friction_coefficient;
  if (s.tangential.slider == CoulombSlider::spring_force)
    return std::make_unique<SpringDashpotLaw<Normal, Tangential, CoulombSlider::spring_force>>(normal, tangential,
                                                                                               dashpots, mu);
  return std::make_unique<SpringDashpotLaw<Normal, Tangential>>(normal, tangential, dashpots, mu);
}

template <class Normal>
std::unique_ptr<ContactLaw> with_tangential(const ContactLawSpec& s, Normal normal) {
  switch (s.tangential.model) {
    case TangentialModel::none:
      return std::make_unique<SpringDashpotLaw<Normal, NoTangential>>(normal, NoTangential{}, make_dashpots(s),
                                                                      s.friction_coefficient);
    case TangentialModel::linear_ratio:
      return with_slider(s, normal, RatioTangential{s.tangential.stiffness_ratio});
    case TangentialModel::mindlin:
      return with_slider(s, normal, MindlinTangential{effective_shear_modulus_Pa(s.material_a, s.material_b)});
  }
  throw InputError("unknown tangential model");
}
}  // namespace

std::unique_ptr<ContactLaw> make_spring_dashpot_law(const ContactLawSpec& s) {
  if (s.normal.model == NormalModel::linear)
    return with_tangential(s, LinearNormal{s.normal.stiffness_N_per_m});
  const HertzNormal hertz{effective_youngs_modulus_Pa(s.material_a, s.material_b)};
  if (s.normal.incremental) return with_tangential(s, IncrementalHertzNormal{hertz});
  return with_tangential(s, hertz);
}

ContactLawRegistry& ContactLawRegistry::global() {
  static ContactLawRegistry registry = [] {
    ContactLawRegistry r;
    r.add("spring_dashpot", make_spring_dashpot_law);
    return r;
  }();
  return registry;
}

void ContactLawRegistry::add(const std::string& name, ContactLawFactory factory) {
  if (!factories_.emplace(name, std::move(factory)).second)
    throw InputError("contact law '" + name + "' is registered twice");
}

std::vector<std::string> ContactLawRegistry::names() const {
  std::vector<std::string> out;
  for (const auto& [name, factory] : factories_) out.push_back(name);
  return out;
}

std::unique_ptr<ContactLaw> ContactLawRegistry::create(const ContactLawSpec& spec) const {
  auto it = factories_.find(spec.law);
  if (it == factories_.end()) {
    std::string known;
    for (const auto& n : names()) known += (known.empty() ? "" : ", ") + n;
    throw InputError("contact law '" + spec.law + "' is not registered (known: " + known + ")");
  }
  validate(spec);
  return it->second(spec);
}

}  // namespace dem
