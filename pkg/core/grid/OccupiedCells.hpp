// The cells of a field update that hold anything, so that its passes skip the empty ones
// (doc/model.md section 3, "what an update costs"). An empty cell wholly in the region, with no
// mesh, has a known state: lambda = 0, vbar = 0, open, fluid fraction 1 and resistance 1, so its
// fluid velocity is its level's G_k. The binning zeroes only the cells the last update filled and
// visits only those this one fills; the level solve sums the other cells of a level by their count
// and writes G_k over the level before the visited cells. The per-cell vectors stay whole: every
// reader sees the field that passes over every cell give, to the round-off of the level sums.
#pragma once

#include "GridGeometry.hpp"

#include <algorithm>
#include <cstdint>
#include <vector>

namespace sfe {

struct OccupiedCells {
	bool enabled {true}; // false: every pass visits every cell (for comparison)
	// Whether `cells` lists every cell with particle volume (and the per-cell vectors are zero,
	// and the cell open, everywhere else); a pass over all cells leaves them unlisted.
	bool listed {true};
	std::vector<std::int64_t> cells; // cells given particle volume by the last binning
	std::vector<std::uint8_t> inList; // per cell: in cells
	// Whether `partial` lists the cells partly or wholly off the region (region fraction below 1),
	// for the region fractions the effective volume was last built from.
	bool partialListed {false};
	std::vector<std::int64_t> partial;
	// The cells the solve visits (cells and partial), grouped by level of the block: those of level
	// k are levelCells[levelStart[k] .. levelStart[k + 1]).
	std::vector<std::int64_t> levelStart, levelCells;

	void reset(std::size_t cellCount)
	{
		listed = true;
		cells.clear();
		inList.assign(cellCount, 0);
		partialListed = false;
		partial.clear();
	}
	void add(std::int64_t c)
	{
		if (inList[c]) return;
		inList[c] = 1;
		cells.push_back(c);
	}
	// Fills levelStart and levelCells from cells and partial, each cell once.
	void groupByLevel(const GridGeometry& grid)
	{
		const int levels = grid.levelCount();
		const std::int64_t nz = grid.shape[2], nyz = std::int64_t(grid.shape[1]) * grid.shape[2];
		const auto levelOf = [&](std::int64_t c) { return int(grid.axis == 2 ? c % nz : grid.axis == 1 ? (c / nz) % grid.shape[1] : c / nyz); };
		levelStart.assign(levels + 1, 0);
		for (std::int64_t c : cells) ++levelStart[levelOf(c) + 1];
		for (std::int64_t c : partial)
			if (!inList[c]) ++levelStart[levelOf(c) + 1];
		for (int k = 0; k < levels; ++k) levelStart[k + 1] += levelStart[k];
		levelCells.resize(levelStart[levels]);
		std::vector<std::int64_t> next(levelStart.begin(), levelStart.end() - 1);
		for (std::int64_t c : cells) levelCells[next[levelOf(c)]++] = c;
		for (std::int64_t c : partial)
			if (!inList[c]) levelCells[next[levelOf(c)]++] = c;
	}
	std::int64_t visitedOfLevel(int k) const { return levelStart[k + 1] - levelStart[k]; }
	template <class F> void forEachVisitedCellOfLevel(int k, F&& f) const
	{
		for (std::int64_t n = levelStart[k]; n < levelStart[k + 1]; ++n) f(levelCells[n]);
	}
};

// values[k] written to every cell of level k of the grid.
template <class T> void fillByLevel(const GridGeometry& grid, const std::vector<double>& values, std::vector<T>& out)
{
	const std::int64_t nx = grid.shape[0], ny = grid.shape[1], nz = grid.shape[2];
	T* o = out.data();
	for (std::int64_t i = 0; i < nx; ++i)
		for (std::int64_t j = 0; j < ny; ++j, o += nz) {
			if (grid.axis == 2)
				std::copy(values.begin(), values.begin() + nz, o);
			else
				std::fill(o, o + nz, values[grid.axis == 1 ? j : i]);
		}
}

} // namespace sfe
