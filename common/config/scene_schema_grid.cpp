// blast::config — the `grid` section: the interface G-mesh shared by solid and gas, defined
// once for the whole scene.
#include "common/config/scene_schema_sections.hpp"

namespace blast::config {

ObjectSchema grid_section() {
  ObjectSchema grid(
      "the interface grid (G-mesh) of square cells on which solid and gas exchange fields");
  grid.vector("origin", nlohmann::json::array({0.0, 0.0}), 2, "m", Range::any(),
              "lower-left corner")
      .number("cell_size", Required{}, "m", Range::positive(), "side a of the square cells")
      .vector("cells", Required{}, 2, "", Range::closed(1, 100000),
              "cells in x and y: (nx+1)(ny+1) nodes", /*integers=*/true)
      .number("thickness", 1.0, "m", Range::positive(),
              "out-of-plane thickness (1 for plane strain)");
  return grid;
}

}  // namespace blast::config
