#include "solid_solver/crack_flow.hpp"

#include "solid_solver/fracture/fracture.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace blast::solid {

namespace {

/// A crack face by the reference positions of its ends, the smaller end first.
struct FaceKey {
  std::array<double, 4> ends;
  std::size_t face;
  bool operator<(const FaceKey& o) const { return ends < o.ends; }
};

FaceKey key_of(const mesh::Mesh& m, const mesh::BoundaryEdges& b, std::size_t k) {
  const auto a = static_cast<std::size_t>(b.a[k]), c = static_cast<std::size_t>(b.b[k]);
  std::array<double, 2> p{m.x[a], m.y[a]}, q{m.x[c], m.y[c]};
  if (q < p) std::swap(p, q);
  return {{p[0], p[1], q[0], q[1]}, k};
}

/// The segment of the face pair (f, g): g's ends matched to f's by reference position.
grid::CrackSegment pair_segment(const fem::Solid& rock, const mesh::BoundaryEdges& b,
                                std::size_t f, std::size_t g) {
  const mesh::Mesh& m = rock.mesh();
  const auto a1 = static_cast<std::size_t>(b.a[f]), b1 = static_cast<std::size_t>(b.b[f]);
  auto a2 = static_cast<std::size_t>(b.b[g]), b2 = static_cast<std::size_t>(b.a[g]);
  if (m.x[a2] != m.x[a1] || m.y[a2] != m.y[a1]) std::swap(a2, b2);  // same orientation
  const double dx = rock.x[b1] - rock.x[a1], dy = rock.y[b1] - rock.y[a1];
  const double len = std::hypot(dx, dy);
  if (!(len > 0.0)) return {0, 0, 0, 0, 0.0};
  const double nx = dy / len, ny = -dx / len;  // outward: the solid is on the face's left
  const double gA = (rock.x[a2] - rock.x[a1]) * nx + (rock.y[a2] - rock.y[a1]) * ny;
  const double gB = (rock.x[b2] - rock.x[b1]) * nx + (rock.y[b2] - rock.y[b1]) * ny;
  // a linear gap: the resistances ∫ ds / w³ in series (docs/CRACK-FLOW.md §1)
  const double w3 = gA > 0.0 && gB > 0.0 ? 2 * gA * gA * gB * gB / (gA + gB) : 0.0;
  return {0.5 * (rock.x[a1] + rock.x[a2]), 0.5 * (rock.y[a1] + rock.y[a2]),
          0.5 * (rock.x[b1] + rock.x[b2]), 0.5 * (rock.y[b1] + rock.y[b2]), w3};
}

}  // namespace

void crack_segments(const fem::Solid& rock, const mesh::BoundaryEdges& boundary,
                    std::vector<grid::CrackSegment>& out) {
  out.clear();
  std::vector<FaceKey> faces;
  for (std::size_t k = 0; k < boundary.size(); ++k)
    if (boundary.side[k] == mesh::Side::crack) faces.push_back(key_of(rock.mesh(), boundary, k));
  std::sort(faces.begin(), faces.end());
  for (std::size_t k = 0; k + 1 < faces.size(); ++k)
    if (faces[k].ends == faces[k + 1].ends) {  // the two faces of one cracked edge
      out.push_back(pair_segment(rock, boundary, faces[k].face, faces[k + 1].face));
      ++k;
    }
}

coupling::Interface with_crack_flow(coupling::Interface iface, const nlohmann::json& cfg) {
  if (!cfg.at("crack_flow").get<bool>()) return iface;
  if (cfg.at("fracture").at("model").get<std::string>() == "none")
    throw std::invalid_argument(
        "solid.crack_flow = true: the cracks' permeability needs cracks; set "
        "solid.fracture.model = \"rankine\" or solid.crack_flow = false");
  const auto writes = cfg.at("writes").get<std::vector<std::string>>();
  for (const std::string& f : kCrackFields) {
    if (std::find(writes.begin(), writes.end(), f) == writes.end())
      throw std::invalid_argument(fmt::format(
          "solid.crack_flow = true but solid.writes = [{}] does not list \"{}\": give solid.writes "
          "= [\"solid_volume\", \"{}\"] (docs/CRACK-FLOW.md §1)",
          fmt::join(writes, ", "), f, fmt::join(kCrackFields, "\", \"")));
    iface.writes.push_back(f);
  }
  return iface;
}

void write_crack_flow(const fem::Solid& rock, coupling::Participant& participant) {
  if (!participant.hasData(kCrackFields[0])) return;
  const auto field = [&](std::size_t k) { return participant.writeData(kCrackFields[k]); };
  std::vector<grid::CrackSegment> segments;
  if (const fracture::Fracture* f = rock.fracture()) crack_segments(rock, f->boundary(), segments);
  grid::crack_moments(participant.grid(), segments,
                      {field(0), field(1), field(2), field(3), field(4), field(5)});
}

}  // namespace blast::solid
