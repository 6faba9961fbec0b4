#include "LevelFlow.hpp"

#include "PressureGradient.hpp"

namespace sfe {

std::vector<double> LevelFlow::addPressureForce(const PressureForceInput& in, std::vector<Eigen::Vector3d>& force) const
{
	const std::vector<double> gradient = levelPressureGradient(in.grid, in.field, in.particles, force, in.levelRegionCells, in.fluidDensity,
	                                                           in.gravity[in.grid.axis], in.interpolation, in.smoothing, in.halo);
	sfe::addPressureForce(in.grid, in.particles, gradient, in.interpolation, force);
	return gradient;
}

} // namespace sfe
