#include "FieldSmoothing.hpp"

#include <algorithm>
#include <utility>

namespace sfe {

namespace {
	// One pass along one line of n values at stride `stride` from `first`; line is scratch space.
	template <class T> void smoothLine(T* first, std::int64_t stride, int n, bool periodic, std::vector<T>& line)
	{
		line.resize(n);
		for (int i = 0; i < n; ++i) line[i] = first[i * stride];
		for (int i = 0; i < n; ++i) {
			const T& below = i > 0 ? line[i - 1] : periodic ? line[n - 1] : line[i];
			const T& above = i + 1 < n ? line[i + 1] : periodic ? line[0] : line[i];
			first[i * stride] = 0.5 * line[i] + 0.25 * (below + above);
		}
	}

	// One pass along an axis whose values are `inner` apart (inner > 1): the values are n rows of
	// `inner` contiguous values in each of `outer` blocks, and a row becomes 0.5 of itself and 0.25 of
	// each neighbouring row, row by row, so that the pass streams through memory (and vectorises)
	// with the same arithmetic as smoothLine. below, here and first are scratch rows.
	template <class T>
	void smoothRows(T* values, std::int64_t outer, int n, std::int64_t inner, bool periodic, std::vector<T>& below, std::vector<T>& here,
	                std::vector<T>& first)
	{
		below.resize(inner);
		here.resize(inner);
		first.resize(inner);
		for (std::int64_t o = 0; o < outer; ++o) {
			T* block = values + o * n * inner;
			std::copy(block, block + inner, first.begin());
			std::copy(block + (periodic ? (n - 1) * inner : 0), block + (periodic ? n : 1) * inner, below.begin());
			for (int i = 0; i < n; ++i) {
				T* row = block + i * inner;
				std::copy(row, row + inner, here.begin());
				const T* above = i + 1 < n ? row + inner : periodic ? first.data() : here.data();
				for (std::int64_t m = 0; m < inner; ++m) row[m] = 0.5 * here[m] + 0.25 * (below[m] + above[m]);
				std::swap(below, here);
			}
		}
	}

	template <class T> void smooth(const GridGeometry& grid, int passes, std::vector<T>& values, bool alongD = true)
	{
		std::vector<T> line, below, here, first;
		for (int pass = 0; pass < passes; ++pass)
			for (int a = 0; a < 3; ++a) {
				const int n = grid.shape[a];
				if (n < 2 || (a == grid.axis && !alongD)) continue;
				std::int64_t outer = 1, inner = 1;
				for (int b = 0; b < a; ++b) outer *= grid.shape[b];
				for (int b = a + 1; b < 3; ++b) inner *= grid.shape[b];
				if (inner > 1) {
					smoothRows(values.data(), outer, n, inner, grid.periodic[a], below, here, first);
					continue;
				}
				for (std::int64_t o = 0; o < outer; ++o) smoothLine(values.data() + o * n, 1, n, grid.periodic[a], line);
			}
	}
}

void smoothCells(const GridGeometry& grid, int passes, std::vector<double>& values) { smooth(grid, passes, values); }
void smoothCells(const GridGeometry& grid, int passes, std::vector<Eigen::Vector3d>& values) { smooth(grid, passes, values); }
void smoothCellsAcross(const GridGeometry& grid, int passes, std::vector<double>& values) { smooth(grid, passes, values, false); }

void smoothLevels(const GridGeometry& grid, int passes, std::vector<double>& values)
{
	const int n = int(values.size());
	if (n < 2) return;
	std::vector<double> line;
	for (int pass = 0; pass < passes; ++pass) smoothLine(values.data(), 1, n, grid.periodic[grid.axis], line);
}

} // namespace sfe
