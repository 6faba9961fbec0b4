// The pressure model: three dimensions, one potential solve on the whole grid (PressureFieldUpdate,
// PressureFlowSolver), so that the fluid goes around obstacles and a jet spreads through a bed. It
// stores every cell and writes fluidVelocityVector, whose d component is fluidVelocity.
#pragma once

#include "FlowStorage.hpp"
#include "PressureForceInput.hpp"

#include "grid/FieldInterpolation.hpp"
#include "PressureFieldUpdate.hpp"

#include <vector>

namespace sfe {

struct PressureFlow {
	static constexpr const char* name = "pressure";
	static constexpr const char* description = "three dimensions, one potential solve on the whole grid, so that the fluid goes around "
	                                           "obstacles and jets spread (under yade.mpy every rank solves the whole grid)"; // flowModel's help
	static constexpr FlowStorage storage = FlowStorage::wholeGrid;
	static constexpr int velocityComponents = 3; // fluidVelocityVector
	static constexpr bool solvesSystem = true;    // one linear system over the open cells at each update
	static constexpr std::array<const char*, 1> parameters {"inflowMask"}; // settings only this model reads
	static constexpr const char* unbalancedLevels =
	        "do not carry the inflow: cells that move with their particles or mesh do not conserve mass between them";
	static constexpr bool unbalancedMeansBlocked = false;

	// The part of the inflow each cell of the whole grid's lowest level takes, in levelCell order,
	// in [0, 1] (empty: 1 everywhere).
	std::vector<double> inflowMask;
	PressureFlowSolver solver; // keeps phi between updates: the next solve starts from it

	// Throws on a grid periodic along its flow direction: the potential solve is driven by its inlet
	// and fixed by its outlet, both on the faces normal to d, and a periodic d has neither.
	void checkGrid(const GridGeometry& grid) const;
	// Every cell's velocity from one potential solve (solvePressureField); in a distributed run every
	// rank solves the whole grid from its completed cell sums, so the halo is not read.
	LevelReport solve(const GridGeometry& stored, const FlowParameters& flow, FluidField& field, const HaloView* halo);
	// The linear solve of the last update.
	const PressureSolveReport* solveReport() const { return &lastSolve; }

	// w += the fluid velocity the drag reads (as LevelFlow's, in three dimensions); every cell is stored.
	static void addVelocityOfCell(const GridGeometry&, const FluidField& field, std::int64_t c, int, Eigen::Vector3d& w)
	{
		w += field.fluidVelocityVector[c];
	}
	static void addVelocityAt(const GridGeometry& grid, const FluidField& field, const Eigen::Vector3d& x, Eigen::Vector3d& w)
	{
		w += interpolateFluidVelocityVector(grid, field, x);
	}
	static void addFluxAt(const GridGeometry& grid, const FluidField& field, const Eigen::Vector3d& x, double voidFraction, Eigen::Vector3d& w)
	{
		w += interpolateFluidFluxVector(grid, field, x) / voidFraction;
	}

	// force[p] += -V_p grad p of each cell's own balance, in three dimensions, of the drag in force;
	// returns the level means of the cells' dp/dd, for output.
	std::vector<double> addPressureForce(const PressureForceInput& in, std::vector<Eigen::Vector3d>& force) const;

private:
	PressureSolveReport lastSolve;
};

} // namespace sfe
