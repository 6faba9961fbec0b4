#include "WholeGridField.hpp"

namespace sfe {

FluidField expandField(const FluidField& field, const GridGeometry& geometry, const FlowModel& flowModel, const std::vector<double>& regionFraction)
{
	FluidField whole;
	whole.resize(geometry);
	whole.regionFraction = regionFraction;
	whole.meshInEffectiveVolume = field.meshInEffectiveVolume;
	whole.clippedCells = field.clippedCells;
	whole.emptyLevelVelocity = field.emptyLevelVelocity;
	whole.inflowCells = field.inflowCells;
	const bool vector = fluidVelocityComponents(flowModel) == 3;
	const bool solvedVector = field.holdsVelocityVector();
	if (vector) whole.fluidVelocityVector.assign(std::size_t(geometry.cellCount()), Eigen::Vector3d::Zero());
	for (int k = 0; k < geometry.levelCount(); ++k) whole.emptyCellVelocity[k] = field.emptyCellVelocityOfLevel(k);
	const std::int64_t n = geometry.cellCount();
	if (field.hasMesh()) {
		whole.meshFraction.assign(n, 0.0);
		whole.meshVelocity.assign(n, 0.0);
	}
	for (int i = 0; i < geometry.shape[0]; ++i)
		for (int j = 0; j < geometry.shape[1]; ++j)
			for (int k = 0; k < geometry.shape[2]; ++k) {
				const std::array<int, 3> ijk {{i, j, k}};
				const std::int64_t c = geometry.index(ijk);
				if (!field.block.contains(ijk)) {
					whole.effectiveVolume[c] = geometry.cellVolume() * whole.openFraction(c);
					whole.fluidVelocity[c] = whole.emptyCellVelocity[ijk[geometry.axis]];
					if (vector) whole.fluidVelocityVector[c][geometry.axis] = whole.fluidVelocity[c];
					continue;
				}
				const std::int64_t b = field.block.index(ijk);
				whole.particleVolume[c] = field.particleVolume[b];
				whole.effectiveVolume[c] = field.effectiveVolume[b];
				whole.volumeFraction[c] = field.volumeFraction[b];
				whole.particleVelocity[c] = field.particleVelocity[b];
				whole.fluidVelocity[c] = field.fluidVelocity[b];
				if (vector && solvedVector)
					whole.fluidVelocityVector[c] = field.fluidVelocityVector[b];
				else if (vector)
					whole.fluidVelocityVector[c][geometry.axis] = whole.fluidVelocity[c];
				whole.closed[c] = field.closed[b];
				if (field.hasMesh()) {
					whole.meshFraction[c] = field.meshFraction[b];
					whole.meshVelocity[c] = field.meshVelocity[b];
				}
			}
	return whole;
}

std::vector<std::uint8_t> ownedCells(const FluidField& field, const GridGeometry& geometry, const std::optional<HaloLayout>& halo)
{
	if (!halo) return std::vector<std::uint8_t>(geometry.cellCount(), 1);
	std::vector<std::uint8_t> owned(geometry.cellCount(), 0);
	if (halo->countsOutside()) // the empty cells that no block holds
		CellBlock(geometry).forEachCell([&](const std::array<int, 3>& ijk, std::int64_t c) { owned[c] = !halo->inSomeBlock(ijk); });
	field.block.forEachCell([&](const std::array<int, 3>& ijk, std::int64_t c) { owned[geometry.index(ijk)] = halo->owns(c); });
	return owned;
}

std::vector<double> wholeLevelResiduals(const FluidField& field, const GridGeometry& geometry, const FlowParameters& flow, const HaloView* halo)
{
	std::vector<double> whole(geometry.levelCount(), 0.0);
	const std::vector<double> stored = levelFluxResidual(field.block.grid, flow, field, halo);
	for (std::size_t k = 0; k < stored.size(); ++k) whole[k + field.firstLevel] = stored[k];
	return whole;
}

} // namespace sfe
