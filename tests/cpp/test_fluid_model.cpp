// End to end through sfe::FluidModel (doc/model.md sections 2, 4, 5, 6): buildGrid, locate,
// updateField, computeForces. Cell statistics are re-binned here by hand, forces are recomputed
// from the textbook formulas with the fluid velocity solved by hand for one-particle levels.
#include "step/FluidModel.hpp"
#include "grid/FieldInterpolation.hpp"
#include "ChangeSettings.hpp"

#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>

namespace {

using Eigen::Vector3d;
using sfe::FluidModel;

const double rho = 1000, nu = 1e-6;
const double nan = std::numeric_limits<double>::quiet_NaN();

double sphereVolume(double r) { return 4.0 / 3.0 * M_PI * r * r * r; }
double relErr(double a, double b) { return std::abs(a - b) / std::max(std::abs(b), 1e-300); }
double snCd(double Re) { return std::max(0.44, 24.0 / Re * (1.0 + 0.15 * std::pow(Re, 0.687))); }

// Box [0,1] x [0,0.8] x [0,1.2], D = 0.1, cellSizeRelative 2.5: h0 = 0.25, a 4 x 3 x 4 grid.
FluidModel makeModel(const std::vector<double>& radii)
{
	FluidModel m;
	changeSettings(m, [&](sfe::ModelSettings& s) {
		s.grid.lower = Vector3d(0, 0, 0);
		s.grid.upper = Vector3d(1, 0.8, 1.2);
		s.grid.axis = 2;
		s.grid.cellSizeRelative = 2.5;
	});
	std::vector<int> ids(radii.size());
	for (std::size_t p = 0; p < ids.size(); ++p) ids[p] = int(100 + p);
	m.setMembers(ids, radii);
	changeSettings(m, [&](sfe::ModelSettings& s) { s.drag.fluid = {rho, nu}; });
	m.buildGrid();
	return m;
}

// A random group: radii in [0.01, 0.04] plus one of 0.05 (D = 0.1), random state in the box.
FluidModel randomModel(unsigned seed, int n = 300)
{
	std::mt19937 rng(seed);
	std::uniform_real_distribution<double> r(0.01, 0.04), u01(0, 1), v(-0.5, 0.5);
	std::vector<double> radii(n);
	for (double& x : radii) x = r(rng);
	radii[n / 2] = 0.05;
	FluidModel m = makeModel(radii);
	for (int p = 0; p < n; ++p) {
		m.particles.position[p] = Vector3d(u01(rng), 0.8 * u01(rng), 1.2 * u01(rng));
		m.particles.velocity[p] = Vector3d(v(rng), v(rng), v(rng));
	}
	return m;
}

void runStep(FluidModel& m)
{
	m.locate();
	m.updateField();
	m.computeForces();
}

// Our own cell lookup: floor((x - lo) / h) with h = L / n, the upper face in the last cell.
std::int64_t handCell(const sfe::GridGeometry& g, const Vector3d& x)
{
	int ijk[3];
	for (int a = 0; a < 3; ++a) {
		const double s = (x[a] - g.origin[a]) / g.cellSize[a];
		if (!(s >= 0 && s <= g.shape[a])) return -1;
		ijk[a] = std::min(int(std::floor(s)), g.shape[a] - 1);
	}
	return (std::int64_t(ijk[0]) * g.shape[1] + ijk[1]) * g.shape[2] + ijk[2];
}

// ---- grid and binning ---------------------------------------------------------------------------

TEST(FluidModel, BuildGridFromGroupDiameter)
{
	FluidModel m = randomModel(1);
	ASSERT_TRUE(m.hasGrid());
	const auto& g = m.grid();
	EXPECT_EQ(g.shape[0], 4);
	EXPECT_EQ(g.shape[1], 3);
	EXPECT_EQ(g.shape[2], 4);
	EXPECT_DOUBLE_EQ(g.cellSize[1], 0.8 / 3);
	m.locate();
	m.updateField();
	EXPECT_EQ(m.expandedField().volumeFraction.size(), std::size_t(48));
	// No particle with a positive radius: the cell size is undefined.
	FluidModel empty;
	changeSettings(empty, [&](sfe::ModelSettings& s) {
		s.grid.lower = Vector3d(0, 0, 0);
		s.grid.upper = Vector3d(1, 1, 1);
	});
	empty.setMembers({1}, {0.0});
	EXPECT_THROW(empty.buildGrid(), std::invalid_argument);
	EXPECT_THROW(FluidModel().locate(), std::logic_error);
}

// Volume is conserved, lambda = V / V_cell, vbar = volume-weighted mean velocity, all against a
// binning done here.
TEST(FluidModel, CellStatisticsMatchHandBinning)
{
	for (unsigned seed : {1u, 2u, 3u}) {
		FluidModel m = randomModel(seed);
		const auto report = m.locate();
		EXPECT_EQ(report.inside, std::int64_t(m.particles.size()));
		m.updateField();
		const auto& g = m.grid();
		const sfe::FluidField f = m.expandedField();
		const double Vc = g.cellSize[0] * g.cellSize[1] * g.cellSize[2];
		std::vector<double> volume(g.cellCount(), 0.0);
		std::vector<Vector3d> momentum(g.cellCount(), Vector3d::Zero());
		double total = 0;
		for (std::size_t p = 0; p < m.particles.size(); ++p) {
			const double V = sphereVolume(m.particles.radius[p]);
			const std::int64_t c = handCell(g, m.particles.position[p]);
			ASSERT_TRUE(m.particles.inRegion(p));
			ASSERT_EQ(g.cellOf(m.particles.position[p]), c);
			volume[c] += V;
			momentum[c] += V * m.particles.velocity[p];
			total += V;
		}
		double binned = 0;
		for (double V : f.particleVolume) binned += V;
		EXPECT_LT(relErr(binned, total), 1e-12) << "seed " << seed;
		EXPECT_EQ(f.clippedCells, 0);
		for (std::int64_t c = 0; c < g.cellCount(); ++c) {
			EXPECT_LT(std::abs(f.particleVolume[c] - volume[c]), 1e-12 * total) << "cell " << c;
			EXPECT_NEAR(f.volumeFraction[c], volume[c] / Vc, 1e-12) << "cell " << c;
			const Vector3d vbar = volume[c] > 0 ? Vector3d(momentum[c] / volume[c]) : Vector3d::Zero();
			EXPECT_LT((f.particleVelocity[c] - vbar).norm(), 1e-12) << "cell " << c;
		}
		// And the levels it feeds balance mass, on the block and over the whole grid.
		for (double r : m.levelResiduals()) EXPECT_LE(std::abs(r), 1e-12);
		for (double r : sfe::levelFluxResidual(g, m.settings().flow, f)) EXPECT_LE(std::abs(r), 1e-12);
	}
}

// lambda is clipped to volumeFractionMax before any formula, and the clipping is counted.
TEST(FluidModel, VolumeFractionClipped)
{
	FluidModel m;
	changeSettings(m, [&](sfe::ModelSettings& s) {
		s.grid.lower = Vector3d(0, 0, 0);
		s.grid.upper = Vector3d(0.2, 0.1, 0.1);
		s.grid.cellSizeRelative = 1; // 2 x 1 x 1 cells of 0.1^3
	});
	m.setMembers({1, 2, 3}, {0.05, 0.05, 0.05});
	m.buildGrid();
	for (int p = 0; p < 3; ++p) m.particles.position[p] = Vector3d(0.05, 0.05, 0.05); // 1.57 cell volumes
	m.locate();
	m.updateField();
	const sfe::FluidField f = m.expandedField();
	EXPECT_EQ(f.volumeFraction[0], m.settings().flow.volumeFractionMax);
	EXPECT_EQ(f.volumeFraction[1], 0.0);
	EXPECT_EQ(f.clippedCells, 1);
	EXPECT_NEAR(f.particleVolume[0], 3 * sphereVolume(0.05), 1e-15);
}

// ---- particles that do not count ----------------------------------------------------------------

TEST(FluidModel, OutsideParticleIsNotBinnedAndGetsNoForce)
{
	FluidModel m = randomModel(4, 50);
	changeSettings(m, [&](sfe::ModelSettings& s) { s.flow.inflowVelocity = 0.2; }); // so that particles inside do feel drag
	m.particles.position[7] = Vector3d(1.5, 0.4, 0.6);
	m.particles.position[8] = Vector3d(0.5, 0.4, -1e-9);
	const double V7 = sphereVolume(m.particles.radius[7]), V8 = sphereVolume(m.particles.radius[8]);
	double total = 0;
	for (double r : m.particles.radius) total += sphereVolume(r);
	const auto report = m.locate();
	EXPECT_EQ(report.inside, 48);
	EXPECT_EQ(m.particles.cell[7], -1);
	EXPECT_EQ(m.particles.cell[8], -1);
	m.updateField();
	double binned = 0;
	for (double V : m.field.particleVolume) binned += V;
	EXPECT_LT(relErr(binned, total - V7 - V8), 1e-12);
	const auto drag = m.computeForces();
	EXPECT_EQ(drag.inside, 48);
	EXPECT_EQ(m.forces()[7], Vector3d::Zero());
	EXPECT_EQ(m.forces()[8], Vector3d::Zero());
	EXPECT_GT(m.forces()[0].norm(), 0.0);
}

TEST(FluidModel, GoneAndRestrictedParticlesGetNoForce)
{
	FluidModel m = randomModel(5, 40);
	m.particles.present[3] = 0;
	const auto report = m.locate();
	EXPECT_EQ(report.missing, 1);
	EXPECT_EQ(report.inside, 39);
	std::vector<std::uint8_t> keep(40, 1);
	keep[11] = 0;
	m.restrictTo(keep);
	EXPECT_EQ(m.particles.cell[11], -1);
	m.updateField();
	m.computeForces();
	EXPECT_EQ(m.forces()[3], Vector3d::Zero());
	EXPECT_EQ(m.forces()[11], Vector3d::Zero());
	EXPECT_THROW(m.restrictTo(std::vector<std::uint8_t>(39, 1)), std::invalid_argument);
}

// A NaN velocity or position must not poison the cell statistics, the flow or the forces.
TEST(FluidModel, NonFiniteParticlesAreExcluded)
{
	for (const char* lawName : {"SchillerNaumann", "DiFelice", "Zastawny"}) {
		FluidModel m = randomModel(6, 60);
		changeSettings(m, [&](sfe::ModelSettings& s) {
			s.law = sfe::makeDragLaw(lawName);
			s.flow.inflowVelocity = 0.1;
		});
		m.particles.velocity[5] = Vector3d(0, nan, 0);
		m.particles.position[9] = Vector3d(nan, 0.4, 0.6);
		m.particles.velocity[13] = Vector3d(0, 0, INFINITY);
		const auto report = m.locate();
		EXPECT_EQ(report.nonFinite, 3) << lawName;
		EXPECT_EQ(report.inside, 57) << lawName;
		m.updateField();
		const sfe::FluidField f = m.expandedField();
		for (std::int64_t c = 0; c < m.grid().cellCount(); ++c) {
			EXPECT_TRUE(std::isfinite(f.volumeFraction[c]) && std::isfinite(f.fluidVelocity[c]) && f.particleVelocity[c].allFinite())
			    << lawName << " cell " << c;
		}
		const auto drag = m.computeForces();
		EXPECT_EQ(drag.nonFinite, 0) << lawName;
		for (const auto& f : m.forces()) EXPECT_TRUE(f.allFinite()) << lawName;
		for (int p : {5, 9, 13}) EXPECT_EQ(m.forces()[p], Vector3d::Zero()) << lawName << " particle " << p;
	}
}

// ---- forces -------------------------------------------------------------------------------------

// One particle at rest in a fluid at rest: no drag for any law; with hydrostatic buoyancy the
// force is exactly -rho g V.
TEST(FluidModel, ParticleAtRestInFluidAtRest)
{
	const double r = 0.05;
	for (const auto& name : sfe::dragLawNames()) {
		FluidModel m = makeModel({r});
		changeSettings(m, [&](sfe::ModelSettings& s) { s.law = lawWithCd(name, 1.0); });
		m.particles.position[0] = Vector3d(0.4, 0.3, 0.7);
		runStep(m);
		EXPECT_EQ(m.forces()[0], Vector3d::Zero()) << name;

		const Vector3d g(0, 0, -9.81);
		m.setBuoyancyPerVolume(-rho * g);
		m.computeForces();
		const Vector3d expected = -rho * g * sphereVolume(r);
		EXPECT_LT((m.forces()[0] - expected).norm(), 1e-12 * expected.norm()) << name;
	}
}

// Fluid velocity of a level with one particle at rest and inflow U, solved by hand (N cells per
// level, ratio 10): G = U N / ((1 - lambda)/(1 + 10 lambda) + N - 1), u = G / (1 + 10 lambda).
TEST(FluidModel, SingleParticleInInflowMatchesHandSolution)
{
	const double r = 0.05, U = 0.02;
	FluidModel m = makeModel({r});
	changeSettings(m, [&](sfe::ModelSettings& s) { s.flow.inflowVelocity = U; });
	m.particles.position[0] = Vector3d(0.4, 0.3, 0.7);
	runStep(m);
	const auto& g = m.grid();
	const double lambda = sphereVolume(r) / (g.cellSize[0] * g.cellSize[1] * g.cellSize[2]);
	const int N = g.shape[0] * g.shape[1];
	const double G = U * N / ((1 - lambda) / (1 + 10 * lambda) + N - 1);
	const double u = G / (1 + 10 * lambda);
	EXPECT_LT(relErr(m.expandedField().fluidVelocity[g.cellOf(m.particles.position[0])], u), 1e-12);
	const double d = 2 * r, Re = d * u / nu;
	const double F = 0.5 * rho * snCd(Re) * M_PI * r * r * u * u;
	const Vector3d f = m.forces()[0];
	EXPECT_LT(relErr(f[2], F), 1e-12);
	EXPECT_EQ(f[0], 0.0);
	EXPECT_EQ(f[1], 0.0);
}

// attenuate scales the drag linearly (buoyancy is not attenuated).
TEST(FluidModel, AttenuateScalesDragLinearly)
{
	FluidModel m = randomModel(7, 120);
	changeSettings(m, [&](sfe::ModelSettings& s) { s.flow.inflowVelocity = 0.3; });
	m.setBuoyancyPerVolume(Vector3d(0, 0, 9810));
	runStep(m);
	const auto full = m.forces();
	for (double a : {0.0, 0.25, 0.6, 2.0}) {
		changeSettings(m, [&](sfe::ModelSettings& s) { s.drag.attenuate = a; });
		m.computeForces();
		for (std::size_t p = 0; p < full.size(); ++p) {
			const Vector3d B = m.dragSettings().buoyancyPerVolume * sphereVolume(m.particles.radius[p]);
			const Vector3d expected = a * (full[p] - B) + B;
			EXPECT_LT((m.forces()[p] - expected).norm(), 1e-12 * std::max(1e-30, full[p].norm())) << "a=" << a << " p=" << p;
		}
	}
}

// drags() is the drag alone: the forces less the buoyancy, whole or part by part; without buoyancy, the forces.
TEST(FluidModel, DragsAreTheForcesLessTheBuoyancy)
{
	FluidModel m = randomModel(7, 120);
	changeSettings(m, [&](sfe::ModelSettings& s) { s.flow.inflowVelocity = 0.3; });
	runStep(m);
	EXPECT_EQ(&m.drags(), &m.forces());
	for (bool parts : {false, true}) {
		m.setBuoyancyPerVolume(Vector3d(0, 0, 9810));
		sfe::DragReport report;
		if (parts) {
			m.beginForces();
			m.computeForcesOf(0, std::int64_t(m.particles.size()), report);
		} else {
			m.computeForces();
		}
		ASSERT_EQ(m.drags().size(), m.forces().size());
		for (std::size_t p = 0; p < m.forces().size(); ++p) {
			const Vector3d B = m.particles.inRegion(p) ? Vector3d(m.dragSettings().buoyancyPerVolume * sphereVolume(m.particles.radius[p])) : Vector3d::Zero();
			EXPECT_LT((m.forces()[p] - m.drags()[p] - B).norm(), 1e-12 * B.norm() + 1e-300) << "parts=" << parts << " p=" << p;
		}
	}
}

// Zastawny's incidence angle comes from orientation * symmetryAxis and the slip: slip across the
// axis gives C_D90, along it C_D0 (5:4 set: C_D,0 = 22.38, C_D,90 = 24.38 at Re = 1).
TEST(FluidModel, ZastawnyIncidenceFromOrientation)
{
	const double r = 0.05, d = 2 * r, w = 1.0 * nu / d; // Re = 1
	auto force = [&](const Eigen::Quaterniond& q, const Vector3d& v, bool withAxis) {
		FluidModel m = makeModel({r});
		sfe::Zastawny law;
		if (withAxis) law.symmetryAxis = Vector3d(0, 0, 1);
		changeSettings(m, [&](sfe::ModelSettings& s) { s.law = law; });
		m.particles.position[0] = Vector3d(0.4, 0.3, 0.7);
		m.particles.velocity[0] = v; // across d = z: no back-flow, slip = -v
		m.particles.orientation[0] = q;
		runStep(m);
		return m.forces()[0];
	};
	auto cd = [&](const Vector3d& f) { return f.norm() / (0.5 * rho * M_PI * r * r * w * w); };
	const Eigen::Quaterniond identity = Eigen::Quaterniond::Identity();
	const Eigen::Quaterniond axisToX(Eigen::AngleAxisd(M_PI / 2, Vector3d::UnitY()));
	EXPECT_NEAR(cd(force(identity, Vector3d(w, 0, 0), true)), 24.38, 1e-9);   // phi = 90
	EXPECT_NEAR(cd(force(axisToX, Vector3d(w, 0, 0), true)), 22.38, 1e-9);    // phi = 0
	EXPECT_NEAR(cd(force(identity, Vector3d(w, 0, 0), false)), 22.38, 1e-9);  // no shape: phi = 0
	const Vector3d f = force(identity, Vector3d(0, -w, 0), true);
	EXPECT_GT(f[1], 0); // along +w
}

// ---- void fraction at the particle --------------------------------------------------------------

// Independent trilinear interpolation of eps = 1 - lambda between centres, clamped outside.
double handVoidFraction(const sfe::GridGeometry& g, const std::vector<double>& lambda, const Vector3d& x)
{
	double eps = 0;
	int i0[3];
	double t[3];
	for (int a = 0; a < 3; ++a) {
		double s = (x[a] - g.origin[a]) / g.cellSize[a] - 0.5;
		s = std::min(std::max(s, 0.0), double(g.shape[a] - 1));
		i0[a] = std::min(int(std::floor(s)), std::max(g.shape[a] - 2, 0));
		t[a] = s - i0[a];
	}
	for (int di = 0; di < 2; ++di)
		for (int dj = 0; dj < 2; ++dj)
			for (int dk = 0; dk < 2; ++dk) {
				const int i = i0[0] + di, j = i0[1] + dj, k = i0[2] + dk;
				const double w = (di ? t[0] : 1 - t[0]) * (dj ? t[1] : 1 - t[1]) * (dk ? t[2] : 1 - t[2]);
				if (w == 0) continue;
				eps += w * (1 - lambda[(std::int64_t(i) * g.shape[1] + j) * g.shape[2] + k]);
			}
	return eps;
}

sfe::GridGeometry interpGrid(std::array<int, 3> shape)
{
	sfe::GridGeometry g;
	g.origin = Vector3d(-0.3, 0.1, 0.0);
	g.cellSize = Vector3d(0.25, 0.2, 0.4);
	g.shape = shape;
	return g;
}
Vector3d centre(const sfe::GridGeometry& g, double i, double j, double k)
{
	return g.origin + g.cellSize.cwiseProduct(Vector3d(i + 0.5, j + 0.5, k + 0.5));
}

TEST(VoidFraction, CentresMidpointsAndClamping)
{
	const sfe::GridGeometry g = interpGrid({{4, 3, 5}});
	std::mt19937 rng(31);
	std::uniform_real_distribution<double> u(0, 0.6);
	std::vector<double> lambda(g.cellCount());
	for (double& l : lambda) l = u(rng);
	auto L = [&](int i, int j, int k) { return lambda[(std::int64_t(i) * 3 + j) * 5 + k]; };
	for (int i = 0; i < 4; ++i)
		for (int j = 0; j < 3; ++j)
			for (int k = 0; k < 5; ++k) {
				EXPECT_NEAR(sfe::interpolateVoidFraction(g, lambda, centre(g, i, j, k)), 1 - L(i, j, k), 1e-14);
				// Halfway to the next centre along each axis: the plain average.
				if (i + 1 < 4) { EXPECT_NEAR(sfe::interpolateVoidFraction(g, lambda, centre(g, i + 0.5, j, k)), 1 - 0.5 * (L(i, j, k) + L(i + 1, j, k)), 1e-14); }
				if (j + 1 < 3) { EXPECT_NEAR(sfe::interpolateVoidFraction(g, lambda, centre(g, i, j + 0.5, k)), 1 - 0.5 * (L(i, j, k) + L(i, j + 1, k)), 1e-14); }
				if (k + 1 < 5) { EXPECT_NEAR(sfe::interpolateVoidFraction(g, lambda, centre(g, i, j, k + 0.5)), 1 - 0.5 * (L(i, j, k) + L(i, j, k + 1)), 1e-14); }
			}
	// Centre of a cube of 8 centres: the mean of the 8.
	double mean = 0;
	for (int c = 0; c < 8; ++c) mean += 1 - L(1 + (c & 1), 1 + (c >> 1 & 1), 2 + (c >> 2 & 1));
	EXPECT_NEAR(sfe::interpolateVoidFraction(g, lambda, centre(g, 1.5, 1.5, 2.5)), mean / 8, 1e-14);
	// Outside the outer centres (inside the box near a face, and beyond it): the nearest value held.
	for (double off : {0.25, 0.5, 3.0}) {
		EXPECT_NEAR(sfe::interpolateVoidFraction(g, lambda, centre(g, -off, 1, 2)), 1 - L(0, 1, 2), 1e-14);
		EXPECT_NEAR(sfe::interpolateVoidFraction(g, lambda, centre(g, 3 + off, 1, 2)), 1 - L(3, 1, 2), 1e-14);
		EXPECT_NEAR(sfe::interpolateVoidFraction(g, lambda, centre(g, 2, -off, 4 + off)), 1 - L(2, 0, 4), 1e-14);
		EXPECT_NEAR(sfe::interpolateVoidFraction(g, lambda, centre(g, 3 + off, 2 + off, -off)), 1 - L(3, 2, 0), 1e-14);
	}
	// Random points, inside and a little outside, against the hand interpolation.
	std::uniform_real_distribution<double> ux(-0.5, 1.5), uy(-0.1, 0.8), uz(-0.3, 2.2);
	for (int n = 0; n < 500; ++n) {
		const Vector3d x(ux(rng), uy(rng), uz(rng));
		const double eps = sfe::interpolateVoidFraction(g, lambda, x);
		EXPECT_NEAR(eps, handVoidFraction(g, lambda, x), 1e-14);
		EXPECT_GE(eps, 0.4 - 1e-15);
		EXPECT_LE(eps, 1.0 + 1e-15);
	}
}

// A field stored on a block (the engine's case): inside it the stencil is read at strides, at its
// edges cell by cell with the cells off the block empty. Both agree with the hand interpolation of
// the whole grid holding zeros off the block.
TEST(VoidFraction, StoredBlockMatchesWholeGrid)
{
	const sfe::GridGeometry g = interpGrid({{6, 4, 7}});
	const sfe::CellBlock block(g, {{1, 0, 2}}, {{4, 2, 5}});
	sfe::FluidField field;
	field.resize(block);
	std::vector<double> whole(g.cellCount(), 0.0);
	std::mt19937 rng(5);
	std::uniform_real_distribution<double> u(0, 0.6);
	block.forEachCell([&](const std::array<int, 3>& ijk, std::int64_t c) { whole[g.index(ijk)] = field.volumeFraction[c] = u(rng); });
	std::uniform_real_distribution<double> ux(-0.5, 1.4), uy(-0.1, 0.9), uz(-0.3, 3.0);
	int inside = 0;
	for (int n = 0; n < 2000; ++n) {
		const Vector3d x(ux(rng), uy(rng), uz(rng));
		EXPECT_NEAR(sfe::interpolateVoidFraction(g, field, x), handVoidFraction(g, whole, x), 1e-14);
		const Vector3d s = (x - g.origin).cwiseQuotient(g.cellSize) - Vector3d::Constant(0.5);
		inside += s[0] > 1 && s[0] < 4 && s[1] > 0 && s[1] < 2 && s[2] > 2 && s[2] < 5; // the strided path
	}
	EXPECT_GT(inside, 100);
}

// One cell along an axis: nothing to interpolate along it.
TEST(VoidFraction, SingleCellAxes)
{
	const sfe::GridGeometry g = interpGrid({{1, 3, 1}});
	const std::vector<double> lambda {0.1, 0.3, 0.5};
	EXPECT_NEAR(sfe::interpolateVoidFraction(g, lambda, centre(g, 0.3, 0.5, -0.2)), 1 - 0.2, 1e-14);
	EXPECT_NEAR(sfe::interpolateVoidFraction(g, lambda, centre(g, 0, 1.75, 0.4)), 1 - (0.25 * 0.3 + 0.75 * 0.5), 1e-14);
	const sfe::GridGeometry one = interpGrid({{1, 1, 1}});
	EXPECT_NEAR(sfe::interpolateVoidFraction(one, {0.35}, Vector3d(5, 5, 5)), 0.65, 1e-15);
}

// DiFelice uses the interpolated eps with voidfractionCorrection and 1 - lambda_c without.
TEST(FluidModel, DiFeliceUsesVoidFractionAtParticle)
{
	const double r = 0.05, d = 2 * r;
	FluidModel m = makeModel({r, 0.04, 0.04, 0.03});
	changeSettings(m, [&](sfe::ModelSettings& s) { s.law = sfe::makeDragLaw("DiFelice"); });
	m.particles.position[0] = Vector3d(0.33, 0.31, 0.52); // off-centre
	m.particles.position[1] = Vector3d(0.12, 0.4, 0.5);   // neighbours, so eps varies
	m.particles.position[2] = Vector3d(0.4, 0.6, 0.6);
	m.particles.position[3] = Vector3d(0.4, 0.3, 0.9);
	m.particles.velocity[0] = Vector3d(0.002, -0.001, 0); // across d: no back-flow from it
	auto expectedForce = [&](double eps) {
		const double w = m.particles.velocity[0].norm(), ReEps = eps * d * w / nu;
		const double cd0 = std::pow(0.63 + 4.8 / std::sqrt(ReEps), 2);
		const double chi = 3.7 - 0.65 * std::exp(-std::pow(1.5 - std::log10(ReEps), 2) / 2);
		return 0.5 * rho * cd0 * M_PI * r * r * std::pow(eps, 2 - chi) * w * w;
	};
	runStep(m);
	const sfe::FluidField f = m.expandedField();
	for (double u : f.fluidVelocity) ASSERT_EQ(u, 0.0); // nothing moves along d
	const double epsInterp = handVoidFraction(m.grid(), f.volumeFraction, m.particles.position[0]);
	const double epsCell = 1 - f.volumeFraction[m.grid().cellOf(m.particles.position[0])];
	ASSERT_GT(std::abs(epsInterp - epsCell), 1e-3); // the two modes really differ here
	EXPECT_LT(relErr(m.forces()[0].norm(), expectedForce(epsInterp)), 1e-12);
	changeSettings(m, [&](sfe::ModelSettings& s) { s.drag.voidfractionCorrection = false; });
	m.computeForces();
	EXPECT_LT(relErr(m.forces()[0].norm(), expectedForce(epsCell)), 1e-12);
	EXPECT_LT((m.forces()[0].normalized() + m.particles.velocity[0].normalized()).norm(), 1e-14); // along w = -v
}

// ---- determinism --------------------------------------------------------------------------------

template <class T> bool sameBits(const std::vector<T>& a, const std::vector<T>& b)
{
	return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

// Two runs, and runs with 1 and 2 threads, give bitwise the same fields and forces.
TEST(FluidModel, BitwiseReproducible)
{
	auto run = [](int threads, const char* law) {
		omp_set_num_threads(threads);
		FluidModel m = randomModel(8, 400);
		changeSettings(m, [&](sfe::ModelSettings& s) {
			s.law = sfe::makeDragLaw(law);
			s.flow.inflowVelocity = 0.05;
		});
		runStep(m);
		return m;
	};
	const int saved = omp_get_max_threads();
	for (const char* law : {"SchillerNaumann", "DiFelice", "Zastawny"}) {
		const FluidModel a = run(2, law), b = run(2, law), c = run(1, law);
		for (const FluidModel* x : {&b, &c}) {
			EXPECT_TRUE(sameBits(a.field.particleVolume, x->field.particleVolume)) << law;
			EXPECT_TRUE(sameBits(a.field.volumeFraction, x->field.volumeFraction)) << law;
			EXPECT_TRUE(sameBits(a.field.particleVelocity, x->field.particleVelocity)) << law;
			EXPECT_TRUE(sameBits(a.field.fluidVelocity, x->field.fluidVelocity)) << law;
			EXPECT_TRUE(sameBits(a.forces(), x->forces())) << law;
		}
		EXPECT_GT(a.forces()[0].norm(), 0.0);
	}
	omp_set_num_threads(saved);
}

} // namespace
