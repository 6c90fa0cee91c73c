#include "solid_solver/mesh/gmsh_mesh.hpp"

#include <fmt/format.h>
#include <gmsh.h>
#include <omp.h>

#include <cmath>
#include <fstream>
#include <mutex>
#include <unordered_map>
#include <vector>

namespace blast::solid::mesh {

namespace {

using json = nlohmann::json;

/// Gmsh is a global library: one session at a time, always finalized. gmsh::initialize()
/// sets OpenMP's thread count to its General.NumThreads (1): the session puts back the
/// count the process had (the scene's `solid.threads`, docs/SOLID.md "Threads"), else the
/// solid's loops would run on one thread after meshing whatever the scene asked.
class GmshSession {
 public:
  GmshSession() : threads_(omp_get_max_threads()) {
    lock_ = std::unique_lock<std::mutex>(mutex());
    gmsh::initialize();
    gmsh::option::setNumber("General.Terminal", 0);
    gmsh::model::add("blastsim");
  }
  ~GmshSession() {
    gmsh::finalize();
    omp_set_num_threads(threads_);
  }
  GmshSession(const GmshSession&) = delete;
  GmshSession& operator=(const GmshSession&) = delete;

 private:
  static std::mutex& mutex() {
    static std::mutex m;
    return m;
  }
  int threads_;  ///< OpenMP's thread count before the session
  std::unique_lock<std::mutex> lock_;
};

/// The 3-node triangles of the current Gmsh model; throws MeshError (via `what`) if the
/// model holds other 2D or any 3D elements.
Mesh extract(const std::string& what) {
  std::vector<int> types;
  std::vector<std::vector<std::size_t>> etags, ntags;
  gmsh::model::mesh::getElements(types, etags, ntags, -1, -1);
  for (int t : types) {
    std::string name;
    int dim = 0, order = 0, nodes = 0, primary = 0;
    std::vector<double> local;
    gmsh::model::mesh::getElementProperties(t, name, dim, order, nodes, local, primary);
    if ((dim == 2 && t != 2) || dim == 3)
      throw MeshError(fmt::format("{}: unsupported elements '{}' (dimension {}); blastsim needs "
                                  "3-node triangles in the plane",
                                  what, name, dim));
  }
  std::vector<std::size_t> tri_tags, tri_nodes;
  gmsh::model::mesh::getElementsByType(2, tri_tags, tri_nodes);
  if (tri_tags.empty())
    throw MeshError(fmt::format("{}: no triangles in the mesh (a 2D mesh of 3-node triangles "
                                "is needed)", what));
  std::vector<std::size_t> node_tags;
  std::vector<double> coord, param;
  gmsh::model::mesh::getNodes(node_tags, coord, param, -1, -1, false, false);
  std::unordered_map<std::size_t, std::size_t> where;
  where.reserve(node_tags.size());
  for (std::size_t k = 0; k < node_tags.size(); ++k) where.emplace(node_tags[k], k);
  Mesh m;
  std::unordered_map<std::size_t, std::int32_t> index;  // Gmsh tag -> our node, used nodes only
  m.tri.reserve(tri_nodes.size());
  for (std::size_t tag : tri_nodes) {
    auto it = index.find(tag);
    if (it == index.end()) {
      const auto w = where.find(tag);
      if (w == where.end())
        throw MeshError(fmt::format("{}: a triangle refers to node {} that does not exist", what, tag));
      const double z = coord[3 * w->second + 2];
      if (std::abs(z) > 1e-12 * (1 + std::abs(coord[3 * w->second])))
        throw MeshError(fmt::format("{}: node {} has z = {}; the mesh must lie in the plane z = 0",
                                    what, tag, z));
      it = index.emplace(tag, m.add_node(coord[3 * w->second], coord[3 * w->second + 1])).first;
    }
    m.tri.push_back(it->second);
  }
  return m;
}

double number(const json& j, const char* key) { return j.at(key).get<double>(); }

void set_size(double h) {
  gmsh::option::setNumber("Mesh.MeshSizeMin", h);
  gmsh::option::setNumber("Mesh.MeshSizeMax", h);
  gmsh::option::setNumber("Mesh.MeshSizeExtendFromBoundary", 1);
  gmsh::option::setNumber("Mesh.MeshSizeFromPoints", 0);
  gmsh::option::setNumber("Mesh.MeshSizeFromCurvature", 0);
}

namespace occ = gmsh::model::occ;
using HoleTest = std::function<bool(double, double)>;

/// One hole of the block: centre, size (side or diameter), shape.
struct Hole {
  double x, y, size;
  bool circle;
};

/// The hole object at `path` of a block of size lx x ly centred at (cx, cy); throws
/// MeshError if it does not fit inside the block.
Hole read_hole(const json& hole, const std::string& path, double cx, double cy, double lx, double ly) {
  const Hole out{cx + hole.at("offset")[0].get<double>(), cy + hole.at("offset")[1].get<double>(),
                 number(hole, "size"), hole.at("shape").get<std::string>() == "circle"};
  if (std::abs(out.x - cx) + out.size / 2 >= lx / 2 || std::abs(out.y - cy) + out.size / 2 >= ly / 2)
    throw MeshError(fmt::format(
        "{}: a hole of size {} m at offset ({}, {}) m does not fit inside the {} x {} m block; "
        "move it (offset) or shrink it (size)",
        path, out.size, out.x - cx, out.y - cy, lx, ly));
  return out;
}

/// Two holes that touch or overlap would make one cavity (or a sliver Gmsh cannot mesh):
/// refused, naming both. Circles by their distance, squares by their sides, a circle and a
/// square by the square around the circle (conservative).
void check_holes_apart(const std::vector<Hole>& holes) {
  for (std::size_t k = 0; k < holes.size(); ++k)
    for (std::size_t l = 0; l < k; ++l) {
      const Hole &a = holes[l], &b = holes[k];
      const double reach = 0.5 * (a.size + b.size);
      const bool apart = a.circle && b.circle
                             ? std::hypot(a.x - b.x, a.y - b.y) > reach
                             : std::abs(a.x - b.x) > reach || std::abs(a.y - b.y) > reach;
      if (!apart)
        throw MeshError(fmt::format(
            "solid.geometry.holes[{}] at ({}, {}) m and solid.geometry.holes[{}] at ({}, {}) m "
            "(sizes {} and {} m) touch or overlap; move them apart (offset)",
            l, a.x, a.y, k, b.x, b.y, a.size, b.size));
    }
}

/// Cuts the holes out of the block surface `block`; the hole-wall test: a boundary point
/// within h of a circular hole's wall (chords of the polygonal circle lie inside it), or on
/// a square hole's sides.
HoleTest cut_holes(int block, const std::vector<Hole>& holes, double h) {
  gmsh::vectorpair tools;
  for (const Hole& o : holes)
    tools.emplace_back(2, o.circle ? occ::addDisk(o.x, o.y, 0, o.size / 2, o.size / 2)
                                   : occ::addRectangle(o.x - o.size / 2, o.y - o.size / 2, 0,
                                                       o.size, o.size));
  gmsh::vectorpair res;
  std::vector<gmsh::vectorpair> map;
  occ::cut({{2, block}}, tools, res, map);
  return [holes, h](double px, double py) {
    for (const Hole& o : holes) {
      const double tol = 1e-6 * o.size;
      const bool on = o.circle ? std::hypot(px - o.x, py - o.y) <= o.size / 2 + tol + h
                               : std::abs(px - o.x) <= o.size / 2 + tol &&
                                     std::abs(py - o.y) <= o.size / 2 + tol;
      if (on) return true;
    }
    return false;
  };
}

/// A rectangle, or a block minus a square or circular hole (type block_with_hole) or minus
/// several (type block_with_holes), in the current model; the hole-wall test (none for a
/// rectangle).
HoleTest add_block(const json& geometry, const std::string& type, double h) {
  const double lx = geometry.at("size")[0].get<double>(), ly = geometry.at("size")[1].get<double>();
  const double cx = geometry.at("centre")[0].get<double>(), cy = geometry.at("centre")[1].get<double>();
  const int block = occ::addRectangle(cx - lx / 2, cy - ly / 2, 0, lx, ly);
  if (type == "rectangle") return {};
  std::vector<Hole> holes;
  if (type == "block_with_hole")
    holes.push_back(read_hole(geometry.at("hole"), "solid.geometry.hole", cx, cy, lx, ly));
  else
    for (std::size_t k = 0; k < geometry.at("holes").size(); ++k)
      holes.push_back(read_hole(geometry.at("holes")[k], fmt::format("solid.geometry.holes[{}]", k),
                                cx, cy, lx, ly));
  check_holes_apart(holes);
  return cut_holes(block, holes, h);
}

/// Walls of thickness `wall` around a rectangular cavity, open through the right wall when
/// open_end = "right"; the cavity-wall test.
HoleTest add_walled_chamber(const json& geometry) {
  const double lx = geometry.at("inner_size")[0].get<double>();
  const double ly = geometry.at("inner_size")[1].get<double>();
  const double w = number(geometry, "wall");
  const double cx = geometry.at("centre")[0].get<double>(), cy = geometry.at("centre")[1].get<double>();
  const bool open = geometry.at("open_end").get<std::string>() == "right";
  const int outer = occ::addRectangle(cx - lx / 2 - w, cy - ly / 2 - w, 0, lx + 2 * w, ly + 2 * w);
  // An open right end: the cavity runs through the right wall.
  const double cav_len = open ? lx + 2 * w : lx;
  const int cavity = occ::addRectangle(cx - lx / 2, cy - ly / 2, 0, cav_len, ly);
  gmsh::vectorpair res;
  std::vector<gmsh::vectorpair> map;
  occ::cut({{2, outer}}, {{2, cavity}}, res, map);
  const double tol = 1e-6 * std::min(lx, ly);
  return [=](double px, double py) {
    return px >= cx - lx / 2 - tol && px <= cx - lx / 2 + cav_len + tol &&
           std::abs(py - cy) <= ly / 2 + tol;
  };
}

/// The quarter of the ring a <= r <= b in x, y >= 0; the inner-wall test.
HoleTest add_quarter_ring(const json& geometry) {
  const double a = number(geometry, "inner_radius"), b = number(geometry, "outer_radius");
  if (b <= a)
    throw MeshError(fmt::format("solid.geometry.outer_radius must be > inner_radius, got {} "
                                "<= {} (m)", b, a));
  const int big = occ::addDisk(0, 0, 0, b, b);
  const int small = occ::addDisk(0, 0, 0, a, a);
  const int box = occ::addRectangle(0, 0, 0, b, b);
  gmsh::vectorpair ring, quarter;
  std::vector<gmsh::vectorpair> map;
  occ::cut({{2, big}}, {{2, small}}, ring, map);
  occ::intersect(ring, {{2, box}}, quarter, map);
  return [=](double px, double py) { return std::hypot(px, py) < 0.5 * (a + b); };
}

/// type "msh": the mesh file; every boundary edge off its bounding box counts as a hole wall.
GeneratedMesh from_msh(const json& geometry) {
  GeneratedMesh out;
  out.mesh = read_msh(geometry.at("file").get<std::string>(), "solid.geometry.file");
  const Box b = bounding_box(out.mesh);
  const double tol = 1e-9 * std::max(b.xmax - b.xmin, b.ymax - b.ymin);
  out.is_hole = [b, tol](double px, double py) {
    return px > b.xmin + tol && px < b.xmax - tol && py > b.ymin + tol && py < b.ymax - tol;
  };
  return out;
}

/// The built-in geometries, meshed by Gmsh at element size h.
GeneratedMesh generate(const json& geometry, const std::string& type, double h) {
  const std::string what = fmt::format("solid.geometry (type '{}')", type);
  GeneratedMesh out;
  GmshSession session;
  try {
    if (type == "rectangle" || type == "block_with_hole" || type == "block_with_holes")
      out.is_hole = add_block(geometry, type, h);
    else if (type == "walled_chamber")
      out.is_hole = add_walled_chamber(geometry);
    else if (type == "quarter_ring")
      out.is_hole = add_quarter_ring(geometry);
    else
      throw MeshError(fmt::format("{}: unknown geometry type", what));  // schema forbids it
    occ::synchronize();
    set_size(h);
    gmsh::model::mesh::generate(2);
  } catch (const MeshError&) {
    throw;
  } catch (const std::exception& e) {
    throw MeshError(fmt::format("{}: Gmsh failed: {}", what, e.what()));
  } catch (...) {
    throw MeshError(fmt::format("{}: Gmsh failed to mesh the geometry at element size {} m",
                                what, h));
  }
  out.mesh = extract(what);
  make_counter_clockwise(out.mesh, what);
  return out;
}

}  // namespace

Mesh read_msh(const std::filesystem::path& file, const std::string& key) {
  const std::string what = fmt::format("{} = '{}'", key, file.string());
  if (!std::filesystem::exists(file))
    throw MeshError(fmt::format("{}: no such file (relative paths are taken from the directory "
                                "the coupler was started in)", what));
  if (!std::ifstream(file).good()) throw MeshError(fmt::format("{}: cannot be read", what));
  GmshSession session;
  try {
    gmsh::open(file.string());
  } catch (...) {
    throw MeshError(fmt::format("{}: Gmsh cannot read it as a mesh file", what));
  }
  Mesh m = extract(what);
  make_counter_clockwise(m, what);
  return m;
}

GeneratedMesh make_mesh(const json& geometry, double h, bool reorder) {
  const std::string type = geometry.at("type").get<std::string>();
  GeneratedMesh out = type == "msh" ? from_msh(geometry) : generate(geometry, type, h);
  if (reorder) reorder_morton(out.mesh);
  return out;
}

}  // namespace blast::solid::mesh
