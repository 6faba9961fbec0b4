// The one-dimensional fluid model (doc/model.md section 4). Each level (cells with the same index
// along the flow direction d) carries the mixture flux Q_k = inflowVelocity * level area:
//   sum_c A [ eps_c u_c + lambda_c vbar_c.d + sigma_c W_c ] = Q_k.
// Closed cells (lambda_c >= volumeFractionThreshold, when the threshold is below 1) move with the
// particles, u_c = vbar_c.d. Open cells share the rest in inverse proportion to their resistance
// R_c = 1 + lambda_c * resistanceRatio: u_c = G_k / R_c.
#pragma once

#include "FluidField.hpp"
#include "parallel/HaloLayout.hpp"

#include <vector>

namespace sfe {

struct FlowParameters {
	double resistanceRatio {10};
	double volumeFractionThreshold {1}; // >= 1: no cell is ever closed
	double volumeFractionMax {0.9};     // lambda_max, clip applied before any formula
	double inflowVelocity {0};          // U [m/s], superficial, along d

	// Both flow models read a cell's state through these two.
	// Whether a cell of volume fraction lambda moves with its particles (is closed).
	bool closes(double lambda) const { return volumeFractionThreshold < 1.0 && lambda >= volumeFractionThreshold; }
	// R_c = 1 + lambda * resistanceRatio.
	double resistance(double lambda) const { return 1.0 + lambda * resistanceRatio; }
};

struct LevelReport {
	std::int64_t closedCells {0};
	std::int64_t levelsWithoutOpenCell {0}; // levels where no open cell carries fluid
	std::int64_t unbalancedLevels {0};      // of those, the ones whose flux balance fails
	int firstUnbalancedLevel {-1};
	double worstRelativeResidual {0};
	std::int64_t clippedCells {0}; // cells whose volume fraction was clipped to volumeFractionMax
	// The cells whose fluid velocity no balance and no closure gives, and which take the mean
	// velocity of what fills them (FluidField::contentVelocity): in the level model the cells of
	// levels without an open cell that are not closed themselves; in the pressure model the
	// cells that are neither solved nor closed. Also any cell whose solution came out non-finite.
	std::int64_t unsolvedCells {0};
	// The levels where no cell's fluid velocity comes from the balance: levelsWithoutOpenCell in
	// the level model; in the pressure model the levels with no solved cell.
	std::int64_t unsolvedLevels {0};
	// Why the unbalanced levels carry no fluid, over their cells (this rank's): cells the source mesh
	// fills (sigma_c ~ 1), and closed cells (volume fraction at or above volumeFractionThreshold).
	std::int64_t meshFilledCells {0}, thresholdClosedCells {0};
};

// Writes fluidVelocity and closed for every cell, and levelFluidVolume and outsideRegionCells,
// over the field's levels. The region cells of a level that no block holds (field.levelRegionCells
// less the owned ones) are empty and open. In a distributed run (halo) the level totals are summed
// over the cells each rank owns; the closed count is of the owned cells.
LevelReport solveLevels(const GridGeometry& grid, const FlowParameters& flow, FluidField& field, const HaloView* halo = nullptr);

// Per level: (sum_c A [eps u + lambda vbar.d + sigma W] - Q_k) / (sum_c A |each term| + |Q_k|),
// the relative mass-balance residual, with Q_k = U A times the level's region cells, or field.inflowCells
// in the pressure model;
// 0 for an empty level with no inflow. It reads fluidVelocity, the d component in both flow models.
// Collective in a distributed run.
std::vector<double> levelFluxResidual(const GridGeometry& grid, const FlowParameters& flow, const FluidField& field, const HaloView* halo = nullptr);
// The same sums before the division: per level k, [2k] the net flux less Q_k and [2k + 1] the scale.
std::vector<double> levelFluxTotals(const GridGeometry& grid, const FlowParameters& flow, const FluidField& field, const HaloView* halo = nullptr);

} // namespace sfe
