// gas.h5 in a resumed run (gas_solver/output.hpp): the steps up to the restart state's time are
// kept bit for bit with their units, the later ones are dropped, and the next output goes into
// the same file after them.
#include "common/io/h5_file.hpp"
#include "gas_solver/output.hpp"
#include "tests/unit/gas/gas_test_util.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace blast::gas {
namespace {

namespace fs = std::filesystem;

/// A solver whose pressure at output `k` is 1e5 + k + node / 7 (distinct bits per step).
void set_pressure(GasSolver& gas, std::uint64_t k) {
  for (std::size_t n = 0; n < gas.s.p.size(); ++n)
    gas.s.p[n] = 1e5 + static_cast<double>(k) + static_cast<double>(n) / 7.0;
}

TEST(GasOutputResume, KeepsTheStepsUpToTheRestartTimeAndAppendsAfterThem) {
  const grid::Grid g = testing::square_grid(6, 1.0);
  const Params prm;
  const Eos eos{IdealEos(287.0, 718.0)};
  GasSolver gas(g, prm, eos, std::optional<Charge>{});
  std::fill(gas.s.V.begin(), gas.s.V.end(), 0.5);
  const fs::path file =
      fs::temp_directory_path() / ("blast_gas_resume_" + std::to_string(::getpid()) + ".h5");
  {
    GasOutput out(file, g);
    for (std::uint64_t k = 0; k < 5; ++k) {  // outputs at 0, 1e-5, ..., 4e-5 s
      set_pressure(gas, k);
      out.write(gas, k, 1e-5 * static_cast<double>(k));
    }
  }
  const std::vector<double> kept = io::H5File::open_read(file).read_doubles("/steps/000002/pressure");
  {
    GasOutput out(file, g, 2e-5);  // resumed from the state at 2e-5 s
    EXPECT_FALSE(fs::exists(file.string() + ".resume"));
    set_pressure(gas, 30);
    out.write(gas, 3, 1e-5 * 3.0);
  }
  const io::H5File f = io::H5File::open_read(file);
  const std::vector<io::StepInfo> steps = f.steps();
  ASSERT_EQ(steps.size(), 4u);
  for (std::uint64_t k = 0; k < 4; ++k) {
    EXPECT_EQ(steps[k].cycle, k);
    EXPECT_EQ(steps[k].time, 1e-5 * static_cast<double>(k));
  }
  EXPECT_EQ(f.read_doubles("/steps/000002/pressure"), kept);  // bit for bit
  EXPECT_EQ(f.attribute_string("/steps/000002/pressure", "unit"), "Pa");
  EXPECT_EQ(f.read_doubles("/steps/000003/pressure")[0], 1e5 + 30.0);  // the resumed run's
  EXPECT_EQ(f.attribute_doubles("/", "cells"), (std::vector<double>{6.0, 6.0}));
  EXPECT_EQ(f.datasets("/steps/000001").size(), 6u);
  fs::remove(file);
}

TEST(GasOutputResume, AMissingFileIsRefusedNamingIt) {
  const grid::Grid g = testing::square_grid(4, 1.0);
  const fs::path file = fs::temp_directory_path() / "blast_gas_resume_missing.h5";
  try {
    GasOutput out(file, g, 1e-5);
    FAIL() << "resumed into a missing gas.h5";
  } catch (const io::H5Error& e) {
    EXPECT_NE(std::string(e.what()).find(file.string()), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace blast::gas
