// The restart state of wetted edges (solid_solver/restart/stream.hpp): the loads' edge lists
// follow the splits and the erosion, so they are state, not the scene's.
#include "solid_solver/loads/pressure.hpp"
#include "solid_solver/restart/stream.hpp"

#include <string>

namespace blast::solid::loads {

void save(restart::Writer& w, std::string_view name, const WettedEdges& e) {
  w.array(std::string(name) + ".a", e.a);
  w.array(std::string(name) + ".b", e.b);
}

WettedEdges load_edges(restart::Reader& r, std::string_view name, std::size_t nodes) {
  WettedEdges e;
  e.a = r.indices(std::string(name) + ".a", nodes);
  e.b = r.indices(std::string(name) + ".b", nodes, e.a.size());
  return e;
}

}  // namespace blast::solid::loads
