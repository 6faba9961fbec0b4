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
		double regionCells = 0;
		for (int n = 0; n < grid.cellsPerLevel(); ++n) regionCells += f.inRegion(grid.levelCell(level, n));
		const double Q = flow.inflowVelocity * A * regionCells;
		LevelFlux sum;
		for (int n = 0; n < grid.cellsPerLevel(); ++n) {
			const std::int64_t c = grid.levelCell(level, n);
			const double terms[3] = {f.fluidFraction(c) * f.fluidVelocity[c], f.particleFraction(c) * f.particleVelocity[c][axis], f.meshFlux(c)};
			for (double t : terms) {
				sum.net += A * t;
				sum.scale += A * std::abs(t);
			}
		}
		sum.net -= Q;
		sum.scale += std::abs(Q);
		return sum;
	}
}

LevelReport solveLevels(const GridGeometry& grid, const FlowParameters& flow, FluidField& f)
{
	const int axis = grid.axis, nLevels = grid.levelCount(), perLevel = grid.cellsPerLevel();
	LevelReport report;
	std::int64_t closedCells = 0, withoutOpen = 0, unbalanced = 0;
	int firstUnbalanced = std::numeric_limits<int>::max();
	double worst = 0;
#pragma omp parallel for reduction(+ : closedCells, withoutOpen, unbalanced) reduction(min : firstUnbalanced) reduction(max : worst) schedule(static)
	for (int k = 0; k < nLevels; ++k) {
		// The cell area A is common to every cell of a level and cancels from G_k; Q_k / A = U * cells in the region.
		double prescribed = 0, openConductance = 0, regionCells = 0;
		for (int n = 0; n < perLevel; ++n) {
			const std::int64_t c = grid.levelCell(k, n);
			const double lambda = f.volumeFraction[c], vd = f.particleVelocity[c][axis];
			regionCells += f.inRegion(c);
			prescribed += f.particleFraction(c) * vd + f.meshFlux(c);
			f.closed[c] = isClosed(lambda, flow);
			if (f.closed[c]) {
				prescribed += f.fluidFraction(c) * vd;
				++closedCells;
			} else
				openConductance += f.fluidFraction(c) / (1.0 + lambda * flow.resistanceRatio);
		}
		if (openConductance > 0) {
			const double G = (flow.inflowVelocity * regionCells - prescribed) / openConductance;
			for (int n = 0; n < perLevel; ++n) {
				const std::int64_t c = grid.levelCell(k, n);
				f.fluidVelocity[c] = f.closed[c] ? f.particleVelocity[c][axis] : G / (1.0 + f.volumeFraction[c] * flow.resistanceRatio);
			}
			continue;
		}
		// No open cell carries fluid: the level moves with its particles, and the balance may fail.
		++withoutOpen;
		for (int n = 0; n < perLevel; ++n) {
			const std::int64_t c = grid.levelCell(k, n);
			f.fluidVelocity[c] = f.particleVelocity[c][axis];
		}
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
