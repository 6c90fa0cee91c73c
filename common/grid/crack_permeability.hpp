// blast::grid — the permeability of open cracks homogenised onto the G-mesh, per G-cell
// (docs/CRACK-FLOW.md derives it):
//
//     k_cell = sum over the crack segments s in the cell of  w_s³ l_s / (12 a²) t_s t_sᵀ   (m²)
//
// w_s³ the cube of the segment's hydraulic aperture, l_s its length inside the cell, t_s its
// unit direction, a² the cell's area. Assumptions: each segment is a pair of parallel plates
// (the cubic law, laminar flow), the cell's flow is the cracks' own (no matrix flow here; the
// gas adds eq. 16's), no tortuosity inside a cell (a segment's flux follows t_s). Divided by
// the gas viscosity, k_cell is the cell's mobility tensor of the gas (m²/(Pa s)).
//
// Layout: cell (i, j) is stored at the index of its lower-left G-node, node(i, j) = i +
// (nx+1) j, so that the tensor travels as three ordinary per-G-node fields; the entries of the
// last node row and column (no cell) are 0. A segment lying on a grid line counts in the cell
// above it (or to its right): the sum over the cells it touches is the same.
//
// The gas carries each crack on its own line (docs/CRACK-FLOW.md §2): its element matrix is
// the line integral ∫ (w³/12 mu) rho (B t)(B t)ᵀ ds with B the Q1 gradients on the segment.
// B t is affine in the cell's local coordinates (xi, eta) in [-1, 1]², so that integral needs
// six moments of the crack's line density per cell (m², all divided by a²):
//     xx, yy, xy = ∫ w³/12 t tᵀ ds           (the tensor above)
//     px = ∫ w³/12 tx v ds,  py = ∫ w³/12 ty v ds,  ss = ∫ w³/12 v² ds,   v = tx eta + ty xi
// A tensor spread evenly over the cell has px = py = 0 and ss = (xx + yy) / 3.
#pragma once

#include "common/grid/grid.hpp"

#include <span>

namespace blast::grid {

/// One straight piece of crack between (x0, y0) and (x1, y1) (m), with the cube of its
/// hydraulic aperture (m³; <= 0: closed, it adds nothing).
struct CrackSegment {
  double x0, y0, x1, y1;
  double aperture_cubed;
};

/// The six per-cell moments of the cracks' line density (m², layout as above), in the order
/// of the fields xx, yy, xy, px, py, ss.
struct CrackMoments {
  std::span<double> xx, yy, xy, px, py, ss;
};

/// The six moments of the segments (each field node_count() values, overwritten). Parts of
/// segments outside the grid are dropped.
void crack_moments(const Grid& g, std::span<const CrackSegment> segments, const CrackMoments& m);

/// The three components of k_cell (m²) into kxx, kyy, kxy (node_count() values each,
/// overwritten). Parts of segments outside the grid are dropped.
void crack_permeability(const Grid& g, std::span<const CrackSegment> segments,
                        std::span<double> kxx, std::span<double> kyy, std::span<double> kxy);

/// Adds one segment's contribution (kxx, kyy, kxy as above, not cleared).
void add_crack_segment(const Grid& g, const CrackSegment& s, std::span<double> kxx,
                       std::span<double> kyy, std::span<double> kxy);

/// The length of the segment inside cell (i, j) (m), by the same walk: for tests.
double length_in_cell(const Grid& g, const CrackSegment& s, std::int64_t i, std::int64_t j);

}  // namespace blast::grid
