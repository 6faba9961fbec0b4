// The pressure model on the engine's field (doc/model.md, "The pressure model"): the solve's inputs
// from the binned cells, one PressureFlowSolver solve, and the field's velocities from it. It plays
// the part that solveLevels plays for the level model, on a field that stores the whole grid (the
// fluid goes around the particles, through cells that hold none).
#pragma once

#include "FluidField.hpp"
#include "LevelFlowSolver.hpp"
#include "PressureFlowSolver.hpp"

namespace sfe {

struct PressureFieldReport {
	LevelReport levels;        // closed cells, and the levels whose balance fails (levelFluxResidual)
	PressureSolveReport solve; // of the linear system
};

// A level whose net flux exceeds this part of the largest level's flux scale is unbalanced: the
// solve's tolerance is 1e-10 of the system's right-hand side, and the level sums add a few roundings.
constexpr double pressureLevelTolerance = 1e-8;

// Writes fluidVelocityVector (all three components), fluidVelocity (its d component), closed,
// emptyCellVelocity (U on every level: no cell lies off the stored grid) and inflowCells. inflowMask: per cell of the lowest level, in levelCell order, in [0, 1] (empty: 1).
// The field's block must be the whole grid.
PressureFieldReport solvePressureField(const GridGeometry& grid, const FlowParameters& flow, const std::vector<double>& inflowMask,
                                       FluidField& field, PressureFlowSolver& solver);

} // namespace sfe
