#include "gas_solver/eos/eos.hpp"

#include <cassert>
#include <cmath>
#include <functional>
#include <map>
#include <stdexcept>

namespace blast::gas {
namespace {

using Factory = std::function<Eos(const nlohmann::json&)>;

const std::map<std::string, Factory>& registry() {
  static const std::map<std::string, Factory> r{
      {"cook",
       [](const nlohmann::json& c) {
         return Eos{CookEos(c.at("gas_constant").get<double>(), c.at("cv").get<double>())};
       }},
      {"ideal",
       [](const nlohmann::json& c) {
         return Eos{IdealEos(c.at("gas_constant").get<double>(), c.at("cv").get<double>())};
       }},
      {"isothermal",
       [](const nlohmann::json& c) {
         return Eos{IsothermalEos(c.at("gas_constant").get<double>(),
                                  c.at("temperature").get<double>())};
       }},
  };
  return r;
}

}  // namespace

Eos make_eos(const nlohmann::json& cfg) {
  const std::string type = cfg.at("type").get<std::string>();
  const auto it = registry().find(type);
  if (it == registry().end())
    throw std::invalid_argument("gas.eos.type: unknown equation of state '" + type + "'");
  return it->second(cfg);
}

std::vector<std::string> eos_names() {
  std::vector<std::string> out;
  for (const auto& [name, f] : registry()) out.push_back(name);
  return out;
}

double density_at(const Eos& eos, double p, double T) {
  assert(p >= 0.0 && T > 0.0);
  return std::visit(
      [&](const auto& law) {
        const double R = law.gas_constant();
        double rho = p / (R * T);  // ideal-gas start; the Cook law only adds co-volume
        for (int it = 0; it < 100; ++it) {
          const EosPoint e = law.evaluate(Density_kg_m3{rho}, T);
          const double step = (e.p - p) / e.dp_drho;
          rho -= step;
          if (std::abs(step) <= 1e-15 * rho) break;
        }
        return rho;
      },
      eos);
}

double cv_of(const Eos& eos) {
  return std::visit([](const auto& law) { return law.cv(); }, eos);
}

}  // namespace blast::gas
