// The geometric multigrid's grids (CellHierarchy): the coarse grids halve the cells, a coarse
// unknown is a parent of fine ones, every prolongation row sums to 1 and carries a linear field
// exactly away from walls, a cell missing from the unknowns is no coarse unknown, and a periodic
// axis wraps. The solve with it (PETSc's PCMG) is tested with the other solvers in
// test_pressure_flow.cpp.
#include "flow/CellHierarchy.hpp"

#include <gtest/gtest.h>

namespace {

std::vector<std::array<int, 3>> allCells(const std::array<int, 3>& shape)
{
	std::vector<std::array<int, 3>> cells;
	for (int i = 0; i < shape[0]; ++i)
		for (int j = 0; j < shape[1]; ++j)
			for (int k = 0; k < shape[2]; ++k) cells.push_back({{i, j, k}});
	return cells;
}

TEST(CellHierarchy, CoarseGridsHalveTheCellsDownToTheCoarsest)
{
	const std::array<int, 3> shape {{9, 8, 1}};
	const auto h = sfe::buildCellHierarchy(shape, {{false, false, false}}, allCells(shape), 5);
	// 72 -> 5 x 4 = 20 -> 3 x 2 = 6 -> 2 x 1 = 2 (the last one below 5)
	ASSERT_EQ(h.unknowns, (std::vector<std::int64_t> {72, 20, 6, 2}));
	ASSERT_EQ(h.prolongation.size(), 3u);
	for (std::size_t l = 0; l < h.prolongation.size(); ++l) {
		EXPECT_EQ(h.prolongation[l].rows(), h.unknowns[l]);
		EXPECT_EQ(h.prolongation[l].cols(), h.unknowns[l + 1]);
	}
	// At most its small size: the given unknowns are the only level.
	EXPECT_EQ(sfe::buildCellHierarchy(shape, {{false, false, false}}, allCells(shape), 72).prolongation.size(), 0u);
}

TEST(CellHierarchy, RowsSumToOneAndCarryALinearFieldAwayFromWalls)
{
	const std::array<int, 3> shape {{10, 7, 6}};
	const auto fine = allCells(shape);
	const auto h = sfe::buildCellHierarchy(shape, {{false, false, false}}, fine, 1);
	const auto& P = h.prolongation[0];
	const Eigen::VectorXd ones = P * Eigen::VectorXd::Ones(P.cols());
	for (Eigen::Index r = 0; r < P.rows(); ++r) EXPECT_NEAR(ones[r], 1.0, 1e-15) << r;
	// A field linear in the cell centres' positions, x = (i + 1/2) h, with a coarse cell's centre at
	// (I + 1/2) 2h, is carried exactly where the fine cell has a coarse neighbour on its side.
	const std::array<int, 3> coarseShape {{5, 4, 3}};
	ASSERT_EQ(P.cols(), coarseShape[0] * coarseShape[1] * coarseShape[2]);
	const auto f = [](double x, double y, double z) { return 1.0 + 2.0 * x - 3.0 * y + 0.5 * z; };
	Eigen::VectorXd coarse(P.cols());
	for (int I = 0; I < coarseShape[0]; ++I)
		for (int J = 0; J < coarseShape[1]; ++J)
			for (int K = 0; K < coarseShape[2]; ++K) coarse[(I * coarseShape[1] + J) * coarseShape[2] + K] = f(2 * I + 1, 2 * J + 1, 2 * K + 1);
	const Eigen::VectorXd carried = P * coarse;
	int interior = 0;
	for (std::size_t r = 0; r < fine.size(); ++r) {
		const auto& ijk = fine[r];
		bool away = true; // a coarse neighbour on the fine cell's side along every axis
		for (int a = 0; a < 3; ++a) {
			const int parent = ijk[a] / 2, beyond = parent + (ijk[a] % 2 ? 1 : -1);
			away = away && beyond >= 0 && beyond < coarseShape[a];
		}
		if (!away) continue;
		++interior;
		EXPECT_NEAR(carried[Eigen::Index(r)], f(ijk[0] + 0.5, ijk[1] + 0.5, ijk[2] + 0.5), 1e-12) << r;
	}
	EXPECT_GT(interior, 100);
}

TEST(CellHierarchy, AMissingCellIsNoCoarseUnknownAndAPeriodicAxisWraps)
{
	// A 4 x 1 x 1 grid, periodic along x, whose cell 1 is not an unknown; then the same with cells
	// 2 and 3 missing, so that coarse cell 1 has no child.
	const std::array<int, 3> shape {{4, 1, 1}};
	const auto h = sfe::buildCellHierarchy(shape, {{true, false, false}}, {{{0, 0, 0}}, {{2, 0, 0}}, {{3, 0, 0}}}, 1);
	ASSERT_GE(h.prolongation.size(), 1u);
	const Eigen::MatrixXd P = h.prolongation[0].toDense();
	ASSERT_EQ(P.rows(), 3);
	ASSERT_EQ(P.cols(), 2);
	// Fine 0 (left child of coarse 0): 3/4 of coarse 0, 1/4 of its left neighbour, coarse 1 across the wrap.
	EXPECT_DOUBLE_EQ(P(0, 0), 0.75);
	EXPECT_DOUBLE_EQ(P(0, 1), 0.25);
	// Fine 3 (right child of coarse 1): its right neighbour is coarse 0, across the wrap.
	EXPECT_DOUBLE_EQ(P(2, 1), 0.75);
	EXPECT_DOUBLE_EQ(P(2, 0), 0.25);
	const auto lone = sfe::buildCellHierarchy(shape, {{true, false, false}}, {{{0, 0, 0}}, {{1, 0, 0}}}, 1);
	const Eigen::MatrixXd Q = lone.prolongation[0].toDense();
	ASSERT_EQ(Q.cols(), 1); // coarse cell 1 has no child: left out, the weights renormalised
	EXPECT_DOUBLE_EQ(Q(0, 0), 1.0);
	EXPECT_DOUBLE_EQ(Q(1, 0), 1.0);
}

} // namespace
