// Overlap binning's shares (doc/model.md section 2): for each particle, the cells its sphere
// overlaps and the part of its volume in each, summing to the whole (SphereCellOverlap gives the
// parts in closed form). They are measured for all the particles at once on the OpenMP threads,
// each particle on its own, into one array in particle order; the binning then adds them to the
// cells in that order on one thread, so that the sums are bitwise the same for any thread count.
// - Along a periodic axis of the grid a sphere's cells run past the ends: they are measured at
//   their unwrapped place next to the sphere and stored as the cell one period away, so a sphere
//   across the boundary is spread over both sides.
// - Beyond the ends of a bounded axis the sphere's pieces are dropped and the others' shares
//   normalised.
#pragma once

#include "GridGeometry.hpp"
#include "step/ParticleSet.hpp"

#include <cstdint>
#include <vector>

namespace sfe {

struct OverlapShares {
	// Particle p's slots are [start[p], start[p + 1]); a slot of cell -1 is unused (a piece of no
	// volume, or off a bounded grid). A particle whose cell is not set has none.
	std::vector<std::int64_t> start;
	std::vector<std::int64_t> cell;
	std::vector<double> volume; // the slot's share of the particle's volume V_p, times V_p [m^3]
};

void measureOverlapShares(const GridGeometry& grid, const ParticleSet& particles, OverlapShares& out);

} // namespace sfe
