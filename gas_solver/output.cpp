#include "gas_solver/output.hpp"

#include "common/io/h5_file.hpp"

#include <array>
#include <vector>

namespace blast::gas {

struct GasOutput::Impl {
  io::H5File file;
  grid::Grid grid;
  std::vector<double> porosity;
};

GasOutput::GasOutput(const std::filesystem::path& file, const grid::Grid& g)
    : impl_(std::make_unique<Impl>(Impl{io::H5File::create(file, "gas"), g, {}})) {
  const std::array<double, 2> origin{g.x0, g.y0};
  const std::array<double, 2> cells{static_cast<double>(g.nx), static_cast<double>(g.ny)};
  impl_->file.attribute("/", "origin", origin);
  impl_->file.attribute("/", "cell_size", g.a);
  impl_->file.attribute("/", "cells", cells);
  impl_->file.attribute("/", "thickness", g.thickness);
}

GasOutput::~GasOutput() = default;

void GasOutput::write(const GasSolver& gas, std::uint64_t cycle, double time) {
  io::H5File& f = impl_->file;
  const grid::Grid& g = impl_->grid;
  const std::vector<std::uint64_t> shape{static_cast<std::uint64_t>(g.ny + 1),
                                        static_cast<std::uint64_t>(g.nx + 1)};
  const std::string step = f.begin_step(cycle, time);
  const State& s = gas.s;
  impl_->porosity.resize(s.Vp.size());
  for (std::size_t n = 0; n < s.Vp.size(); ++n) impl_->porosity[n] = s.Vp[n] / s.V[n];
  f.write(step + "/pressure", s.p, shape, "Pa");
  f.write(step + "/density", s.rho, shape, "kg/m^3");
  f.write(step + "/temperature", s.T, shape, "K");
  f.write(step + "/mass", s.M, shape, "kg");
  f.write(step + "/internal_energy", s.U, shape, "J");
  f.write(step + "/porosity", impl_->porosity, shape, "1");
  f.flush();
}

}  // namespace blast::gas
