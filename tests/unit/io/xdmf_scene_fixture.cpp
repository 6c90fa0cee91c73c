// A small results folder for xdmf_reader_check.py: gas.h5 and solid.h5 laid out as
// gas_solver/output.cpp and solid_solver/output.cpp lay them out, written with blast::io's own
// writer, and the scene.xdmf that the coupler writes over them (coupler/run.cpp).
//
// Every number differs along x and y (grid origin, cells, node values, mesh position), so a
// reader that swaps the axes or puts the grid in another plane is caught; none of the grid's
// is a float (single precision), so one read as a float is caught too. The solid's last
// output time differs from the gas's by 1e-14 relative: the XDMF shows them as one time.
//
// Usage: xdmf_scene_fixture FOLDER
#include "common/io/h5_file.hpp"
#include "common/io/xdmf.hpp"

#include <array>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <vector>

namespace {
namespace fs = std::filesystem;
using blast::io::H5File;

constexpr int kSteps = 3;
constexpr double kDt = 2.5e-5;  // s between output times
constexpr std::int64_t kNx = 8, kNy = 5;
constexpr double kX0 = -1.3, kY0 = -0.7, kCell = 0.1;  // m, none of them a float

/// gas.h5: the root attributes of gas_solver/output.cpp and two node arrays per step.
void write_gas(const fs::path& file) {
  H5File f = H5File::create(file, "gas");
  const std::array<double, 2> origin{kX0, kY0};
  const std::array<double, 2> cells{static_cast<double>(kNx), static_cast<double>(kNy)};
  f.attribute("/", "origin", origin);
  f.attribute("/", "cell_size", kCell);
  f.attribute("/", "cells", cells);
  f.attribute("/", "thickness", 1.0);
  const std::vector<std::uint64_t> shape{kNy + 1, kNx + 1};
  for (int s = 0; s < kSteps; ++s) {
    const std::string g = f.begin_step(static_cast<std::uint64_t>(s), kDt * s);
    std::vector<double> p, rho;
    for (std::int64_t j = 0; j <= kNy; ++j)
      for (std::int64_t i = 0; i <= kNx; ++i) {  // node (i, j) at index i + (nx+1) j
        p.push_back(1e5 * (s + 1) + 100.0 * static_cast<double>(i) + static_cast<double>(j));
        rho.push_back(1.0 + 0.01 * static_cast<double>(i) + 0.1 * static_cast<double>(j));
      }
    f.write(g + "/pressure", p, shape, "Pa");
    f.write(g + "/density", rho, shape, "kg/m^3");
  }
}

/// solid.h5: a 3 x 2 node patch of 4 triangles inside the gas grid, moving +x step by step.
void write_solid(const fs::path& file) {
  H5File f = H5File::create(file, "solid");
  const std::vector<double> x0 = {-1.2, -0.6, -1.0, -0.6, -0.8, -0.6,
                                  -1.2, -0.35, -1.0, -0.35, -0.8, -0.35};
  const std::vector<std::int64_t> conn = {0, 1, 4, 0, 4, 3, 1, 2, 5, 1, 5, 4};
  const std::uint64_t nn = x0.size() / 2, nt = conn.size() / 3;
  for (int s = 0; s < kSteps; ++s) {
    const double t = kDt * s * (s == kSteps - 1 ? 1.0 + 1e-14 : 1.0);
    const std::string g = f.begin_step(static_cast<std::uint64_t>(s), t);
    std::vector<double> x = x0, u(2 * nn, 0.0), v(2 * nn, 0.0), stress, damage;
    for (std::uint64_t n = 0; n < nn; ++n) {
      u[2 * n] = 0.01 * s;
      x[2 * n] += u[2 * n];
      v[2 * n] = 400.0 + static_cast<double>(n);
      v[2 * n + 1] = -static_cast<double>(n);
    }
    for (std::uint64_t e = 0; e < nt; ++e) {
      for (int k = 0; k < 3; ++k)
        stress.push_back(-1e6 * (s + 1) - 1e3 * static_cast<double>(e) + k);
      damage.push_back(0.1 * static_cast<double>(e));
    }
    f.write(g + "/coordinates", x, {nn, 2}, "m");
    f.write(g + "/displacement", u, {nn, 2}, "m");
    f.write(g + "/velocity", v, {nn, 2}, "m/s");
    f.write(g + "/connectivity", conn, {nt, 3});
    f.write(g + "/stress", stress, {nt, 3}, "Pa");
    f.write(g + "/damage", damage, {nt});
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s FOLDER\n", argv[0]);
    return 2;
  }
  try {
    const fs::path folder = argv[1];
    fs::create_directories(folder);
    write_gas(folder / "gas.h5");
    write_solid(folder / "solid.h5");
    const std::size_t times =
        blast::io::write_xdmf(folder / "scene.xdmf", {folder / "gas.h5", folder / "solid.h5"});
    std::printf("%s: %zu output times\n", (folder / "scene.xdmf").c_str(), times);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "xdmf_scene_fixture: %s\n", e.what());
    return 1;
  }
  return 0;
}
