// fragments.csv: written sorted by size, read back with the same numbers; appended times;
// clear errors on a foreign file; passing.csv has one row per size class.
#include "solid_solver/fragments/csv.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

namespace blast::solid::fragments {
namespace {

std::filesystem::path scratch(const std::string& name) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("blast-fragments-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return dir / name;
}

std::vector<Fragment> some_fragments() {
  std::vector<Fragment> f(7);
  for (std::size_t k = 0; k < f.size(); ++k) {
    const double d = static_cast<double>(k);
    const double a = 1.0 / 3.0 + 0.3 * std::sin(1.7 * d);  // numbers without short decimals
    f[k] = {static_cast<std::int32_t>(k),
            static_cast<std::int32_t>(10 + k),
            a,
            2650 * 0.5 * a * (1 + 1e-3 * d),
            std::sqrt(a),
            0.1 * d - 1.0 / 7.0,
            std::exp(-d),
            -3.0 * d / 11.0,
            1e-300 * d};
  }
  f[3].size = f[5].size;  // a tie: broken by id
  return f;
}

TEST(FragmentsCsv, RoundTripSortedBySizeDescending) {
  const auto f = some_fragments();
  const auto path = scratch("fragments.csv");
  write_csv(path, 1.25e-3, f);
  {
    std::ifstream in(path);
    std::string header;
    std::getline(in, header);
    EXPECT_EQ(header, "t_s,id,triangles,size_m,area_m2,mass_kg,x_m,y_m,vx_m_per_s,vy_m_per_s");
  }
  const FragmentsTable t = read_csv(path);
  ASSERT_EQ(t.fragments.size(), f.size());
  for (std::size_t r = 0; r < t.fragments.size(); ++r) {
    EXPECT_EQ(t.time[r], 1.25e-3);
    if (r > 0) {
      const Fragment &a = t.fragments[r - 1], &b = t.fragments[r];
      EXPECT_TRUE(a.size > b.size || (a.size == b.size && a.id < b.id)) << "row " << r;
    }
    const Fragment& g = t.fragments[r];
    const Fragment& o = f[static_cast<std::size_t>(g.id)];
    EXPECT_EQ(g.triangles, o.triangles);
    EXPECT_EQ(g.area, o.area);  // shortest round-trip form: the same doubles
    EXPECT_EQ(g.mass, o.mass);
    EXPECT_EQ(g.size, o.size);
    EXPECT_EQ(g.x, o.x);
    EXPECT_EQ(g.y, o.y);
    EXPECT_EQ(g.vx, o.vx);
    EXPECT_EQ(g.vy, o.vy);
  }
}

TEST(FragmentsCsv, AppendKeepsOneHeaderAndEachRowsTime) {
  const auto f = some_fragments();
  const auto path = scratch("appended.csv");
  std::filesystem::remove(path);
  write_csv(path, 0.001, f, true);
  write_csv(path, 0.002, std::span(f).first(3), true);
  std::ifstream in(path);
  std::string line;
  int headers = 0;
  while (std::getline(in, line)) headers += line.rfind("t_s,", 0) == 0;
  EXPECT_EQ(headers, 1);
  const FragmentsTable t = read_csv(path);
  ASSERT_EQ(t.fragments.size(), 10u);
  EXPECT_EQ(t.time.front(), 0.001);
  EXPECT_EQ(t.time.back(), 0.002);
}

TEST(FragmentsCsv, ForeignFilesAreRefusedWithThePath) {
  const auto path = scratch("foreign.csv");
  {
    std::ofstream out(path);
    out << "a,b,c\n1,2,3\n";
  }
  try {
    read_csv(path);
    FAIL() << "a wrong header must throw";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos) << e.what();
  }
  {
    std::ofstream out(path);
    out << kFragmentsHeader << "\n0,1,2,x,4,5,6,7,8,9\n";
  }
  EXPECT_THROW(read_csv(path), std::runtime_error);
  EXPECT_THROW(read_csv(scratch("missing.csv")), std::runtime_error);
}

TEST(PassingCsv, OneRowPerSizeClass) {
  const auto f = some_fragments();
  const Distribution d = distribution(f);
  const auto path = scratch("passing.csv");
  write_passing_csv(path, 0.5, d);
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "t_s,size_m,passing,plotting_position,rosin_rammler,swebrec");
  std::size_t rows = 0;
  while (std::getline(in, line)) ++rows;
  EXPECT_EQ(rows, d.curve.classes());
  EXPECT_EQ(rows, 6u);  // two fragments of one size
}

}  // namespace
}  // namespace blast::solid::fragments
