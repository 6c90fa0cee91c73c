#include "common/io/xdmf.hpp"

#include "common/io/h5_file.hpp"

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>

namespace blast::io {
namespace fs = std::filesystem;

namespace {

std::string dims_text(const std::vector<std::uint64_t>& shape) {
  std::string s;
  for (std::size_t i = 0; i < shape.size(); ++i) s += (i ? " " : "") + std::to_string(shape[i]);
  return s;
}

std::string data_item(const std::string& file, const std::string& path,
                      const std::vector<std::uint64_t>& shape, bool integer) {
  return fmt::format(
      "<DataItem Format=\"HDF\" NumberType=\"{}\" Precision=\"8\" Dimensions=\"{}\">{}:{}"
      "</DataItem>",
      integer ? "Int" : "Float", dims_text(shape), file, path);
}

const char* attribute_type(const std::vector<std::uint64_t>& shape, bool structured) {
  const std::size_t rank = structured ? 2 : 1;  // the gas grid's node arrays are 2-D
  if (shape.size() == rank) return "Scalar";
  return shape.back() == 2 || shape.back() == 3 ? (shape.back() == 2 ? "Vector" : "Matrix")
                                                 : "Matrix";
}

/// The XDMF grid of one step of a gas file.
std::string gas_grid(const H5File& f, const std::string& rel, const StepInfo& step) {
  const auto origin = f.attribute_doubles("/", "origin");
  const double a = f.attribute_double("/", "cell_size");
  const auto cells = f.attribute_doubles("/", "cells");
  const auto nx = static_cast<std::uint64_t>(cells.at(0)) + 1;
  const auto ny = static_cast<std::uint64_t>(cells.at(1)) + 1;
  std::ostringstream g;
  g << fmt::format("      <Grid Name=\"gas\" GridType=\"Uniform\">\n"
                   "        <Topology TopologyType=\"2DCoRectMesh\" Dimensions=\"{} {}\"/>\n"
                   "        <Geometry GeometryType=\"ORIGIN_DXDY\">\n"
                   "          <DataItem Format=\"XML\" Dimensions=\"2\">{:.17g} {:.17g}</DataItem>\n"
                   "          <DataItem Format=\"XML\" Dimensions=\"2\">{:.17g} {:.17g}</DataItem>\n"
                   "        </Geometry>\n",
                   ny, nx, origin.at(1), origin.at(0), a, a);
  for (const auto& name : f.datasets(step.group)) {
    const std::string path = step.group + "/" + name;
    const auto shape = f.shape(path);
    g << fmt::format("        <Attribute Name=\"{}\" AttributeType=\"{}\" Center=\"Node\">\n"
                     "          {}\n        </Attribute>\n",
                     name, attribute_type(shape, true), data_item(rel, path, shape, false));
  }
  g << "      </Grid>\n";
  return g.str();
}

/// The XDMF grid of one step of a solid file.
std::string solid_grid(const H5File& f, const std::string& rel, const StepInfo& step) {
  const std::string conn = step.group + "/connectivity", coords = step.group + "/coordinates";
  const auto cshape = f.shape(conn), xshape = f.shape(coords);
  std::ostringstream g;
  g << fmt::format("      <Grid Name=\"solid\" GridType=\"Uniform\">\n"
                   "        <Topology TopologyType=\"Triangle\" NumberOfElements=\"{}\">\n"
                   "          {}\n        </Topology>\n"
                   "        <Geometry GeometryType=\"XY\">\n          {}\n        </Geometry>\n",
                   cshape.at(0), data_item(rel, conn, cshape, true),
                   data_item(rel, coords, xshape, false));
  for (const auto& name : f.datasets(step.group)) {
    if (name == "connectivity" || name == "coordinates") continue;
    const std::string path = step.group + "/" + name;
    const auto shape = f.shape(path);
    const char* centre = shape.at(0) == xshape.at(0) ? "Node" : "Cell";
    g << fmt::format("        <Attribute Name=\"{}\" AttributeType=\"{}\" Center=\"{}\">\n"
                     "          {}\n        </Attribute>\n",
                     name, attribute_type(shape, false), centre,
                     data_item(rel, path, shape, false));
  }
  g << "      </Grid>\n";
  return g.str();
}

}  // namespace

std::size_t write_xdmf(const fs::path& xdmf, const std::vector<fs::path>& h5_files) {
  // Time -> the grids written at that time, in file order. Times that agree to 1e-12
  // relative are one output time.
  std::map<double, std::vector<std::string>> at_time;
  auto key_for = [&](double t) {
    for (const auto& [k, v] : at_time)
      if (std::abs(k - t) <= 1e-12 * std::max(1.0, std::abs(t))) return k;
    return t;
  };
  for (const auto& file : h5_files) {
    if (!fs::exists(file)) continue;
    const H5File f = H5File::open_read(file);
    const std::string kind = f.attribute_string("/", "kind");
    const std::string rel = fs::relative(file, xdmf.parent_path()).string();
    for (const auto& step : f.steps()) {
      const std::string grid = kind == "gas" ? gas_grid(f, rel, step) : solid_grid(f, rel, step);
      at_time[key_for(step.time)].push_back(grid);
    }
  }
  std::ofstream out(xdmf);
  out << "<?xml version=\"1.0\" ?>\n<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n"
         "<Xdmf Version=\"2.0\">\n  <Domain>\n"
         "    <Grid Name=\"blastsim\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (const auto& [t, grids] : at_time) {
    out << "    <Grid Name=\"step\" GridType=\"Collection\" CollectionType=\"Spatial\">\n"
        << fmt::format("      <Time Value=\"{:.17g}\"/>\n", t);
    for (const auto& g : grids) out << g;
    out << "    </Grid>\n";
  }
  out << "    </Grid>\n  </Domain>\n</Xdmf>\n";
  if (!out) throw H5Error("cannot write " + xdmf.string());
  return at_time.size();
}

}  // namespace blast::io
