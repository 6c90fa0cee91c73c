// HDF5 field files and scene.xdmf: written, read back, and every dataset that the XDMF
// refers to exists with the dimensions the XDMF declares (docs/CONTRIBUTING.md rule 14).
#include "common/io/h5_file.hpp"
#include "common/io/xdmf.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

namespace blast::io {
namespace {
namespace fs = std::filesystem;

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("blast-io-" + std::to_string(::getpid())) / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

void write_gas(const fs::path& file, int steps) {
  H5File f = H5File::create(file, "gas");
  const double origin[2] = {-1.0, -0.5}, cells[2] = {4, 3};
  f.attribute("/", "origin", origin);
  f.attribute("/", "cell_size", 0.25);
  f.attribute("/", "cells", cells);
  for (int s = 0; s < steps; ++s) {
    const std::string g = f.begin_step(static_cast<std::uint64_t>(s), 1e-4 * s);
    std::vector<double> p(4 * 5, 1e5 * (s + 1));
    f.write(g + "/pressure", p, {4, 5}, "Pa");
  }
}

void write_solid(const fs::path& file, int steps) {
  H5File f = H5File::create(file, "solid");
  for (int s = 0; s < steps; ++s) {
    const std::string g = f.begin_step(static_cast<std::uint64_t>(s), 1e-4 * s);
    const std::vector<double> x = {0, 0, 1, 0, 0, 1, 1, 1};
    const std::vector<std::int64_t> conn = {0, 1, 2, 1, 3, 2};
    f.write(g + "/coordinates", x, {4, 2}, "m");
    f.write(g + "/connectivity", conn, {2, 3});
    f.write(g + "/velocity", std::vector<double>(8, 0.5 * s), {4, 2}, "m/s");
    f.write(g + "/stress", std::vector<double>(6, -1e6), {2, 3}, "Pa");
  }
}

TEST(H5File, WritesAndReadsBack) {
  const fs::path d = fresh_dir("roundtrip");
  write_solid(d / "solid.h5", 3);
  const H5File f = H5File::open_read(d / "solid.h5");
  EXPECT_EQ(f.attribute_string("/", "kind"), "solid");
  EXPECT_NE(f.attribute_string("/", "blastsim").find('.'), std::string::npos);
  const auto steps = f.steps();
  ASSERT_EQ(steps.size(), 3u);
  EXPECT_EQ(steps[2].cycle, 2u);
  EXPECT_EQ(steps[2].group, "/steps/000002");
  EXPECT_DOUBLE_EQ(steps[2].time, 2e-4);
  EXPECT_EQ(f.shape("/steps/000001/connectivity"), (std::vector<std::uint64_t>{2, 3}));
  EXPECT_EQ(f.read_ints("/steps/000001/connectivity")[4], 3);
  EXPECT_DOUBLE_EQ(f.read_doubles("/steps/000002/velocity")[7], 1.0);
  EXPECT_EQ(f.attribute_string("/steps/000002/velocity", "unit"), "m/s");
  EXPECT_TRUE(f.exists("/steps/000002/stress"));
  EXPECT_FALSE(f.exists("/steps/000009/stress"));
  EXPECT_THROW(f.read_doubles("/steps/000009/stress"), H5Error);
  EXPECT_THROW(H5File::open_read(d / "missing.h5"), H5Error);
}

/// Every HDF DataItem of the XDMF: file, path and declared dimensions.
struct Reference {
  std::string file, path;
  std::vector<std::uint64_t> dims;
};
std::vector<Reference> references(const fs::path& xdmf) {
  std::ifstream in(xdmf);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  const std::regex item(R"re(Format="HDF"[^>]*Dimensions="([0-9 ]+)">([^:<]+):([^<]+)</DataItem>)re");
  std::vector<Reference> out;
  for (auto it = std::sregex_iterator(text.begin(), text.end(), item); it != std::sregex_iterator();
       ++it) {
    Reference r{(*it)[2], (*it)[3], {}};
    std::stringstream dims((*it)[1]);
    for (std::uint64_t d; dims >> d;) r.dims.push_back(d);
    out.push_back(r);
  }
  return out;
}

TEST(Xdmf, DescribesBothFilesAsOneTimeSeries) {
  const fs::path d = fresh_dir("xdmf");
  write_gas(d / "gas.h5", 3);
  write_solid(d / "solid.h5", 3);
  EXPECT_EQ(write_xdmf(d / "scene.xdmf", {d / "gas.h5", d / "solid.h5", d / "absent.h5"}), 3u);
  const auto refs = references(d / "scene.xdmf");
  // Per step: gas pressure; solid connectivity, coordinates, velocity, stress.
  ASSERT_EQ(refs.size(), 3u * 5u);
  for (const auto& r : refs) {
    const H5File f = H5File::open_read(d / r.file);
    ASSERT_TRUE(f.exists(r.path)) << r.file << ":" << r.path;
    auto shape = f.shape(r.path);  // the gas grid's arrays are declared on its one layer
    if (r.file == "gas.h5") shape.insert(shape.begin(), 1);
    EXPECT_EQ(shape, r.dims) << r.file << ":" << r.path;
  }
  std::ifstream in(d / "scene.xdmf");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  EXPECT_NE(text.find("<Time Value=\"0.00020000000000000001\"/>"), std::string::npos);
  EXPECT_NE(text.find("TopologyType=\"3DCoRectMesh\" Dimensions=\"1 4 5\""), std::string::npos);
  EXPECT_NE(text.find("Name=\"stress\" AttributeType=\"Matrix\" Center=\"Cell\""),
            std::string::npos);
  EXPECT_NE(text.find("Name=\"velocity\" AttributeType=\"Vector\" Center=\"Node\""),
            std::string::npos);
}

}  // namespace
}  // namespace blast::io
