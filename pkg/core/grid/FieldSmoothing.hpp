// Smoothing of the binned cell sums (doc/model.md section 2, `smoothing`): each pass applies the
// filter [1/4, 1/2, 1/4] along each axis of the grid, so that a cell keeps half of what it holds and
// gives a quarter to each neighbour. A pass spreads a cell's content over about one cell (variance
// h^2 / 2 per axis) and removes the grid's shortest wave, the one that alternates from cell to cell,
// entirely: a pattern one cell long cannot drive the forces.
// - The sum over the grid is conserved to round-off: at a grid face that is not periodic the quarter
//   that would leave stays in the face cell; along a periodic axis it goes round.
// - On a stored block, the result equals the whole grid's in every cell at least `passes` cells
//   inside the block's edge (the edge is then empty, or the grid's own face).
#pragma once

#include "GridGeometry.hpp"

#include <vector>

namespace sfe {

// values: one per cell of grid, C order (double or Eigen::Vector3d).
void smoothCells(const GridGeometry& grid, int passes, std::vector<double>& values);
void smoothCells(const GridGeometry& grid, int passes, std::vector<Eigen::Vector3d>& values);
// The same along the two axes across the grid's flow direction d only.
void smoothCellsAcross(const GridGeometry& grid, int passes, std::vector<double>& values);
// values: one per level of grid, along its axis d.
void smoothLevels(const GridGeometry& grid, int passes, std::vector<double>& values);

} // namespace sfe
