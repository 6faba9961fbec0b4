// The grids of a geometric multigrid for a system whose unknowns are cells of a grid (the pressure
// model's open cells connected to the outlet): each coarser grid halves the cells along every axis
// that has more than one, and the prolongation carries a coarser grid's values to the finer one's
// unknowns. PETSc's multigrid (PCMG, PetscSystemSolver) does the rest: its smoothers, its cycle, the
// Galerkin coarse operators P^T K P and the direct solve on the coarsest grid.
//
// The prolongation is the cell-centred trilinear one: along an axis a fine cell takes 3/4 of its
// parent's value and 1/4 of the parent's neighbour on its own side, so that a field linear in
// space is carried exactly where no wall or missing cell intervenes. Beyond a wall (the grid's
// bounded end) the neighbour is left out; across a periodic end it is the cell at the other end.
// A coarse cell none of whose children is an unknown is no unknown of its grid: it is left out,
// and the weights of the others renormalised, so that no coarse value couples cells that a closed
// or unconnected region parts. Every row of a prolongation therefore sums to 1 (constants are
// carried exactly), and a coarse unknown is each of its children's parent.
#pragma once

#include <Eigen/SparseCore>
#include <array>
#include <cstdint>
#include <vector>

namespace sfe {

struct CellHierarchy {
	// prolongation[l] carries level l + 1 to level l (level 0: the unknowns given); its rows are
	// level l's unknowns, its columns level l + 1's.
	std::vector<Eigen::SparseMatrix<double, Eigen::RowMajor, int>> prolongation;
	std::vector<std::int64_t> unknowns; // per level
};

// The hierarchy down to a grid of at most `coarsest` unknowns, or until no axis can be halved.
// cells: each unknown's (i, j, k) on a grid of `shape` cells, in the order of the system's rows.
CellHierarchy buildCellHierarchy(const std::array<int, 3>& shape, const std::array<bool, 3>& periodic, const std::vector<std::array<int, 3>>& cells,
                                 std::int64_t coarsest);

} // namespace sfe
