#include "FluidModel.hpp"
#include "parallel/ParallelLoops.hpp"

#include <climits>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace sfe {

GridSizing FluidModel::buildGrid(double groupDiameter)
{
	GridRequest request = applied.grid;
	request.maxDiameter = applied.referenceDiameter > 0 ? applied.referenceDiameter : groupDiameter > 0 ? groupDiameter : particles.maxDiameter();
	if (!(request.maxDiameter > 0))
		throw std::invalid_argument("grid: the group has no particle with a positive radius and no referenceDiameter is set, so the cell size is undefined");
	GridSizing sizing = sizeGrid(request);
	// Periodic axes: a region spanning the period is a periodic grid axis, whose cells fill the
	// period exactly (the period, not the region's rounded extent, sets the cell size there, so
	// that a wrapped position is always inside the grid); a longer one would hold a place twice.
	static const char* axisNames[] = {"x", "y", "z"};
	for (int a = 0; a < 3; ++a) {
		if (!cellAxes[a]) continue;
		const double length = request.upper[a] - request.lower[a], period = cellPeriod[a];
		if (length > period * (1 + periodicTolerance)) {
			std::ostringstream msg;
			msg << "region: " << length << " m along " << axisNames[a] << " is longer than the periodic cell's " << period
			    << " m; a region spans at most one period";
			throw std::invalid_argument(msg.str());
		}
		if (std::abs(length - period) <= periodicTolerance * period) {
			sizing.geometry.periodic[a] = true;
			sizing.geometry.cellSize[a] = period / sizing.geometry.shape[a];
		}
	}
	GridGeometry built = sizing.geometry;
	built.origin += offset;
	checkFlowGrid(built);
	geometry = built;
	wrapAxis = cellAxes;
	wrapPeriod = cellPeriod;
	wrapPositions = cellAxes[0] || cellAxes[1] || cellAxes[2];
	gridBuilt = true;
	setRegionFraction({});
	// The block is chosen at the first field update; until then one cell is stored.
	field.resize(compactStorage ? CellBlock(geometry, {{0, 0, 0}}, {{0, 0, 0}}) : CellBlock(geometry));
	return sizing;
}

void FluidModel::setPeriodicity(const std::array<bool, 3>& axes, const Eigen::Vector3d& period)
{
	for (int a = 0; a < 3; ++a)
		if (axes[a] && !(period[a] > 0 && std::isfinite(period[a])))
			throw std::invalid_argument("periodicity: the periodic cell's length along a periodic axis must be positive and finite");
	cellAxes = axes;
	cellPeriod = period;
}

void FluidModel::checkFlowGrid(const GridGeometry& g) const
{
	std::visit([&](const auto& model) { model.checkGrid(g); }, activeFlow);
}

void FluidModel::apply(const ModelSettings& settings)
{
	settings.check();
	if (flowModelName(activeFlow) != settings.flowModel) activeFlow = makeFlowModel(settings.flowModel);
	// A model other than the pressure model reads no linear solver.
	if (auto* pressure = std::get_if<PressureFlow>(&activeFlow)) pressure->solver.method = settings.pressureSolver;
	applied = settings;
	static_cast<DragOptions&>(drag) = settings.drag;
}

void FluidModel::setInflowMask(std::vector<double> mask)
{
	auto* pressure = std::get_if<PressureFlow>(&activeFlow);
	if (!pressure && !mask.empty())
		throw std::invalid_argument("inflowMask: only flowModel='pressure' reads it (the model is '" + flowModelName(activeFlow) + "')");
	if (pressure) pressure->inflowMask = std::move(mask);
}

void FluidModel::wrapPosition(Eigen::Vector3d& x) const
{
	for (int a = 0; a < 3; ++a) {
		if (!wrapAxis[a]) continue;
		const double o = geometry.origin[a], P = wrapPeriod[a];
		// x - P floor((x - o) / P), rounded once: x and x + k P land on the same value up to the
		// rounding of x + k P itself. The guards keep the result in [o, o + P) where the quotient
		// rounds across an integer.
		double w = std::fma(-P, std::floor((x[a] - o) / P), x[a]);
		if (w < o) w += P;
		if (!(w < o + P)) w = o;
		x[a] = w;
	}
}

void FluidModel::setRegionFraction(std::vector<double> fraction)
{
	if (!gridBuilt) throw std::logic_error("FluidModel::setRegionFraction before buildGrid");
	if (!fraction.empty() && std::int64_t(fraction.size()) != geometry.cellCount())
		throw std::invalid_argument("volumeCorrection: the region fractions do not match the grid");
	regionFraction = std::move(fraction);
	++regionFractionVersion;
	levelRegionCells.assign(geometry.levelCount(), 0.0);
	for (int k = 0; k < geometry.levelCount(); ++k)
		geometry.forEachCellOfLevel(k, [&](std::int64_t c) { levelRegionCells[k] += regionFractionOf(c); });
}

void FluidModel::setRegionOffset(const Eigen::Vector3d& newOffset)
{
	offset = newOffset;
	if (!gridBuilt) return;
	geometry.origin = applied.grid.lower + offset;
	field.block = CellBlock(geometry, field.block.lo, field.block.hi); // moves with the grid; the data stay
}

std::int64_t FluidModel::blockCell(const Eigen::Vector3d& x, int& level) const
{
	std::array<int, 3> ijk;
	if (!geometry.indicesOf(x, ijk)) {
		level = -1;
		return ParticleSet::outsideRegion;
	}
	level = ijk[geometry.axis];
	return blockCellOf(ijk);
}

void FluidModel::locateParticle(std::size_t p, LocateReport& report)
{
	std::int64_t c = ParticleSet::outsideRegion;
	int level = -1;
	std::array<int, 3> ijk;
	if (!particles.present[p])
		++report.missing;
	else if (!particles.position[p].allFinite() || !particles.velocity[p].allFinite())
		++report.nonFinite;
	else {
		// The wrapped position is the one every later pass reads (binning, overlap, interpolation).
		if (wrapPositions) wrapPosition(particles.position[p]);
		if (geometry.indicesOf(particles.position[p], ijk)) {
			level = ijk[geometry.axis];
			c = blockCellOf(ijk);
			report.include(ijk);
		} else
			++report.outside;
	}
	particles.cell[p] = c;
	particles.level[p] = level;
}

void FluidModel::locateRange(std::size_t first, std::size_t last, LocateReport& report)
{
	LocateReport mine; // a local, not the caller's: its counters and bounds stay in registers
	for (std::size_t p = first; p < last; ++p) locateParticle(p, mine);
	report.merge(mine);
}

void FluidModel::finishLocate(const LocateReport& report)
{
	if (!gridBuilt) throw std::logic_error("FluidModel::locate before buildGrid");
	located = report;
}

LocateReport FluidModel::locate()
{
	constexpr std::int64_t locatePart = 512; // a range of particles placed with one local report
	if (!gridBuilt) throw std::logic_error("FluidModel::locate before buildGrid");
	const auto n = std::int64_t(particles.size());
	LocateReport report;
#pragma omp parallel
	{
		LocateReport mine;
#pragma omp for schedule(static) nowait
		for (std::int64_t part = 0; part < n; part += locatePart) locateRange(part, std::min(n, part + locatePart), mine);
#pragma omp critical(sfeLocate)
		report.merge(mine);
	}
	finishLocate(report);
	return report;
}

void FluidModel::restrictTo(const std::vector<std::uint8_t>& keep)
{
	if (keep.size() != particles.size()) throw std::invalid_argument("restrictTo: one flag per group particle is needed");
	LocateReport kept = located;
	kept.inside = 0, kept.lo = LocateReport().lo, kept.hi = LocateReport().hi;
	for (std::size_t p = 0; p < keep.size(); ++p) {
		if (!keep[p]) {
			kept.outside += particles.inRegion(p); // in the box, outside the finer test
			particles.cell[p] = ParticleSet::outsideRegion;
			particles.level[p] = -1;
		}
		std::array<int, 3> ijk;
		if (particles.inRegion(p) && geometry.indicesOf(particles.position[p], ijk)) kept.include(ijk);
	}
	located = kept;
}

CellBlock FluidModel::occupiedBlock(int padding) const
{
	if (!compactStorage) return CellBlock(geometry);
	std::array<int, 3> lo = located.lo, hi = located.hi; // of the particles, from locate
	if (sourceMesh)
		for (const Eigen::Vector3d& v : sourceMesh->vertices) {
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

std::optional<HaloView> FluidModel::haloView(const FieldReducer* reducer) const
{
	if (!reducer) return std::nullopt;
	if (!halo) throw std::logic_error("FluidModel: a distributed step before the distributed field update");
	return HaloView(*halo, *reducer);
}

void FluidModel::placeParticles()
{
	const auto n = std::int64_t(particles.size());
	forEachIndex(n, n >= parallelLoopFrom, [&](std::int64_t p) {
		if (particles.inRegion(p)) particles.cell[p] = blockCell(particles.position[p], particles.level[p]);
	});
}

LevelReport FluidModel::updateField(const FieldReducer* reducer)
{
	if (!gridBuilt) throw std::logic_error("FluidModel::updateField before buildGrid");
	checkFlowGrid(geometry); // flowModel may have changed since buildGrid
	const bool wholeGrid = flowStorage(activeFlow) == FlowStorage::wholeGrid;
	if (reducer) {
		// Rank 0 alone measures the mesh: its block covers the mesh, so it owns every mesh cell and
		// counts the mesh terms. With a model that stores the occupied block (the level model) the
		// others need sigma only where it takes a closed mesh's interior out of the effective volume
		// (shareClosedMesh); u and the drag depend on lambda alone.
		// With a model that stores the whole grid (the pressure model) every rank stores it,
		// completes its cell sums with all the others on it, and solves it: the first distributed
		// form, whose messages grow with the grid and the square of the ranks (doc/model.md section 11).
		if (sourceMesh && reducer->rank() != 0) throw std::invalid_argument("sourceMesh: in a distributed run only rank 0 measures the mesh");
		if (applied.ghostBins < 1 + applied.smoothing)
			throw std::invalid_argument("ghostBins: must be at least 1 + smoothing (" + std::to_string(1 + applied.smoothing)
			                            + "): overlap and hat binning reach the next cell, and each smoothing pass one more");
		const bool holdsParticles = wholeGrid || located.hi[0] >= 0 || sourceMesh || !compactStorage;
		halo.emplace(geometry, holdsParticles, wholeGrid ? CellBlock(geometry) : occupiedBlock(applied.ghostBins), sourceMesh.has_value(), *reducer);
	} else
		halo.reset();
	const std::optional<HaloView> view = haloView(reducer);
	// One cell of padding: overlap and hat binning spread a particle into the neighbours; and one
	// more a smoothing pass (FieldSmoothing). A model that stores the whole grid stores every cell:
	// its fluid goes around the particles, through empty cells.
	const CellBlock block = wholeGrid ? CellBlock(geometry) : halo ? halo->storedBlock() : occupiedBlock(1 + applied.smoothing);
	const int firstLevel = halo ? halo->firstLevel() : block.firstLevel(), levels = halo ? halo->levelCount() : block.grid.levelCount();
	if (!(block == field.block) || firstLevel != field.firstLevel || levels != field.levelCount()) {
		field.resize(block, firstLevel, levels);
		placeParticles();
	}
	const GridGeometry& stored = field.block.grid;
	if (!sourceMesh) {
		field.meshFraction.clear();
		field.meshVelocity.clear();
		meshGeometry = MeshGeometry();
		lastMeshVertices.clear();
	} else {
		if (sourceMesh->vertices != lastMeshVertices || stored.origin != lastMeshOrigin || !(field.block == lastMeshBlock)
		    || applied.meshSamples != lastMeshSamples || applied.meshRole != lastMeshRole || meshGeometry.fraction.size() != std::size_t(stored.cellCount())) {
			// The stored block holds every cell the mesh meets or encloses (occupiedBlock), so the
			// container rule counts the whole grid's cells from it.
			meshGeometry = measureMesh(stored, *sourceMesh, applied.meshSamples, applied.meshRole, geometry.cellCount());
			lastMeshVertices = sourceMesh->vertices;
			lastMeshOrigin = stored.origin;
			lastMeshBlock = field.block;
			lastMeshSamples = applied.meshSamples;
			lastMeshRole = applied.meshRole;
		}
		applyMeshVelocity(meshGeometry, *sourceMesh, field); // velocities change while a mesh stands still
	}
	closedMesh = field.hasMesh() && meshGeometry.report.closed && !meshGeometry.report.container;
	if (halo && halo->anyMesh()) {
		if (wholeGrid)
			shareMesh(*reducer); // every rank solves the whole grid: it needs sigma and W everywhere
		else if (applied.volumeCorrection)
			shareClosedMesh(*reducer);
	}
	updateEffectiveVolume();
	field.occupied.enabled = skipEmptyCells;
	binParticles(stored, particles, applied.flow.volumeFractionMax, field, applied.binning, view ? &*view : nullptr, applied.smoothing);
	if (reducer && refinementInUse() > 1)
		throw std::invalid_argument("voidFractionRefinement: a distributed run (yade.mpy) takes 1 only; the finer void fraction is not exchanged between ranks");
	binFineVolumeFraction(stored, refinementInUse(), particles, applied.flow.volumeFractionMax, field);
	LevelReport report = std::visit([&](auto& model) { return model.solve(stored, applied.flow, field, view ? &*view : nullptr); }, activeFlow);
	if (report.firstUnbalancedLevel >= 0) report.firstUnbalancedLevel += field.firstLevel;
	report.clippedCells = field.clippedCells;
	lastFieldReport = report;
	return report;
}

void FluidModel::shareClosedMesh(const FieldReducer& reducer)
{
	// Rank 0's block covers the mesh, so a rank's own block meets sigma > 0 only where it overlaps
	// rank 0's, and the halo brings it there: 1 double a shared cell, the others adding 0.
	double closed = closedMesh ? 1.0 : 0.0;
	reducer.max(&closed, 1);
	if (!(closed > 0)) return; // an open mesh leaves the effective volume as it is
	closedMesh = true;
	if (!sourceMesh) {
		const auto n = std::size_t(field.block.grid.cellCount());
		field.meshFraction.assign(n, 0.0);
		field.meshVelocity.assign(n, 0.0); // the mesh terms are rank 0's, which owns the mesh cells
	}
	halo->completeCellSums(reducer, field.meshFraction);
}

void FluidModel::shareMesh(const FieldReducer& reducer)
{
	double closed = closedMesh ? 1.0 : 0.0;
	reducer.max(&closed, 1);
	closedMesh = closed > 0;
	if (!sourceMesh) { // rank 0's mesh terms, added to zeros
		const auto n = std::size_t(field.block.grid.cellCount());
		field.meshFraction.assign(n, 0.0);
		field.meshVelocity.assign(n, 0.0);
	}
	halo->completeCellSums(reducer, field.meshFraction);
	halo->completeCellSums(reducer, field.meshVelocity);
}

void FluidModel::updateEffectiveVolume()
{
	const CellBlock& block = field.block;
	const GridGeometry& stored = block.grid;
	const std::int64_t n = stored.cellCount();
	const bool corrected = applied.volumeCorrection && !regionFraction.empty();
	field.meshInEffectiveVolume = applied.volumeCorrection && closedMesh;
	// Without a mesh the effective volume changes only with the region fractions and the cells.
	const EffectiveVolumeKey key {regionFractionVersion, corrected, field.hasMesh(), stored.cellVolume()};
	if (field.hasMesh() || !field.occupied.partialListed || !(key == effectiveVolumeKey)) {
		if (corrected) {
			field.regionFraction.resize(n);
			for (int i = 0; i < stored.shape[0]; ++i)
				for (int j = 0; j < stored.shape[1]; ++j)
					for (int k = 0; k < stored.shape[2]; ++k)
						field.regionFraction[stored.index(i, j, k)] = regionFraction[geometry.index(i + block.lo[0], j + block.lo[1], k + block.lo[2])];
		} else
			field.regionFraction.clear();
		field.occupied.partial.clear();
		for (std::int64_t c = 0; c < n; ++c) {
			field.effectiveVolume[c] = stored.cellVolume() * field.openFraction(c);
			if (field.inRegion(c) < 1) field.occupied.partial.push_back(c);
		}
		field.occupied.partialListed = true;
		effectiveVolumeKey = key;
	}
	// The whole levels' region cells: the solve counts those that no block holds as empty open cells.
	field.levelRegionCells.resize(field.levelCount());
	for (int k = 0; k < field.levelCount(); ++k)
		field.levelRegionCells[k] = corrected ? levelRegionCells[k + field.firstLevel] : double(geometry.cellsPerLevel());
}

FluidField FluidModel::expandedField() const
{
	if (!gridBuilt) throw std::logic_error("FluidModel::expandedField before buildGrid");
	FluidField whole;
	whole.resize(geometry);
	whole.regionFraction = applied.volumeCorrection ? regionFraction : std::vector<double>();
	whole.meshInEffectiveVolume = field.meshInEffectiveVolume;
	whole.clippedCells = field.clippedCells;
	whole.emptyLevelVelocity = field.emptyLevelVelocity;
	whole.inflowCells = field.inflowCells;
	// A model of three components has the vector of every cell; where the field holds none (not yet
	// solved by this model), the fluid moves along d.
	const bool vector = fluidVelocityComponents(activeFlow) == 3;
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

std::vector<std::uint8_t> FluidModel::ownedCells() const
{
	if (!gridBuilt) throw std::logic_error("FluidModel::ownedCells before buildGrid");
	if (!halo) return std::vector<std::uint8_t>(geometry.cellCount(), 1);
	std::vector<std::uint8_t> owned(geometry.cellCount(), 0);
	if (halo->countsOutside()) // the empty cells that no block holds
		CellBlock(geometry).forEachCell([&](const std::array<int, 3>& ijk, std::int64_t c) { owned[c] = !halo->inSomeBlock(ijk); });
	field.block.forEachCell([&](const std::array<int, 3>& ijk, std::int64_t c) { owned[geometry.index(ijk)] = halo->owns(c); });
	return owned;
}

std::vector<double> FluidModel::levelResiduals(const FieldReducer* reducer) const
{
	if (!gridBuilt) throw std::logic_error("FluidModel::levelResiduals before buildGrid");
	std::vector<double> whole(geometry.levelCount(), 0.0);
	const std::optional<HaloView> view = haloView(reducer);
	const std::vector<double> stored = levelFluxResidual(field.block.grid, applied.flow, field, view ? &*view : nullptr);
	for (std::size_t k = 0; k < stored.size(); ++k) whole[k + field.firstLevel] = stored[k];
	return whole;
}

void FluidModel::addPressureGradient(const FieldReducer* reducer)
{
	if (!pressureGradientGravity) {
		lastPressureGradient.clear();
		return;
	}
	const std::optional<HaloView> view = haloView(reducer);
	const bool corrected = applied.volumeCorrection && !regionFraction.empty();
	const std::vector<double> noRegionCells;
	const PressureForceInput in {geometry,           field,      particles, corrected ? levelRegionCells : noRegionCells,
	                             drag.fluid.density, *pressureGradientGravity, drag.interpolation, applied.smoothing, view ? &*view : nullptr};
	lastPressureGradient = std::visit([&](const auto& model) { return model.addPressureForce(in, lastForce); }, activeFlow);
}

std::vector<Eigen::Vector3d> FluidModel::otherAccelerations(const FieldReducer* reducer)
{
	// The engine's own non-drag forces (buoyancy, pressure) from the explicit drag of this step:
	// the pressure gradient depends on the drag, and at the terminal velocity the two drags agree.
	DragSettings explicitDrag = drag;
	explicitDrag.implicit = false;
	assembleDrag(applied.law, activeFlow, explicitDrag, geometry, field, particles, nullptr, lastForce, &lastDrag);
	addPressureGradient(reducer);
	const std::size_t n = particles.size();
	std::vector<Eigen::Vector3d> a(n, Eigen::Vector3d::Zero());
	const bool haveOther = particles.otherForce.size() == n;
	for (std::size_t p = 0; p < n; ++p) {
		const double m = particles.mass.empty() ? 0.0 : particles.mass[p];
		if (!(m > 0) || !particles.inRegion(p)) continue;
		const Eigen::Vector3d own = lastForce[p] - lastDrag[p];
		a[p] = drag.gravity + ((haveOther ? particles.otherForce[p] : Eigen::Vector3d::Zero()) + own) / m;
	}
	return a;
}

void FluidModel::checkFieldOfFlowModel() const
{
	// A model of three components reads fluidVelocityVector at every cell: it must have written it.
	if (fluidVelocityComponents(activeFlow) == 3 && !field.holdsVelocityVector())
		throw std::logic_error("FluidModel: flowModel '" + flowModelName(activeFlow) + "' has not updated the field yet; updateField before the forces");
}

DragReport FluidModel::computeForces(const FieldReducer* reducer)
{
	checkFieldOfFlowModel();
	const std::vector<Eigen::Vector3d> otherAcceleration = drag.implicit ? otherAccelerations(reducer) : std::vector<Eigen::Vector3d>();
	dragKept = !drag.buoyancyPerVolume.isZero() || pressureGradientGravity.has_value();
	const DragReport report = assembleDrag(applied.law, activeFlow, drag, geometry, field, particles, drag.implicit ? &otherAcceleration : nullptr,
	                                       lastForce, dragKept ? &lastDrag : nullptr);
	addPressureGradient(reducer);
	return report;
}

std::int64_t FluidModel::particlesOffOwnBlock() const
{
	if (!halo) return 0;
	std::int64_t off = 0; // a rank stores its own block only: every particle was on it at the update
	for (std::int64_t c : particles.cell) off += c == ParticleSet::outsideBlock;
	return off;
}

void FluidModel::beginForces()
{
	if (!forcesAreLocal()) throw std::logic_error("FluidModel::beginForces: implicit drag and the pressure gradient need computeForces");
	checkFieldOfFlowModel();
	lastForce.resize(particles.size());
	dragKept = !drag.buoyancyPerVolume.isZero();
	if (dragKept) lastDrag.resize(particles.size());
	lastPressureGradient.clear();
}

void FluidModel::computeForcesOf(std::int64_t first, std::int64_t last, DragReport& report)
{
	assembleDragRange(applied.law, activeFlow, drag, geometry, field, particles, nullptr, first, last, lastForce, dragKept ? &lastDrag : nullptr, report);
}

int FluidModel::refinementInUse() const
{
	const bool readsVoidFraction = std::visit([](const auto& l) { return std::decay_t<decltype(l)>::usesVoidFraction; }, applied.law);
	return readsVoidFraction && drag.voidfractionCorrection ? applied.voidFractionRefinement : 1;
}

bool FluidModel::needsOrientation() const
{
	return std::visit(
	        [](const auto& l) {
		        if constexpr (std::decay_t<decltype(l)>::usesOrientation)
			        return l.symmetryAxis.has_value();
		        else
			        return false;
	        },
	        applied.law);
}

} // namespace sfe
