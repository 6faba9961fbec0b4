// The field update (doc/model.md): the stored block chosen from the particles and the mesh, the
// particles placed on it, the mesh terms and the effective volume, the binned statistics and the
// flow model's solve. In a distributed run (state.reducer) each rank stores the block of its own
// particles padded by ghostBins, with the levels of all ranks' blocks; HaloLayout says what is
// exchanged. Collective then.
#pragma once

#include "FieldState.hpp"
#include "ModelSettings.hpp"
#include "ParticleSet.hpp"
#include "flow/FlowModel.hpp"
#include "grid/RegionFractions.hpp"

#include <optional>

namespace sfe {

// The stored cell of the whole grid's cell ijk (ParticleSet::outsideBlock off the block).
inline std::int64_t storedCellOf(const CellBlock& block, const std::array<int, 3>& ijk)
{
	return block.contains(ijk) ? block.index(ijk) : ParticleSet::outsideBlock;
}

// What a field update reads besides what it writes.
struct FieldUpdateInputs {
	const ModelSettings& settings;
	int refinement; // of the void fraction the law reads (FluidModel::refinementInUse)
	const GridGeometry& grid; // the whole grid
	bool compactStorage, skipEmptyCells;
	const std::optional<SourceMesh>& sourceMesh;
	const RegionFractions& region;
};

// Writes the field, the particles' stored cells, and the state's caches and field report.
LevelReport updateField(const FieldUpdateInputs& in, FlowModel& flowModel, ParticleSet& particles, FluidField& field, FieldState& state);

} // namespace sfe
