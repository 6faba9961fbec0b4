// What a flow model's pressure force reads (buoyancy='pressureGradient', PressureGradient.hpp).
#pragma once

#include "grid/FieldInterpolation.hpp"
#include "FluidField.hpp"
#include "parallel/HaloLayout.hpp"
#include "step/ParticleSet.hpp"

#include <vector>

namespace sfe {

struct PressureForceInput {
	const GridGeometry& grid; // the whole grid
	const FluidField& field;
	const ParticleSet& particles;
	const std::vector<double>& levelRegionCells; // per level of the whole grid (empty: every cell of the level)
	double fluidDensity;
	Eigen::Vector3d gravity;
	FieldInterpolation interpolation;
	int smoothing;
	const HaloView* halo; // a distributed run; nullptr when serial
};

} // namespace sfe
