#include "PressureGradient.hpp"

namespace sfe {

namespace {
	int levelOf(const GridGeometry& grid, std::int64_t c)
	{
		const std::int64_t ny = grid.shape[1], nz = grid.shape[2];
		const std::int64_t ijk[3] = {c / (ny * nz), (c / nz) % ny, c % nz};
		return int(ijk[grid.axis]);
	}
}

std::vector<double> levelPressureGradient(const GridGeometry& grid, const FluidField& field, const ParticleSet& particles,
                                          const std::vector<Eigen::Vector3d>& force, double fluidDensity, double gravityAlongAxis)
{
	const int nLevels = grid.levelCount();
	std::vector<double> drag(nLevels, 0.0), fluidVolume(nLevels, 0.0);
	for (std::size_t p = 0; p < particles.size(); ++p) // serial: the sums do not depend on the thread count
		if (particles.cell[p] >= 0) drag[levelOf(grid, particles.cell[p])] += force[p][grid.axis];
	for (int k = 0; k < nLevels; ++k) // fluidFraction is of the whole cell
		grid.forEachCellOfLevel(k, [&](std::int64_t c) { fluidVolume[k] += grid.cellVolume() * field.fluidFraction(c); });
	std::vector<double> gradient(nLevels);
	for (int k = 0; k < nLevels; ++k)
		gradient[k] = fluidDensity * gravityAlongAxis - (fluidVolume[k] > 0 ? drag[k] / fluidVolume[k] : 0.0);
	return gradient;
}

void addPressureForce(const GridGeometry& grid, const ParticleSet& particles, const std::vector<double>& gradient,
                      std::vector<Eigen::Vector3d>& force)
{
	const auto n = std::int64_t(particles.size());
#pragma omp parallel for schedule(static)
	for (std::int64_t p = 0; p < n; ++p)
		if (particles.cell[p] >= 0)
			force[p][grid.axis] -= ParticleSet::volumeOf(particles.radius[p]) * gradient[levelOf(grid, particles.cell[p])];
}

} // namespace sfe
