#include "gas_solver/integrators/explicit.hpp"
#include "gas_solver/integrators/implicit.hpp"
#include "gas_solver/integrators/integrator.hpp"

#include <functional>
#include <map>

namespace blast::gas {
namespace {

using Factory = std::function<std::unique_ptr<Integrator>(const nlohmann::json&)>;

const std::map<std::string, Factory>& registry() {
  static const std::map<std::string, Factory> r{
      {"explicit",
       [](const nlohmann::json& c) -> std::unique_ptr<Integrator> {
         return std::make_unique<ExplicitIntegrator>(c.at("safety_factor").get<double>(),
                                                     c.at("max_substeps").get<long>());
       }},
      {"implicit",
       [](const nlohmann::json& c) -> std::unique_ptr<Integrator> {
         ImplicitOptions o;
         o.scheme = c.at("scheme").get<std::string>() == "tr-bdf2" ? ImplicitScheme::TrBdf2
                                                                   : ImplicitScheme::BackwardEuler;
         o.max_step_factor = c.at("max_step_factor").get<double>();
         o.step_tolerance = c.at("step_tolerance").get<double>();
         o.newton_tolerance = c.at("newton_tolerance").get<double>();
         o.max_newton_iterations = c.at("max_newton_iterations").get<int>();
         o.linear_tolerance = c.at("linear_tolerance").get<double>();
         return std::make_unique<ImplicitIntegrator>(o);
       }},
  };
  return r;
}

}  // namespace

std::unique_ptr<Integrator> make_integrator(const nlohmann::json& cfg) {
  const std::string type = cfg.at("type").get<std::string>();
  const auto it = registry().find(type);
  if (it == registry().end())
    throw std::invalid_argument("gas.time_integration.type: unknown integrator '" + type + "'");
  return it->second(cfg);
}

std::vector<std::string> integrator_names() {
  std::vector<std::string> out;
  for (const auto& [name, f] : registry()) out.push_back(name);
  return out;
}

}  // namespace blast::gas
