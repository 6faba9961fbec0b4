// The fields at a particle (doc/model.md section 5): trilinear interpolation between cell centres,
// and its adjoint, the hat kernel that spreads a particle's share over the same 2 x 2 x 2 centres.
// - Outside the outermost centres the nearest centre value is held (the weights go to the last
//   centre), so an interpolated value stays within the bounds of its inputs and a spread share is
//   kept whole.
// - Along a periodic axis of the grid there is no outermost centre: the stencil runs from the last
//   centre to the first one across the boundary (its lower index -1 or its upper index n, read one
//   period away).
// - The weights of a stencil are non-negative and sum to one: what is spread with them is conserved
//   to round-off, and a uniform field interpolates to itself.
#pragma once

#include "flow/FluidField.hpp"
#include "Vocabulary.hpp"

#include <algorithm>
#include <cmath>
#include <type_traits>

namespace sfe {

// What a particle sees of the per-cell fields (fieldInterpolation): the values of the cell that
// holds its centre, or the trilinear interpolation between the centres around it, which is
// continuous as the particle crosses a face (and spreads the drag a pressure gradient balances with
// the same weights). automatic is a setting alone: FluidModel::apply makes the choice
// (ModelSettings::resolved), so that the drag never reads it.
enum class FieldInterpolation { automatic, cell, trilinear };
inline constexpr Vocabulary<FieldInterpolation, 3> fieldInterpolations {
        "fieldInterpolation",
        {{{"auto", FieldInterpolation::automatic}, {"trilinear", FieldInterpolation::trilinear}, {"cell", FieldInterpolation::cell}}}};

// The lower centre and the weight t of the upper one along one axis of the grid, at coordinate x.
struct AxisStencil {
	int lo;
	double t;
};

inline AxisStencil axisStencil(const GridGeometry& grid, int a, double x)
{
	const double s = (x - grid.origin[a]) / grid.cellSize[a] - 0.5;
	const int n = grid.shape[a];
	if (grid.periodic[a] && n > 1) { // x is in [origin, origin + n h): s in [-0.5, n - 0.5)
		const int lo = std::min(n - 1, std::max(-1, int(std::floor(s))));
		return {lo, std::clamp(s - lo, 0.0, 1.0)};
	}
	if (n == 1 || s <= 0) return {0, 0.0};
	if (s >= n - 1) return {n - 2, 1.0};
	const int lo = int(std::floor(s));
	return {lo, s - lo};
}

// The 2 x 2 x 2 centres around x: the lower one and the weights t of the upper ones, per axis.
struct CentreStencil {
	std::array<int, 3> lo;
	double t[3];
};

inline CentreStencil centreStencil(const GridGeometry& grid, const Eigen::Vector3d& x)
{
	CentreStencil st;
	for (int a = 0; a < 3; ++a) {
		const AxisStencil s = axisStencil(grid, a, x[a]);
		st.lo[a] = s.lo;
		st.t[a] = s.t;
	}
	return st;
}

// f(ijk, w) for each corner of the stencil with a non-zero weight, ijk its cell of the grid (wrapped
// along periodic axes); corner bit a is the upper centre on axis a.
template <class F> void forEachCorner(const GridGeometry& grid, const CentreStencil& st, F&& f)
{
	for (int corner = 0; corner < 8; ++corner) {
		double w = 1;
		std::array<int, 3> ijk;
		for (int a = 0; a < 3; ++a) {
			const int up = (corner >> a) & 1;
			w *= up ? st.t[a] : 1 - st.t[a];
			ijk[a] = grid.wrapIndex(a, st.lo[a] + up);
		}
		if (w != 0) f(ijk, w);
	}
}

template <class T> T zeroOf()
{
	if constexpr (std::is_arithmetic_v<T>)
		return T(0);
	else
		return T::Zero();
}

// sum over the corners of weight * valueAt(ijk).
template <class T, class ValueAt> T interpolate(const GridGeometry& grid, const CentreStencil& st, const ValueAt& valueAt)
{
	T sum = zeroOf<T>();
	forEachCorner(grid, st, [&](const std::array<int, 3>& ijk, double w) { sum += w * valueAt(ijk); });
	return sum;
}

// sum over the corners of weight * values[the corner's index in the block], when the whole stencil
// is on the field's block and the grid is 3D (nearly always): the 8 values are read at fixed strides
// from one base index and blended axis by axis, without a test per corner (the per-corner loop took
// half of DiFelice's time). False when it does not apply, and then sum is not written.
template <class T> bool interpolateOnBlock(const GridGeometry& grid, const FluidField& field, const CentreStencil& st, const T* values, T& sum)
{
	const CellBlock& block = field.block;
	const std::array<int, 3> top {{st.lo[0] + 1, st.lo[1] + 1, st.lo[2] + 1}};
	if (grid.shape[0] == 1 || grid.shape[1] == 1 || grid.shape[2] == 1 || !block.contains(st.lo) || !block.contains(top)) return false;
	const std::int64_t s0 = std::int64_t(block.grid.shape[1]) * block.grid.shape[2], s1 = block.grid.shape[2];
	const T* v = values + block.index(st.lo);
	const double t0 = st.t[0], t1 = st.t[1], t2 = st.t[2];
	const auto along2 = [&](std::int64_t o) -> T { return (1 - t2) * v[o] + t2 * v[o + 1]; };
	const T low = (1 - t1) * along2(0) + t1 * along2(s1), high = (1 - t1) * along2(s0) + t1 * along2(s0 + s1);
	sum = (1 - t0) * low + t0 * high;
	return true;
}

// eps = 1 - lambda at x, lambdaAt(ijk) giving lambda of the grid's cell ijk.
template <class LambdaAt> double interpolateVoidFraction(const GridGeometry& grid, const LambdaAt& lambdaAt, const Eigen::Vector3d& x)
{
	return 1.0 - interpolate<double>(grid, centreStencil(grid, x), lambdaAt);
}

// Over a field stored on its block: cells off the block are empty.
inline double interpolateVoidFraction(const GridGeometry& grid, const FluidField& field, const Eigen::Vector3d& x)
{
	const CentreStencil st = centreStencil(grid, x);
	double lambda;
	if (!interpolateOnBlock(grid, field, st, field.volumeFraction.data(), lambda))
		lambda = interpolate<double>(grid, st, [&](const std::array<int, 3>& ijk) { return field.volumeFractionAt(ijk); });
	return 1.0 - lambda;
}

// Over a whole-grid lambda array.
inline double interpolateVoidFraction(const GridGeometry& grid, const std::vector<double>& lambda, const Eigen::Vector3d& x)
{
	return interpolateVoidFraction(grid, [&](const std::array<int, 3>& ijk) { return lambda[grid.index(ijk)]; }, x);
}

// The level model's u along d at x; a cell off the block is an empty open cell of its level.
inline double interpolateFluidVelocity(const GridGeometry& grid, const FluidField& field, const Eigen::Vector3d& x)
{
	const CentreStencil st = centreStencil(grid, x);
	double u;
	if (interpolateOnBlock(grid, field, st, field.fluidVelocity.data(), u)) return u;
	return interpolate<double>(grid, st, [&](const std::array<int, 3>& ijk) {
		return field.block.contains(ijk) ? field.fluidVelocity[field.block.index(ijk)] : field.emptyCellVelocityOfLevel(ijk[grid.axis]);
	});
}

// The pressure model's u (three components) at x; that model stores the whole grid.
inline Eigen::Vector3d interpolateFluidVelocityVector(const GridGeometry& grid, const FluidField& field, const Eigen::Vector3d& x)
{
	const CentreStencil st = centreStencil(grid, x);
	Eigen::Vector3d u;
	if (interpolateOnBlock(grid, field, st, field.fluidVelocityVector.data(), u)) return u;
	return interpolate<Eigen::Vector3d>(grid, st, [&](const std::array<int, 3>& ijk) { return field.fluidVelocityVector[field.block.index(ijk)]; });
}

// The fluid flux eps_c u_c at x, eps_c = 1 - lambda_c (what the particle's own void fraction divides
// when the drag law sees a finer one, FineVoidFraction): along d in the level model, where a cell off
// the block is an empty open cell of its level; all three components in the pressure model.
inline double interpolateFluidFlux(const GridGeometry& grid, const FluidField& field, const Eigen::Vector3d& x)
{
	return interpolate<double>(grid, centreStencil(grid, x), [&](const std::array<int, 3>& ijk) {
		if (!field.block.contains(ijk)) return field.emptyCellVelocityOfLevel(ijk[grid.axis]);
		const std::int64_t c = field.block.index(ijk);
		return (1.0 - field.volumeFraction[c]) * field.fluidVelocity[c];
	});
}
inline Eigen::Vector3d interpolateFluidFluxVector(const GridGeometry& grid, const FluidField& field, const Eigen::Vector3d& x)
{
	return interpolate<Eigen::Vector3d>(grid, centreStencil(grid, x), [&](const std::array<int, 3>& ijk) -> Eigen::Vector3d {
		const std::int64_t c = field.block.index(ijk);
		return (1.0 - field.volumeFraction[c]) * field.fluidVelocityVector[c];
	});
}

// f(level, w) for the one or two levels of the whole grid whose centres bracket x along d (the hat
// kernel along d alone: a per-level field, seen from x or spread from it).
template <class F> void forEachLevelOf(const GridGeometry& grid, const Eigen::Vector3d& x, F&& f)
{
	const int d = grid.axis;
	const AxisStencil s = axisStencil(grid, d, x[d]);
	if (s.t < 1) f(grid.wrapIndex(d, s.lo), 1 - s.t);
	if (s.t > 0) f(grid.wrapIndex(d, s.lo + 1), s.t);
}

} // namespace sfe
