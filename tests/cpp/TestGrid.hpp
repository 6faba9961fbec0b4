// A grid for the flow tests: given shape, cell sizes and flow axis, at an origin off zero (so that
// no test passes only because the grid starts at 0).
#pragma once

#include "grid/GridGeometry.hpp"

inline sfe::GridGeometry makeTestGrid(std::array<int, 3> shape, Eigen::Vector3d h, int axis)
{
	sfe::GridGeometry g;
	g.origin = Eigen::Vector3d(0.1, -0.2, 0.3);
	g.cellSize = h;
	g.shape = shape;
	g.axis = axis;
	return g;
}
