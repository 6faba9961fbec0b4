// The level model, the reference: one dimension, each level's flux shared by its open cells
// (LevelFlowSolver). It stores the occupied block only; a cell off it is an empty open cell of its
// level, whose fluid velocity is that level's. Its fluid moves along the flow direction d alone.
#pragma once

#include "FlowStorage.hpp"
#include "PressureForceInput.hpp"

#include "grid/FieldInterpolation.hpp"
#include "LevelFlowSolver.hpp"

namespace sfe {

struct PressureSolveReport;

struct LevelFlow {
	static constexpr const char* name = "level";
	static constexpr const char* description = "one dimension, each level's flux shared by its open cells (the reference model)"; // flowModel's help
	static constexpr FlowStorage storage = FlowStorage::occupiedBlock;
	static constexpr int velocityComponents = 1; // fluidVelocity, along d
	static constexpr bool solvesSystem = false;   // each level's balance in closed form
	static constexpr std::array<const char*, 0> parameters {}; // settings only this model reads
	// What an unbalanced level means here: a level that no open cell crosses (something fills it).
	static constexpr const char* unbalancedLevels = "have no open cell carrying fluid and cannot conserve mass";
	static constexpr bool unbalancedMeansBlocked = true;

	// Any grid will do, periodic along d too.
	void checkGrid(const GridGeometry&) const {}
	// fluidVelocity and closed of every stored cell, and the level totals (solveLevels).
	LevelReport solve(const GridGeometry& stored, const FlowParameters& flow, FluidField& field, const HaloView* halo)
	{
		return solveLevels(stored, flow, field, halo);
	}
	// No linear system is solved.
	const PressureSolveReport* solveReport() const { return nullptr; }

	// w += the fluid velocity the drag reads: of the particle's cell c (ParticleSet::outsideBlock:
	// an empty cell of the whole grid's level `level`), interpolated at x, or the interpolated flux
	// eps u at x over the particle's own void fraction.
	static void addVelocityOfCell(const GridGeometry& grid, const FluidField& field, std::int64_t c, int level, Eigen::Vector3d& w)
	{
		w[grid.axis] += c >= 0 ? field.fluidVelocity[c] : field.emptyCellVelocityOfLevel(level);
	}
	static void addVelocityAt(const GridGeometry& grid, const FluidField& field, const Eigen::Vector3d& x, Eigen::Vector3d& w)
	{
		w[grid.axis] += interpolateFluidVelocity(grid, field, x);
	}
	static void addFluxAt(const GridGeometry& grid, const FluidField& field, const Eigen::Vector3d& x, double voidFraction, Eigen::Vector3d& w)
	{
		w[grid.axis] += interpolateFluidFlux(grid, field, x) / voidFraction;
	}

	// force[p] += -V_p dp/dd e_d from each level's balance of the drag in force; returns dp/dd per
	// level of the whole grid.
	std::vector<double> addPressureForce(const PressureForceInput& in, std::vector<Eigen::Vector3d>& force) const;
};

} // namespace sfe
