#include "CellStatistics.hpp"

namespace sfe {

void binParticles(const GridGeometry& grid, const ParticleSet& particles, double lambdaMax, FluidField& field)
{
	const std::int64_t nCells = grid.cellCount();
	std::vector<Eigen::Vector3d> momentum(nCells, Eigen::Vector3d::Zero());
	std::fill(field.particleVolume.begin(), field.particleVolume.end(), 0.0);
	for (std::size_t p = 0; p < particles.size(); ++p) {
		const std::int64_t c = particles.cell[p];
		if (c < 0) continue;
		const double V = ParticleSet::volumeOf(particles.radius[p]);
		field.particleVolume[c] += V;
		momentum[c] += V * particles.velocity[p];
	}
	std::int64_t clipped = 0;
#pragma omp parallel for reduction(+ : clipped) schedule(static)
	for (std::int64_t c = 0; c < nCells; ++c) {
		const double V = field.particleVolume[c];
		const double lambda = V / field.effectiveVolume[c];
		if (lambda > lambdaMax) ++clipped;
		field.volumeFraction[c] = std::min(lambda, lambdaMax);
		field.particleVelocity[c] = V > 0 ? Eigen::Vector3d(momentum[c] / V) : Eigen::Vector3d::Zero();
	}
	field.clippedCells = clipped;
}

} // namespace sfe
