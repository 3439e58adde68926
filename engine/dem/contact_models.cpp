// Registry of the contact sub-models and the per-pair parameters; see contact_models.h.
#include "engine/dem/contact_models.h"
#include <cmath>
#include <stdexcept>
#include "engine/dem/restitution_damping.h"

namespace df {

const std::vector<ContactModelEntry>& contact_model_registry() {
  static const std::vector<ContactModelEntry> registry = {
      {"normal", "hertz", "Hertz (1882): F = 4/3 E* sqrt(R*) d^1.5"},
      {"normal", "linear", "linear spring k_n = 2 E* sqrt(0.01) R* (studies only)"},
      {"damping", "restitution", "c from e by exact numerical inversion of the impact ODE"},
      {"damping", "tsuji_formula", "Tsuji et al. (1992) closed form (LIGGGHTS), approximate e"},
      {"damping", "none", "no viscous damping (e = 1)"},
      {"tangential", "mindlin", "Mindlin (1949) no-slip spring with history, Coulomb cap"},
      {"tangential", "none", "frictionless"},
      {"rolling", "epsd", "Ai et al. (2011) type C elastic-plastic spring-dashpot"},
      {"rolling", "none", "no rolling resistance"},
  };
  return registry;
}

std::vector<std::string> contact_model_names(const std::string& family) {
  std::vector<std::string> out;
  for (const auto& e : contact_model_registry())
    if (e.family == family) out.push_back(e.name);
  return out;
}

namespace {
int choice_index(const std::string& family, const std::string& name) {
  const auto names = contact_model_names(family);
  for (size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return int(i);
  std::string allowed;
  for (const auto& n : names) allowed += (allowed.empty() ? "" : "|") + n;
  throw std::invalid_argument("contact " + family + " model '" + name + "' unknown; allowed: " +
                              allowed);
}
}  // namespace

ContactModels ContactModels::from_names(const std::string& normal, const std::string& damping,
                                        const std::string& tangential,
                                        const std::string& rolling) {
  // registry order == enum order (checked by the registry test)
  ContactModels m;
  m.normal = NormalModel(choice_index("normal", normal));
  m.damping = DampingModel(choice_index("damping", damping));
  m.tangential = TangentialModel(choice_index("tangential", tangential));
  m.rolling = RollingModel(choice_index("rolling", rolling));
  return m;
}

PairParameters make_pair_parameters(const ContactModels& models, const ContactMaterial& a,
                                    const ContactMaterial& b, double restitution, double friction,
                                    double rolling_friction, double rolling_damping_ratio) {
  auto compliance = [](const ContactMaterial& m) {
    return (1.0 - m.poisson * m.poisson) / m.youngs_modulus;
  };
  auto shear_compliance = [](const ContactMaterial& m) {
    const double g = m.youngs_modulus / (2.0 * (1.0 + m.poisson));
    return (2.0 - m.poisson) / g;
  };
  PairParameters p;
  p.e_eff = 1.0 / (compliance(a) + compliance(b));
  p.g_eff = 1.0 / (shear_compliance(a) + shear_compliance(b));
  p.stiffness_ratio_t = 4.0 * p.g_eff / p.e_eff;
  p.damping_ratio_t = std::sqrt(p.stiffness_ratio_t);
  p.friction = friction;
  p.rolling_friction = rolling_friction;
  p.rolling_damping_ratio = rolling_damping_ratio;
  switch (models.damping) {
    case DampingModel::restitution:
      p.damping_c = damping_for_restitution(models.normal, restitution);
      p.restitution = restitution;
      break;
    case DampingModel::tsuji_formula:
      p.damping_c = restitution < 1.0 ? damping_tsuji_formula(models.normal, restitution) : 0.0;
      p.restitution = restitution;
      break;
    case DampingModel::none:
      p.damping_c = 0.0;
      p.restitution = 1.0;
      break;
  }
  return p;
}

}  // namespace df
