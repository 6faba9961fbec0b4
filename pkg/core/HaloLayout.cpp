#include "HaloLayout.hpp"

#include <algorithm>

namespace sfe {

namespace {
	struct Box {
		bool any {false};
		std::array<int, 3> lo {{0, 0, 0}}, hi {{-1, -1, -1}};
		bool contains(const std::array<int, 3>& ijk) const
		{
			if (!any) return false;
			for (int a = 0; a < 3; ++a)
				if (ijk[a] < lo[a] || ijk[a] > hi[a]) return false;
			return true;
		}
	};

	template <class F> void forEachCell(const CellBlock& block, F&& f)
	{
		std::int64_t c = 0;
		for (int i = block.lo[0]; i <= block.hi[0]; ++i)
			for (int j = block.lo[1]; j <= block.hi[1]; ++j)
				for (int k = block.lo[2]; k <= block.hi[2]; ++k) f(std::array<int, 3> {{i, j, k}}, c++);
	}
}

HaloLayout::HaloLayout(const GridGeometry& whole, bool holdsParticles, const CellBlock& own, const FieldReducer& reducer) : rank(reducer.rank())
{
	const double mine[7] = {holdsParticles ? 1.0 : 0.0, double(own.lo[0]), double(own.lo[1]), double(own.lo[2]),
	                        double(own.hi[0]), double(own.hi[1]), double(own.hi[2])};
	const std::vector<double> all = reducer.allgather(mine, 7);
	const int size = reducer.size(), me = rank;
	std::vector<Box> boxes(size);
	Box span;
	for (int q = 0; q < size; ++q) {
		const double* b = &all[7 * q];
		if (b[0] == 0) continue;
		boxes[q].any = true;
		for (int a = 0; a < 3; ++a) boxes[q].lo[a] = int(b[1 + a]), boxes[q].hi[a] = int(b[4 + a]);
		for (int a = 0; a < 3; ++a) {
			span.lo[a] = span.any ? std::min(span.lo[a], boxes[q].lo[a]) : boxes[q].lo[a];
			span.hi[a] = span.any ? std::max(span.hi[a], boxes[q].hi[a]) : boxes[q].hi[a];
		}
		span.any = true;
	}
	stored = span.any ? CellBlock(whole, span.lo, span.hi) : CellBlock(whole, {{0, 0, 0}}, {{0, 0, 0}});
	owned.assign(stored.grid.cellCount(), 0);
	overlapCells.assign(size, {});
	forEachCell(stored, [&](const std::array<int, 3>& ijk, std::int64_t c) {
		int owner = 0; // cells no block covers are empty; rank 0 counts them
		for (int q = 0; q < size; ++q)
			if (boxes[q].contains(ijk)) {
				owner = q;
				break;
			}
		owned[c] = owner == me;
		if (!boxes[me].contains(ijk)) return;
		for (int q = 0; q < size; ++q)
			if (q != me && boxes[q].contains(ijk)) overlapCells[q].push_back(c);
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
