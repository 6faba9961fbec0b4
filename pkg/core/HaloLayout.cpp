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
	std::vector<std::optional<CellBlock>> blocks(size); // none: the rank holds nothing
	std::array<int, 3> lo {{INT_MAX, INT_MAX, INT_MAX}}, hi {{-1, -1, -1}};
	for (int q = 0; q < size; ++q) {
		const double* b = &all[perRank * q];
		if (b[7] != 0) meshOnSomeRank = true;
		if (b[0] == 0) continue;
		blocks[q] = CellBlock(whole, {{int(b[1]), int(b[2]), int(b[3])}}, {{int(b[4]), int(b[5]), int(b[6])}});
		for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], blocks[q]->lo[a]), hi[a] = std::max(hi[a], blocks[q]->hi[a]);
	}
	stored = hi[0] >= 0 ? CellBlock(whole, lo, hi) : CellBlock(whole, {{0, 0, 0}}, {{0, 0, 0}});
	const auto covers = [&](int q, const std::array<int, 3>& ijk) { return blocks[q] && blocks[q]->contains(ijk); };
	owned.assign(stored.grid.cellCount(), 0);
	ownBlock.assign(stored.grid.cellCount(), 0);
	overlapCells.assign(size, {});
	stored.forEachCell([&](const std::array<int, 3>& ijk, std::int64_t c) {
		int owner = 0; // cells no block covers are empty; rank 0 counts them
		while (owner < size && !covers(owner, ijk)) ++owner;
		owned[c] = (owner < size ? owner : 0) == me;
		if (!covers(me, ijk)) return;
		ownBlock[c] = 1;
		for (int q = 0; q < size; ++q)
			if (q != me && covers(q, ijk)) overlapCells[q].push_back(c);
	});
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

} // namespace sfe
