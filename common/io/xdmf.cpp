#include "common/io/xdmf.hpp"

#include "common/io/h5_file.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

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

/// Three numbers in the XDMF text, z y x, as doubles: a reader takes an XML DataItem without
/// a Precision as floats (VTK's do), which puts a grid of cell size 1/12 m 6e-8 m off.
std::string xml_triple(double z, double y, double x) {
  return fmt::format(
      "<DataItem Format=\"XML\" NumberType=\"Float\" Precision=\"8\" Dimensions=\"3\">"
      "{:.17g} {:.17g} {:.17g}</DataItem>",
      z, y, x);
}

const char* attribute_type(const std::vector<std::uint64_t>& shape, bool structured) {
  const std::size_t rank = structured ? 2 : 1;  // the gas grid's node arrays are 2-D
  if (shape.size() == rank) return "Scalar";
  return shape.back() == 2 || shape.back() == 3 ? (shape.back() == 2 ? "Vector" : "Matrix")
                                                : "Matrix";
}

/// The XDMF grid of one step of a gas file: a one-layer 3DCoRectMesh, as XDMF orders
/// everything z y x. (A 2DCoRectMesh with ORIGIN_DXDY is read by VTK's XDMF readers, those
/// of ParaView 5.11, as the plane x = 0 with the grid's x along y and its y along z.)
std::string gas_grid(const H5File& f, const std::string& block_name, const std::string& rel,
                     const StepInfo& step, double time) {
  const auto origin = f.attribute_doubles("/", "origin");
  const double a = f.attribute_double("/", "cell_size");
  const auto cells = f.attribute_doubles("/", "cells");
  const auto nx = static_cast<std::uint64_t>(cells.at(0)) + 1;
  const auto ny = static_cast<std::uint64_t>(cells.at(1)) + 1;
  std::ostringstream g;
  g << fmt::format(
      "        <Grid Name=\"{}\" GridType=\"Uniform\">\n"
      "          <Time Value=\"{:.17g}\"/>\n"
      "          <Topology TopologyType=\"3DCoRectMesh\" Dimensions=\"1 {} {}\"/>\n"
      "          <Geometry GeometryType=\"ORIGIN_DXDYDZ\">\n"
      "            {}\n            {}\n"
      "          </Geometry>\n",
      block_name, time, ny, nx, xml_triple(0.0, origin.at(1), origin.at(0)),
      xml_triple(a, a, a));  // dz: any, one layer
  for (const auto& name : f.datasets(step.group)) {
    const std::string path = step.group + "/" + name;
    const auto shape = f.shape(path);
    // Declared with the mesh's layer in front (1 ny+1 nx+1 ...), as the same values in the
    // same order: VTK's XDMF 2 reader reads the HDF5 array through the mesh's 3-D extent
    // and, declared 2-D, takes only its first ny+1 values.
    std::vector<std::uint64_t> dims{1};
    dims.insert(dims.end(), shape.begin(), shape.end());
    g << fmt::format(
        "          <Attribute Name=\"{}\" AttributeType=\"{}\" Center=\"Node\">\n"
        "            {}\n          </Attribute>\n",
        name, attribute_type(shape, true), data_item(rel, path, dims, false));
  }
  g << "        </Grid>\n";
  return g.str();
}

/// The XDMF grid of one step of a solid file: triangles over XY coordinates, which VTK's
/// readers put in the plane z = 0, the gas grid's.
std::string solid_grid(const H5File& f, const std::string& block_name, const std::string& rel,
                       const StepInfo& step, double time) {
  const std::string conn = step.group + "/connectivity", coords = step.group + "/coordinates";
  const auto cshape = f.shape(conn), xshape = f.shape(coords);
  std::ostringstream g;
  g << fmt::format(
      "        <Grid Name=\"{}\" GridType=\"Uniform\">\n"
      "          <Time Value=\"{:.17g}\"/>\n"
      "          <Topology TopologyType=\"Triangle\" NumberOfElements=\"{}\">\n"
      "            {}\n          </Topology>\n"
      "          <Geometry GeometryType=\"XY\">\n            {}\n          </Geometry>\n",
      block_name, time, cshape.at(0), data_item(rel, conn, cshape, true),
      data_item(rel, coords, xshape, false));
  for (const auto& name : f.datasets(step.group)) {
    if (name == "connectivity" || name == "coordinates") continue;
    const std::string path = step.group + "/" + name;
    const auto shape = f.shape(path);
    const char* centre = shape.at(0) == xshape.at(0) ? "Node" : "Cell";
    g << fmt::format(
        "          <Attribute Name=\"{}\" AttributeType=\"{}\" Center=\"{}\">\n"
        "            {}\n          </Attribute>\n",
        name, attribute_type(shape, false), centre, data_item(rel, path, shape, false));
  }
  g << "        </Grid>\n";
  return g.str();
}

/// Output times of all files: a time that agrees with an earlier one to 1e-12 relative is
/// that time, so that every block is shown at it.
class OutputTimes {
 public:
  double key_for(double t) {
    for (const double k : times_)
      if (std::abs(k - t) <= 1e-12 * std::max(1.0, std::abs(t))) return k;
    times_.push_back(t);
    return t;
  }
  std::size_t size() const { return times_.size(); }

 private:
  std::vector<double> times_;
};

/// One block of the scene: the time series of one file, named by its kind (by kind and file
/// when two files are of one kind).
std::string block(const H5File& f, const fs::path& file, const fs::path& folder,
                  std::vector<std::string>& names, OutputTimes& times) {
  const std::string kind = f.attribute_string("/", "kind");
  std::string name = kind;
  if (std::ranges::find(names, name) != names.end()) name += "-" + file.stem().string();
  names.push_back(name);
  const std::string rel = fs::relative(file, folder).string();
  std::ostringstream b;
  b << fmt::format("      <Grid Name=\"{}\" GridType=\"Collection\" CollectionType=\"Temporal\">\n",
                   name);
  for (const auto& step : f.steps()) {
    const double t = times.key_for(step.time);
    b << (kind == "gas" ? gas_grid(f, name, rel, step, t) : solid_grid(f, name, rel, step, t));
  }
  b << "      </Grid>\n";
  return b.str();
}

}  // namespace

std::size_t write_xdmf(const fs::path& xdmf, const std::vector<fs::path>& h5_files) {
  OutputTimes times;
  std::vector<std::string> names;
  std::ostringstream blocks;
  for (const auto& file : h5_files) {
    if (!fs::exists(file)) continue;
    const H5File f = H5File::open_read(file);
    if (!f.steps().empty()) blocks << block(f, file, xdmf.parent_path(), names, times);
  }
  std::ofstream out(xdmf);
  out << "<?xml version=\"1.0\" ?>\n<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n"
         "<Xdmf Version=\"2.0\">\n  <Domain>\n"
         "    <Grid Name=\"blastsim\" GridType=\"Collection\" CollectionType=\"Spatial\">\n"
      << blocks.str() << "    </Grid>\n  </Domain>\n</Xdmf>\n";
  if (!out) throw H5Error("cannot write " + xdmf.string());
  return times.size();
}

}  // namespace blast::io
