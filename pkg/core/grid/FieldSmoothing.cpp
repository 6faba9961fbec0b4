#include "FieldSmoothing.hpp"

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

	template <class T> void smooth(const GridGeometry& grid, int passes, std::vector<T>& values, bool alongD = true)
	{
		const std::int64_t strides[3] = {std::int64_t(grid.shape[1]) * grid.shape[2], grid.shape[2], 1};
		std::vector<T> line;
		for (int pass = 0; pass < passes; ++pass)
			for (int a = 0; a < 3; ++a) {
				const int n = grid.shape[a];
				if (n < 2 || (a == grid.axis && !alongD)) continue;
				const int b = (a + 1) % 3, c = (a + 2) % 3; // the other two axes span the lines' starts
				for (int i = 0; i < grid.shape[b]; ++i)
					for (int j = 0; j < grid.shape[c]; ++j)
						smoothLine(values.data() + i * strides[b] + j * strides[c], strides[a], n, grid.periodic[a], line);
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
