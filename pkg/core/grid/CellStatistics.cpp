#include "CellStatistics.hpp"
#include "FieldInterpolation.hpp"
#include "FieldSmoothing.hpp"
#include "parallel/ParallelLoops.hpp"
#include "SphereCellOverlap.hpp"

#include <algorithm>
#include <cmath>

namespace sfe {

namespace {
	// Cells overlapped by the sphere of particle p, with their share of its volume (summing to 1).
	// Along a periodic axis of the grid the sphere's cells run past the ends, measured at their
	// unwrapped place next to the sphere and stored in the cell one period away: a sphere across the
	// boundary is spread over both sides, and its shares still sum to 1. Beyond the ends of a
	// bounded axis the sphere's pieces are dropped and the shares of the others normalised.
	void overlapShares(const GridGeometry& grid, const ParticleSet& particles, std::size_t p, std::vector<std::int64_t>& cells,
	                   std::vector<double>& shares)
	{
		thread_local std::vector<double> cuts[3], volumes;
		cells.clear();
		shares.clear();
		const Eigen::Vector3d& x = particles.position[p];
		const double r = particles.radius[p];
		int lo[3], hi[3];
		bool inOneCell = true;
		for (int a = 0; a < 3; ++a) {
			lo[a] = int(std::floor((x[a] - r - grid.origin[a]) / grid.cellSize[a]));
			hi[a] = int(std::floor((x[a] + r - grid.origin[a]) / grid.cellSize[a]));
			if (grid.periodic[a]) { // r <= h / 2 reaches at most the next cell; one period at most in any case
				lo[a] = std::max(lo[a], -grid.shape[a]);
				hi[a] = std::min(hi[a], 2 * grid.shape[a] - 1);
			}
			inOneCell = inOneCell && (lo[a] == hi[a] || (!grid.periodic[a] && (hi[a] <= 0 || lo[a] >= grid.shape[a] - 1)));
			cuts[a].clear();
			for (int i = lo[a] + 1; i <= hi[a]; ++i) cuts[a].push_back(grid.origin[a] + i * grid.cellSize[a]);
		}
		const auto cellAt = [&](int i, int j, int k) { return grid.index(grid.wrapIndex(0, i), grid.wrapIndex(1, j), grid.wrapIndex(2, k)); };
		const auto inGrid = [&](int a, int i) { return grid.periodic[a] || (i >= 0 && i < grid.shape[a]); };
		if (inOneCell) { // the whole sphere in one cell (or beyond the grid's end next to it): no cuts
			const auto cell = [&](int a) { return grid.periodic[a] ? lo[a] : std::clamp(lo[a], 0, grid.shape[a] - 1); };
			cells.assign(1, cellAt(cell(0), cell(1), cell(2)));
			shares.assign(1, 1.0);
			return;
		}
		sphereCutVolumes(x, r, cuts, volumes);
		double total = 0;
		std::size_t n = 0;
		for (int i = lo[0]; i <= hi[0]; ++i)
			for (int j = lo[1]; j <= hi[1]; ++j)
				for (int k = lo[2]; k <= hi[2]; ++k, ++n) {
					const double v = volumes[n];
					if (!(v > 0) || !inGrid(0, i) || !inGrid(1, j) || !inGrid(2, k)) continue;
					cells.push_back(cellAt(i, j, k));
					shares.push_back(v);
					total += v;
				}
		if (total > 0) {
			for (double& s : shares) s /= total;
		} else { // the sphere's share inside the grid is below round-off: keep it whole
			cells.assign(1, particles.cell[p]);
			shares.assign(1, 1.0);
		}
	}
}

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
		// Serial: on this machine's two threads a parallel measurement of the shares, summed after
		// in particle order, was slower than this single pass.
		std::vector<std::int64_t> cells;
		std::vector<double> shares;
		for (std::size_t p = 0; p < particles.size(); ++p) {
			if (particles.cell[p] < 0) continue;
			const double V = ParticleSet::volumeOf(particles.radius[p]);
			overlapShares(grid, particles, p, cells, shares);
			for (std::size_t n = 0; n < cells.size(); ++n) deposit(cells[n], shares[n] * V, particles.velocity[p]);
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
