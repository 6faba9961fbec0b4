// The void fraction at the particle's own scale (doc/model.md section 5, voidFractionRefinement):
// lambda on the stored block's cells split r times along each axis, for the drag law alone. The
// flow solve keeps the cells: a level's balance is unchanged, and the particle sees the
// interstitial velocity of the cell's fluid flux through its finer void fraction,
// u = (eps_c u_c, interpolated) / eps_fine, so that the fluid carried across a cell is the cell's
// while a layer thinner than a cell is seen as dense as it is.
// - Each particle's volume is spread with the hat kernel of the finer cells and one pass of the
//   filter [1/4, 1/2, 1/4] along each axis across the flow (FieldSmoothing), so that it reaches the
//   neighbours beside it a diameter away; the particle reads it back with the hat kernel.
// - Along the flow direction d the hat kernel alone: a filter along d would spread a bed's free
//   surface, where a bead on top would see the empty fluid above it inside its kernel, take too
//   little drag and sink, so that the top of an expanded bed packs into a dense layer.
// - A particle's own volume is in what it reads: alone in finer cells of its own size it would see
//   eps of 0.5 to 0.9 by where it sits. So it sees the others' part at the finer scale and its own
//   at the cells': the value read, less its own part in it (V_p / V_f times the product over the
//   axes of the reading and spreading weights: ((1 - t)^2 + t^2 + (1 - t) t) / 2 across the flow,
//   (1 - t)^2 + t^2 along it), plus V_p / V_c. A lone particle then sees V_p / V_c wherever it
//   sits; a simple cubic lattice of one particle per finer cell, at their centres, sees 7/8 of its
//   packing (its own part there is 2 V_p / V_c with r = 2). (With r > 2 a lone particle would see
//   less than V_p / V_c: r is 1 or 2.) At a face of the grid that is not periodic the filter keeps
//   what would leave, and the own part there is that of the open grid (within a quarter of it).
#pragma once

#include "FieldInterpolation.hpp"
#include "flow/FluidField.hpp"
#include "parallel/HaloLayout.hpp"
#include "step/ParticleSet.hpp"

#include <algorithm>

namespace sfe {

// Fills field.fineGrid and field.fineVolumeFraction (clipped to lambdaMax) from the particles whose
// cell is set; refinement 1 clears them. The finer cell's volume open to particles is its cell's
// fraction of it (region and mesh), as for lambda_c. The stored block must reach at least one cell
// beyond the particles' cells (the filter's reach is one finer cell).
// In a distributed run, fineHalo (the finer cells of the ranks' blocks) completes the sums on the
// overlaps of the blocks before the filter, as the cells' own are (HaloLayout).
void binFineVolumeFraction(const GridGeometry& stored, int refinement, const ParticleSet& particles, double lambdaMax, FluidField& field,
                           const HaloLayout* fineHalo = nullptr, const FieldReducer* reducer = nullptr);

// eps at x of a particle of volume V, on a field with a finer void fraction; cellVolume is V_c.
inline double fineVoidFractionAt(const FluidField& field, const Eigen::Vector3d& x, double V, double cellVolume)
{
	const GridGeometry& fine = field.fineGrid;
	const CentreStencil st = centreStencil(fine, x);
	const double lambda = interpolate<double>(fine, st, [&](const std::array<int, 3>& ijk) { return field.fineVolumeFraction[fine.index(ijk)]; });
	double own = V / fine.cellVolume();
	for (int a = 0; a < 3; ++a) {
		const double lo = 1 - st.t[a], hi = st.t[a];
		if (fine.shape[a] > 1) own *= a == fine.axis ? lo * lo + hi * hi : 0.5 * (lo * lo + hi * hi + lo * hi);
	}
	// The own part can fall below V / V_c (at t = 1/2 across the flow): what the particle sees is
	// clipped as lambda is, so that eps stays positive where the spheres outgrow the finer cells.
	return 1.0 - std::clamp(lambda - own + V / cellVolume, 0.0, field.fineVolumeFractionMax);
}

} // namespace sfe
