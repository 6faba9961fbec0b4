#include "LevelFlowSolver.hpp"

#include <cmath>
#include <limits>

namespace sfe {

namespace {
	bool isClosed(double lambda, const FlowParameters& flow)
	{
		return flow.volumeFractionThreshold < 1.0 && lambda >= flow.volumeFractionThreshold;
	}

	// Sum over a level of the flux terms; with magnitudes, the scale that makes the residual relative.
	struct LevelFlux {
		double net {0}, scale {0};
	};
	LevelFlux levelFlux(const GridGeometry& grid, const FlowParameters& flow, const FluidField& f, int level)
	{
		const int axis = grid.axis;
		const double A = grid.cellArea();
		double regionCells = f.outsideCells(level);
		grid.forEachCellOfLevel(level, [&](std::int64_t c) { regionCells += f.inRegion(c); });
		const double Q = flow.inflowVelocity * A * regionCells;
		LevelFlux sum;
		const double outsideFlux = A * f.outsideCells(level) * f.emptyCellVelocity[level];
		sum.net += outsideFlux;
		sum.scale += std::abs(outsideFlux);
		grid.forEachCellOfLevel(level, [&](std::int64_t c) {
			const double terms[3] = {f.fluidFraction(c) * f.fluidVelocity[c], f.particleFraction(c) * f.particleVelocity[c][axis], f.meshFlux(c)};
			for (double t : terms) {
				sum.net += A * t;
				sum.scale += A * std::abs(t);
			}
		});
		sum.net -= Q;
		sum.scale += std::abs(Q);
		return sum;
	}
}

LevelReport solveLevels(const GridGeometry& grid, const FlowParameters& flow, FluidField& f)
{
	const int axis = grid.axis, nLevels = grid.levelCount();
	LevelReport report;
	std::int64_t closedCells = 0, withoutOpen = 0, unbalanced = 0;
	int firstUnbalanced = std::numeric_limits<int>::max();
	double worst = 0;
	f.emptyCellVelocity.assign(nLevels, 0.0);
	f.emptyLevelVelocity = flow.inflowVelocity;
	// Threads only pay off on large grids (the micro-benchmark: slower on 2 threads below ~1e5 cells).
#pragma omp parallel for reduction(+ : closedCells, withoutOpen, unbalanced) reduction(min : firstUnbalanced) reduction(max : worst) schedule(static) if (grid.cellCount() > 200000)
	for (int k = 0; k < nLevels; ++k) {
		// The cell area A is common to every cell of a level and cancels from G_k; Q_k / A = U * cells in the region.
		// Cells of the level outside the block are empty and open: conductance 1 each, no prescribed flux.
		double prescribed = 0, openConductance = f.outsideCells(k), regionCells = f.outsideCells(k);
		grid.forEachCellOfLevel(k, [&](std::int64_t c) {
			const double lambda = f.volumeFraction[c], vd = f.particleVelocity[c][axis];
			regionCells += f.inRegion(c);
			prescribed += f.particleFraction(c) * vd + f.meshFlux(c);
			f.closed[c] = isClosed(lambda, flow);
			if (f.closed[c]) {
				prescribed += f.fluidFraction(c) * vd;
				++closedCells;
			} else
				openConductance += f.fluidFraction(c) / (1.0 + lambda * flow.resistanceRatio);
		});
		if (openConductance > 0) {
			const double G = (flow.inflowVelocity * regionCells - prescribed) / openConductance;
			f.emptyCellVelocity[k] = G;
			grid.forEachCellOfLevel(k, [&](std::int64_t c) {
				f.fluidVelocity[c] = f.closed[c] ? f.particleVelocity[c][axis] : G / (1.0 + f.volumeFraction[c] * flow.resistanceRatio);
			});
			continue;
		}
		// No open cell carries fluid: the level moves with its particles, and the balance may fail.
		++withoutOpen;
		f.emptyCellVelocity[k] = 0;
		grid.forEachCellOfLevel(k, [&](std::int64_t c) { f.fluidVelocity[c] = f.particleVelocity[c][axis]; });
		const LevelFlux flux = levelFlux(grid, flow, f, k);
		const double relative = flux.scale > 0 ? std::abs(flux.net) / flux.scale : 0.0;
		if (relative > 1e-12) {
			++unbalanced;
			firstUnbalanced = std::min(firstUnbalanced, k);
			worst = std::max(worst, relative);
		}
	}
	report.closedCells = closedCells;
	report.levelsWithoutOpenCell = withoutOpen;
	report.unbalancedLevels = unbalanced;
	report.firstUnbalancedLevel = unbalanced ? firstUnbalanced : -1;
	report.worstRelativeResidual = worst;
	return report;
}

std::vector<double> levelFluxResidual(const GridGeometry& grid, const FlowParameters& flow, const FluidField& field)
{
	std::vector<double> residual(grid.levelCount(), 0.0);
	for (int k = 0; k < grid.levelCount(); ++k) {
		const LevelFlux flux = levelFlux(grid, flow, field, k);
		residual[k] = flux.scale > 0 ? flux.net / flux.scale : 0.0;
	}
	return residual;
}

} // namespace sfe
