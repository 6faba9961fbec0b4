// Trilinear interpolation of eps = 1 - lambda between cell centres (MODEL.md section 5,
// voidfractionCorrection). Outside the outermost centres the nearest centre value is held, and the
// result stays in [1 - volumeFractionMax, 1] because every input does.
#pragma once

#include "FluidField.hpp"

#include <cmath>

namespace sfe {

// lambdaAt(ijk) gives lambda of the grid's cell ijk.
template <class LambdaAt> double interpolateVoidFraction(const GridGeometry& grid, const LambdaAt& lambdaAt, const Eigen::Vector3d& x)
{
	int lo[3];
	double t[3];
	for (int a = 0; a < 3; ++a) {
		const double s = (x[a] - grid.origin[a]) / grid.cellSize[a] - 0.5;
		const int n = grid.shape[a];
		if (n == 1 || s <= 0) {
			lo[a] = 0;
			t[a] = 0;
		} else if (s >= n - 1) {
			lo[a] = n - 2;
			t[a] = 1;
		} else {
			lo[a] = int(std::floor(s));
			t[a] = s - lo[a];
		}
	}
	double eps = 0;
	for (int corner = 0; corner < 8; ++corner) {
		std::array<int, 3> ijk;
		double w = 1;
		for (int a = 0; a < 3; ++a) {
			const int up = (corner >> a) & 1;
			if (grid.shape[a] == 1 && up) {
				w = 0;
				break;
			}
			ijk[a] = lo[a] + up;
			w *= up ? t[a] : 1 - t[a];
		}
		if (w != 0) eps += w * (1.0 - lambdaAt(ijk));
	}
	return eps;
}

// Over a field stored on its block: cells off the block are empty.
inline double interpolateVoidFraction(const GridGeometry& grid, const FluidField& field, const Eigen::Vector3d& x)
{
	return interpolateVoidFraction(grid, [&](const std::array<int, 3>& ijk) { return field.volumeFractionAt(ijk); }, x);
}

// Over a whole-grid lambda array.
inline double interpolateVoidFraction(const GridGeometry& grid, const std::vector<double>& lambda, const Eigen::Vector3d& x)
{
	return interpolateVoidFraction(grid, [&](const std::array<int, 3>& ijk) { return lambda[grid.index(ijk)]; }, x);
}

} // namespace sfe
