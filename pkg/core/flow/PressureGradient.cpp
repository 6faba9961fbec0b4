#include "PressureGradient.hpp"
#include "grid/FieldSmoothing.hpp"
#include "parallel/ParallelLoops.hpp"

namespace sfe {

std::vector<double> levelPressureGradient(const GridGeometry& grid, const FluidField& field, const ParticleSet& particles,
                                          const std::vector<Eigen::Vector3d>& force, const std::vector<double>& levelRegionCells,
                                          double fluidDensity, double gravityAlongAxis, FieldInterpolation interpolation, int smoothing,
                                          const HaloView* halo)
{
	const int nLevels = grid.levelCount();
	std::vector<double> drag(nLevels, 0.0), fluidVolume(nLevels, 0.0);
	for (std::size_t p = 0; p < particles.size(); ++p) { // serial: the sums do not depend on the thread count
		if (!particles.inRegion(p)) continue;
		const double f = force[p][grid.axis];
		if (interpolation == FieldInterpolation::cell)
			drag[particles.level[p]] += f;
		else
			forEachLevelOf(grid, particles.position[p], [&](int k, double w) { drag[k] += w * f; });
	}
	if (halo) halo->sum(drag);
	smoothLevels(grid, smoothing, drag);
	// Off every block each cell is empty, so a level's fluid volume is its region volume.
	for (int k = 0; k < nLevels; ++k) fluidVolume[k] = grid.cellVolume() * (levelRegionCells.empty() ? grid.cellsPerLevel() : levelRegionCells[k]);
	// On the block, the fluid volume of the last field update (summed over the ranks by the solve).
	for (std::size_t k = 0; k < field.levelFluidVolume.size(); ++k) fluidVolume[k + field.firstLevel] = field.levelFluidVolume[k];
	std::vector<double> gradient(nLevels);
	for (int k = 0; k < nLevels; ++k)
		gradient[k] = fluidDensity * gravityAlongAxis - (fluidVolume[k] > 0 ? drag[k] / fluidVolume[k] : 0.0);
	return gradient;
}

std::vector<Eigen::Vector3d> cellPressureGradient(const GridGeometry& grid, const FluidField& field, const ParticleSet& particles,
                                                  const std::vector<Eigen::Vector3d>& force, double fluidDensity, const Eigen::Vector3d& gravity,
                                                  FieldInterpolation interpolation, int smoothing, const HaloView* halo)
{
	const std::size_t n = field.volumeFraction.size();
	std::vector<Eigen::Vector3d> drag(n, Eigen::Vector3d::Zero()), gradient(n);
	for (std::size_t p = 0; p < particles.size(); ++p) { // serial: the sums do not depend on the thread count
		if (!particles.inRegion(p)) continue;
		if (interpolation == FieldInterpolation::cell)
			drag[particles.cell[p]] += force[p];
		else
			forEachCorner(grid, centreStencil(grid, particles.position[p]),
			              [&](const std::array<int, 3>& ijk, double w) { drag[field.block.index(ijk)] += w * force[p]; });
	}
	if (halo) halo->layout.completeCellSums(halo->reducer, drag);
	smoothCells(field.block.grid, smoothing, drag);
	const double V = field.block.grid.cellVolume();
	for (std::size_t c = 0; c < n; ++c) {
		const double fluidVolume = V * field.fluidFraction(std::int64_t(c));
		gradient[c] = fluidDensity * gravity - (fluidVolume > 0 ? Eigen::Vector3d(drag[c] / fluidVolume) : Eigen::Vector3d::Zero());
	}
	return gradient;
}

std::vector<double> levelMeanOfCellGradient(const FluidField& field, const std::vector<Eigen::Vector3d>& cellGradient, double hydrostatic)
{
	const GridGeometry& grid = field.block.grid;
	std::vector<double> gradient(grid.levelCount(), hydrostatic);
	for (int k = 0; k < grid.levelCount(); ++k) {
		double weighted = 0, fluid = 0;
		grid.forEachCellOfLevel(k, [&](std::int64_t c) {
			weighted += field.fluidFraction(c) * cellGradient[c][grid.axis];
			fluid += field.fluidFraction(c);
		});
		if (fluid > 0) gradient[k] = weighted / fluid;
	}
	return gradient;
}

void addPressureForce(const GridGeometry& grid, const FluidField& field, const ParticleSet& particles, const std::vector<Eigen::Vector3d>& cellGradient,
                      FieldInterpolation interpolation, std::vector<Eigen::Vector3d>& force)
{
	const auto n = std::int64_t(particles.size());
	forEachIndex(n, n >= parallelLoopFrom, [&](std::int64_t p) {
		if (!particles.inRegion(p)) return;
		Eigen::Vector3d gradient;
		if (interpolation == FieldInterpolation::cell)
			gradient = cellGradient[particles.cell[p]];
		else {
			const CentreStencil st = centreStencil(grid, particles.position[p]);
			if (!interpolateOnBlock(grid, field, st, cellGradient.data(), gradient))
				gradient = interpolate<Eigen::Vector3d>(grid, st, [&](const std::array<int, 3>& ijk) { return cellGradient[field.block.index(ijk)]; });
		}
		force[p] -= ParticleSet::volumeOf(particles.radius[p]) * gradient;
	});
}

void addPressureForce(const GridGeometry& grid, const ParticleSet& particles, const std::vector<double>& gradient,
                      FieldInterpolation interpolation, std::vector<Eigen::Vector3d>& force)
{
	const auto n = std::int64_t(particles.size());
	forEachIndex(n, n >= parallelLoopFrom, [&](std::int64_t p) {
		if (!particles.inRegion(p)) return;
		double g = 0;
		if (interpolation == FieldInterpolation::cell)
			g = gradient[particles.level[p]];
		else
			forEachLevelOf(grid, particles.position[p], [&](int k, double w) { g += w * gradient[k]; });
		force[p][grid.axis] -= ParticleSet::volumeOf(particles.radius[p]) * g;
	});
}

} // namespace sfe
