#include "PressureFlow.hpp"

#include "PressureGradient.hpp"

#include <stdexcept>
#include <string>

namespace sfe {

void PressureFlow::checkGrid(const GridGeometry& g) const
{
	if (!g.periodic[g.axis]) return;
	static const char* axisNames[] = {"x", "y", "z"};
	const std::string d = axisNames[g.axis];
	throw std::invalid_argument("flowModel='pressure': the region spans the periodic cell along direction '" + d
	                            + "', where the pressure model needs an inlet and an outlet; use flowModel='level', or a region shorter than the cell along "
	                            + d);
}

LevelReport PressureFlow::solve(const GridGeometry& stored, const FlowParameters& flow, FluidField& field, const HaloView*)
{
	const PressureFieldReport solved = solvePressureField(stored, flow, inflowMask, field, solver);
	lastSolve = solved.solve;
	return solved.levels;
}

std::vector<double> PressureFlow::addPressureForce(const PressureForceInput& in, std::vector<Eigen::Vector3d>& force) const
{
	const double hydrostatic = in.fluidDensity * in.gravity[in.grid.axis];
	const std::vector<Eigen::Vector3d> cells =
	        cellPressureGradient(in.grid, in.field, in.particles, force, in.fluidDensity, in.gravity, in.interpolation, in.smoothing, in.halo);
	std::vector<double> levels = levelMeanOfCellGradient(in.field, cells, hydrostatic);
	sfe::addPressureForce(in.grid, in.field, in.particles, cells, in.interpolation, force);
	return levels;
}

} // namespace sfe
