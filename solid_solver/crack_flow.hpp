// blast::solid — what the rock tells the gas about its open cracks (solid.crack_flow,
// docs/CRACK-FLOW.md §1): each pair of crack faces (the two boundary edges that node
// splitting made of one cracked edge) is a crack segment from the mid-point of its two
// first ends to the mid-point of its two second ends, with the hydraulic aperture of a gap
// that varies linearly between the end gaps g_A and g_B (normal to the face, positive open):
//     w³ = 2 g_A² g_B² / (g_A + g_B)   (the plates' resistances in series; 0 if an end is shut)
// The gas receives the cubic-law moments of these segments' line density per G-cell as six
// fields (common/grid/crack_permeability.hpp), written at every window end.
#pragma once

#include "common/coupling/participant.hpp"
#include "common/grid/crack_permeability.hpp"
#include "solid_solver/fem/solid.hpp"
#include "solid_solver/mesh/mesh.hpp"

#include <nlohmann/json.hpp>

#include <array>
#include <string>
#include <vector>

namespace blast::solid {

/// The fields of the cracks' line moments (m², per G-cell at its lower-left node, in the order
/// of grid::CrackMoments): the tensor xx, yy, xy and px, py, ss (docs/CRACK-FLOW.md §2).
inline const std::array<std::string, 6> kCrackFields{
    "crack_permeability_xx", "crack_permeability_yy", "crack_permeability_xy",
    "crack_permeability_px", "crack_permeability_py", "crack_permeability_ss"};

/// The open crack segments of `rock` from its crack faces in `boundary` (Side::crack),
/// paired by their reference positions (a split node keeps its original's), into `out`.
/// Segments whose faces touch or overlap (contact) have w³ = 0.
void crack_segments(const fem::Solid& rock, const mesh::BoundaryEdges& boundary,
                    std::vector<grid::CrackSegment>& out);

/// The interface with the crack fields added when `cfg` (the resolved scene["solid"]) has
/// crack_flow = true. Throws std::invalid_argument naming solid.crack_flow when it is on
/// without solid.fracture.model = rankine, or when solid.writes does not list the fields.
coupling::Interface with_crack_flow(coupling::Interface iface, const nlohmann::json& cfg);

/// At a window end: the crack fields into their slots when this run exchanges them.
void write_crack_flow(const fem::Solid& rock, coupling::Participant& participant);

}  // namespace blast::solid
