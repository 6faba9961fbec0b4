#include "CellStatistics.hpp"
#include "FieldInterpolation.hpp"
#include "FieldSmoothing.hpp"
#include "parallel/ParallelLoops.hpp"
#include "OverlapShares.hpp"

#include <algorithm>
#include <cmath>

namespace sfe {

void binParticles(const GridGeometry& grid, const ParticleSet& particles, double lambdaMax, FluidField& field, BinningMethod method,
                  const HaloView* halo, int smoothing)
{
	const std::int64_t nCells = grid.cellCount();
	// Empty cells are skipped unless the sums are completed over the ranks or smoothed: then every cell takes part.
	OccupiedCells& occupied = field.occupied;
	const bool everyCell = halo || smoothing > 0 || !occupied.enabled;
	std::vector<Eigen::Vector3d> momentum;
	if (everyCell) {
		momentum.assign(nCells, Eigen::Vector3d::Zero());
		std::fill(field.particleVolume.begin(), field.particleVolume.end(), 0.0);
		occupied.listed = false;
	} else {
		// The momentum sums go to particleVelocity, zero off the listed cells, and become vbar below.
		if (!occupied.listed) {
			std::fill(field.particleVolume.begin(), field.particleVolume.end(), 0.0);
			std::fill(field.volumeFraction.begin(), field.volumeFraction.end(), 0.0);
			std::fill(field.particleVelocity.begin(), field.particleVelocity.end(), Eigen::Vector3d::Zero());
			std::fill(field.closed.begin(), field.closed.end(), 0);
			occupied.reset(nCells);
		}
		for (std::int64_t c : occupied.cells) {
			field.particleVolume[c] = 0;
			field.volumeFraction[c] = 0;
			field.particleVelocity[c].setZero();
			field.closed[c] = 0;
			occupied.inList[c] = 0;
		}
		occupied.cells.clear();
	}
	std::vector<Eigen::Vector3d>& momentumSum = everyCell ? momentum : field.particleVelocity;
	const auto deposit = [&](std::int64_t c, double V, const Eigen::Vector3d& v) {
		if (!everyCell) occupied.add(c);
		field.particleVolume[c] += V;
		momentumSum[c] += V * v;
	};
	// Serial, so the sums do not depend on the thread count (and agree with a distributed run).
	if (method == BinningMethod::centroid) {
		for (std::size_t p = 0; p < particles.size(); ++p) {
			const std::int64_t c = particles.cell[p];
			if (c < 0) continue;
			deposit(c, ParticleSet::volumeOf(particles.radius[p]), particles.velocity[p]);
		}
	} else if (method == BinningMethod::hat) {
		// The stored block is padded by at least one cell around the particles' cells, so the
		// stencil of a particle meets the block's own edge only where it is the grid's.
		for (std::size_t p = 0; p < particles.size(); ++p) {
			if (particles.cell[p] < 0) continue;
			const double V = ParticleSet::volumeOf(particles.radius[p]);
			forEachCorner(grid, centreStencil(grid, particles.position[p]),
			              [&](const std::array<int, 3>& ijk, double w) { deposit(grid.index(ijk), w * V, particles.velocity[p]); });
		}
	} else {
		// The shares are measured on the threads, then added in particle order.
		thread_local OverlapShares shares; // kept between updates; read on this thread only
		measureOverlapShares(grid, particles, shares);
		// On raw arrays: the sums written could otherwise alias the vectors, whose data would be read
		// again at every slot.
		const std::int64_t *start = shares.start.data(), *cell = shares.cell.data();
		const double* volume = shares.volume.data();
		const Eigen::Vector3d* velocity = particles.velocity.data();
		double* volumeSum = field.particleVolume.data();
		Eigen::Vector3d* momentumOf = momentumSum.data();
		for (std::size_t p = 0; p < particles.size(); ++p)
			for (std::int64_t n = start[p]; n < start[p + 1]; ++n) {
				const std::int64_t c = cell[n];
				if (c < 0) continue;
				if (!everyCell) occupied.add(c);
				volumeSum[c] += volume[n];
				momentumOf[c] += volume[n] * velocity[p];
			}
	}
	const auto finish = [&](std::int64_t c) {
		const double V = field.particleVolume[c];
		// A cell (almost) wholly outside the region or inside a mesh has no room: clip what it holds.
		const double lambda = V > 0 ? (field.effectiveVolume[c] > 0 ? V / field.effectiveVolume[c] : INFINITY) : 0.0;
		field.volumeFraction[c] = std::min(lambda, lambdaMax);
		field.particleVelocity[c] = V > 0 ? Eigen::Vector3d(momentumSum[c] / V) : Eigen::Vector3d::Zero();
		return lambda > lambdaMax;
	};
	if (everyCell) {
		if (halo) halo->layout.completeCellSums(halo->reducer, field.particleVolume, momentum);
		smoothCells(grid, smoothing, field.particleVolume);
		smoothCells(grid, smoothing, momentum);
		field.clippedCells = countOver(nCells, nCells >= parallelLoopFrom, finish);
	} else {
		field.clippedCells = 0;
		for (std::int64_t c : occupied.cells) field.clippedCells += finish(c);
	}
}

} // namespace sfe
