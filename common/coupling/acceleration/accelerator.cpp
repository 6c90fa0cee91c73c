// The accelerators by name (docs/CONTRIBUTING.md rule 10): one model per file, listed here.
#include "common/coupling/acceleration/accelerator.hpp"

#include "common/coupling/acceleration/models.hpp"

#include <cassert>

namespace blast::coupling::acceleration {

std::unique_ptr<Accelerator> make_accelerator(const Settings& s) {
  if (s.accelerator == "constant") return std::make_unique<ConstantRelaxation>(s.omega);
  if (s.accelerator == "aitken") return std::make_unique<AitkenRelaxation>(s.omega);
  assert(s.accelerator == "iqn-ils" && "the scene schema admits only accelerator_names()");
  return std::make_unique<IqnIls>(s.omega, static_cast<std::size_t>(s.reuse_windows), s.qr_filter);
}

std::vector<std::string> accelerator_names() {
  return {"constant", "aitken", "iqn-ils"};
}

}  // namespace blast::coupling::acceleration
