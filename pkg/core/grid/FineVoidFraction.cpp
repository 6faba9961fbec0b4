#include "FineVoidFraction.hpp"
#include "FieldInterpolation.hpp"
#include "FieldSmoothing.hpp"

#include <cmath>

namespace sfe {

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
	lambda.assign(std::size_t(fine.cellCount()), 0.0);
	for (std::size_t p = 0; p < particles.size(); ++p) { // serial: the sums do not depend on the thread count
		if (particles.cell[p] < 0) continue;
		const double V = ParticleSet::volumeOf(particles.radius[p]);
		forEachCorner(fine, centreStencil(fine, particles.position[p]),
		              [&](const std::array<int, 3>& ijk, double w) { lambda[fine.index(ijk)] += w * V; });
	}
	if (fineHalo) fineHalo->completeCellSums(*reducer, lambda);
	smoothCellsAcross(fine, 1, lambda);
	// A row of finer cells at a time, the open volume once for the finer cells of each cell along it.
	const double fineVolume = fine.cellVolume();
	for (int i = 0; i < fine.shape[0]; ++i)
		for (int j = 0; j < fine.shape[1]; ++j) {
			double* row = lambda.data() + fine.index(i, j, 0);
			const std::int64_t cellRow = stored.index(i / refinement, j / refinement, 0);
			for (int c = 0; c < stored.shape[2]; ++c) {
				const double open = fineVolume * field.openFraction(cellRow + c);
				for (double* l = row + c * refinement; l < row + (c + 1) * refinement; ++l)
					*l = *l > 0 ? std::min(lambdaMax, open > 0 ? *l / open : INFINITY) : 0.0;
			}
		}
}

} // namespace sfe
