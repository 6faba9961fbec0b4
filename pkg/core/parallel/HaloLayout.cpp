#include "HaloLayout.hpp"

#include <algorithm>
#include <climits>
#include <optional>

namespace sfe {

HaloLayout::HaloLayout(const GridGeometry& whole, bool holdsParticles, const CellBlock& own, bool holdsMesh, const FieldReducer& reducer)
        : rank(reducer.rank())
{
	constexpr int perRank = 8;
	const double mine[perRank] = {holdsParticles ? 1.0 : 0.0, double(own.lo[0]), double(own.lo[1]), double(own.lo[2]),
	                              double(own.hi[0]),          double(own.hi[1]), double(own.hi[2]), holdsMesh ? 1.0 : 0.0};
	const std::vector<double> all = reducer.allgather(mine, perRank);
	const int size = reducer.size(), me = rank;
	blocks.assign(size, std::nullopt);
	int top = -1;
	levelFirst = INT_MAX;
	for (int q = 0; q < size; ++q) {
		const double* b = &all[perRank * q];
		if (b[7] != 0) meshOnSomeRank = true;
		if (b[0] == 0) continue;
		blocks[q] = CellBlock(whole, {{int(b[1]), int(b[2]), int(b[3])}}, {{int(b[4]), int(b[5]), int(b[6])}});
		levelFirst = std::min(levelFirst, blocks[q]->firstLevel());
		top = std::max(top, blocks[q]->hi[whole.axis]);
	}
	if (top < 0) levelFirst = 0, top = 0; // nobody holds anything: one level, every cell empty
	levels = top - levelFirst + 1;
	// A rank that holds nothing stores one cell, in the first level so that the solve writes its (empty) fields.
	std::array<int, 3> corner {{0, 0, 0}};
	corner[whole.axis] = levelFirst;
	stored = blocks[me] ? *blocks[me] : CellBlock(whole, corner, corner);
	owned.assign(stored.grid.cellCount(), 0);
	overlapCells.assign(size, {});
	if (!blocks[me]) { // its one cell is empty: rank 0's when no block holds it, like every such cell
		owned[0] = me == 0 && !inSomeBlock(corner);
		return;
	}
	const auto covers = [&](int q, const std::array<int, 3>& ijk) { return blocks[q] && blocks[q]->contains(ijk); };
	stored.forEachCell([&](const std::array<int, 3>& ijk, std::int64_t c) {
		int owner = 0;
		while (!covers(owner, ijk)) ++owner; // this rank covers it, at the latest
		owned[c] = owner == me;
		for (int q = 0; q < size; ++q)
			if (q != me && covers(q, ijk)) overlapCells[q].push_back(c);
	});
}

bool HaloLayout::inSomeBlock(const std::array<int, 3>& ijk) const
{
	for (const auto& b : blocks)
		if (b && b->contains(ijk)) return true;
	return false;
}

template <class Pack, class Add> void HaloLayout::exchangeOverlaps(const FieldReducer& reducer, int width, Pack pack, Add add) const
{
	const int size = reducer.size();
	std::vector<std::vector<double>> send(size), receive(size);
	for (int q = 0; q < size; ++q) {
		const auto& cells = overlapCells[q];
		send[q].resize(width * cells.size());
		sentValues += send[q].size();
		for (std::size_t n = 0; n < cells.size(); ++n) pack(cells[n], &send[q][width * n]);
		receive[q].resize(width * cells.size());
	}
	reducer.exchange(send, receive);
	for (int q = 0; q < size; ++q) {
		const auto& cells = overlapCells[q];
		for (std::size_t n = 0; n < cells.size(); ++n) add(cells[n], &receive[q][width * n]);
	}
}

void HaloLayout::completeCellSums(const FieldReducer& reducer, std::vector<double>& volume, std::vector<Eigen::Vector3d>& momentum) const
{
	exchangeOverlaps(
	        reducer, 4,
	        [&](std::int64_t c, double* v) { v[0] = volume[c], v[1] = momentum[c][0], v[2] = momentum[c][1], v[3] = momentum[c][2]; },
	        [&](std::int64_t c, const double* v) {
		        volume[c] += v[0];
		        momentum[c] += Eigen::Vector3d(v[1], v[2], v[3]);
	        });
}

void HaloLayout::completeCellSums(const FieldReducer& reducer, std::vector<double>& values) const
{
	exchangeOverlaps(
	        reducer, 1, [&](std::int64_t c, double* v) { v[0] = values[c]; }, [&](std::int64_t c, const double* v) { values[c] += v[0]; });
}

void HaloLayout::completeCellSums(const FieldReducer& reducer, std::vector<Eigen::Vector3d>& vectors) const
{
	exchangeOverlaps(
	        reducer, 3, [&](std::int64_t c, double* v) { v[0] = vectors[c][0], v[1] = vectors[c][1], v[2] = vectors[c][2]; },
	        [&](std::int64_t c, const double* v) { vectors[c] += Eigen::Map<const Eigen::Vector3d>(v); });
}

} // namespace sfe
