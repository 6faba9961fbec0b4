// Particle statistics per cell (MODEL.md section 2), centroid binning: a particle counts with
// weight 1 in the cell that holds its centre.
#pragma once

#include "FluidField.hpp"
#include "ParticleSet.hpp"

namespace sfe {

// Fills particleVolume, volumeFraction (clipped to lambdaMax, clippedCells counted) and
// particleVelocity from the particles whose cell is set. The accumulation is serial, in particle
// order, so the sums are bitwise the same for any thread count.
void binParticles(const GridGeometry& grid, const ParticleSet& particles, double lambdaMax, FluidField& field);

} // namespace sfe
