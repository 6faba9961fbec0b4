// Trilinear interpolation of eps = 1 - lambda between cell centres (doc/model.md section 5,
// voidfractionCorrection). Outside the outermost centres the nearest centre value is held, and the
// result stays in [1 - volumeFractionMax, 1] because every input does. Along a periodic axis of the
// grid there is no outermost centre: the stencil runs from the last centre to the first one across
// the boundary (its lower index -1 or its upper index n, read one period away).
#pragma once

#include "FluidField.hpp"

#include <algorithm>
#include <cmath>

namespace sfe {

// The 2 x 2 x 2 centres around x: the lower one and the weights t of the upper ones, per axis.
struct CentreStencil {
	std::array<int, 3> lo;
	double t[3];
};

inline CentreStencil centreStencil(const GridGeometry& grid, const Eigen::Vector3d& x)
{
	CentreStencil st;
	for (int a = 0; a < 3; ++a) {
		const double s = (x[a] - grid.origin[a]) / grid.cellSize[a] - 0.5;
		const int n = grid.shape[a];
		if (grid.periodic[a] && n > 1) { // x is in [origin, origin + n h): s in [-0.5, n - 0.5)
			st.lo[a] = std::min(n - 1, std::max(-1, int(std::floor(s))));
			st.t[a] = std::clamp(s - st.lo[a], 0.0, 1.0);
		} else if (n == 1 || s <= 0) {
			st.lo[a] = 0;
			st.t[a] = 0;
		} else if (s >= n - 1) {
			st.lo[a] = n - 2;
			st.t[a] = 1;
		} else {
			st.lo[a] = int(std::floor(s));
			st.t[a] = s - st.lo[a];
		}
	}
	return st;
}

// sum over the corners of weight * (1 - lambdaOfCorner(corner)); corner bit a is the upper centre on axis a.
template <class LambdaOfCorner> double blendCorners(const GridGeometry& grid, const CentreStencil& st, const LambdaOfCorner& lambdaOfCorner)
{
	double eps = 0;
	for (int corner = 0; corner < 8; ++corner) {
		double w = 1;
		for (int a = 0; a < 3; ++a) {
			const int up = (corner >> a) & 1;
			if (grid.shape[a] == 1 && up) {
				w = 0;
				break;
			}
			w *= up ? st.t[a] : 1 - st.t[a];
		}
		if (w != 0) eps += w * (1.0 - lambdaOfCorner(corner));
	}
	return eps;
}

// lambdaAt(ijk) gives lambda of the grid's cell ijk.
template <class LambdaAt> double interpolateVoidFraction(const GridGeometry& grid, const LambdaAt& lambdaAt, const Eigen::Vector3d& x)
{
	const CentreStencil st = centreStencil(grid, x);
	return blendCorners(grid, st, [&](int corner) {
		std::array<int, 3> ijk;
		for (int a = 0; a < 3; ++a) ijk[a] = grid.wrapIndex(a, st.lo[a] + ((corner >> a) & 1));
		return lambdaAt(ijk);
	});
}

// Over a field stored on its block: cells off the block are empty.
// When the grid is 3D and the whole stencil is on the block (nearly always), the 8 values are read
// at fixed strides from one base index and blended axis by axis, without a test per corner (the
// per-corner loop took half of DiFelice's time); else the general form.
inline double interpolateVoidFraction(const GridGeometry& grid, const FluidField& field, const Eigen::Vector3d& x)
{
	const CentreStencil st = centreStencil(grid, x);
	const CellBlock& block = field.block;
	const std::array<int, 3> top {{st.lo[0] + 1, st.lo[1] + 1, st.lo[2] + 1}};
	if (grid.shape[0] == 1 || grid.shape[1] == 1 || grid.shape[2] == 1 || !block.contains(st.lo) || !block.contains(top))
		return interpolateVoidFraction(grid, [&](const std::array<int, 3>& ijk) { return field.volumeFractionAt(ijk); }, x);
	const std::int64_t s0 = std::int64_t(block.grid.shape[1]) * block.grid.shape[2], s1 = block.grid.shape[2];
	const double* l = field.volumeFraction.data() + block.index(st.lo);
	const double t0 = st.t[0], t1 = st.t[1], t2 = st.t[2];
	const auto along2 = [&](std::int64_t o) { return (1 - t2) * (1.0 - l[o]) + t2 * (1.0 - l[o + 1]); };
	const double low = (1 - t1) * along2(0) + t1 * along2(s1), high = (1 - t1) * along2(s0) + t1 * along2(s0 + s1);
	return (1 - t0) * low + t0 * high;
}

// Over a whole-grid lambda array.
inline double interpolateVoidFraction(const GridGeometry& grid, const std::vector<double>& lambda, const Eigen::Vector3d& x)
{
	return interpolateVoidFraction(grid, [&](const std::array<int, 3>& ijk) { return lambda[grid.index(ijk)]; }, x);
}

} // namespace sfe
