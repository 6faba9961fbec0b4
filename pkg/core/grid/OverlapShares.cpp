#include "OverlapShares.hpp"
#include "parallel/ParallelLoops.hpp"
#include "SphereCellOverlap.hpp"

#include <algorithm>
#include <cmath>

namespace sfe {

namespace {
	// The cells a sphere's box spans along each axis, [lo, hi]; along a periodic axis at most one
	// period (r <= h / 2 reaches at most the next cell).
	struct Span {
		int lo[3], hi[3];
		bool inOneCell;
	};

	Span spanOf(const GridGeometry& grid, const double (&perCell)[3], const Eigen::Vector3d& x, double r)
	{
		Span s;
		s.inOneCell = true;
		for (int a = 0; a < 3; ++a) {
			// A sphere touching a face within round-off may count as cut there: its piece beyond has no volume.
			s.lo[a] = int(std::floor((x[a] - r - grid.origin[a]) * perCell[a]));
			s.hi[a] = int(std::floor((x[a] + r - grid.origin[a]) * perCell[a]));
			if (grid.periodic[a]) {
				s.lo[a] = std::max(s.lo[a], -grid.shape[a]);
				s.hi[a] = std::min(s.hi[a], 2 * grid.shape[a] - 1);
			}
			// Beyond the end of a bounded axis next to its last cell counts as that cell.
			s.inOneCell = s.inOneCell && (s.lo[a] == s.hi[a] || (!grid.periodic[a] && (s.hi[a] <= 0 || s.lo[a] >= grid.shape[a] - 1)));
		}
		return s;
	}

	std::int64_t slotsOf(const Span& s)
	{
		return s.inOneCell ? 1 : std::int64_t(s.hi[0] - s.lo[0] + 1) * (s.hi[1] - s.lo[1] + 1) * (s.hi[2] - s.lo[2] + 1);
	}

	// Writes particle p's shares to cell[0 .. slots) and share[0 .. slots).
	void sharesOf(const GridGeometry& grid, const ParticleSet& particles, std::size_t p, const Span& s, std::int64_t* cell, double* share)
	{
		const auto cellAt = [&](int i, int j, int k) { return grid.index(grid.wrapIndex(0, i), grid.wrapIndex(1, j), grid.wrapIndex(2, k)); };
		if (s.inOneCell) { // the whole sphere in one cell (or beyond the grid's end next to it): no cuts
			const auto at = [&](int a) { return grid.periodic[a] ? s.lo[a] : std::clamp(s.lo[a], 0, grid.shape[a] - 1); };
			cell[0] = cellAt(at(0), at(1), at(2));
			share[0] = 1.0;
			return;
		}
		thread_local std::vector<double> cuts[3], manyVolumes;
		double oneCutVolumes[8];
		const double* volumes = oneCutVolumes;
		if (s.hi[0] - s.lo[0] <= 1 && s.hi[1] - s.lo[1] <= 1 && s.hi[2] - s.lo[2] <= 1) { // every sphere in cells as wide as itself
			bool cut[3];
			double at[3];
			for (int a = 0; a < 3; ++a) {
				cut[a] = s.hi[a] > s.lo[a];
				at[a] = grid.origin[a] + s.hi[a] * grid.cellSize[a];
			}
			sphereOneCutVolumes(particles.position[p], particles.radius[p], cut, at, oneCutVolumes);
		} else {
			for (int a = 0; a < 3; ++a) {
				cuts[a].clear();
				for (int i = s.lo[a] + 1; i <= s.hi[a]; ++i) cuts[a].push_back(grid.origin[a] + i * grid.cellSize[a]);
			}
			sphereCutVolumes(particles.position[p], particles.radius[p], cuts, manyVolumes);
			volumes = manyVolumes.data();
		}
		const auto inGrid = [&](int a, int i) { return grid.periodic[a] || (i >= 0 && i < grid.shape[a]); };
		double total = 0;
		std::size_t n = 0;
		for (int i = s.lo[0]; i <= s.hi[0]; ++i)
			for (int j = s.lo[1]; j <= s.hi[1]; ++j)
				for (int k = s.lo[2]; k <= s.hi[2]; ++k, ++n) {
					const double v = volumes[n];
					const bool kept = v > 0 && inGrid(0, i) && inGrid(1, j) && inGrid(2, k);
					cell[n] = kept ? cellAt(i, j, k) : -1;
					share[n] = kept ? v : 0.0;
					total += kept ? v : 0.0;
				}
		if (total > 0) {
			for (std::size_t m = 0; m < n; ++m) share[m] /= total;
		} else { // the sphere's share inside the grid is below round-off: keep it whole
			std::fill(cell, cell + n, std::int64_t(-1));
			std::fill(share, share + n, 0.0);
			cell[0] = particles.cell[p];
			share[0] = 1.0;
		}
	}
}

void measureOverlapShares(const GridGeometry& grid, const ParticleSet& particles, OverlapShares& out)
{
	const std::int64_t n = std::int64_t(particles.size());
	const bool parallel = n >= parallelLoopFrom;
	const double perCell[3] = {1 / grid.cellSize[0], 1 / grid.cellSize[1], 1 / grid.cellSize[2]};
	// The caller's scratch, named by reference: in the loops a thread_local name would be each thread's own.
	thread_local std::vector<Span> kept;
	std::vector<Span>& spans = kept;
	spans.resize(std::size_t(n));
	out.start.resize(std::size_t(n) + 1);
	out.start[0] = 0;
	forEachIndex(n, parallel, [&](std::int64_t p) {
		if (particles.cell[p] < 0) {
			out.start[p + 1] = 0;
			return;
		}
		spans[p] = spanOf(grid, perCell, particles.position[p], particles.radius[p]);
		out.start[p + 1] = slotsOf(spans[p]);
	});
	for (std::int64_t p = 0; p < n; ++p) out.start[p + 1] += out.start[p];
	out.cell.resize(std::size_t(out.start[n]));
	out.volume.resize(std::size_t(out.start[n]));
	forEachIndex(n, parallel, [&](std::int64_t p) {
		if (particles.cell[p] < 0) return;
		double* volume = &out.volume[out.start[p]];
		sharesOf(grid, particles, std::size_t(p), spans[p], &out.cell[out.start[p]], volume);
		const double V = ParticleSet::volumeOf(particles.radius[p]);
		for (std::int64_t k = 0; k < out.start[p + 1] - out.start[p]; ++k) volume[k] *= V;
	});
}

} // namespace sfe
