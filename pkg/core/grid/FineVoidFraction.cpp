#include "FineVoidFraction.hpp"
#include "FieldInterpolation.hpp"
#include "FieldSmoothing.hpp"

#include <cmath>

namespace sfe {

namespace {
	// The finer cells of cell (i, j, k) of the stored grid, r along each axis.
	template <class F> void forEachFinerCell(const GridGeometry& fine, int r, const std::array<int, 3>& cell, F&& f)
	{
		for (int a = 0; a < r; ++a)
			for (int b = 0; b < r; ++b)
				for (int e = 0; e < r; ++e) {
					const std::array<int, 3> ijk {{r * cell[0] + a, r * cell[1] + b, r * cell[2] + e}};
					f(fine.index(ijk), ijk);
				}
	}

	std::array<int, 3> cellIndices(const GridGeometry& g, std::int64_t c)
	{
		const std::int64_t nz = g.shape[2], nyz = std::int64_t(g.shape[1]) * nz;
		return {{int(c / nyz), int((c / nz) % g.shape[1]), int(c % nz)}};
	}

	// The listed cells and their neighbours (one cell along each axis, round a periodic axis), each
	// once, into `within`: a particle's hat kernel on the finer cells reaches the finer cells of the
	// neighbours of its cell, and the filter one finer cell further, still inside those neighbours.
	void cellsAround(const GridGeometry& g, const std::vector<std::int64_t>& listed, std::vector<std::uint8_t>& mark,
	                 std::vector<std::int64_t>& within)
	{
		within.clear();
		for (std::int64_t c : listed) {
			const std::array<int, 3> centre = cellIndices(g, c);
			for (int di = -1; di <= 1; ++di)
				for (int dj = -1; dj <= 1; ++dj)
					for (int dk = -1; dk <= 1; ++dk) {
						std::array<int, 3> ijk {{centre[0] + di, centre[1] + dj, centre[2] + dk}};
						bool inside = true;
						for (int a = 0; a < 3; ++a) {
							if (ijk[a] >= 0 && ijk[a] < g.shape[a]) continue;
							if (g.periodic[a] && g.shape[a] > 1)
								ijk[a] = (ijk[a] + g.shape[a]) % g.shape[a];
							else
								inside = false;
						}
						if (!inside) continue;
						const std::int64_t n = g.index(ijk);
						if (!mark[n]) {
							mark[n] = 1;
							within.push_back(n);
						}
					}
		}
		for (std::int64_t n : within) mark[n] = 0;
	}

	// One pass of the filter [1/4, 1/2, 1/4] along axis a over the finer cells of `cells`, with
	// the arithmetic of FieldSmoothing (the quarter that would leave a face that is not periodic
	// stays): the finer cells off them are zero, and scratch, zero there too, holds the values before
	// the pass.
	void filterFinerCells(const GridGeometry& stored, const GridGeometry& fine, int r, int a, const std::vector<std::int64_t>& cells,
	                      std::vector<double>& lambda, std::vector<double>& scratch)
	{
		std::array<int, 3> unit {{0, 0, 0}};
		unit[a] = 1;
		const std::int64_t stride = fine.index(unit), n = fine.shape[a];
		const bool periodic = fine.periodic[a];
		for (std::int64_t c : cells) forEachFinerCell(fine, r, cellIndices(stored, c), [&](std::int64_t f, const std::array<int, 3>&) { scratch[f] = lambda[f]; });
		for (std::int64_t c : cells)
			forEachFinerCell(fine, r, cellIndices(stored, c), [&](std::int64_t f, const std::array<int, 3>& ijk) {
				const int i = ijk[a];
				const double below = i > 0 ? scratch[f - stride] : periodic ? scratch[f + (n - 1) * stride] : scratch[f];
				const double above = i + 1 < n ? scratch[f + stride] : periodic ? scratch[f - (n - 1) * stride] : scratch[f];
				lambda[f] = 0.5 * scratch[f] + 0.25 * (below + above);
			});
		for (std::int64_t c : cells) forEachFinerCell(fine, r, cellIndices(stored, c), [&](std::int64_t f, const std::array<int, 3>&) { scratch[f] = 0; });
	}

	// A finer cell's particle volume over its open volume (its cell's open fraction of it), clipped.
	double finerFraction(double volume, double open, double lambdaMax)
	{
		return volume > 0 ? std::min(lambdaMax, open > 0 ? volume / open : INFINITY) : 0.0;
	}
}

void binFineVolumeFraction(const GridGeometry& stored, int refinement, const ParticleSet& particles, double lambdaMax, FluidField& field,
                           const HaloLayout* fineHalo, const FieldReducer* reducer)
{
	if (refinement <= 1) {
		field.fineVolumeFraction.clear();
		return;
	}
	const GridGeometry fine = refinedGrid(stored, refinement);
	field.fineGrid = fine;
	field.fineVolumeFractionMax = lambdaMax;
	std::vector<double>& lambda = field.fineVolumeFraction;
	FluidField::FineCells& written = field.fineCells;
	// Where the binning listed the cells that hold particles, only the finer cells of those and of
	// their neighbours can hold any: they are the ones zeroed, filtered and divided, and the last
	// update's are zeroed. Otherwise (the sums completed over the ranks, smoothing, or every cell
	// visited) every finer cell is.
	const bool listed = field.occupied.enabled && field.occupied.listed && !fineHalo;
	const auto fineCount = std::size_t(fine.cellCount());
	if (!listed || written.all || lambda.size() != fineCount) {
		lambda.assign(fineCount, 0.0);
		written = FluidField::FineCells {};
	} else
		for (std::int64_t c : written.written) forEachFinerCell(fine, refinement, cellIndices(stored, c), [&](std::int64_t f, const std::array<int, 3>&) { lambda[f] = 0; });
	if (listed) {
		written.all = false;
		written.mark.resize(std::size_t(stored.cellCount()), 0);
		written.scratch.resize(fineCount, 0.0);
		cellsAround(stored, field.occupied.cells, written.mark, written.written);
	}
	for (std::size_t p = 0; p < particles.size(); ++p) { // serial: the sums do not depend on the thread count
		if (particles.cell[p] < 0) continue;
		const double V = ParticleSet::volumeOf(particles.radius[p]);
		forEachCorner(fine, centreStencil(fine, particles.position[p]),
		              [&](const std::array<int, 3>& ijk, double w) { lambda[fine.index(ijk)] += w * V; });
	}
	const double fineVolume = fine.cellVolume();
	if (listed) {
		for (int a = 0; a < 3; ++a)
			if (a != fine.axis && fine.shape[a] > 1) filterFinerCells(stored, fine, refinement, a, written.written, lambda, written.scratch);
		for (std::int64_t c : written.written) {
			const double open = fineVolume * field.openFraction(c);
			forEachFinerCell(fine, refinement, cellIndices(stored, c),
			                 [&](std::int64_t f, const std::array<int, 3>&) { lambda[f] = finerFraction(lambda[f], open, lambdaMax); });
		}
		return;
	}
	if (fineHalo) fineHalo->completeCellSums(*reducer, lambda);
	smoothCellsAcross(fine, 1, lambda);
	// A row of finer cells at a time, the open volume once for the finer cells of each cell along it.
	for (int i = 0; i < fine.shape[0]; ++i)
		for (int j = 0; j < fine.shape[1]; ++j) {
			double* row = lambda.data() + fine.index(i, j, 0);
			const std::int64_t cellRow = stored.index(i / refinement, j / refinement, 0);
			for (int c = 0; c < stored.shape[2]; ++c) {
				const double open = fineVolume * field.openFraction(cellRow + c);
				for (double* l = row + c * refinement; l < row + (c + 1) * refinement; ++l) *l = finerFraction(*l, open, lambdaMax);
			}
		}
}

} // namespace sfe
