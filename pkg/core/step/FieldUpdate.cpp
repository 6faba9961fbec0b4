#include "FieldUpdate.hpp"
#include "grid/FineVoidFraction.hpp"
#include "parallel/ParallelLoops.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace sfe {

namespace {
	// The cells holding particles and mesh, padded by `padding` cells; the whole grid without compact storage.
	CellBlock occupiedBlock(const FieldUpdateInputs& in, const LocateReport& located, int padding)
	{
		const GridGeometry& geometry = in.grid;
		if (!in.compactStorage) return CellBlock(geometry);
		std::array<int, 3> lo = located.lo, hi = located.hi; // of the particles, from locate
		if (in.sourceMesh)
			for (const Eigen::Vector3d& v : in.sourceMesh->vertices) {
				if (!v.allFinite()) continue; // left out of the measurement too
				for (int a = 0; a < 3; ++a) {
					const double s = std::floor((v[a] - geometry.origin[a]) / geometry.cellSize[a]);
					const int i = int(std::clamp(s, 0.0, double(geometry.shape[a] - 1)));
					lo[a] = std::min(lo[a], i);
					hi[a] = std::max(hi[a], i);
				}
			}
		if (hi[0] < 0) return CellBlock(geometry, {{0, 0, 0}}, {{0, 0, 0}}); // nothing to store
		for (int a = 0; a < 3; ++a) {
			lo[a] = std::max(0, lo[a] - padding);
			hi[a] = std::min(geometry.shape[a] - 1, hi[a] + padding);
			// Along a periodic axis the block spans the whole axis: its grid is then periodic too, so
			// overlap binning and the interpolation wrap on it, and the particles' bounds never need
			// to wrap (a group straddling the boundary would otherwise ask for the whole axis anyway).
			if (geometry.periodic[a]) lo[a] = 0, hi[a] = geometry.shape[a] - 1;
		}
		return CellBlock(geometry, lo, hi);
	}

	// The stored cell of every particle in the region, on a block chosen anew.
	void placeParticles(const GridGeometry& geometry, const CellBlock& block, ParticleSet& particles)
	{
		const auto n = std::int64_t(particles.size());
		forEachIndex(n, n >= parallelLoopFrom, [&](std::int64_t p) {
			if (!particles.inRegion(p)) return;
			std::array<int, 3> ijk;
			if (!geometry.indicesOf(particles.position[p], ijk)) {
				particles.level[p] = -1;
				particles.cell[p] = ParticleSet::outsideRegion;
				return;
			}
			particles.level[p] = ijk[geometry.axis];
			particles.cell[p] = storedCellOf(block, ijk);
		});
	}
}

LevelReport updateField(const FieldUpdateInputs& in, FlowModel& flowModel, ParticleSet& particles, FluidField& field, FieldState& state)
{
	const ModelSettings& settings = in.settings;
	const GridGeometry& geometry = in.grid;
	const FieldReducer* reducer = state.reducer;
	const bool wholeGrid = flowStorage(flowModel) == FlowStorage::wholeGrid;
	if (reducer) {
		// Rank 0 alone measures the mesh: its block covers the mesh, so it owns every mesh cell and
		// counts the mesh terms. With a model that stores the occupied block (the level model) the
		// others need sigma only where it takes a closed mesh's interior out of the effective volume
		// (shareClosedMesh); u and the drag depend on lambda alone.
		// With a model that stores the whole grid (the pressure model) every rank stores it,
		// completes its cell sums with all the others on it, and solves it: the first distributed
		// form, whose messages grow with the grid and the square of the ranks (doc/model.md section 11).
		if (in.sourceMesh && reducer->rank() != 0) throw std::invalid_argument("sourceMesh: in a distributed run only rank 0 measures the mesh");
		// The passes would need the neighbours' sums beyond each rank's block, along d too: the drag
		// came out up to 5% off the serial run's. Refused on every rank alike, before any collective.
		if (settings.smoothing > 0)
			throw std::invalid_argument("smoothing: a distributed run (yade.mpy) takes 0 only; the passes are not completed across the "
			                            "ranks' blocks (use voidFractionRefinement=2 with fieldInterpolation='trilinear' for fields "
			                            "continuous at the particle)");
		if (settings.ghostBins < 1)
			throw std::invalid_argument("ghostBins: must be at least 1 in a distributed run: a rank's block must hold the next cell, "
			                            "which the interpolation, and overlap and hat binning, reach");
		const bool holdsParticles = wholeGrid || state.located.hi[0] >= 0 || in.sourceMesh || !in.compactStorage;
		const CellBlock own = wholeGrid ? CellBlock(geometry) : occupiedBlock(in, state.located, settings.ghostBins);
		state.halo.emplace(geometry, holdsParticles, own, in.sourceMesh.has_value(), *reducer);
		// The finer void fraction is exchanged on the finer cells of the same blocks.
		if (in.refinement > 1)
			state.fineHalo.emplace(refinedGrid(geometry, in.refinement), holdsParticles, refinedBlock(own, geometry, in.refinement), false, *reducer);
		else
			state.fineHalo.reset();
	} else {
		state.halo.reset();
		state.fineHalo.reset();
	}
	const std::optional<HaloView> view = state.haloView();
	const std::optional<HaloLayout>& halo = state.halo;
	// One cell of padding: overlap and hat binning spread a particle into the neighbours; and one
	// more a smoothing pass (FieldSmoothing). A model that stores the whole grid stores every cell:
	// its fluid goes around the particles, through empty cells.
	// Overlap binning reaches as far as a sphere's radius: more than the next cell where the cells
	// are smaller than the spheres (referenceDiameter below the largest diameter).
	int reach = 1;
	if (settings.binning == BinningMethod::overlap && !wholeGrid && !halo) {
		const double radius = particles.maxDiameter() / 2;
		for (int a = 0; a < 3; ++a) reach = std::max(reach, int(std::ceil(radius / geometry.cellSize[a])));
	}
	const CellBlock block = wholeGrid ? CellBlock(geometry) : halo ? halo->storedBlock() : occupiedBlock(in, state.located, reach + settings.smoothing);
	const int firstLevel = halo ? halo->firstLevel() : block.firstLevel(), levels = halo ? halo->levelCount() : block.grid.levelCount();
	if (!(block == field.block) || firstLevel != field.firstLevel || levels != field.levelCount()) {
		field.resize(block, firstLevel, levels);
		placeParticles(geometry, field.block, particles);
	}
	const GridGeometry& stored = field.block.grid;
	state.closedMesh = updateMeshTerms(in.sourceMesh, settings.meshSamples, settings.meshRole, geometry.cellCount(), field, state.mesh);
	if (halo && halo->anyMesh()) {
		if (wholeGrid)
			state.closedMesh = shareMesh(state.closedMesh, field, *halo, *reducer);
		else if (settings.volumeCorrection)
			state.closedMesh = shareClosedMesh(state.closedMesh, field, *halo, *reducer);
	}
	updateEffectiveVolume(field, geometry, in.region, settings.volumeCorrection, state.closedMesh, state.effectiveVolume);
	field.occupied.enabled = in.skipEmptyCells;
	binParticles(stored, particles, settings.flow.volumeFractionMax, field, settings.binning, view ? &*view : nullptr, settings.smoothing);
	binFineVolumeFraction(stored, in.refinement, particles, settings.flow.volumeFractionMax, field, state.fineHalo ? &*state.fineHalo : nullptr,
	                      reducer);
	LevelReport report = std::visit([&](auto& model) { return model.solve(stored, settings.flow, field, view ? &*view : nullptr); }, flowModel);
	if (report.firstUnbalancedLevel >= 0) report.firstUnbalancedLevel += field.firstLevel;
	report.clippedCells = field.clippedCells;
	state.fieldReport = report;
	return report;
}

} // namespace sfe
