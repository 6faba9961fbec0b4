#include "LevelFlowSolver.hpp"
#include "parallel/ParallelLoops.hpp"

#include <cmath>
#include <cstdint>
#include <limits>

namespace sfe {

namespace {
	// Sum over a level of the flux terms; with magnitudes, the scale that makes the residual relative.
	// Over the cells this rank owns, and the cells no block holds where this rank counts them.
	struct LevelFlux {
		double net {0}, scale {0};
	};
	LevelFlux levelFlux(const GridGeometry& grid, const FlowParameters& flow, const FluidField& f, int level, const HaloView* halo)
	{
		const int axis = grid.axis;
		const double A = grid.cellArea();
		const double outside = countsOutside(halo) ? f.outsideCells(level) : 0.0;
		double regionCells = outside;
		LevelFlux sum;
		const double outsideFlux = A * outside * f.emptyCellVelocity[level];
		sum.net += outsideFlux;
		sum.scale += std::abs(outsideFlux);
		f.forEachCellOfLevel(level, [&](std::int64_t c) {
			if (!ownsCell(halo, c)) return;
			regionCells += f.inRegion(c);
			const double terms[3] = {f.fluidFraction(c) * f.fluidVelocity[c], f.particleFraction(c) * f.particleVelocity[c][axis], f.meshFlux(c)};
			for (double t : terms) {
				sum.net += A * t;
				sum.scale += A * std::abs(t);
			}
		});
		// The level model's inflow is the owned region cells'; the pressure model's, of the whole lower
		// face, is counted once, by the rank that counts the cells no block holds.
		const double inflowCells = f.inflowCells < 0 ? regionCells : countsOutside(halo) ? f.inflowCells : 0.0;
		const double Q = flow.inflowVelocity * A * inflowCells;
		sum.net -= Q;
		sum.scale += std::abs(Q);
		return sum;
	}

	// net and scale of every level (of `levels`, the others 0), summed over the ranks.
	std::vector<double> levelFluxes(const GridGeometry& grid, const FlowParameters& flow, const FluidField& f, const HaloView* halo,
	                                const std::vector<std::uint8_t>* levels = nullptr)
	{
		const int nLevels = f.levelCount();
		std::vector<double> flux(2 * nLevels, 0.0);
		for (int k = 0; k < nLevels; ++k) {
			if (levels && !(*levels)[k]) continue;
			const LevelFlux l = levelFlux(grid, flow, f, k, halo);
			flux[2 * k] = l.net, flux[2 * k + 1] = l.scale;
		}
		if (halo) halo->sum(flux);
		return flux;
	}
}

LevelReport solveLevels(const GridGeometry& grid, const FlowParameters& flow, FluidField& f, const HaloView* halo)
{
	const int axis = grid.axis, nLevels = f.levelCount();
	LevelReport report;
	f.emptyCellVelocity.assign(nLevels, 0.0);
	f.emptyLevelVelocity = flow.inflowVelocity;
	f.inflowCells = -1;
	f.fluidVelocityVector.clear(); // this model's fluid moves along d only
	// Per level, the totals of G_k: prescribed flux, open conductance and region cells. The cell area
	// A is common to every cell of a level and cancels from G_k; Q_k / A = U * cells in the region.
	// Cells of the level that no block holds are empty and open: conductance 1 each (times their
	// part in the region), no prescribed flux. They are what the owned cells leave of the level.
	constexpr int perLevel = 5; // prescribed flux, open conductance, region cells, fluid volume, open area
	std::vector<double> totals(perLevel * nLevels, 0.0);
	// Threads only pay off on large grids (the micro-benchmark: slower on 2 threads below ~1e5 cells).
	const bool parallel = grid.cellCount() > 200000;
	// Empty open cells wholly in the region are summed by their count (OccupiedCells): each adds 1
	// to the open conductance (resistance 1), the region cells, the fluid volume and the open area.
	const OccupiedCells& occupied = f.occupied;
	const bool skipEmpty = !halo && !f.hasMesh() && !flow.closes(0.0) && occupied.listed && occupied.partialListed;
	if (skipEmpty) f.occupied.groupByLevel(grid);
	const auto visitLevel = [&](std::int64_t k, auto&& visit) {
		if (skipEmpty)
			occupied.forEachVisitedCellOfLevel(int(k), visit);
		else
			f.forEachCellOfLevel(int(k), visit);
	};
	const std::int64_t closedCells = countOver(nLevels, parallel, [&](std::int64_t k) {
		std::int64_t closedOfLevel = 0;
		const double empty = skipEmpty ? double(grid.cellsPerLevel() - occupied.visitedOfLevel(int(k))) : 0.0;
		double prescribed = 0, openConductance = empty, regionCells = empty, fluidCells = empty, openArea = empty;
		visitLevel(k, [&](std::int64_t c) {
			const double lambda = f.volumeFraction[c], vd = f.particleVelocity[c][axis];
			f.closed[c] = flow.closes(lambda);
			if (!ownsCell(halo, c)) return;
			regionCells += f.inRegion(c);
			fluidCells += f.fluidFraction(c);
			prescribed += f.particleFraction(c) * vd + f.meshFlux(c);
			if (f.closed[c]) {
				prescribed += f.fluidFraction(c) * vd;
				++closedOfLevel;
			} else {
				openConductance += f.fluidFraction(c) / flow.resistance(lambda);
				openArea += f.fluidFraction(c);
			}
		});
		double* t = &totals[perLevel * k];
		t[0] = prescribed, t[1] = openConductance, t[2] = regionCells, t[3] = fluidCells, t[4] = openArea;
		return closedOfLevel;
	});
	if (halo) halo->sum(totals);
	f.outsideRegionCells.assign(f.levelRegionCells.empty() ? 0 : nLevels, 0.0);
	for (std::size_t k = 0; k < f.outsideRegionCells.size(); ++k) {
		double* t = &totals[perLevel * k];
		const double outside = std::max(0.0, f.levelRegionCells[k] - t[2]);
		f.outsideRegionCells[k] = outside;
		t[1] += outside, t[2] += outside, t[3] += outside, t[4] += outside;
	}
	f.levelFluidVolume.resize(nLevels);
	for (int k = 0; k < nLevels; ++k) f.levelFluidVolume[k] = grid.cellVolume() * totals[perLevel * k + 3];
	std::vector<std::uint8_t> withoutOpen(nLevels, 0);
	std::vector<std::int64_t> unsolvedOfLevel(nLevels, 0);
	for (int k = 0; k < nLevels; ++k) {
		const double prescribed = totals[perLevel * k], openConductance = totals[perLevel * k + 1], regionCells = totals[perLevel * k + 2];
		// An open area of round-off size would pass the level's flux at a velocity with no physical
		// bound: below openTolerance of the level's area in the region, the level has no open cell.
		const bool open = openConductance > 0 && totals[perLevel * k + 4] >= openTolerance * regionCells;
		const double G = open ? (flow.inflowVelocity * regionCells - prescribed) / openConductance : 0.0;
		withoutOpen[k] = !(open && std::isfinite(G));
		f.emptyCellVelocity[k] = withoutOpen[k] ? 0.0 : G;
	}
	// An empty cell's u is G_k / 1, and 0 in a level without an open cell (as what fills it, nothing).
	if (skipEmpty) fillByLevel(grid, f.emptyCellVelocity, f.fluidVelocity);
	forEachIndex(nLevels, parallel, [&](std::int64_t k) {
		if (!withoutOpen[k]) {
			const double G = f.emptyCellVelocity[k];
			visitLevel(k, [&](std::int64_t c) {
				f.fluidVelocity[c] = f.closed[c] ? f.particleVelocity[c][axis] : G / flow.resistance(f.volumeFraction[c]);
			});
			return;
		}
		// No open cell carries fluid: the closed cells move with their particles, the others (filled
		// by a mesh, or off the region) with what fills them, so that every u_c is defined; the
		// balance may fail.
		if (skipEmpty) unsolvedOfLevel[k] += grid.cellsPerLevel() - occupied.visitedOfLevel(int(k)); // a non-finite G_k
		visitLevel(k, [&](std::int64_t c) {
			if (f.closed[c]) {
				f.fluidVelocity[c] = f.particleVelocity[c][axis];
				return;
			}
			f.fluidVelocity[c] = f.contentVelocity(c, axis)[axis];
			unsolvedOfLevel[k] += ownsCell(halo, c);
		});
	});
	report.closedCells = closedCells;
	for (std::uint8_t w : withoutOpen) report.levelsWithoutOpenCell += w;
	for (std::int64_t u : unsolvedOfLevel) report.unsolvedCells += u;
	report.unsolvedLevels = report.levelsWithoutOpenCell;
	if (report.levelsWithoutOpenCell) { // every rank knows these levels: the totals are global
		const std::vector<double> flux = levelFluxes(grid, flow, f, halo, &withoutOpen);
		for (int k = 0; k < nLevels; ++k) {
			const double relative = flux[2 * k + 1] > 0 ? std::abs(flux[2 * k]) / flux[2 * k + 1] : 0.0;
			if (!withoutOpen[k] || !(relative > 1e-12)) continue;
			if (!report.unbalancedLevels++) report.firstUnbalancedLevel = k;
			report.worstRelativeResidual = std::max(report.worstRelativeResidual, relative);
			f.forEachCellOfLevel(k, [&](std::int64_t c) {
				if (!ownsCell(halo, c)) return;
				if (f.closed[c])
					++report.thresholdClosedCells;
				else if (f.sigma(c) >= 1 - openTolerance * std::max(1.0, totals[perLevel * k + 2])) // no fluid by the level rule
					++report.meshFilledCells;
			});
		}
	}
	return report;
}

std::vector<double> levelFluxTotals(const GridGeometry& grid, const FlowParameters& flow, const FluidField& field, const HaloView* halo)
{
	return levelFluxes(grid, flow, field, halo);
}

std::vector<double> levelFluxResidual(const GridGeometry& grid, const FlowParameters& flow, const FluidField& field, const HaloView* halo)
{
	const std::vector<double> flux = levelFluxes(grid, flow, field, halo);
	std::vector<double> residual(field.levelCount(), 0.0);
	for (int k = 0; k < field.levelCount(); ++k) residual[k] = flux[2 * k + 1] > 0 ? flux[2 * k] / flux[2 * k + 1] : 0.0;
	return residual;
}

} // namespace sfe
