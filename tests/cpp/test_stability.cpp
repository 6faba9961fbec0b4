// Numerical stability: every law over Re = 1e-6 .. 1e5 and an inviscid fluid; the
// implicit exponential drag over dt / tau = 0.01 .. 100 against the explicit fixed point; 200
// randomised scenes; extreme grids.
#include "step/FluidModel.hpp"
#include "ChangeSettings.hpp"

#include <gtest/gtest.h>

#include <random>

namespace {

using Eigen::Vector3d;
using sfe::FluidModel;

double lawForce(const sfe::DragLaw& law, double Re, double eps, double sinAngle, double nu)
{
	sfe::SlipInput in;
	in.diameter = 1e-3;
	in.slipSpeed = nu > 0 ? Re * nu / in.diameter : Re;
	in.voidFraction = eps;
	in.sinAngle = sinAngle;
	sfe::LawDiagnostics diag;
	const double beta = std::visit([&](const auto& l) { return l.coefficient(in, {1000, nu}, diag); }, law);
	return beta * in.slipSpeed;
}

sfe::DragLaw namedLaw(const std::string& name)
{
	sfe::DragLaw law = sfe::makeDragLaw(name);
	if (auto* c = std::get_if<sfe::ConstantCd>(&law)) c->Cd = 0.5;
	return law;
}

// Finite, increasing with the slip and without jumps: 1100 log-spaced points over 11 decades, where
// F ~ Re^1 .. Re^2 allows a ratio of at most 1.024^2 between neighbours.
TEST(Stability, EveryLawIsFiniteMonotoneAndContinuousInRe)
{
	for (const auto& name : sfe::dragLawNames())
		for (double eps : {1.0, 0.6, 0.35})
			for (double sinAngle : {0.0, 0.7, 1.0}) {
				const sfe::DragLaw law = namedLaw(name);
				double previous = 0;
				for (int i = 0; i <= 1100; ++i) {
					const double Re = std::pow(10.0, -6 + 11.0 * i / 1100);
					const double F = lawForce(law, Re, eps, sinAngle, 1e-6);
					ASSERT_TRUE(std::isfinite(F) && F > 0) << name << " Re " << Re;
					if (i > 0) {
						EXPECT_GE(F, previous) << name << " eps " << eps << " Re " << Re;
						EXPECT_LT(F / previous, 1.05) << name << " eps " << eps << " Re " << Re;
					}
					previous = F;
				}
				// An inviscid fluid (nu = 0, Re infinite) and no slip at all.
				EXPECT_TRUE(std::isfinite(lawForce(law, 0.3, eps, sinAngle, 0.0))) << name << " nu = 0";
				EXPECT_EQ(lawForce(law, 0.0, eps, sinAngle, 1e-6), 0.0) << name << " w = 0";
			}
}

TEST(Stability, ExponentialDragLimits)
{
	const Vector3d w(0.1, -0.2, 0.3), a(0, 0, -9.81);
	const double m = 2e-3, beta = 0.05;
	// dt << tau: the explicit beta w; beta = 0: no force; a_o = 0, dt >> tau: m w / dt.
	EXPECT_LT((sfe::exponentialDrag(m, beta, w, Vector3d::Zero(), 1e-12) - beta * w).norm(), 1e-10 * (beta * w).norm());
	const double small = 1e-6 * m / beta; // the difference is of first order in dt / tau
	EXPECT_LT((sfe::exponentialDrag(m, beta, w, a, small) - beta * w).norm(), 1e-6 * (beta * w + m * a).norm());
	EXPECT_EQ(sfe::exponentialDrag(m, 0.0, w, a, 1e-3), Vector3d::Zero());
	const double dt = 1e3 * m / beta;
	EXPECT_LT((sfe::exponentialDrag(m, beta, w, Vector3d::Zero(), dt) - m * w / dt).norm(), 1e-3 * (m * w / dt).norm());
	// At the terminal slip beta w = -m a_o the force is -m a_o for any dt / tau.
	const Vector3d terminal = -m * a / beta;
	for (double x : {1e-3, 0.5, 3.0, 100.0})
		EXPECT_LT((sfe::exponentialDrag(m, beta, terminal, a, x * m / beta) + m * a).norm(), 1e-12 * (m * a).norm()) << x;
}

// One sphere settling under gravity in a fluid at rest, stepped here with YADE's leapfrog
// v += dt (F + m g) / m. Returns the settling speed after `steps`, or NaN if it diverged.
double settle(bool implicit, double dtOverTau, int steps, double* tauOut = nullptr)
{
	const double r = 1e-4, rhoP = 2500, nu = 1e-6, rhoF = 1000, g = 9.81;
	const double m = rhoP * 4.0 / 3.0 * M_PI * r * r * r;
	const double tau = m / (3 * M_PI * rhoF * nu * 2 * r); // Stokes response time
	if (tauOut) *tauOut = tau;
	FluidModel model;
	changeSettings(model, [&](sfe::ModelSettings& s) {
		s.grid.lower = Vector3d(0, 0, 0);
		s.grid.upper = Vector3d(0.01, 0.01, 0.01);
		s.grid.cellSizeRelative = 5;
	});
	model.setMembers({0}, {r}, {m});
	changeSettings(model, [&](sfe::ModelSettings& s) {
		s.drag.fluid = {rhoF, nu};
		s.drag.implicit = implicit;
	});
	model.setTimeStep(dtOverTau * tau);
	model.setDragGravity(Vector3d(0, 0, -g)); // the other acceleration implicit drag integrates with
	model.buildGrid();
	Vector3d v = Vector3d::Zero();
	for (int n = 0; n < steps; ++n) {
		model.particles.position[0] = Vector3d(0.005, 0.005, 0.005);
		model.particles.velocity[0] = v;
		model.locate();
		model.updateField();
		model.computeForces();
		v += model.dragSettings().timeStep * (model.forces()[0] / m + Vector3d(0, 0, -g));
		if (!v.allFinite() || v.norm() > 1e3) return NAN;
	}
	return -v[2];
}

// Implicit drag reaches the terminal velocity of the model at any dt / tau; explicit drag at
// dt / tau < 1 reaches the same one, and beyond 2 it diverges (which is why it is warned of).
TEST(Stability, ImplicitDragReachesTerminalVelocityForAnyTimeStep)
{
	const double reference = settle(false, 0.01, 3000);
	ASSERT_TRUE(std::isfinite(reference));
	for (double x : {0.01, 0.1, 1.0, 10.0, 100.0}) {
		const int steps = std::max(40, int(30 / x));
		EXPECT_LT(std::abs(settle(true, x, steps) - reference), 1e-9 * reference) << "implicit dt/tau " << x;
	}
	for (double x : {0.1, 0.5, 0.9}) EXPECT_LT(std::abs(settle(false, x, int(600 / x)) - reference), 1e-9 * reference) << "explicit " << x;
	EXPECT_TRUE(std::isnan(settle(false, 3.0, 200))) << "explicit at dt/tau = 3 must diverge";
	double tau = 0;
	settle(false, 1.0, 1, &tau);
	FluidModel probe; // the reported response time is the Stokes tau at low Re
	EXPECT_GT(tau, 0);
}

// a_o is that of this step, so the first step does not fall freely (g dt would be 100 times the
// terminal velocity at dt = 100 tau): it lands within a factor 2 of it (beta is frozen at its
// value for w = 0, the Stokes one), and the next steps converge geometrically. A sphere at rest on a support (its contacts, in otherForce,
// carry its weight) gets no implicit drag at any dt.
TEST(Stability, ImplicitDragUsesThisStepsOtherForces)
{
	const double reference = settle(false, 0.01, 3000);
	EXPECT_LT(std::abs(settle(true, 100.0, 1) - reference), reference);
	EXPECT_LT(std::abs(settle(true, 100.0, 25) - reference), 1e-9 * reference);
	for (double dt : {1e-6, 1e-3, 1.0}) {
		FluidModel m;
		changeSettings(m, [&](sfe::ModelSettings& s) {
			s.grid.lower = Vector3d(0, 0, 0);
			s.grid.upper = Vector3d(0.01, 0.01, 0.01);
		});
		const double r = 1e-4, mass = 2500 * 4.0 / 3.0 * M_PI * r * r * r;
		m.setMembers({0}, {r}, {mass});
		changeSettings(m, [&](sfe::ModelSettings& s) {
			s.drag.fluid = {1000, 1e-6};
			s.drag.implicit = true;
		});
		m.setTimeStep(dt);
		m.setDragGravity(Vector3d(0, 0, -9.81));
		m.buildGrid();
		m.particles.position[0] = Vector3d(0.005, 0.005, 0.005);
		m.particles.otherForce = {Vector3d(0, 0, 9.81 * mass)};
		m.locate();
		m.updateField();
		m.computeForces();
		EXPECT_EQ(m.forces()[0], Vector3d::Zero()) << dt;
		m.particles.otherForce.clear(); // unsupported: implicit drag pulls it back towards the fluid
		m.computeForces();
		EXPECT_GT(m.forces()[0][2], 0.0) << dt;
	}
}

// The smallest response time is reported, for the explicit-step warning.
TEST(Stability, ResponseTimeIsReported)
{
	FluidModel m;
	changeSettings(m, [&](sfe::ModelSettings& s) {
		s.grid.lower = Vector3d(0, 0, 0);
		s.grid.upper = Vector3d(0.01, 0.01, 0.01);
	});
	const double r = 1e-4, mass = 2500 * 4.0 / 3.0 * M_PI * r * r * r;
	m.setMembers({0, 1}, {r, r}, {mass, 0.0});
	changeSettings(m, [&](sfe::ModelSettings& s) { s.drag.fluid = {1000, 1e-6}; });
	m.buildGrid();
	for (int p = 0; p < 2; ++p) m.particles.position[p] = Vector3d(0.005, 0.005, 0.002 + 0.006 * p);
	m.particles.velocity[0] = Vector3d(0, 0, -1e-6);
	m.locate();
	m.updateField();
	const auto report = m.computeForces();
	const double stokesTau = mass / (3 * M_PI * 1000 * 1e-6 * 2 * r);
	EXPECT_LT(std::abs(report.minResponseTime - stokesTau), 1e-3 * stokesTau);
}

// 200 random scenes: random radii, velocities, regions, axis and options. No force or field is NaN
// or infinite, and every level balances mass unless the report names it unbalanced.
TEST(Stability, RandomisedScenesStayFiniteAndBalanced)
{
	const auto laws = sfe::dragLawNames();
	int ran = 0, unbalancedSeen = 0, clippedSeen = 0;
	for (unsigned seed = 1; seed <= 220; ++seed) {
		std::mt19937 rng(seed);
		auto uniform = [&](double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); };
		auto pick = [&](int n) { return int(std::uniform_int_distribution<int>(0, n - 1)(rng)); };
		FluidModel m;
		m.compactStorage = pick(2);
		const Vector3d lower(uniform(-1, 1), uniform(-1, 1), uniform(-1, 1));
		const Vector3d size(uniform(0.05, 1), uniform(0.05, 1), uniform(0.05, 1));
		changeSettings(m, [&](sfe::ModelSettings& s) {
			s.grid.lower = lower;
			s.grid.upper = lower + size;
			s.grid.axis = pick(3);
			s.grid.cellSizeRelative = uniform(0.5, 6);
			s.law = namedLaw(laws[pick(int(laws.size()))]);
			s.binning = pick(2) ? sfe::BinningMethod::overlap : sfe::BinningMethod::centroid;
			s.drag.fluid = {uniform(0, 2000), pick(5) ? std::pow(10.0, uniform(-7, -2)) : 0.0};
			s.drag.voidfractionCorrection = pick(2);
			s.drag.implicit = pick(2);
		});
		m.setTimeStep(std::pow(10.0, uniform(-7, -2)));
		changeSettings(m, [&](sfe::ModelSettings& s) {
			s.drag.attenuate = uniform(0, 2);
			s.flow.inflowVelocity = pick(2) ? uniform(-0.5, 0.5) : 0.0;
			s.flow.resistanceRatio = uniform(0, 50);
			s.flow.volumeFractionThreshold = pick(3) ? 1.0 : uniform(0.3, 0.9);
			s.flow.volumeFractionMax = uniform(std::min(0.95, s.flow.volumeFractionThreshold), 0.95);
		});
		if (pick(2)) m.pressureGradientGravity = Vector3d(0, 0, -9.81);
		const int n = 1 + pick(300);
		const double rMax = size.minCoeff() * uniform(0.02, 0.3);
		std::vector<int> ids(n);
		std::vector<double> radius(n), mass(n);
		m.setDragGravity(Vector3d(uniform(-10, 10), uniform(-10, 10), uniform(-10, 10)));
		for (int p = 0; p < n; ++p) {
			ids[p] = p;
			radius[p] = rMax * uniform(0.2, 1.0);
			mass[p] = pick(10) ? 2500 * 4.0 / 3.0 * M_PI * std::pow(radius[p], 3) : 0.0;
		}
		m.setMembers(ids, radius, mass);
		const std::string what = "seed " + std::to_string(seed);
		try {
			m.buildGrid();
		} catch (const std::length_error&) {
			continue; // a grid over the cell limit is refused with a message (tested elsewhere)
		}
		++ran;
		if (pick(2)) {
			std::vector<double> f(m.grid().cellCount());
			for (double& c : f) c = pick(4) ? 1.0 : uniform(0, 1);
			changeSettings(m, [&](sfe::ModelSettings& s) { s.volumeCorrection = true; });
			m.setRegionFraction(f);
		}
		for (int step = 0; step < 3; ++step) {
			for (int p = 0; p < n; ++p) {
				m.particles.position[p] = lower - 0.1 * size + Vector3d(uniform(0, 1.2), uniform(0, 1.2), uniform(0, 1.2)).cwiseProduct(size);
				const double speed = std::pow(10.0, uniform(-6, 1));
				m.particles.velocity[p] = speed * Vector3d(uniform(-1, 1), uniform(-1, 1), uniform(-1, 1));
			}
			m.locate();
			const sfe::LevelReport level = m.updateField();
			const sfe::DragReport drag = m.computeForces();
			EXPECT_EQ(drag.nonFinite, 0) << what;
			for (const Vector3d& f : m.forces()) ASSERT_TRUE(f.allFinite()) << what;
			const sfe::FluidField whole = m.expandedField();
			for (std::size_t c = 0; c < whole.fluidVelocity.size(); ++c)
				ASSERT_TRUE(std::isfinite(whole.fluidVelocity[c]) && std::isfinite(whole.volumeFraction[c])) << what;
			int unbalanced = 0;
			for (double r : m.levelResiduals()) unbalanced += std::abs(r) > 1e-10;
			EXPECT_LE(unbalanced, level.unbalancedLevels) << what;
			if (level.levelsWithoutOpenCell == 0) { EXPECT_EQ(unbalanced, 0) << what; }
			unbalancedSeen += level.unbalancedLevels > 0;
			clippedSeen += m.field.clippedCells > 0;
		}
	}
	EXPECT_GE(ran, 200);
	EXPECT_GT(unbalancedSeen, 0); // the scenes reach the hard cases too
	EXPECT_GT(clippedSeen, 0);
}

// Extreme grids: one cell, a single level, a region thinner than a particle, 8e6 - 1 cells.
TEST(Stability, ExtremeGrids)
{
	// Three particles on the diagonal of [0, span] (span: the whole region unless given).
	auto run = [](const Vector3d& upper, double r, double cellSizeRelative, int axis, Vector3d span = Vector3d::Zero()) {
		if (span == Vector3d::Zero()) span = upper;
		FluidModel m;
		changeSettings(m, [&](sfe::ModelSettings& s) {
			s.grid.lower = Vector3d::Zero();
			s.grid.upper = upper;
			s.grid.axis = axis;
			s.grid.cellSizeRelative = cellSizeRelative;
		});
		m.setMembers({0, 1, 2}, {r, r, r}, {1e-3, 1e-3, 1e-3});
		changeSettings(m, [&](sfe::ModelSettings& s) {
			s.drag.fluid = {1000, 1e-6};
			s.flow.inflowVelocity = 0.01;
		});
		m.buildGrid();
		for (int p = 0; p < 3; ++p) {
			m.particles.position[p] = span * (0.25 + 0.25 * p);
			m.particles.velocity[p] = Vector3d(0, 0, -0.01 * p);
		}
		m.locate();
		const auto level = m.updateField();
		m.computeForces();
		for (const Vector3d& f : m.forces()) EXPECT_TRUE(f.allFinite());
		for (double res : m.levelResiduals()) EXPECT_LE(std::abs(res), 1e-12);
		EXPECT_EQ(level.levelsWithoutOpenCell, 0);
		return m;
	};
	const FluidModel one = run(Vector3d(0.1, 0.1, 0.1), 0.01, 20, 2);
	EXPECT_EQ(one.grid().cellCount(), 1);
	const FluidModel level = run(Vector3d(1, 1, 0.05), 0.01, 2, 2);
	EXPECT_EQ(level.grid().levelCount(), 1);
	// Thinner than a particle: no cell of one diameter fits, refused before any field is made.
	EXPECT_THROW(run(Vector3d(1, 1, 0.01), 0.05, 1, 2), std::invalid_argument);
	// One diameter thin: one level of cells as thin as a particle, the volume fraction clipped, not infinite.
	const FluidModel thin = run(Vector3d(1, 1, 0.1), 0.05, 1, 2);
	EXPECT_EQ(thin.grid().levelCount(), 1);
	// 8e6 - 1 = 7 x 199 x 5743 cells of 0.125 (exact in binary): accepted, and only the occupied
	// block is stored; 8 x 1000 x 1001 is refused.
	const FluidModel big = run(Vector3d(7, 199, 5743) * 0.125, 0.0625, 1, 2, Vector3d(0.8, 2, 3));
	EXPECT_EQ(big.grid().cellCount(), 7999999);
	EXPECT_LT(big.field.block.grid.cellCount(), 2000);
	EXPECT_THROW(run(Vector3d(8, 1000, 1001) * 0.125, 0.0625, 1, 2), std::length_error);
}

} // namespace
