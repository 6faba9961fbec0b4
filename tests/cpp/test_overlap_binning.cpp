// Overlap binning: the whole particle volume is binned (to round-off) for random packings and for
// spheres larger than a cell, and a single cell's share matches the exact lens/cap geometry.
#include "CellStatistics.hpp"
#include "SphereCellOverlap.hpp"

#include <gtest/gtest.h>
#include <random>

namespace {

sfe::GridGeometry smallCells(double h, int n)
{
	sfe::GridGeometry g;
	g.origin = Eigen::Vector3d::Zero();
	g.cellSize = Eigen::Vector3d::Constant(h);
	g.shape = {{n, n, n}};
	return g;
}

double totalBinned(const sfe::GridGeometry& grid, const sfe::ParticleSet& ps)
{
	sfe::FluidField field;
	field.resize(grid);
	sfe::binParticles(grid, ps, 0.999999, field, sfe::BinningMethod::overlap);
	double sum = 0;
	for (double v : field.particleVolume) sum += v;
	return sum;
}

sfe::ParticleSet randomParticles(int n, double rMin, double rMax, double box, unsigned seed)
{
	std::mt19937 rng(seed);
	std::uniform_real_distribution<double> r(rMin, rMax), x(0, box);
	sfe::ParticleSet ps;
	std::vector<int> ids(n);
	std::vector<double> radius(n);
	for (int i = 0; i < n; ++i) {
		ids[i] = i;
		radius[i] = r(rng);
	}
	ps.setMembers(ids, radius);
	for (int i = 0; i < n; ++i) {
		ps.position[i] = Eigen::Vector3d(x(rng), x(rng), x(rng));
		ps.cell[i] = 0; // any cell >= 0 marks "inside"; overlap binning uses the position
	}
	return ps;
}

double sumVolumes(const sfe::ParticleSet& ps)
{
	double v = 0;
	for (double r : ps.radius) v += sfe::ParticleSet::volumeOf(r);
	return v;
}

} // namespace

TEST(OverlapBinning, ConservesVolumeOfRandomPackings)
{
	for (unsigned seed = 1; seed <= 5; ++seed) {
		const auto grid = smallCells(0.1, 10);
		const auto ps = randomParticles(400, 0.005, 0.04, 1.0, seed);
		EXPECT_NEAR(totalBinned(grid, ps) / sumVolumes(ps), 1.0, 1e-12) << "seed " << seed;
	}
}

TEST(OverlapBinning, ConservesVolumeOfSpheresLargerThanACell)
{
	for (unsigned seed = 1; seed <= 5; ++seed) {
		const auto grid = smallCells(0.02, 30);                         // cells of 0.02
		const auto ps = randomParticles(50, 0.03, 0.08, 0.6, seed); // radii up to 4 cells
		EXPECT_NEAR(totalBinned(grid, ps) / sumVolumes(ps), 1.0, 1e-12) << "seed " << seed;
	}
}

TEST(SphereCellOverlap, HalfSpaceAndCapVolumes)
{
	const Eigen::Vector3d c(0, 0, 0);
	const double r = 1, V = 4.0 / 3.0 * M_PI;
	const Eigen::Vector3d big(10, 10, 10);
	EXPECT_NEAR(sfe::sphereBoxOverlap(c, r, -big, big) / V, 1.0, 1e-10);
	EXPECT_NEAR(sfe::sphereBoxOverlap(c, r, Eigen::Vector3d(-10, -10, 0), big) / V, 0.5, 1e-10);
	EXPECT_NEAR(sfe::sphereBoxOverlap(c, r, Eigen::Vector3d(0, 0, 0), big) / V, 0.125, 1e-10);
	// a spherical cap of height t = 0.4, cut across z, x and y: pi t^2 (3 r - t) / 3
	const double t = 0.4, cap = M_PI * t * t * (3 - t) / 3;
	EXPECT_NEAR(sfe::sphereBoxOverlap(c, r, Eigen::Vector3d(-10, -10, 1 - t), big), cap, 1e-10);
	// cut across x or y the section meets the edge with an (R - d)^1.5 kink: the documented 1e-6 of V
	EXPECT_NEAR(sfe::sphereBoxOverlap(c, r, Eigen::Vector3d(1 - t, -10, -10), big), cap, 1e-6 * V);
	EXPECT_NEAR(sfe::sphereBoxOverlap(c, r, Eigen::Vector3d(-10, 1 - t, -10), big), cap, 1e-6 * V);
	// an octant of the cap: symmetric about the axis, so a quarter of it
	EXPECT_NEAR(sfe::sphereBoxOverlap(c, r, Eigen::Vector3d(0, 0, 1 - t), big), cap / 4, 1e-10);
	EXPECT_EQ(sfe::sphereBoxOverlap(c, r, Eigen::Vector3d(2, 2, 2), big), 0.0);
}

TEST(SphereCellOverlap, DiskRectangleAreaClosedForms)
{
	EXPECT_NEAR(sfe::diskRectangleArea(1, -2, 2, -2, 2), M_PI, 1e-14);
	EXPECT_NEAR(sfe::diskRectangleArea(1, 0, 2, 0, 2), M_PI / 4, 1e-14);
	EXPECT_NEAR(sfe::diskRectangleArea(1, -0.5, 0.5, -0.5, 0.5), 1.0, 1e-14); // the square is inside
	// a circular segment beyond x = 0.5: R^2 acos(d/R) - d sqrt(R^2 - d^2)
	EXPECT_NEAR(sfe::diskRectangleArea(1, 0.5, 2, -2, 2), std::acos(0.5) - 0.5 * std::sqrt(0.75), 1e-14);
}

TEST(SphereCellOverlap, CellSharesOfAGridSumToTheSphere)
{
	// 1e-10 without any normalisation: the method itself, not the binning, conserves the volume
	const Eigen::Vector3d c(0.0123, -0.0456, 0.0789);
	const double r = 0.3, h = 0.1;
	double sum = 0;
	for (int i = -4; i < 4; ++i)
		for (int j = -4; j < 4; ++j)
			for (int k = -4; k < 4; ++k) {
				const Eigen::Vector3d lo(i * h, j * h, k * h);
				sum += sfe::sphereBoxOverlap(c, r, lo, lo + Eigen::Vector3d::Constant(h));
			}
	EXPECT_NEAR(sum / (4.0 / 3.0 * M_PI * r * r * r), 1.0, 1e-10);
}
