#include "EffectiveVolume.hpp"

namespace sfe {

void updateEffectiveVolume(FluidField& field, const GridGeometry& whole, const RegionFractions& region, bool volumeCorrection, bool closedMesh,
                           EffectiveVolumeKey& built)
{
	const CellBlock& block = field.block;
	const GridGeometry& stored = block.grid;
	const std::int64_t n = stored.cellCount();
	const bool corrected = volumeCorrection && !region.fraction.empty();
	field.meshInEffectiveVolume = volumeCorrection && closedMesh;
	// Without a mesh the effective volume changes only with the region fractions and the cells.
	const EffectiveVolumeKey key {region.version, corrected, field.hasMesh(), stored.cellVolume()};
	if (field.hasMesh() || !field.occupied.partialListed || !(key == built)) {
		if (corrected) {
			field.regionFraction.resize(n);
			for (int i = 0; i < stored.shape[0]; ++i)
				for (int j = 0; j < stored.shape[1]; ++j)
					for (int k = 0; k < stored.shape[2]; ++k)
						field.regionFraction[stored.index(i, j, k)] = region.fraction[whole.index(i + block.lo[0], j + block.lo[1], k + block.lo[2])];
		} else
			field.regionFraction.clear();
		field.occupied.partial.clear();
		for (std::int64_t c = 0; c < n; ++c) {
			field.effectiveVolume[c] = stored.cellVolume() * field.openFraction(c);
			if (field.inRegion(c) < 1) field.occupied.partial.push_back(c);
		}
		field.occupied.partialListed = true;
		built = key;
	}
	field.levelRegionCells.resize(field.levelCount());
	for (int k = 0; k < field.levelCount(); ++k)
		field.levelRegionCells[k] = corrected ? region.levelCells[k + field.firstLevel] : double(whole.cellsPerLevel());
}

} // namespace sfe
