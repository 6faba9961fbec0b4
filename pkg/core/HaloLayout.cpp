#include "HaloLayout.hpp"

#include <algorithm>
#include <climits>
#include <optional>

namespace sfe {

HaloLayout::HaloLayout(const GridGeometry& whole, bool holdsParticles, const CellBlock& own, const FieldReducer& reducer) : rank(reducer.rank())
{
	const double mine[7] = {holdsParticles ? 1.0 : 0.0, double(own.lo[0]), double(own.lo[1]), double(own.lo[2]),
	                        double(own.hi[0]), double(own.hi[1]), double(own.hi[2])};
	const std::vector<double> all = reducer.allgather(mine, 7);
	const int size = reducer.size(), me = rank;
	std::vector<std::optional<CellBlock>> blocks(size); // none: the rank holds nothing
	std::array<int, 3> lo {{INT_MAX, INT_MAX, INT_MAX}}, hi {{-1, -1, -1}};
	for (int q = 0; q < size; ++q) {
		const double* b = &all[7 * q];
		if (b[0] == 0) continue;
		blocks[q] = CellBlock(whole, {{int(b[1]), int(b[2]), int(b[3])}}, {{int(b[4]), int(b[5]), int(b[6])}});
		for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], blocks[q]->lo[a]), hi[a] = std::max(hi[a], blocks[q]->hi[a]);
	}
	stored = hi[0] >= 0 ? CellBlock(whole, lo, hi) : CellBlock(whole, {{0, 0, 0}}, {{0, 0, 0}});
	const auto covers = [&](int q, const std::array<int, 3>& ijk) { return blocks[q] && blocks[q]->contains(ijk); };
	owned.assign(stored.grid.cellCount(), 0);
	overlapCells.assign(size, {});
	stored.forEachCell([&](const std::array<int, 3>& ijk, std::int64_t c) {
		int owner = 0; // cells no block covers are empty; rank 0 counts them
		while (owner < size && !covers(owner, ijk)) ++owner;
		owned[c] = (owner < size ? owner : 0) == me;
		if (!covers(me, ijk)) return;
		for (int q = 0; q < size; ++q)
			if (q != me && covers(q, ijk)) overlapCells[q].push_back(c);
	});
}

std::size_t HaloLayout::haloValues() const
{
	std::size_t n = 0;
	for (const auto& cells : overlapCells) n += 4 * cells.size();
	return n;
}

void HaloLayout::completeCellSums(const FieldReducer& reducer, std::vector<double>& volume, std::vector<Eigen::Vector3d>& momentum) const
{
	const int size = reducer.size();
	std::vector<std::vector<double>> send(size), receive(size);
	for (int q = 0; q < size; ++q) {
		const auto& cells = overlapCells[q];
		send[q].reserve(4 * cells.size());
		for (std::int64_t c : cells) send[q].insert(send[q].end(), {volume[c], momentum[c][0], momentum[c][1], momentum[c][2]});
		receive[q].resize(4 * cells.size());
	}
	reducer.exchange(send, receive);
	for (int q = 0; q < size; ++q) {
		const auto& cells = overlapCells[q];
		for (std::size_t n = 0; n < cells.size(); ++n) {
			const double* v = &receive[q][4 * n];
			volume[cells[n]] += v[0];
			momentum[cells[n]] += Eigen::Vector3d(v[1], v[2], v[3]);
		}
	}
}

} // namespace sfe
