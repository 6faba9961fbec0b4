// Grid sizing and cell lookup (doc/model.md section 1): n_i = max(1, floor(L_i / h0)), h_i = L_i / n_i,
// h0 = cellSizeRelative * D raised to D, more than maxCells cells is an error.
#include "grid/GridGeometry.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <set>
#include <stdexcept>
#include <string>

namespace {

using sfe::GridGeometry;
using sfe::GridRequest;
using sfe::Vector3;

GridRequest request(const Vector3& lower, const Vector3& upper, double D, double csr, int axis = 2)
{
	GridRequest r;
	r.lower = lower;
	r.upper = upper;
	r.maxDiameter = D;
	r.cellSizeRelative = csr;
	r.axis = axis;
	return r;
}

// The message of the exception fn throws as E; fails the test if it does not.
template <class E, class Fn> std::string messageOf(Fn fn)
{
	try {
		fn();
	} catch (const E& e) {
		return e.what();
	} catch (const std::exception& e) {
		ADD_FAILURE() << "wrong exception type: " << e.what();
		return {};
	}
	ADD_FAILURE() << "no exception";
	return {};
}
bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

// ---- sizing rules -------------------------------------------------------------------------------

// 0.036 / 0.003 is 11.999999999999998 in double: the length is still 12 cells of 3 mm, as a user
// who wrote it in decimal expects, and 0.0359 is 11.
TEST(GridSizing, ALengthThatIsAWholeNumberOfCellsInDecimalIsNotOneCellShort)
{
	ASSERT_LT(0.036 / 0.003, 12.0);
	const auto s = sfe::sizeGrid(request(Vector3(0, 0, 0), Vector3(0.036, 0.3, 0.7), 0.001, 3));
	EXPECT_EQ(s.geometry.shape[0], 12);
	EXPECT_EQ(s.geometry.shape[1], 100);
	EXPECT_EQ(s.geometry.shape[2], 233);
	EXPECT_NEAR(s.geometry.cellSize[0], 0.003, 1e-15);
	EXPECT_EQ(sfe::sizeGrid(request(Vector3(0, 0, 0), Vector3(0.0359, 1, 1), 0.001, 3)).geometry.shape[0], 11);
}

// L = 1, D = 0.03, csr = 5: h0 = 0.15, 1/0.15 = 6.67 rounds down to n = 6, so h = 1/6 >= h0.
TEST(GridSizing, RoundsCountDownSoCellsAreNeverSmallerThanAsked)
{
	const auto s = sfe::sizeGrid(request(Vector3(0, 0, 0), Vector3(1, 1, 1), 0.03, 5));
	EXPECT_DOUBLE_EQ(s.requestedSize, 0.15);
	EXPECT_FALSE(s.raisedToDiameter);
	for (int a = 0; a < 3; ++a) {
		EXPECT_EQ(s.geometry.shape[a], 6);
		EXPECT_NEAR(s.geometry.cellSize[a], 1.0 / 6.0, 1e-15);
		EXPECT_GE(s.geometry.cellSize[a], 0.15);
	}
	EXPECT_EQ(s.geometry.cellCount(), 216);
}

TEST(GridSizing, AnisotropicBoxKeepsOriginAxisAndUpperCorner)
{
	const Vector3 lo(-0.5, 2.0, 10.0), hi(0.5, 2.35, 13.0);
	const auto s = sfe::sizeGrid(request(lo, hi, 0.02, 5, 0)); // h0 = 0.1
	const GridGeometry& g = s.geometry;
	EXPECT_EQ(g.shape[0], 10);
	EXPECT_EQ(g.shape[1], 3); // 0.35 / 0.1 = 3.5
	EXPECT_EQ(g.shape[2], 30);
	EXPECT_EQ(g.axis, 0);
	EXPECT_EQ(g.origin, lo);
	for (int a = 0; a < 3; ++a) EXPECT_NEAR(g.upper()[a], hi[a], 1e-14);
	EXPECT_NEAR(g.cellSize[1], 0.35 / 3, 1e-15);
	// Levels along x: 10 levels of 3 x 30 cells, area h_y h_z.
	EXPECT_EQ(g.levelCount(), 10);
	EXPECT_EQ(g.cellsPerLevel(), 90);
	EXPECT_NEAR(g.cellArea(), g.cellSize[1] * g.cellSize[2], 1e-15);
	EXPECT_NEAR(g.cellVolume(), g.cellSize[0] * g.cellSize[1] * g.cellSize[2], 1e-18);
}

// The rule against random boxes: n = max(1, floor(L / h0)) and h = L / n, so h >= h0 whenever
// L >= h0, and h < 2 h0 (a coarser count would have fitted).
TEST(GridSizing, RandomBoxesFollowTheRule)
{
	std::mt19937 rng(12345);
	std::uniform_real_distribution<double> length(0.01, 3.0), diameter(0.02, 0.1), csr(1.0, 8.0);
	for (int trial = 0; trial < 500; ++trial) {
		const Vector3 lo(length(rng) - 1.5, length(rng) - 1.5, length(rng) - 1.5);
		const Vector3 hi = lo + Vector3(length(rng), length(rng), length(rng));
		const Vector3 L = hi - lo; // the lengths the library sees
		const double D = diameter(rng), c = csr(rng), h0 = c * D;
		if (L.minCoeff() < D) { // holds no cell of one diameter
			EXPECT_THROW(sfe::sizeGrid(request(lo, hi, D, c)), std::invalid_argument) << "trial " << trial;
			continue;
		}
		const auto s = sfe::sizeGrid(request(lo, hi, D, c));
		for (int a = 0; a < 3; ++a) {
			const int n = std::max(1, int(std::floor(L[a] / h0)));
			ASSERT_EQ(s.geometry.shape[a], n) << "trial " << trial << " axis " << a;
			EXPECT_NEAR(s.geometry.cellSize[a], L[a] / n, 1e-15 * L[a]);
			if (L[a] >= h0) {
				EXPECT_GE(s.geometry.cellSize[a], h0 * (1 - 1e-15));
				EXPECT_LT(s.geometry.cellSize[a], 2 * h0);
			}
		}
	}
}

// cellSizeRelative < 1 would make cells smaller than a particle: the size is raised to D.
TEST(GridSizing, RaisedToOneDiameter)
{
	const double D = 0.1;
	const auto s = sfe::sizeGrid(request(Vector3(0, 0, 0), Vector3(1.05, 0.55, 2.05), D, 0.5));
	EXPECT_TRUE(s.raisedToDiameter);
	EXPECT_DOUBLE_EQ(s.requestedSize, 0.05); // what was asked, before the raise
	EXPECT_EQ(s.geometry.shape[0], 10);
	EXPECT_EQ(s.geometry.shape[1], 5);
	EXPECT_EQ(s.geometry.shape[2], 20);
	for (int a = 0; a < 3; ++a) EXPECT_GE(s.geometry.cellSize[a], D);

	// cellSizeRelative = 1 is exactly one diameter: no raise.
	EXPECT_FALSE(sfe::sizeGrid(request(Vector3(0, 0, 0), Vector3(1.05, 1.05, 1.05), D, 1.0)).raisedToDiameter);
	EXPECT_TRUE(sfe::sizeGrid(request(Vector3(0, 0, 0), Vector3(1.05, 1.05, 1.05), D, 0.999)).raisedToDiameter);
}

// A box thinner than h0 along an axis, but not thinner than D, still gets one cell, as thin as the box.
TEST(GridSizing, ThinBoxGetsOneCell)
{
	const auto s = sfe::sizeGrid(request(Vector3(0, 0, 0), Vector3(1, 1, 0.04), 0.03, 5));
	EXPECT_EQ(s.geometry.shape[0], 6);
	EXPECT_EQ(s.geometry.shape[2], 1);
	EXPECT_DOUBLE_EQ(s.geometry.cellSize[2], 0.04);
	EXPECT_EQ(s.geometry.levelCount(), 1);
	const auto tiny = sfe::sizeGrid(request(Vector3(0, 0, 0), Vector3(0.1, 0.1, 0.1), 0.03, 5));
	EXPECT_EQ(tiny.geometry.cellCount(), 1);
}

// A box thinner than one diameter holds no cell: refused, naming the axis, both lengths and the fix.
TEST(GridSizing, BoxThinnerThanADiameterIsRefused)
{
	const std::string msg = messageOf<std::invalid_argument>([] { sfe::sizeGrid(request(Vector3(0, 0, 0), Vector3(1, 0.02, 1), 0.03, 5)); });
	EXPECT_TRUE(contains(msg, "0.02 m along y is less than the largest particle diameter, 0.03 m")) << msg;
	EXPECT_TRUE(contains(msg, "enlarge the region along y")) << msg;
	EXPECT_NO_THROW(sfe::sizeGrid(request(Vector3(0, 0, 0), Vector3(1, 0.03, 1), 0.03, 5))); // exactly one diameter: one cell
}

// ---- the cell limit -----------------------------------------------------------------------------

// 5 x 5 x 5 = 125 cells: accepted at maxCells = 125, refused at 124.
TEST(GridSizing, LimitIsInclusive)
{
	GridRequest r = request(Vector3(0, 0, 0), Vector3(1, 1, 1), 0.04, 5); // h0 = 0.2
	r.maxCells = 125;
	EXPECT_EQ(sfe::sizeGrid(r).geometry.cellCount(), 125);
	r.maxCells = 124;
	const std::string msg = messageOf<std::length_error>([&] { sfe::sizeGrid(r); });
	EXPECT_TRUE(contains(msg, "125")) << msg;
	EXPECT_TRUE(contains(msg, "124")) << msg;
	EXPECT_TRUE(contains(msg, "cellSizeRelative")) << msg;
}

// The real limit, 8e6 cells: exactly 8e6 (200^3) passes without allocating anything; one more
// layer of cells, 201 x 200 x 200 = 8 040 000, is refused with the count in the message.
TEST(GridSizing, EightMillionCellLimit)
{
	GridRequest r = request(Vector3(0, 0, 0), Vector3(200, 200, 200), 0.2, 5); // h0 = 1
	EXPECT_EQ(r.maxCells, 8000000);
	EXPECT_EQ(sfe::sizeGrid(r).geometry.cellCount(), 8000000);

	r.upper = Vector3(201.5, 200.5, 200.5);
	const std::string msg = messageOf<std::length_error>([&] { sfe::sizeGrid(r); });
	EXPECT_TRUE(contains(msg, "201 x 200 x 200")) << msg;
	EXPECT_TRUE(contains(msg, "cellSizeRelative")) << msg;
	EXPECT_TRUE(contains(msg, "8000000")) << msg; // the limit
	// The count itself, as an integer a user can compare with the limit.
	EXPECT_TRUE(contains(msg, "8040000")) << msg;
}

// A count just above the limit must not read as equal to it ("8e+06 cells exceeds 8000000").
TEST(GridSizing, LimitMessageDistinguishesCountFromLimit)
{
	GridRequest r = request(Vector3(0, 0, 0), Vector3(8000001.5, 1, 1), 0.2, 5); // 8000001 x 1 x 1
	const std::string msg = messageOf<std::length_error>([&] { sfe::sizeGrid(r); });
	EXPECT_TRUE(contains(msg, "8000001")) << msg;
}

// The per-axis counts in the message are the ones the grid would have: a thin axis has 1 cell.
TEST(GridSizing, LimitMessageNamesPerAxisCounts)
{
	GridRequest r = request(Vector3(0, 0, 0), Vector3(30, 30, 0.5), 0.2, 5); // 30 x 30 x 1 (0.5 < h0)
	r.maxCells = 100;
	const std::string msg = messageOf<std::length_error>([&] { sfe::sizeGrid(r); });
	EXPECT_TRUE(contains(msg, "30 x 30 x 1")) << msg;
	EXPECT_TRUE(contains(msg, "900")) << msg;
}

// A huge box must fail cleanly (no int overflow before the check).
TEST(GridSizing, HugeBoxThrowsLengthError)
{
	EXPECT_THROW(sfe::sizeGrid(request(Vector3(0, 0, 0), Vector3(1e12, 1e12, 1e12), 1e-3, 5)), std::length_error);
}

// With a raised maxCells, one axis may need more cells than an int holds (3e9 x 1 x 1 passes a
// 1e10 limit). The grid must then be refused, never returned with a wrapped, negative shape.
TEST(GridSizing, AxisCountBeyondIntRangeIsNotWrapped)
{
	GridRequest r = request(Vector3(0, 0, 0), Vector3(3e9, 1, 1), 0.2, 5); // h0 = 1
	r.maxCells = 10000000000LL;
	try {
		const auto s = sfe::sizeGrid(r);
		for (int a = 0; a < 3; ++a) EXPECT_GT(s.geometry.shape[a], 0) << "axis " << a;
		EXPECT_EQ(s.geometry.cellCount(), 3000000000LL);
	} catch (const std::length_error&) {
		SUCCEED(); // refusing is fine
	}
}

// ---- invalid requests ---------------------------------------------------------------------------

TEST(GridSizing, InvalidBoxOrDiameterThrows)
{
	const double nan = std::numeric_limits<double>::quiet_NaN();
	EXPECT_THROW(sfe::sizeGrid(request(Vector3(0, 0, 0), Vector3(1, 1, 0), 0.01, 5)), std::invalid_argument);   // empty
	EXPECT_THROW(sfe::sizeGrid(request(Vector3(0, 0, 0), Vector3(1, -1, 1), 0.01, 5)), std::invalid_argument);  // inverted
	EXPECT_THROW(sfe::sizeGrid(request(Vector3(1, 1, 1), Vector3(0, 0, 0), 0.01, 5)), std::invalid_argument);   // inverted
	EXPECT_THROW(sfe::sizeGrid(request(Vector3(0, 0, 0), Vector3(1, nan, 1), 0.01, 5)), std::invalid_argument);  // NaN
	EXPECT_THROW(sfe::sizeGrid(request(Vector3(0, 0, 0), Vector3(1, 1, 1), 0.0, 5)), std::invalid_argument);    // D = 0
	EXPECT_THROW(sfe::sizeGrid(request(Vector3(0, 0, 0), Vector3(1, 1, 1), 0.01, 0)), std::invalid_argument);   // csr = 0
	EXPECT_THROW(sfe::sizeGrid(request(Vector3(0, 0, 0), Vector3(1, 1, 1), 0.01, -2)), std::invalid_argument);  // csr < 0
	EXPECT_THROW(sfe::sizeGrid(request(Vector3(0, 0, 0), Vector3(1, 1, 1), 0.01, 5, 3)), std::invalid_argument); // axis
	const std::string msg = messageOf<std::invalid_argument>([] { sfe::sizeGrid(request(Vector3(0, 0, 0), Vector3(1, -1, 1), 0.01, 5)); });
	EXPECT_TRUE(contains(msg, "upper > lower")) << msg;
}

// ---- cell lookup --------------------------------------------------------------------------------

// Dyadic sizes so every face coordinate is exact.
GridGeometry smallGrid(int axis = 2)
{
	GridGeometry g;
	g.origin = Vector3(-1, 0, 2);
	g.cellSize = Vector3(0.5, 0.25, 1);
	g.shape = {{2, 4, 3}};
	g.axis = axis;
	return g;
}
std::int64_t cOrder(const GridGeometry& g, int i, int j, int k) { return (std::int64_t(i) * g.shape[1] + j) * g.shape[2] + k; }

TEST(GridGeometry, CellOfInsideOutsideAndFaces)
{
	const GridGeometry g = smallGrid();
	// Centres map to their own cell, in C order.
	for (int i = 0; i < 2; ++i)
		for (int j = 0; j < 4; ++j)
			for (int k = 0; k < 3; ++k) {
				const Vector3 centre = g.origin + g.cellSize.cwiseProduct(Vector3(i + 0.5, j + 0.5, k + 0.5));
				EXPECT_EQ(g.cellOf(centre), cOrder(g, i, j, k));
			}
	// Lower corner is cell 0; the upper face belongs to the last cell; interior faces go up.
	EXPECT_EQ(g.cellOf(g.origin), 0);
	EXPECT_EQ(g.cellOf(g.upper()), g.cellCount() - 1);
	EXPECT_EQ(g.cellOf(Vector3(0.0, 1.0, 5.0)), cOrder(g, 1, 3, 2));
	EXPECT_EQ(g.cellOf(Vector3(-0.5, 0.25, 3.0)), cOrder(g, 1, 1, 1));
	// Outside, on each side of each axis (a hair beyond the face, 1e-9 of a cell).
	for (int a = 0; a < 3; ++a) {
		Vector3 below = g.origin + 0.5 * g.cellSize, above = below;
		below[a] = g.origin[a] - 1e-9 * g.cellSize[a];
		above[a] = g.upper()[a] + 1e-9 * g.cellSize[a];
		EXPECT_EQ(g.cellOf(below), -1) << "axis " << a;
		EXPECT_EQ(g.cellOf(above), -1) << "axis " << a;
	}
	// Not finite.
	const double nan = std::numeric_limits<double>::quiet_NaN();
	EXPECT_EQ(g.cellOf(Vector3(nan, 0.5, 2.5)), -1);
	EXPECT_EQ(g.cellOf(Vector3(-0.5, 0.5, nan)), -1);
	EXPECT_EQ(g.cellOf(Vector3(-0.5, INFINITY, 2.5)), -1);
	EXPECT_EQ(g.cellOf(Vector3(-INFINITY, 0.5, 2.5)), -1);
}

// Every level's cells are enumerated exactly once, they all have the level's index along the
// axis, and the levels together cover the grid.
TEST(GridGeometry, LevelCellEnumeratesEachLevelOnce)
{
	for (int axis = 0; axis < 3; ++axis) {
		const GridGeometry g = smallGrid(axis);
		ASSERT_EQ(g.levelCount(), g.shape[axis]);
		ASSERT_EQ(g.cellsPerLevel() * g.levelCount(), g.cellCount());
		std::set<std::int64_t> all;
		for (int level = 0; level < g.levelCount(); ++level) {
			std::set<std::int64_t> expected, got;
			for (int i = 0; i < 2; ++i)
				for (int j = 0; j < 4; ++j)
					for (int k = 0; k < 3; ++k)
						if (std::array<int, 3> {{i, j, k}}[axis] == level) expected.insert(cOrder(g, i, j, k));
			for (int n = 0; n < g.cellsPerLevel(); ++n) {
				const std::int64_t c = g.levelCell(level, n);
				EXPECT_TRUE(got.insert(c).second) << "axis " << axis << " level " << level << ": cell " << c << " twice";
				all.insert(c);
			}
			EXPECT_EQ(got, expected) << "axis " << axis << " level " << level;
		}
		EXPECT_EQ(std::int64_t(all.size()), g.cellCount()) << "axis " << axis;
	}
}

} // namespace
