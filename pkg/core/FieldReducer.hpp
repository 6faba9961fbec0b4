// Sums over the ranks of a distributed run (YADE's MPI mode): each rank bins only the particles
// it owns, and the per-cell and per-level sums the 1D model needs are reduced across ranks before
// the levels are solved. Every rank then holds the same field. Serial runs pass no reducer.
#pragma once

#include <cstddef>

namespace sfe {

struct FieldReducer {
	virtual ~FieldReducer() = default;
	// In place, element by element, over all ranks; every rank calls them in the same order.
	virtual void sum(double* values, std::size_t count) const = 0;
	virtual void max(double* values, std::size_t count) const = 0;
};

} // namespace sfe
