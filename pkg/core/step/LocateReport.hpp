// What placing the particles on the grid found: how many are missing, not finite, inside and outside
// the region, and the cell bounds of those inside, from which the stored block is chosen.
#pragma once

#include <algorithm>
#include <array>
#include <climits>
#include <cstdint>

namespace sfe {

struct LocateReport {
	std::int64_t missing {0};   // bodies gone from the scene
	std::int64_t nonFinite {0}; // position or velocity NaN/inf: no drag, not binned
	std::int64_t inside {0};
	// Present and finite, but outside the region box (after restrictTo: outside the region).
	std::int64_t outside {0};
	// Whole-grid cell bounds of the particles in the region (hi < 0: none); they size the stored block.
	std::array<int, 3> lo {{INT_MAX, INT_MAX, INT_MAX}}, hi {{-1, -1, -1}};
	// A particle in the region, in the whole grid's cell ijk.
	void include(const std::array<int, 3>& ijk)
	{
		++inside;
		// Compare and store one index at a time: a vectorised load of the indices just stored one
		// by one stalls on store forwarding (perf: most of the placement's time).
		for (int a = 0; a < 3; ++a) {
			if (ijk[a] < lo[a]) lo[a] = ijk[a];
			if (ijk[a] > hi[a]) hi[a] = ijk[a];
		}
	}
	void merge(const LocateReport& o)
	{
		missing += o.missing, nonFinite += o.nonFinite, inside += o.inside, outside += o.outside;
		for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], o.lo[a]), hi[a] = std::max(hi[a], o.hi[a]);
	}
};

} // namespace sfe
