#include "solid_solver/restart/model.hpp"

namespace blast::solid::restart {

namespace {

/// The load whose edges follow the splits (nullptr: none, or one without edges).
const loads::EdgeLoad* edge_load(const Model& m) {
  return dynamic_cast<const loads::EdgeLoad*>(m.solid->load());
}

}  // namespace

void save(Writer& w, const Model& m) {
  m.solid->save(w);
  w.flag("model.has_fracture", m.fracture() != nullptr);
  if (const fracture::Fracture* f = m.fracture()) f->save(w);
  const loads::EdgeLoad* load = edge_load(m);
  w.flag("model.has_edge_load", load != nullptr);
  if (load != nullptr) load->save(w);
}

void load(Reader& r, Model& m) {
  m.solid->load(r);
  const bool fracture = r.flag("model.has_fracture");
  r.check(fracture == (m.fracture() != nullptr), "model.has_fracture",
          fracture ? "the state has a fracture model, the scene's solid none"
                   : "the scene's solid has a fracture model, the state none");
  if (fracture::Fracture* f = m.fracture()) f->load(r);
  auto* load = const_cast<loads::EdgeLoad*>(edge_load(m));
  const bool has_load = r.flag("model.has_edge_load");
  r.check(has_load == (load != nullptr), "model.has_edge_load",
          has_load ? "the state has a load on wetted edges, the scene's solid none"
                   : "the scene's solid has a load on wetted edges, the state none");
  if (load != nullptr) load->load(r, m.solid->nodes());
}

}  // namespace blast::solid::restart
