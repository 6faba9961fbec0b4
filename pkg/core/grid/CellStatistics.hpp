// Particle statistics per cell (doc/model.md section 2). Centroid binning: a particle counts with
// weight 1 in the cell that holds its centre. Overlap binning: it is spread over the cells its
// sphere overlaps, in proportion to the overlap volume (OverlapShares, measured on the threads),
// normalised so that the whole particle volume is binned. Hat binning: it is spread over the 8 cells whose centres surround
// its centre, with the trilinear weights (FieldInterpolation.hpp), a kernel about one cell wide that
// moves its share from cell to cell continuously as it moves. Only particles whose centre is in the
// region count.
#pragma once

#include "flow/FluidField.hpp"
#include "parallel/HaloLayout.hpp"
#include "step/ParticleSet.hpp"
#include "Vocabulary.hpp"

namespace sfe {

// Fills particleVolume, volumeFraction (clipped to lambdaMax, clippedCells counted) and
// particleVelocity from the particles whose cell is set. The accumulation is serial, in particle
// order, so the sums are bitwise the same for any thread count. In a distributed run (halo) the
// volume and momentum sums are completed on the halo before lambda and vbar are formed.
enum class BinningMethod { centroid, overlap, hat };
inline constexpr Vocabulary<BinningMethod, 3> binningMethods {
        "volumeFractionMethod", {{{"centroid", BinningMethod::centroid}, {"overlap", BinningMethod::overlap}, {"hat", BinningMethod::hat}}}};

// smoothing: passes of FieldSmoothing over the volume and momentum sums, before lambda and vbar are
// formed (the stored block must reach at least that many cells beyond the particles' stencils).
void binParticles(const GridGeometry& grid, const ParticleSet& particles, double lambdaMax, FluidField& field,
                  BinningMethod method = BinningMethod::centroid, const HaloView* halo = nullptr, int smoothing = 0);

} // namespace sfe
