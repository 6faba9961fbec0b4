#include "CellHierarchy.hpp"
#include "grid/GridGeometry.hpp"

#include <utility>

namespace sfe {

namespace {
	// Along one axis, the coarse cells a fine cell i takes its value from, with their weights: its
	// parent, and the parent's neighbour on its side unless a wall or a single coarse cell is there.
	struct AxisWeights {
		int count {1};
		int cell[2] {0, 0};
		double weight[2] {1.0, 0.0};
	};
	AxisWeights axisWeights(int i, int fine, int coarse, bool periodic)
	{
		AxisWeights w;
		w.cell[0] = fine > 1 ? i / 2 : i;
		if (fine == 1 || coarse == 1) return w;
		int beyond = w.cell[0] + (i % 2 ? 1 : -1);
		if (periodic) beyond = (beyond + coarse) % coarse;
		else if (beyond < 0 || beyond >= coarse) return w;
		w.count = 2;
		w.cell[1] = beyond;
		w.weight[0] = 0.75, w.weight[1] = 0.25;
		return w;
	}
}

CellHierarchy buildCellHierarchy(const std::array<int, 3>& shape, const std::array<bool, 3>& periodic, const std::vector<std::array<int, 3>>& cells,
                                 std::int64_t coarsest)
{
	CellHierarchy h;
	std::array<int, 3> fineShape = shape;
	std::vector<std::array<int, 3>> fine = cells;
	h.unknowns.push_back(std::int64_t(fine.size()));
	while (std::int64_t(fine.size()) > coarsest) {
		GridGeometry coarseGrid; // its shape alone: the cells' order
		std::array<int, 3>& coarseShape = coarseGrid.shape;
		for (int a = 0; a < 3; ++a) coarseShape[a] = fineShape[a] > 1 ? (fineShape[a] + 1) / 2 : 1;
		if (coarseShape == fineShape) break;
		// Each fine unknown's weights along the axes; the first cell of each is its parent.
		std::vector<std::array<AxisWeights, 3>> weights(fine.size());
		for (std::size_t r = 0; r < fine.size(); ++r)
			for (int a = 0; a < 3; ++a) weights[r][a] = axisWeights(fine[r][a], fineShape[a], coarseShape[a], periodic[a]);
		// The coarse unknowns: the parents of the fine ones, numbered in the coarse grid's cell order.
		std::vector<int> number(std::size_t(coarseGrid.cellCount()), -1);
		for (const auto& w : weights) number[std::size_t(coarseGrid.index(w[0].cell[0], w[1].cell[0], w[2].cell[0]))] = 0;
		std::vector<std::array<int, 3>> coarse;
		for (int i = 0; i < coarseShape[0]; ++i)
			for (int j = 0; j < coarseShape[1]; ++j)
				for (int k = 0; k < coarseShape[2]; ++k) {
					int& n = number[std::size_t(coarseGrid.index(i, j, k))];
					if (n < 0) continue;
					n = int(coarse.size());
					coarse.push_back({{i, j, k}});
				}
		// The rows of P, in CSR: each fine unknown's up to 8 coarse cells, those that are unknowns.
		std::vector<int> rowStart(fine.size() + 1, 0), columns;
		std::vector<double> values;
		columns.reserve(8 * fine.size());
		values.reserve(8 * fine.size());
		for (std::size_t r = 0; r < fine.size(); ++r) {
			const auto& w = weights[r];
			std::pair<int, double> row[8];
			int count = 0;
			double total = 0;
			for (int x = 0; x < w[0].count; ++x)
				for (int y = 0; y < w[1].count; ++y)
					for (int z = 0; z < w[2].count; ++z) {
						const int n = number[std::size_t(coarseGrid.index(w[0].cell[x], w[1].cell[y], w[2].cell[z]))];
						if (n < 0) continue;
						const double weight = w[0].weight[x] * w[1].weight[y] * w[2].weight[z];
						row[count++] = {n, weight};
						total += weight;
					}
			for (int e = 1; e < count; ++e) // in column order: at most 8 entries
				for (int f = e; f > 0 && row[f].first < row[f - 1].first; --f) std::swap(row[f], row[f - 1]);
			for (int e = 0; e < count; ++e) { // distinct columns: a neighbour is never the parent
				columns.push_back(row[e].first);
				values.push_back(row[e].second / total);
			}
			rowStart[r + 1] = int(columns.size());
		}
		h.prolongation.emplace_back(Eigen::Map<const Eigen::SparseMatrix<double, Eigen::RowMajor, int>>(
		        Eigen::Index(fine.size()), Eigen::Index(coarse.size()), Eigen::Index(columns.size()), rowStart.data(), columns.data(), values.data()));
		h.unknowns.push_back(std::int64_t(coarse.size()));
		fine = std::move(coarse);
		fineShape = coarseShape;
	}
	return h;
}

} // namespace sfe
