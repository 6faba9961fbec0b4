// The part of each cell of the whole grid inside the region (volumeCorrection, doc/model.md), with
// its sum per level. Scene state: computed in Python from the region and given whole.
#pragma once

#include "GridGeometry.hpp"

#include <cstdint>
#include <stdexcept>
#include <vector>

namespace sfe {

struct RegionFractions {
	std::vector<double> fraction;   // per cell of the whole grid; empty: every cell wholly inside
	std::vector<double> levelCells; // per level of the whole grid, the sum of its cells' fractions
	std::uint64_t version {0};      // counts the assignments: a cache built from them compares it

	// Throws std::invalid_argument when the fractions are not one per cell of the grid.
	void assign(const GridGeometry& grid, std::vector<double> fractions)
	{
		if (!fractions.empty() && std::int64_t(fractions.size()) != grid.cellCount())
			throw std::invalid_argument("volumeCorrection: the region fractions do not match the grid");
		fraction = std::move(fractions);
		++version;
		levelCells.assign(grid.levelCount(), 0.0);
		for (int k = 0; k < grid.levelCount(); ++k) grid.forEachCellOfLevel(k, [&](std::int64_t c) { levelCells[k] += of(c); });
	}
	double of(std::int64_t wholeCell) const { return fraction.empty() ? 1.0 : fraction[wholeCell]; }
};

} // namespace sfe
