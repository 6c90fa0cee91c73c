#include "gas_solver/output.hpp"

#include "common/io/h5_file.hpp"

#include <array>
#include <filesystem>
#include <string>
#include <vector>

namespace blast::gas {

struct GasOutput::Impl {
  io::H5File file;
  grid::Grid grid;
  std::vector<double> porosity;
};

namespace {

/// A new gas.h5 with the root attributes of the grid.
io::H5File create_file(const std::filesystem::path& file, const grid::Grid& g) {
  io::H5File f = io::H5File::create(file, "gas");
  const std::array<double, 2> origin{g.x0, g.y0};
  const std::array<double, 2> cells{static_cast<double>(g.nx), static_cast<double>(g.ny)};
  f.attribute("/", "origin", origin);
  f.attribute("/", "cell_size", g.a);
  f.attribute("/", "cells", cells);
  f.attribute("/", "thickness", g.thickness);
  return f;
}

/// `file` with the steps of times <= resume_time only, written to <file>.resume and renamed.
void keep_steps_until(const std::filesystem::path& file, const grid::Grid& g, double resume_time) {
  const std::filesystem::path tmp = file.string() + ".resume";
  {
    const io::H5File old = io::H5File::open_read(file);
    io::H5File kept = create_file(tmp, g);
    for (const io::StepInfo& step : old.steps()) {
      if (step.time > resume_time) continue;  // written after the restart state: dropped
      const std::string group = kept.begin_step(step.cycle, step.time);
      for (const std::string& name : old.datasets(step.group)) {
        const std::string path = step.group + "/" + name;
        kept.write(group + "/" + name, old.read_doubles(path), old.shape(path),
                   old.attribute_string(path, "unit"));
      }
    }
    kept.flush();
  }
  std::filesystem::rename(tmp, file);
}

}  // namespace

GasOutput::GasOutput(const std::filesystem::path& file, const grid::Grid& g)
    : impl_(std::make_unique<Impl>(Impl{create_file(file, g), g, {}})) {}

GasOutput::GasOutput(const std::filesystem::path& file, const grid::Grid& g, double resume_time)
    : impl_(std::make_unique<Impl>(
          Impl{(keep_steps_until(file, g, resume_time), io::H5File::open_append(file)), g, {}})) {}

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
