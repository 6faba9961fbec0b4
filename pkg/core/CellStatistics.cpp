#include "CellStatistics.hpp"
#include "FieldInterpolation.hpp"
#include "FieldSmoothing.hpp"
#include "ParallelLoops.hpp"
#include "SphereCellOverlap.hpp"

#include <cmath>

namespace sfe {

namespace {
	// Cells overlapped by the sphere of particle p, with their share of its volume (summing to 1).
	// Along a periodic axis of the grid the sphere's cells run past the ends, measured at their
	// unwrapped place next to the sphere and stored in the cell one period away: a sphere across the
	// boundary is spread over both sides, and its shares still sum to 1.
	void overlapShares(const GridGeometry& grid, const ParticleSet& particles, std::size_t p, std::vector<std::int64_t>& cells,
	                   std::vector<double>& shares)
	{
		cells.clear();
		shares.clear();
		const Eigen::Vector3d& x = particles.position[p];
		const double r = particles.radius[p];
		int lo[3], hi[3];
		for (int a = 0; a < 3; ++a) {
			lo[a] = int(std::floor((x[a] - r - grid.origin[a]) / grid.cellSize[a]));
			hi[a] = int(std::floor((x[a] + r - grid.origin[a]) / grid.cellSize[a]));
			if (grid.periodic[a]) { // r <= h / 2 reaches at most the next cell; one period at most in any case
				lo[a] = std::max(lo[a], -grid.shape[a]);
				hi[a] = std::min(hi[a], 2 * grid.shape[a] - 1);
			} else {
				lo[a] = std::max(0, lo[a]);
				hi[a] = std::min(grid.shape[a] - 1, hi[a]);
			}
		}
		const auto cellAt = [&](int i, int j, int k) { return grid.index(grid.wrapIndex(0, i), grid.wrapIndex(1, j), grid.wrapIndex(2, k)); };
		if (lo[0] == hi[0] && lo[1] == hi[1] && lo[2] == hi[2]) { // the whole sphere in one cell: no quadrature
			cells.assign(1, cellAt(lo[0], lo[1], lo[2]));
			shares.assign(1, 1.0);
			return;
		}
		double total = 0;
		for (int i = lo[0]; i <= hi[0]; ++i)
			for (int j = lo[1]; j <= hi[1]; ++j)
				for (int k = lo[2]; k <= hi[2]; ++k) {
					const Eigen::Vector3d cellLo = grid.origin + grid.cellSize.cwiseProduct(Eigen::Vector3d(i, j, k));
					const double v = sphereBoxOverlap(x, r, cellLo, cellLo + grid.cellSize);
					if (v <= 0) continue;
					cells.push_back(cellAt(i, j, k));
					shares.push_back(v);
					total += v;
				}
		if (total > 0) {
			for (double& s : shares) s /= total;
		} else { // the sphere lies on a cell face too thinly for the quadrature: keep it whole
			cells.assign(1, particles.cell[p]);
			shares.assign(1, 1.0);
		}
	}
}

void binParticles(const GridGeometry& grid, const ParticleSet& particles, double lambdaMax, FluidField& field, BinningMethod method,
                  const HaloView* halo, int smoothing)
{
	const std::int64_t nCells = grid.cellCount();
	std::vector<Eigen::Vector3d> momentum(nCells, Eigen::Vector3d::Zero());
	std::fill(field.particleVolume.begin(), field.particleVolume.end(), 0.0);
	// Serial, so the sums do not depend on the thread count (and agree with a distributed run).
	if (method == BinningMethod::centroid) {
		for (std::size_t p = 0; p < particles.size(); ++p) {
			const std::int64_t c = particles.cell[p];
			if (c < 0) continue;
			const double V = ParticleSet::volumeOf(particles.radius[p]);
			field.particleVolume[c] += V;
			momentum[c] += V * particles.velocity[p];
		}
	} else if (method == BinningMethod::hat) {
		// The stored block is padded by at least one cell around the particles' cells, so the
		// stencil of a particle meets the block's own edge only where it is the grid's.
		for (std::size_t p = 0; p < particles.size(); ++p) {
			if (particles.cell[p] < 0) continue;
			const double V = ParticleSet::volumeOf(particles.radius[p]);
			forEachCorner(grid, centreStencil(grid, particles.position[p]), [&](const std::array<int, 3>& ijk, double w) {
				const std::int64_t c = grid.index(ijk);
				field.particleVolume[c] += w * V;
				momentum[c] += w * V * particles.velocity[p];
			});
		}
	} else {
		std::vector<std::int64_t> cells;
		std::vector<double> shares;
		for (std::size_t p = 0; p < particles.size(); ++p) {
			if (particles.cell[p] < 0) continue;
			const double V = ParticleSet::volumeOf(particles.radius[p]);
			overlapShares(grid, particles, p, cells, shares);
			for (std::size_t n = 0; n < cells.size(); ++n) {
				field.particleVolume[cells[n]] += shares[n] * V;
				momentum[cells[n]] += shares[n] * V * particles.velocity[p];
			}
		}
	}
	if (halo) halo->layout.completeCellSums(halo->reducer, field.particleVolume, momentum);
	smoothCells(grid, smoothing, field.particleVolume);
	smoothCells(grid, smoothing, momentum);
	field.clippedCells = countOver(nCells, nCells >= parallelLoopFrom, [&](std::int64_t c) {
		const double V = field.particleVolume[c];
		// A cell (almost) wholly outside the region or inside a mesh has no room: clip what it holds.
		const double lambda = V > 0 ? (field.effectiveVolume[c] > 0 ? V / field.effectiveVolume[c] : INFINITY) : 0.0;
		field.volumeFraction[c] = std::min(lambda, lambdaMax);
		field.particleVelocity[c] = V > 0 ? Eigen::Vector3d(momentum[c] / V) : Eigen::Vector3d::Zero();
		return lambda > lambdaMax;
	});
}

} // namespace sfe
