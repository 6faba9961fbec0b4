// Periodic cells (doc/model.md section 1, periodic cells): positions are wrapped into the period, so
// a group moved by whole periods gives the same cells, fields and forces in both flow models and
// both binnings; overlap binning spreads a sphere across the boundary and conserves its volume; the
// void fraction interpolation runs across the boundary; the pressure model links the faces of a
// periodic lateral axis; the level model balances every level of a periodic flow direction; the
// pressure model refuses one; a region longer than the period is refused.
#include "step/FluidModel.hpp"
#include "grid/FieldInterpolation.hpp"
#include "ChangeSettings.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace {

using Eigen::Vector3d;
using sfe::BinningMethod;
using sfe::FlowModel;
using sfe::FluidModel;

const Vector3d lower(0.1, -0.2, 0.3), extent(1.0, 0.8, 1.2);

// Region lower + [0,1] x [0,0.8] x [0,1.2] along z, D = 0.1, cellSizeRelative 2.5: 4 x 3 x 4 cells.
// The periodic cell spans the region along x and y; along z it spans it too when periodicZ, and is
// 2 m long otherwise.
FluidModel makeModel(std::size_t n, FlowModel flowModel, BinningMethod binning, bool periodic, bool periodicZ)
{
	FluidModel m;
	changeSettings(m, [&](sfe::ModelSettings& s) {
		s.grid.lower = lower;
		s.grid.upper = lower + extent;
		s.grid.axis = 2;
		s.grid.cellSizeRelative = 2.5;
		s.referenceDiameter = 0.1;
	});
	std::vector<int> ids(n);
	for (std::size_t p = 0; p < n; ++p) ids[p] = int(p);
	m.setMembers(ids, std::vector<double>(n, 0.03));
	changeSettings(m, [&](sfe::ModelSettings& s) {
		s.drag.fluid = {1000, 1e-6};
		s.flow.inflowVelocity = 0.05;
		s.flowModel = sfe::flowModelName(flowModel);
		s.binning = binning;
	});
	if (periodic) m.setPeriodicity({{true, true, true}}, Vector3d(extent[0], extent[1], periodicZ ? extent[2] : 2.0));
	m.buildGrid();
	return m;
}

struct Group {
	std::vector<double> radius;
	std::vector<Vector3d> position, velocity;
};

Group randomGroup(unsigned seed, int n)
{
	std::mt19937 rng(seed);
	std::uniform_real_distribution<double> r(0.01, 0.05), u01(0, 1), v(-0.5, 0.5);
	Group g;
	for (int p = 0; p < n; ++p) {
		g.radius.push_back(r(rng));
		g.position.push_back(lower + Vector3d(u01(rng) * extent[0], u01(rng) * extent[1], u01(rng) * extent[2]));
		g.velocity.push_back(Vector3d(v(rng), v(rng), v(rng)));
	}
	return g;
}

void setGroup(FluidModel& m, const Group& g)
{
	m.particles.radius = g.radius;
	m.particles.position = g.position;
	m.particles.velocity = g.velocity;
}

sfe::LevelReport runStep(FluidModel& m)
{
	m.locate();
	const sfe::LevelReport report = m.updateField();
	m.computeForces();
	return report;
}

double maxNorm(const std::vector<Vector3d>& v)
{
	double s = 0;
	for (const Vector3d& x : v) s = std::max(s, x.norm());
	return s;
}

TEST(Periodic, WrappingIsExactForWholePeriodsAndStaysInThePeriod)
{
	FluidModel m = makeModel(6, sfe::LevelFlow {}, BinningMethod::centroid, true, true);
	// 0.375 + k: x + k P is exact for P = 1, so the wrap is bit-identical.
	const double o = lower[0];
	const std::vector<double> x {0.375, 0.375 + 3.0, 0.375 - 7.0, o + 1.0, o - 1e-17, o + 1.0 - 1e-16};
	for (std::size_t p = 0; p < x.size(); ++p) {
		m.particles.position[p] = Vector3d(x[p], lower[1] + 0.4, lower[2] + 0.6);
		m.particles.velocity[p] = Vector3d::Zero();
	}
	const sfe::LocateReport report = m.locate();
	EXPECT_EQ(report.inside, 6);
	EXPECT_EQ(report.outside, 0);
	EXPECT_EQ(m.particles.position[1][0], m.particles.position[0][0]);
	EXPECT_EQ(m.particles.position[2][0], m.particles.position[0][0]);
	EXPECT_NEAR(m.particles.position[3][0], o, 1e-15); // the upper face of the period is its lower face
	for (const Vector3d& p : m.particles.position) {
		EXPECT_GE(p[0], o);
		EXPECT_LT(p[0], o + 1.0);
	}
	EXPECT_EQ(m.periodicAxes(), (std::array<bool, 3> {{true, true, true}}));
	const sfe::GridGeometry& g = m.grid();
	for (int a = 0; a < 3; ++a) EXPECT_NEAR(g.cellSize[a] * g.shape[a], extent[a], 1e-15);
}

// Random spheres, a third moved by whole periods along each axis: the same cells, fields and forces.
void expectShiftInvariance(FlowModel flowModel, BinningMethod binning, bool periodicZ)
{
	const Group base = randomGroup(11, 300);
	Group moved = base;
	std::mt19937 rng(5);
	std::uniform_int_distribution<int> k(-3, 3);
	const Vector3d period(extent[0], extent[1], periodicZ ? extent[2] : 2.0);
	int shifted = 0;
	for (std::size_t p = 0; p < moved.position.size(); ++p) {
		if (p % 3) continue;
		for (int a = 0; a < 3; ++a) moved.position[p][a] += k(rng) * period[a];
		shifted += moved.position[p] != base.position[p];
	}
	ASSERT_GT(shifted, 50);
	FluidModel a = makeModel(300, flowModel, binning, true, periodicZ), b = makeModel(300, flowModel, binning, true, periodicZ);
	for (FluidModel* m : {&a, &b}) {
		changeSettings(*m, [&](sfe::ModelSettings& s) {
			s.law = sfe::makeDragLaw("DiFelice");
			s.drag.voidfractionCorrection = true; // the interpolation at every particle
		});
		m->pressureGradientGravity = Vector3d(0, 0, -9.81);
	}
	setGroup(a, base);
	setGroup(b, moved);
	const sfe::LevelReport ra = runStep(a), rb = runStep(b);
	EXPECT_EQ(ra.unbalancedLevels, 0);
	EXPECT_EQ(rb.unbalancedLevels, 0);
	EXPECT_EQ(a.outsideRegion(), 0);
	EXPECT_EQ(b.outsideRegion(), 0);
	for (std::size_t p = 0; p < base.position.size(); ++p) {
		ASSERT_EQ(a.particles.cell[p], b.particles.cell[p]) << "particle " << p;
		EXPECT_LT((a.particles.position[p] - b.particles.position[p]).norm(), 1e-14) << "particle " << p;
	}
	const sfe::FluidField fa = a.expandedField(), fb = b.expandedField();
	for (std::size_t c = 0; c < fa.volumeFraction.size(); ++c) {
		EXPECT_NEAR(fa.volumeFraction[c], fb.volumeFraction[c], 1e-12) << "cell " << c;
		EXPECT_NEAR(fa.fluidVelocity[c], fb.fluidVelocity[c], 1e-12) << "cell " << c;
		EXPECT_LT((fa.particleVelocity[c] - fb.particleVelocity[c]).norm(), 1e-12) << "cell " << c;
		if (!fa.fluidVelocityVector.empty()) EXPECT_LT((fa.fluidVelocityVector[c] - fb.fluidVelocityVector[c]).norm(), 1e-12) << "cell " << c;
	}
	const double scale = maxNorm(a.forces());
	ASSERT_GT(scale, 0);
	for (std::size_t p = 0; p < base.position.size(); ++p)
		EXPECT_LT((a.forces()[p] - b.forces()[p]).norm(), 1e-12 * scale) << "particle " << p;
}

TEST(Periodic, LevelModelCentroidIsInvariantUnderWholePeriodShifts) { expectShiftInvariance(sfe::LevelFlow {}, BinningMethod::centroid, true); }
TEST(Periodic, LevelModelOverlapIsInvariantUnderWholePeriodShifts) { expectShiftInvariance(sfe::LevelFlow {}, BinningMethod::overlap, true); }
TEST(Periodic, PressureModelCentroidIsInvariantUnderWholePeriodShifts) { expectShiftInvariance(sfe::PressureFlow {}, BinningMethod::centroid, false); }
TEST(Periodic, PressureModelOverlapIsInvariantUnderWholePeriodShifts) { expectShiftInvariance(sfe::PressureFlow {}, BinningMethod::overlap, false); }

TEST(Periodic, OverlapBinningSpreadsASphereAcrossTheBoundaryAndConservesItsVolume)
{
	// Cells of 0.25 x 0.2667 x 0.3: a sphere at a corner of the period, one on the z boundary alone.
	FluidModel m = makeModel(2, sfe::LevelFlow {}, BinningMethod::overlap, true, true);
	m.particles.radius = {0.1, 0.12};
	m.particles.position = {lower + Vector3d(0.03, -0.05, 1.2 + 0.02), lower + Vector3d(0.625, 0.4, 3 * 1.2)};
	m.particles.velocity = {Vector3d(0, 0, 0.1), Vector3d(0, 0, -0.1)};
	m.locate();
	m.updateField();
	const sfe::GridGeometry& g = m.grid();
	const sfe::FluidField f = m.expandedField();
	const double V0 = sfe::ParticleSet::volumeOf(0.1), V1 = sfe::ParticleSet::volumeOf(0.12);
	double total = 0;
	for (double v : f.particleVolume) total += v;
	EXPECT_NEAR(total, V0 + V1, 1e-12 * (V0 + V1));
	// The first: in the 8 cells around the corner (0 or 3, 0 or 2, 0 or 3), all of it.
	double corner = 0;
	for (int i : {0, 3})
		for (int j : {0, 2})
			for (int k : {0, 3}) {
				const double v = f.particleVolume[g.index(i, j, k)];
				EXPECT_GT(v, 0) << i << j << k;
				corner += v;
			}
	// The second: centred on the z boundary (wrapped to its lower face), half on each side.
	const std::int64_t below = g.index(2, 1, 3), above = g.index(2, 1, 0);
	EXPECT_NEAR(corner + f.particleVolume[below] + f.particleVolume[above], V0 + V1, 1e-12 * (V0 + V1));
	EXPECT_NEAR(f.particleVolume[below], 0.5 * V1, 1e-9 * V1);
	EXPECT_NEAR(f.particleVolume[above], 0.5 * V1, 1e-9 * V1);
	for (double r : m.levelResiduals()) EXPECT_LE(std::abs(r), 1e-12);
}

TEST(Periodic, TheVoidFractionIsInterpolatedAcrossTheBoundary)
{
	sfe::GridGeometry g;
	g.origin = Vector3d(0.1, -0.2, 0.3);
	g.cellSize = Vector3d(0.25, 0.5, 0.5);
	g.shape = {{4, 2, 2}};
	g.periodic = {{true, false, false}};
	// lambda varies along x only: 0.1, 0.2, 0.3, 0.45; its mirror about the boundary x = origin.
	const double column[4] = {0.1, 0.2, 0.3, 0.45};
	std::vector<double> lambda(g.cellCount()), mirror(g.cellCount());
	for (int i = 0; i < 4; ++i)
		for (int j = 0; j < 2; ++j)
			for (int k = 0; k < 2; ++k) lambda[g.index(i, j, k)] = column[i], mirror[g.index(i, j, k)] = column[3 - i];
	const double P = 1.0;
	for (double d : {0.0, 0.01, 0.05, 0.1, 0.125, 0.2, 0.3}) {
		const Vector3d x(g.origin[0] + d, 0.05, 0.6), xm(d > 0 ? g.origin[0] + P - d : g.origin[0], 0.05, 0.6);
		EXPECT_NEAR(sfe::interpolateVoidFraction(g, lambda, x), sfe::interpolateVoidFraction(g, mirror, xm), 1e-14) << "d " << d;
	}
	// On the boundary, the mean of the last and first centres; continuous across it.
	EXPECT_NEAR(sfe::interpolateVoidFraction(g, lambda, Vector3d(g.origin[0], 0.05, 0.6)), 1 - 0.5 * (0.45 + 0.1), 1e-15);
	EXPECT_NEAR(sfe::interpolateVoidFraction(g, lambda, Vector3d(g.origin[0] + 1e-9, 0.05, 0.6)),
	            sfe::interpolateVoidFraction(g, lambda, Vector3d(g.origin[0] + P - 1e-9, 0.05, 0.6)), 2e-9 * 0.35 / 0.25 + 1e-14);
	// A non-periodic axis holds the edge value there.
	g.periodic = {{false, false, false}};
	EXPECT_NEAR(sfe::interpolateVoidFraction(g, lambda, Vector3d(g.origin[0], 0.05, 0.6)), 1 - 0.1, 1e-15);
}

// A dense column of 8 spheres a cell in the cells (i0, 1, k) and (i0 + 1, 1, k) along x, settling
// in the pressure model (lateral axes periodic, z not).
FluidModel denseColumn(int i0, bool periodic)
{
	FluidModel probe = makeModel(1, sfe::PressureFlow {}, BinningMethod::centroid, periodic, false);
	const sfe::GridGeometry g = probe.grid();
	Group col;
	for (int di = 0; di < 2; ++di)
		for (int k = 0; k < g.shape[2]; ++k)
			for (int q = 0; q < 8; ++q) {
				const Vector3d corner((q & 1) * 0.5 + 0.25, ((q >> 1) & 1) * 0.5 + 0.25, ((q >> 2) & 1) * 0.5 + 0.25);
				col.radius.push_back(0.06);
				// Periodic: i0 + di + corner, wrapped by the model where it passes the end of the
				// period; with walls, in the same cells.
				const int i = periodic ? i0 + di : (i0 + di) % g.shape[0];
				col.position.push_back(g.origin + g.cellSize.cwiseProduct(Vector3d(i, 1, k) + corner));
				col.velocity.push_back(Vector3d(0.01 * (q % 3), 0, -0.1 + 0.02 * k));
			}
	FluidModel m = makeModel(col.radius.size(), sfe::PressureFlow {}, BinningMethod::centroid, periodic, false);
	changeSettings(m, [&](sfe::ModelSettings& s) { s.flow.resistanceRatio = 20; });
	setGroup(m, col);
	m.pressureGradientGravity = Vector3d(0, 0, -9.81);
	return m;
}

TEST(Periodic, PressureModelLinksTheFacesOfAPeriodicLateralAxis)
{
	FluidModel straddling = denseColumn(3, true), inside = denseColumn(1, true), walls = denseColumn(3, false);
	const sfe::LevelReport rs = runStep(straddling), ri = runStep(inside), rw = runStep(walls);
	EXPECT_EQ(straddling.periodicAxes(), (std::array<bool, 3> {{true, true, false}}));
	EXPECT_EQ(walls.periodicAxes(), (std::array<bool, 3> {{false, false, false}}));
	for (const sfe::LevelReport* r : {&rs, &ri, &rw}) EXPECT_EQ(r->unbalancedLevels, 0);
	for (FluidModel* m : {&straddling, &inside, &walls}) {
		EXPECT_TRUE(m->solveReport()->converged);
		for (double r : m->levelResiduals()) EXPECT_LT(std::abs(r), 1e-9);
	}
	const sfe::GridGeometry& g = straddling.grid();
	const sfe::FluidField fs = straddling.expandedField(), fi = inside.expandedField(), fw = walls.expandedField();
	double scale = 0, wallDifference = 0;
	for (const Vector3d& u : fs.fluidVelocityVector) scale = std::max(scale, u.norm());
	ASSERT_GT(scale, 0);
	// The inside column is the straddling one moved by 2 cells along x: its field is shifted by 2.
	for (int i = 0; i < g.shape[0]; ++i)
		for (int j = 0; j < g.shape[1]; ++j)
			for (int k = 0; k < g.shape[2]; ++k) {
				const std::int64_t c = g.index(i, j, k), from = g.index((i + 2) % g.shape[0], j, k);
				EXPECT_NEAR(fi.volumeFraction[from], fs.volumeFraction[c], 1e-12);
				EXPECT_LT((fi.fluidVelocityVector[from] - fs.fluidVelocityVector[c]).norm(), 1e-9 * scale) << i << j << k;
				wallDifference = std::max(wallDifference, (fw.fluidVelocityVector[c] - fs.fluidVelocityVector[c]).norm());
			}
	const double fScale = maxNorm(straddling.forces());
	for (std::size_t p = 0; p < straddling.particles.size(); ++p)
		EXPECT_LT((straddling.forces()[p] - inside.forces()[p]).norm(), 1e-9 * fScale) << "particle " << p;
	// Walls at the column's sides turn the fluid there; the periodic faces let it through.
	EXPECT_GT(wallDifference, 1e-3 * scale);
}

TEST(Periodic, LevelModelBalancesEveryLevelOfAPeriodicFlowDirection)
{
	FluidModel m = makeModel(300, sfe::LevelFlow {}, BinningMethod::overlap, true, true);
	Group g = randomGroup(3, 300);
	for (std::size_t p = 0; p < g.position.size(); p += 2) g.position[p][2] += (p % 7) * extent[2] - 2 * extent[2];
	setGroup(m, g);
	const sfe::LevelReport report = runStep(m);
	EXPECT_EQ(m.periodicAxes(), (std::array<bool, 3> {{true, true, true}}));
	EXPECT_EQ(report.unbalancedLevels, 0);
	EXPECT_EQ(m.outsideRegion(), 0);
	// Each level's mixture flux is U times its area: the residuals, and the sums themselves.
	for (double r : m.levelResiduals()) EXPECT_LE(std::abs(r), 1e-12);
	const sfe::GridGeometry& grid = m.grid();
	const sfe::FluidField f = m.expandedField();
	for (int k = 0; k < grid.levelCount(); ++k) {
		double flux = 0;
		grid.forEachCellOfLevel(k, [&](std::int64_t c) {
			const double lambda = f.volumeFraction[c];
			flux += (1 - lambda) * f.fluidVelocity[c] + lambda * f.particleVelocity[c][2];
		});
		EXPECT_NEAR(flux / grid.cellsPerLevel(), m.settings().flow.inflowVelocity, 1e-12) << "level " << k;
	}
}

TEST(Periodic, PressureModelRefusesAPeriodicFlowDirection)
{
	const std::string expected =
	        "flowModel='pressure': the region spans the periodic cell along direction 'z', where the pressure model needs an inlet and an "
	        "outlet; use flowModel='level', or a region shorter than the cell along z";
	try {
		makeModel(10, sfe::PressureFlow {}, BinningMethod::centroid, true, true);
		FAIL() << "no error";
	} catch (const std::invalid_argument& e) {
		EXPECT_EQ(e.what(), expected);
	}
	// Chosen after the grid: the first field update refuses it.
	FluidModel m = makeModel(10, sfe::LevelFlow {}, BinningMethod::centroid, true, true);
	setGroup(m, randomGroup(1, 10));
	m.locate();
	changeSettings(m, [&](sfe::ModelSettings& s) { s.flowModel = "pressure"; });
	try {
		m.updateField();
		FAIL() << "no error";
	} catch (const std::invalid_argument& e) {
		EXPECT_EQ(e.what(), expected);
	}
}

TEST(Periodic, ARegionLongerThanThePeriodIsRefused)
{
	FluidModel m;
	changeSettings(m, [&](sfe::ModelSettings& s) {
		s.grid.lower = Vector3d(0, 0, 0);
		s.grid.upper = Vector3d(0.03, 0.02, 0.02);
		s.referenceDiameter = 0.005;
	});
	m.setPeriodicity({{true, true, true}}, Vector3d(0.02, 0.02, 0.02));
	try {
		m.buildGrid();
		FAIL() << "no error";
	} catch (const std::invalid_argument& e) {
		EXPECT_STREQ(e.what(), "region: 0.03 m along x is longer than the periodic cell's 0.02 m; a region spans at most one period");
	}
	EXPECT_FALSE(m.hasGrid());
	EXPECT_THROW(m.setPeriodicity({{true, false, false}}, Vector3d(0, 1, 1)), std::invalid_argument);
	// Within the tolerance the axis is periodic, and its cells fill the period exactly.
	changeSettings(m, [&](sfe::ModelSettings& s) { s.grid.upper = Vector3d(0.02 * (1 + 1e-10), 0.02, 0.015); });
	m.buildGrid();
	EXPECT_EQ(m.periodicAxes(), (std::array<bool, 3> {{true, true, false}}));
	EXPECT_EQ(m.grid().cellSize[0], 0.02 / m.grid().shape[0]);
}

TEST(Periodic, ARegionShorterThanThePeriodCountsTheParticlesOutsideIt)
{
	// Along z the cell is 2 m and the region 1.2 m: positions wrap into [0.3, 2.3), and those above
	// 1.5 are outside the region.
	FluidModel m = makeModel(4, sfe::LevelFlow {}, BinningMethod::centroid, true, false);
	m.particles.position = {lower + Vector3d(0.5, 0.4, 0.6), lower + Vector3d(0.5, 0.4, 0.6 + 4.0), lower + Vector3d(0.5, 0.4, 1.6),
	                        lower + Vector3d(0.5, 0.4, 1.6 - 6.0)};
	m.particles.velocity.assign(4, Vector3d::Zero());
	const sfe::LocateReport report = m.locate();
	EXPECT_EQ(report.inside, 2);
	EXPECT_EQ(report.outside, 2);
	EXPECT_EQ(m.outsideRegion(), 2);
	EXPECT_EQ(m.periodicAxes(), (std::array<bool, 3> {{true, true, false}}));
	EXPECT_NEAR(m.particles.position[1][2], lower[2] + 0.6, 1e-14);
	EXPECT_NEAR(m.particles.position[3][2], lower[2] + 1.6, 1e-14);
	// Without a periodic cell the position is kept as given.
	FluidModel plain = makeModel(1, sfe::LevelFlow {}, BinningMethod::centroid, false, false);
	plain.particles.position = {lower + Vector3d(0.5, 0.4, 4.6)};
	plain.particles.velocity = {Vector3d::Zero()};
	plain.locate();
	EXPECT_EQ(plain.particles.position[0], lower + Vector3d(0.5, 0.4, 4.6));
	EXPECT_EQ(plain.outsideRegion(), 1);
}

} // namespace
