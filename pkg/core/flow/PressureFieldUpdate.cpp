#include "PressureFieldUpdate.hpp"

#include <cmath>
#include <stdexcept>

namespace sfe {

PressureFieldReport solvePressureField(const GridGeometry& grid, const FlowParameters& flow, const std::vector<double>& inflowMask,
                                       FluidField& f, PressureFlowSolver& solver)
{
	if (!(f.block == CellBlock(grid))) throw std::logic_error("solvePressureField: the field must store the whole grid");
	if (!inflowMask.empty() && inflowMask.size() != std::size_t(grid.cellsPerLevel()))
		throw std::invalid_argument("inflowMask: one value per cell of the lowest level is needed");
	const std::int64_t n = grid.cellCount();
	const int axis = grid.axis;
	PressureCells cells;
	cells.fluidFraction.resize(n);
	cells.resistance.resize(n);
	cells.closed.resize(n);
	cells.particleVelocity.resize(n);
	cells.sourceFlux.resize(n);
	// The inflow enters through the part of each lower cell inside the region.
	cells.inflowMask.reserve(std::size_t(grid.cellsPerLevel()));
	int position = 0;
	grid.forEachCellOfLevel(0, [&](std::int64_t c) { cells.inflowMask.push_back(f.inRegion(c) * (inflowMask.empty() ? 1.0 : inflowMask[position++])); });
	f.inflowCells = 0;
	for (double m : cells.inflowMask) f.inflowCells += m;
	PressureFieldReport report;
	for (std::int64_t c = 0; c < n; ++c) {
		const double lambda = f.volumeFraction[c];
		f.closed[c] = flow.closes(lambda);
		report.levels.closedCells += f.closed[c];
		cells.closed[c] = f.closed[c];
		// Where the solve does not reach, a closed cell's fluid moves with its particles, any other
		// (cut off from the outlet, or with no fluid) with what fills it: particles, mesh, or nothing.
		cells.particleVelocity[c] = f.closed[c] ? f.particleVelocity[c] : f.contentVelocity(c, axis);
		cells.fluidFraction[c] = f.fluidFraction(c);
		cells.resistance[c] = flow.resistance(lambda);
		cells.sourceFlux[c] = f.particleFraction(c) * f.particleVelocity[c];
		cells.sourceFlux[c][axis] += f.meshFlux(c);
	}
	report.solve = solver.solve(grid, flow.inflowVelocity, cells, f.fluidVelocityVector);
	const std::vector<std::uint8_t>& solved = solver.solvedCells();
	for (int k = 0; k < grid.levelCount(); ++k) {
		bool levelSolved = false;
		grid.forEachCellOfLevel(k, [&](std::int64_t c) {
			Eigen::Vector3d& u = f.fluidVelocityVector[c];
			const bool finite = u.allFinite();
			if (!finite) u = cells.particleVelocity[c]; // a solution that is not a number is none: the cell moves with what fills it
			report.levels.unsolvedCells += !finite || (!solved[c] && !f.closed[c]);
			levelSolved = levelSolved || (finite && solved[c]);
			f.fluidVelocity[c] = u[axis];
		});
		report.levels.unsolvedLevels += !levelSolved;
	}

	// The level totals the rest of the model reads.
	const int levels = grid.levelCount();
	f.levelFluidVolume.clear(); // the level model's: this model's pressure gradient is per cell
	f.outsideRegionCells.clear();
	f.emptyCellVelocity.assign(levels, flow.inflowVelocity);
	f.emptyLevelVelocity = flow.inflowVelocity;

	// A level is unbalanced when its net flux exceeds the tolerance of the largest level's flux: the
	// solve's error is relative to the whole system, and a quiet level's own scale can be far smaller.
	const std::vector<double> flux = levelFluxTotals(grid, flow, f);
	double scale = 0;
	for (int k = 0; k < levels; ++k) scale = std::max(scale, flux[2 * k + 1]);
	for (int k = 0; k < levels; ++k) {
		const double r = scale > 0 ? std::abs(flux[2 * k]) / scale : 0.0;
		if (r <= pressureLevelTolerance) continue; // NaN counts as unbalanced
		if (!report.levels.unbalancedLevels++) report.levels.firstUnbalancedLevel = k;
		report.levels.worstRelativeResidual = std::max(report.levels.worstRelativeResidual, r);
	}
	return report;
}

} // namespace sfe
