#include "solid_solver/material/law.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <cmath>
#include <functional>
#include <map>
#include <stdexcept>

namespace blast::solid::material {

double p_wave_speed(const Lame& l, double density) {
  return std::sqrt((l.lambda + 2 * l.mu) / density);
}

namespace {

using Factory = std::function<Law(const Lame&)>;

const std::map<std::string, Factory>& registry() {
  static const std::map<std::string, Factory> r = {
      {std::string(StVenantKirchhoff::name), [](const Lame& c) { return Law{StVenantKirchhoff{c}}; }},
      {std::string(NeoHookean::name), [](const Lame& c) { return Law{NeoHookean{c}}; }},
  };
  return r;
}

}  // namespace

Law make_law(const std::string& name, const Lame& constants) {
  const auto it = registry().find(name);
  if (it == registry().end())
    throw std::invalid_argument(fmt::format("solid.material.model: unknown law '{}'; known: {}",
                                            name, fmt::join(law_names(), ", ")));
  return it->second(constants);
}

std::vector<std::string> law_names() {
  std::vector<std::string> names;
  for (const auto& [n, f] : registry()) names.push_back(n);
  return names;
}

}  // namespace blast::solid::material
