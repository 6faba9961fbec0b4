// Collectives over the ranks of a distributed run (YADE's MPI mode). Each rank bins only the
// particles it owns; HaloLayout uses these to complete the per-cell sums on the halo and to sum
// the per-level totals. Serial runs pass no reducer. Every rank calls each function in the same
// order (the master, which holds no particles, included).
#pragma once

#include <cstddef>
#include <vector>

namespace sfe {

struct FieldReducer {
	virtual ~FieldReducer() = default;
	// In place, element by element, over all ranks.
	virtual void sum(double* values, std::size_t count) const = 0;
	virtual void max(double* values, std::size_t count) const = 0;
	virtual int rank() const = 0;
	virtual int size() const = 0;
	// The count values of every rank, rank after rank (count is the same on every rank).
	virtual std::vector<double> allgather(const double* values, std::size_t count) const = 0;
	// Point to point: send[r] goes to rank r and receive[r], sized by the caller, gets what rank r
	// sent here (an empty pair: no message). The pairs are symmetric, so no rank waits alone.
	virtual void exchange(const std::vector<std::vector<double>>& send, std::vector<std::vector<double>>& receive) const = 0;
};

} // namespace sfe
