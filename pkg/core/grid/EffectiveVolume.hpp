// The effective volume of the stored cells, V_c^eff = V_c (part inside the region) (part outside a
// closed solid mesh) with volumeCorrection, and the list of the cells partly outside the region;
// rebuilt only when what it is built from changed (at every update with a mesh).
#pragma once

#include "RegionFractions.hpp"
#include "flow/FluidField.hpp"

#include <cstdint>

namespace sfe {

// What the stored effective volume was built from.
struct EffectiveVolumeKey {
	std::uint64_t regionFractionVersion {~std::uint64_t(0)};
	bool corrected {false}, meshed {false};
	double cellVolume {0};
	bool operator==(const EffectiveVolumeKey& o) const
	{
		return regionFractionVersion == o.regionFractionVersion && corrected == o.corrected && meshed == o.meshed && cellVolume == o.cellVolume;
	}
};

// Writes field.effectiveVolume, field.regionFraction, field.occupied.partial and each stored level's
// region cells (field.levelRegionCells: the cells no block holds count as empty open ones in the
// solve). closedMesh: the mesh of this update is closed and solid. built: what the stored volume
// was built from, updated here.
void updateEffectiveVolume(FluidField& field, const GridGeometry& whole, const RegionFractions& region, bool volumeCorrection, bool closedMesh,
                           EffectiveVolumeKey& built);

} // namespace sfe
