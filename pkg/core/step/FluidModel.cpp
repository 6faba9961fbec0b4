#include "FluidModel.hpp"
#include "WholeGridField.hpp"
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
	applied = settings.resolved();
	static_cast<DragOptions&>(drag) = applied.drag;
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
	region.assign(geometry, std::move(fraction));
}

void FluidModel::setRegionOffset(const Eigen::Vector3d& newOffset)
{
	offset = newOffset;
	if (!gridBuilt) return;
	geometry.origin = applied.grid.lower + offset;
	field.block = CellBlock(geometry, field.block.lo, field.block.hi); // moves with the grid; the data stay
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
			c = storedCellOf(field.block, ijk);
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
	state.located = report;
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
	LocateReport kept = state.located;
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
	state.located = kept;
}

LevelReport FluidModel::updateField()
{
	if (!gridBuilt) throw std::logic_error("FluidModel::updateField before buildGrid");
	checkFlowGrid(geometry); // the flow model may have changed since buildGrid
	const FieldUpdateInputs in {applied, refinementInUse(), geometry, compactStorage, skipEmptyCells, sourceMesh, region};
	return sfe::updateField(in, activeFlow, particles, field, state);
}

FluidField FluidModel::expandedField() const
{
	if (!gridBuilt) throw std::logic_error("FluidModel::expandedField before buildGrid");
	return expandField(field, geometry, activeFlow, applied.volumeCorrection ? region.fraction : std::vector<double>());
}

std::vector<std::uint8_t> FluidModel::ownedCells() const
{
	if (!gridBuilt) throw std::logic_error("FluidModel::ownedCells before buildGrid");
	return sfe::ownedCells(field, geometry, state.halo);
}

std::vector<double> FluidModel::levelResiduals() const
{
	if (!gridBuilt) throw std::logic_error("FluidModel::levelResiduals before buildGrid");
	const std::optional<HaloView> view = state.haloView();
	return wholeLevelResiduals(field, geometry, applied.flow, view ? &*view : nullptr);
}

ForceInputs FluidModel::forceInputs(const HaloView* halo) const
{
	static const std::vector<double> everyCell; // the levels' region cells without volumeCorrection
	const bool corrected = applied.volumeCorrection && !region.fraction.empty();
	return {applied.law, activeFlow, drag, geometry, field, particles, corrected ? region.levelCells : everyCell, pressureGradientGravity,
	        applied.smoothing, halo};
}

void FluidModel::checkFieldOfFlowModel() const
{
	// A model of three components reads fluidVelocityVector at every cell: it must have written it.
	if (fluidVelocityComponents(activeFlow) == 3 && !field.holdsVelocityVector())
		throw std::logic_error("FluidModel: flowModel '" + flowModelName(activeFlow) + "' has not updated the field yet; updateField before the forces");
}

DragReport FluidModel::computeForces()
{
	checkFieldOfFlowModel();
	const std::optional<HaloView> view = state.haloView();
	return sfe::computeForces(forceInputs(view ? &*view : nullptr), state.forces);
}

std::int64_t FluidModel::particlesOffOwnBlock() const
{
	if (!state.halo) return 0;
	std::int64_t off = 0; // a rank stores its own block only: every particle was on it at the update
	for (std::int64_t c : particles.cell) off += c == ParticleSet::outsideBlock;
	return off;
}

void FluidModel::beginForces()
{
	if (!forcesAreLocal()) throw std::logic_error("FluidModel::beginForces: implicit drag and the pressure gradient need computeForces");
	checkFieldOfFlowModel();
	sfe::beginForces(forceInputs(nullptr), state.forces);
}

void FluidModel::computeForcesOf(std::int64_t first, std::int64_t last, DragReport& report)
{
	sfe::computeForcesOf(forceInputs(nullptr), first, last, report, state.forces);
}

int FluidModel::refinementInUse() const
{
	return applied.refinementInUse();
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
