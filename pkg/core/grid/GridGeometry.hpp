// Regular Eulerian grid over the bounding box of the region (doc/model.md section 1).
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cstdint>
#include <string>

namespace sfe {

using Vector3 = Eigen::Vector3d;

// Cells are stored in C order, (i, j, k) -> (i * ny + j) * nz + k, so a numpy array of shape
// (nx, ny, nz) views the same memory without copying.
struct GridGeometry {
	Vector3 origin {Vector3::Zero()};
	Vector3 cellSize {Vector3::Ones()};
	std::array<int, 3> shape {{1, 1, 1}};
	int axis {2}; // flow direction d: 0, 1 or 2
	// Along a periodic axis the grid spans exactly one period of the scene's periodic cell: the
	// last cell's upper face is the first cell's lower face (doc/model.md section 1, periodic cells).
	// A CellBlock's grid is periodic along an axis only where the block spans the whole axis.
	std::array<bool, 3> periodic {{false, false, false}};
	bool anyPeriodic() const { return periodic[0] || periodic[1] || periodic[2]; }
	// i taken modulo the cell count along a periodic axis a (i within one period of the grid), else as is.
	int wrapIndex(int a, int i) const
	{
		if (!periodic[a]) return i;
		return i < 0 ? i + shape[a] : i >= shape[a] ? i - shape[a] : i;
	}

	std::int64_t cellCount() const { return std::int64_t(shape[0]) * shape[1] * shape[2]; }
	std::int64_t index(int i, int j, int k) const { return (std::int64_t(i) * shape[1] + j) * shape[2] + k; }
	std::int64_t index(const std::array<int, 3>& ijk) const { return index(ijk[0], ijk[1], ijk[2]); }
	int levelCount() const { return shape[axis]; }
	int cellsPerLevel() const { return int(cellCount() / shape[axis]); }
	double cellVolume() const { return cellSize.prod(); }
	// Area A = h_a h_b of one cell seen along the flow direction.
	double cellArea() const { return cellVolume() / cellSize[axis]; }
	Vector3 upper() const { return origin + cellSize.cwiseProduct(Vector3(shape[0], shape[1], shape[2])); }

	// Cell holding x, or -1 when x is outside the closed box [origin, upper()] or not finite.
	std::int64_t cellOf(const Vector3& x) const;
	// The (i, j, k) of the cell holding x; false (ijk unset) where cellOf gives -1. Inline: it runs
	// for every particle at every step.
	bool indicesOf(const Vector3& x, std::array<int, 3>& ijk) const
	{
		for (int a = 0; a < 3; ++a) {
			const double s = (x[a] - origin[a]) / cellSize[a];
			// The negated comparison also rejects NaN.
			if (!(s >= 0.0 && s <= double(shape[a]))) return false;
			ijk[a] = std::min(int(s), shape[a] - 1); // the upper face belongs to the last cell
		}
		return true;
	}
	// The n-th cell (0 <= n < cellsPerLevel()) of level k, walking the two other axes.
	std::int64_t levelCell(int level, int n) const;
	// f(c) for every cell of a level, in levelCell order, without a division per cell.
	template <class F> void forEachCellOfLevel(int level, F&& f) const
	{
		const int a = (axis + 1) % 3, b = (axis + 2) % 3;
		std::array<int, 3> ijk {{0, 0, 0}};
		ijk[axis] = level;
		const std::int64_t base = index(ijk);
		ijk[axis] = 0;
		ijk[a] = 1;
		const std::int64_t strideA = index(ijk);
		ijk[a] = 0;
		ijk[b] = 1;
		const std::int64_t strideB = index(ijk);
		for (int i = 0; i < shape[a]; ++i)
			for (int j = 0; j < shape[b]; ++j) f(base + i * strideA + j * strideB);
	}
};

// A box of cells [lo, hi] (inclusive) of a grid, seen as a grid of its own with the same cells.
// The fields are stored only on the block that holds particles and mesh (FluidModel).
struct CellBlock {
	std::array<int, 3> lo {{0, 0, 0}}, hi {{0, 0, 0}};
	GridGeometry grid;

	CellBlock() = default;
	CellBlock(const GridGeometry& whole, const std::array<int, 3>& lo, const std::array<int, 3>& hi);
	explicit CellBlock(const GridGeometry& whole) : CellBlock(whole, {{0, 0, 0}}, {{whole.shape[0] - 1, whole.shape[1] - 1, whole.shape[2] - 1}}) { }
	bool contains(const std::array<int, 3>& ijk) const
	{
		for (int a = 0; a < 3; ++a)
			if (ijk[a] < lo[a] || ijk[a] > hi[a]) return false;
		return true;
	}
	// Block cell of the whole grid's cell ijk, which must be inside.
	std::int64_t index(const std::array<int, 3>& ijk) const { return grid.index(ijk[0] - lo[0], ijk[1] - lo[1], ijk[2] - lo[2]); }
	int firstLevel() const { return lo[grid.axis]; }
	// f(ijk of the whole grid, index on the block) for every cell of the block, in C order.
	template <class F> void forEachCell(F&& f) const
	{
		std::int64_t c = 0;
		for (int i = lo[0]; i <= hi[0]; ++i)
			for (int j = lo[1]; j <= hi[1]; ++j)
				for (int k = lo[2]; k <= hi[2]; ++k) f(std::array<int, 3> {{i, j, k}}, c++);
	}
	bool operator==(const CellBlock& o) const { return lo == o.lo && hi == o.hi; }
};

// The grid with each cell split r times along every axis (the same box, origin and periodic axes).
inline GridGeometry refinedGrid(const GridGeometry& g, int r)
{
	GridGeometry fine = g;
	for (int a = 0; a < 3; ++a) {
		fine.shape[a] = g.shape[a] * r;
		fine.cellSize[a] = g.cellSize[a] / r;
	}
	return fine;
}

// The finer cells of block b of whole, on refinedGrid(whole, r): its grid is refinedGrid(b.grid, r).
inline CellBlock refinedBlock(const CellBlock& b, const GridGeometry& whole, int r)
{
	std::array<int, 3> lo, hi;
	for (int a = 0; a < 3; ++a) lo[a] = b.lo[a] * r, hi[a] = (b.hi[a] + 1) * r - 1;
	return CellBlock(refinedGrid(whole, r), lo, hi);
}

struct GridRequest {
	Vector3 lower, upper;
	double maxDiameter {0};      // D, the largest particle diameter in the group
	double cellSizeRelative {5}; // h0 = cellSizeRelative * D
	int axis {2};
	std::int64_t maxCells {8000000};
};

struct GridSizing {
	GridGeometry geometry;
	double requestedSize {0};    // h0
	bool raisedToDiameter {false};
};

// Applies the sizing rules: h0 raised to D if smaller, n_i = max(1, floor(L_i / h0)), h_i = L_i / n_i.
// Throws std::invalid_argument for an empty or inverted box, a box thinner than D along an axis
// (it holds no cell of at least one diameter) or a non-positive D, and
// std::length_error, naming the counts and the fix, when the grid has more than maxCells cells.
GridSizing sizeGrid(const GridRequest& request);

} // namespace sfe
