// The one-dimensional level flow (doc/model.md section 4). The mass balance of every level,
//   sum_c A [eps_c u_c + lambda_c vbar_c.d + sigma_c W_c] = Q_k = U * level area,
// is recomputed here from the cell values with our own loops over (i, j, k), not through the
// library's level enumeration or levelFluxResidual.
#include "flow/LevelFlowSolver.hpp"

#include "TestGrid.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace {

using sfe::FlowParameters;
using sfe::FluidField;
using sfe::GridGeometry;
using Eigen::Vector3d;

std::int64_t cellIndex(const GridGeometry& g, int i, int j, int k) { return (std::int64_t(i) * g.shape[1] + j) * g.shape[2] + k; }

// Calls fn(c) for every cell of level `level`, by direct (i, j, k) loops.
template <class Fn> void forLevel(const GridGeometry& g, int level, Fn fn)
{
	for (int i = 0; i < g.shape[0]; ++i)
		for (int j = 0; j < g.shape[1]; ++j)
			for (int k = 0; k < g.shape[2]; ++k)
				if (std::array<int, 3> {{i, j, k}}[g.axis] == level) fn(cellIndex(g, i, j, k));
}

struct Balance {
	double net {0}, scale {0};
	double relative() const { return scale > 0 ? std::abs(net) / scale : std::abs(net); }
};
// Independent mass balance of one level: net flux minus Q_k, and the sum of magnitudes.
Balance levelBalance(const GridGeometry& g, const FluidField& f, double U, int level)
{
	const int a = (g.axis + 1) % 3, b = (g.axis + 2) % 3;
	const double A = g.cellSize[a] * g.cellSize[b];
	Balance s;
	int cells = 0;
	forLevel(g, level, [&](std::int64_t c) {
		const double lambda = f.volumeFraction[c];
		const double sigma = f.meshFraction.empty() ? 0.0 : f.meshFraction[c];
		const double W = f.meshVelocity.empty() ? 0.0 : f.meshVelocity[c];
		const double eps = std::max(0.0, 1.0 - lambda - sigma);
		for (double t : {eps * f.fluidVelocity[c], lambda * f.particleVelocity[c][g.axis], sigma * W}) {
			s.net += A * t;
			s.scale += A * std::abs(t);
		}
		++cells;
	});
	const double Q = U * A * cells;
	s.net -= Q;
	s.scale += std::abs(Q);
	return s;
}

// Random particle statistics: a quarter of the cells empty, the rest lambda in [0, 0.6].
void fillRandom(const GridGeometry& g, FluidField& f, std::mt19937& rng)
{
	std::uniform_real_distribution<double> lambda(0.0, 0.6), v(-1.0, 1.0), u01(0.0, 1.0);
	f.resize(g);
	for (std::int64_t c = 0; c < g.cellCount(); ++c) {
		if (u01(rng) < 0.25) continue;
		f.volumeFraction[c] = lambda(rng);
		f.particleVelocity[c] = Vector3d(v(rng), v(rng), v(rng));
	}
}

struct RandomCase {
	std::array<int, 3> shape;
	Vector3d h;
	int axis;
	unsigned seed;
	double resistanceRatio, inflow;
};
const RandomCase randomCases[] = {
    {{{3, 4, 20}}, Vector3d(0.1, 0.07, 0.05), 2, 1u, 10, 0},
    {{{3, 4, 20}}, Vector3d(0.1, 0.07, 0.05), 2, 2u, 10, 0.37},
    {{{25, 3, 2}}, Vector3d(0.02, 0.3, 0.11), 0, 3u, 3.7, 0},
    {{{25, 3, 2}}, Vector3d(0.02, 0.3, 0.11), 0, 4u, 3.7, -1.25},
    {{{5, 30, 6}}, Vector3d(0.2, 0.01, 0.5), 1, 5u, 0, 0.8},
    {{{5, 30, 6}}, Vector3d(0.2, 0.01, 0.5), 1, 6u, 250, 0},
    {{{1, 1, 50}}, Vector3d(0.3, 0.3, 0.3), 2, 7u, 10, 0.1}, // one cell per level
};

// ---- mass balance -------------------------------------------------------------------------------

TEST(LevelFlow, RandomLevelsBalanceMass)
{
	for (const auto& rc : randomCases) {
		const GridGeometry g = makeTestGrid(rc.shape, rc.h, rc.axis);
		std::mt19937 rng(rc.seed);
		FluidField f;
		fillRandom(g, f, rng);
		FlowParameters flow;
		flow.resistanceRatio = rc.resistanceRatio;
		flow.inflowVelocity = rc.inflow;
		const auto report = sfe::solveLevels(g, flow, f);
		EXPECT_EQ(report.unbalancedLevels, 0);
		EXPECT_EQ(report.closedCells, 0); // threshold 1 by default
		const auto residual = sfe::levelFluxResidual(g, flow, f);
		ASSERT_EQ(int(residual.size()), g.levelCount());
		for (int k = 0; k < g.levelCount(); ++k) {
			const Balance b = levelBalance(g, f, rc.inflow, k);
			EXPECT_LE(b.relative(), 1e-12) << "seed " << rc.seed << " level " << k << ": net " << b.net << " scale " << b.scale;
			EXPECT_LE(std::abs(residual[k]), 1e-12) << "seed " << rc.seed << " level " << k;
		}
		for (double u : f.fluidVelocity) EXPECT_TRUE(std::isfinite(u));
	}
}

// levelFluxResidual itself, on an arbitrary (unsolved) field: signed net over magnitudes.
TEST(LevelFlow, FluxResidualMatchesIndependentBalance)
{
	const GridGeometry g = makeTestGrid({{4, 3, 5}}, Vector3d(0.1, 0.2, 0.3), 1);
	std::mt19937 rng(99);
	FluidField f;
	fillRandom(g, f, rng);
	std::uniform_real_distribution<double> u(-2, 2);
	for (double& x : f.fluidVelocity) x = u(rng);
	FlowParameters flow;
	flow.inflowVelocity = 0.4;
	const auto residual = sfe::levelFluxResidual(g, flow, f);
	for (int k = 0; k < g.levelCount(); ++k) {
		const Balance b = levelBalance(g, f, flow.inflowVelocity, k);
		EXPECT_NEAR(residual[k], b.net / b.scale, 1e-14) << "level " << k;
		EXPECT_GT(std::abs(residual[k]), 1e-3); // random velocities do not balance
	}
}

// ---- closed-form levels -------------------------------------------------------------------------

// A level with no particles carries the inflow: u = Q_k / level area = U (0 in a closed vessel).
TEST(LevelFlow, EmptyLevelCarriesInflow)
{
	const GridGeometry g = makeTestGrid({{3, 2, 4}}, Vector3d(0.1, 0.2, 0.05), 2);
	for (double U : {0.0, 0.45, -2.0}) {
		FluidField f;
		f.resize(g);
		FlowParameters flow;
		flow.inflowVelocity = U;
		sfe::solveLevels(g, flow, f);
		for (double u : f.fluidVelocity) EXPECT_NEAR(u, U, 1e-15) << "U=" << U;
	}
}

// A uniform level (same lambda and vbar everywhere) gives the back flow
// u = (U - lambda vbar.d) / (1 - lambda), i.e. u = -lambda vbar / (1 - lambda) without inflow.
TEST(LevelFlow, UniformLevelGivesBackFlow)
{
	struct Row {
		double lambda, vd, U;
	};
	const Row rows[] = {{0.3, -0.2, 0}, {0.55, 0.7, 0}, {0.05, -1.3, 0}, {0.3, -0.2, 0.15}, {0.45, 0.25, -0.6}};
	for (int axis = 0; axis < 3; ++axis) {
		const GridGeometry g = makeTestGrid({{3, 4, 5}}, Vector3d(0.1, 0.15, 0.2), axis);
		for (const Row& row : rows) {
			FluidField f;
			f.resize(g);
			for (std::int64_t c = 0; c < g.cellCount(); ++c) {
				f.volumeFraction[c] = row.lambda;
				Vector3d v(0.9, -0.4, 0.6); // components across d must not matter
				v[axis] = row.vd;
				f.particleVelocity[c] = v;
			}
			FlowParameters flow;
			flow.inflowVelocity = row.U;
			sfe::solveLevels(g, flow, f);
			const double expected = (row.U - row.lambda * row.vd) / (1 - row.lambda);
			for (double u : f.fluidVelocity)
				EXPECT_NEAR(u, expected, 1e-14 * std::max(1.0, std::abs(expected))) << "axis " << axis << " lambda " << row.lambda;
		}
	}
}

// Open cells share the flux in inverse proportion to R = 1 + lambda * ratio:
// u1 / u2 = (1 + lambda2 ratio) / (1 + lambda1 ratio).
TEST(LevelFlow, ResistanceRule)
{
	const GridGeometry g = makeTestGrid({{2, 1, 3}}, Vector3d(0.1, 0.1, 0.1), 2);
	const double lambda1 = 0.1, lambda2 = 0.45;
	for (double ratio : {0.0, 1.0, 10.0, 100.0}) {
		FluidField f;
		f.resize(g);
		for (int k = 0; k < 3; ++k) {
			f.volumeFraction[cellIndex(g, 0, 0, k)] = lambda1;
			f.volumeFraction[cellIndex(g, 1, 0, k)] = lambda2;
			f.particleVelocity[cellIndex(g, 0, 0, k)] = Vector3d(0, 0, -0.3);
			f.particleVelocity[cellIndex(g, 1, 0, k)] = Vector3d(0, 0, 0.1 * (k - 1) - 0.2);
		}
		FlowParameters flow;
		flow.resistanceRatio = ratio;
		sfe::solveLevels(g, flow, f);
		for (int k = 0; k < 3; ++k) {
			const double u1 = f.fluidVelocity[cellIndex(g, 0, 0, k)], u2 = f.fluidVelocity[cellIndex(g, 1, 0, k)];
			ASSERT_NE(u2, 0.0);
			EXPECT_NEAR(u1 / u2, (1 + lambda2 * ratio) / (1 + lambda1 * ratio), 1e-13) << "ratio " << ratio << " level " << k;
			EXPECT_LE(levelBalance(g, f, 0, k).relative(), 1e-12);
		}
		// Two-cell closed form: u_i = G / R_i with G from the balance.
		const double R1 = 1 + lambda1 * ratio, R2 = 1 + lambda2 * ratio;
		const double G = -(lambda1 * -0.3 + lambda2 * -0.3) / ((1 - lambda1) / R1 + (1 - lambda2) / R2); // level 0
		EXPECT_NEAR(f.fluidVelocity[cellIndex(g, 0, 0, 0)], G / R1, 1e-14);
		EXPECT_NEAR(f.fluidVelocity[cellIndex(g, 1, 0, 0)], G / R2, 1e-14);
	}
}

// ---- closed cells -------------------------------------------------------------------------------

// threshold < 1: cells with lambda >= threshold move with their particles, the open ones balance.
TEST(LevelFlow, ThresholdClosesDenseCells)
{
	const GridGeometry g = makeTestGrid({{4, 5, 12}}, Vector3d(0.1, 0.1, 0.05), 2);
	std::mt19937 rng(2024);
	FluidField f;
	fillRandom(g, f, rng);
	f.volumeFraction[0] = 0.375; // exactly at the threshold: closed (>=)
	FlowParameters flow;
	flow.volumeFractionThreshold = 0.375;
	flow.inflowVelocity = 0.2;
	const auto report = sfe::solveLevels(g, flow, f);
	std::int64_t closed = 0;
	for (std::int64_t c = 0; c < g.cellCount(); ++c) {
		const bool dense = f.volumeFraction[c] >= 0.375;
		closed += dense;
		EXPECT_EQ(bool(f.closed[c]), dense) << "cell " << c;
		if (dense) { EXPECT_EQ(f.fluidVelocity[c], f.particleVelocity[c][2]) << "cell " << c; }
	}
	EXPECT_TRUE(f.closed[0]);
	EXPECT_GT(closed, 50);
	EXPECT_EQ(report.closedCells, closed);
	EXPECT_EQ(report.unbalancedLevels, 0);
	for (int k = 0; k < g.levelCount(); ++k) EXPECT_LE(levelBalance(g, f, 0.2, k).relative(), 1e-12) << "level " << k;
}

// The default threshold 1 (and anything above) closes nothing, however dense the cell.
TEST(LevelFlow, ThresholdOneClosesNothing)
{
	const GridGeometry g = makeTestGrid({{2, 2, 3}}, Vector3d(0.1, 0.1, 0.1), 2);
	for (double threshold : {1.0, 1.5}) {
		FluidField f;
		f.resize(g);
		for (std::int64_t c = 0; c < g.cellCount(); ++c) {
			f.volumeFraction[c] = c % 2 ? 0.95 : 0.99;
			f.particleVelocity[c] = Vector3d(0, 0, 0.1 * c);
		}
		FlowParameters flow;
		flow.volumeFractionThreshold = threshold;
		const auto report = sfe::solveLevels(g, flow, f);
		EXPECT_EQ(report.closedCells, 0);
		for (auto flag : f.closed) EXPECT_EQ(flag, 0);
		for (int k = 0; k < g.levelCount(); ++k) EXPECT_LE(levelBalance(g, f, 0, k).relative(), 1e-12);
	}
}

// A level whose cells are all closed cannot balance when its particles carry a net flux; it
// moves with them and is reported. All closed and at rest (or with zero net flux) is balanced.
TEST(LevelFlow, FullyClosedLevels)
{
	const GridGeometry g = makeTestGrid({{2, 2, 6}}, Vector3d(0.1, 0.1, 0.1), 2);
	FluidField f;
	f.resize(g);
	auto closeLevel = [&](int k, double vz0, double vz1) {
		forLevel(g, k, [&](std::int64_t c) {
			f.volumeFraction[c] = 0.6;
			f.particleVelocity[c] = Vector3d(0.3, 0, (c / g.shape[2]) % 2 ? vz1 : vz0);
		});
	};
	closeLevel(1, 0, 0);       // at rest: balanced
	closeLevel(2, 0.1, 0.1);   // moving up: unbalanced
	closeLevel(3, 0.2, -0.2);  // zero net flux: balanced
	closeLevel(4, -0.1, -0.3); // moving down: unbalanced
	// level 0 and 5 open (empty)
	FlowParameters flow;
	flow.volumeFractionThreshold = 0.5;
	const auto report = sfe::solveLevels(g, flow, f);
	EXPECT_EQ(report.closedCells, 16);
	EXPECT_EQ(report.levelsWithoutOpenCell, 4);
	EXPECT_EQ(report.unbalancedLevels, 2);
	EXPECT_EQ(report.firstUnbalancedLevel, 2);
	// Level 2: net = 4 A (0.4 * 0.1 + 0.6 * 0.1), equal to the magnitude sum: relative 1.
	EXPECT_NEAR(report.worstRelativeResidual, 1.0, 1e-12);
	for (int k : {1, 2, 3, 4}) forLevel(g, k, [&](std::int64_t c) { EXPECT_EQ(f.fluidVelocity[c], f.particleVelocity[c][2]); });
	for (int k : {0, 1, 3, 5}) EXPECT_LE(levelBalance(g, f, 0, k).relative(), 1e-12) << "level " << k;
	EXPECT_NEAR(levelBalance(g, f, 0, 2).relative(), 1.0, 1e-12);

	// Only the level at rest closed: balanced everywhere.
	FluidField rest;
	rest.resize(g);
	forLevel(g, 3, [&](std::int64_t c) { rest.volumeFraction[c] = 0.6; });
	const auto quiet = sfe::solveLevels(g, flow, rest);
	EXPECT_EQ(quiet.levelsWithoutOpenCell, 1);
	EXPECT_EQ(quiet.unbalancedLevels, 0);
	EXPECT_EQ(quiet.firstUnbalancedLevel, -1);

	// With inflow, a closed level at rest blocks it: unbalanced.
	flow.inflowVelocity = 0.05;
	const auto blocked = sfe::solveLevels(g, flow, rest);
	EXPECT_EQ(blocked.unbalancedLevels, 1);
	EXPECT_EQ(blocked.firstUnbalancedLevel, 3);
}

// ---- mesh source term ---------------------------------------------------------------------------

TEST(LevelFlow, MeshSourceTermBalances)
{
	for (const auto& rc : randomCases) {
		const GridGeometry g = makeTestGrid(rc.shape, rc.h, rc.axis);
		std::mt19937 rng(rc.seed + 100);
		FluidField f;
		fillRandom(g, f, rng);
		std::uniform_real_distribution<double> sigma(0.0, 0.3), W(-0.5, 0.5);
		f.meshFraction.assign(g.cellCount(), 0.0);
		f.meshVelocity.assign(g.cellCount(), 0.0);
		for (std::int64_t c = 0; c < g.cellCount(); c += 2) {
			f.meshFraction[c] = sigma(rng);
			f.meshVelocity[c] = W(rng);
		}
		FlowParameters flow;
		flow.resistanceRatio = rc.resistanceRatio;
		flow.inflowVelocity = rc.inflow;
		const auto report = sfe::solveLevels(g, flow, f);
		EXPECT_EQ(report.unbalancedLevels, 0);
		for (int k = 0; k < g.levelCount(); ++k) {
			const Balance b = levelBalance(g, f, rc.inflow, k);
			EXPECT_LE(b.relative(), 1e-12) << "seed " << rc.seed << " level " << k;
		}
	}
}

// Mesh only, uniform over a level: the fluid makes room for the swept volume,
// u = (U - sigma W) / (1 - sigma).
TEST(LevelFlow, UniformMeshLevel)
{
	const GridGeometry g = makeTestGrid({{3, 3, 2}}, Vector3d(0.1, 0.1, 0.1), 2);
	FluidField f;
	f.resize(g);
	f.meshFraction.assign(g.cellCount(), 0.25);
	f.meshVelocity.assign(g.cellCount(), -0.8);
	for (double U : {0.0, 0.3}) {
		FlowParameters flow;
		flow.inflowVelocity = U;
		sfe::solveLevels(g, flow, f);
		for (double u : f.fluidVelocity) EXPECT_NEAR(u, (U + 0.25 * 0.8) / 0.75, 1e-14);
	}
}

// A level with no open cell and no solution: each cell takes a defined velocity, its particles' in a
// closed cell, else the volume-weighted mean of its particles and mesh, 0 where it holds neither
// (a cell off the region); those cells and the level are counted, and every level keeps finite
// values with or without inflow.
TEST(LevelFlow, AnUnsolvableLevelMovesWithWhatFillsItsCells)
{
	const GridGeometry g = makeTestGrid({{2, 2, 4}}, Vector3d(0.1, 0.1, 0.1), 2);
	for (const double U : {0.0, 0.05}) {
		FluidField f;
		f.resize(g);
		f.meshFraction.assign(std::size_t(g.cellCount()), 0.0);
		f.meshVelocity.assign(std::size_t(g.cellCount()), 0.0);
		f.regionFraction.assign(std::size_t(g.cellCount()), 1.0);
		const std::int64_t closedCell = cellIndex(g, 0, 0, 2), meshCell = cellIndex(g, 0, 1, 2), mixedCell = cellIndex(g, 1, 0, 2),
		                   offRegion = cellIndex(g, 1, 1, 2);
		f.volumeFraction[closedCell] = 0.6, f.particleVelocity[closedCell] = Vector3d(0.3, 0, -0.07);
		f.meshFraction[meshCell] = 1.0, f.meshVelocity[meshCell] = 0.2;
		f.volumeFraction[mixedCell] = 0.3, f.particleVelocity[mixedCell] = Vector3d(0, 0.1, 0.11);
		f.meshFraction[mixedCell] = 0.7, f.meshVelocity[mixedCell] = -0.05;
		f.regionFraction[offRegion] = 0.0;
		FlowParameters flow;
		flow.volumeFractionThreshold = 0.5;
		flow.inflowVelocity = U;
		const auto report = sfe::solveLevels(g, flow, f);
		for (double u : f.fluidVelocity) ASSERT_TRUE(std::isfinite(u));
		EXPECT_EQ(report.levelsWithoutOpenCell, 1);
		EXPECT_EQ(report.unsolvedLevels, 1);
		EXPECT_EQ(report.unsolvedCells, 3); // the mesh cell, the mixed one and the one off the region
		EXPECT_EQ(f.fluidVelocity[closedCell], -0.07);
		EXPECT_EQ(f.fluidVelocity[meshCell], 0.2);
		EXPECT_NEAR(f.fluidVelocity[mixedCell], 0.3 * 0.11 + 0.7 * -0.05, 1e-15);
		EXPECT_EQ(f.fluidVelocity[offRegion], 0.0);
		EXPECT_GE(report.unbalancedLevels, 1);
		for (int k : {0, 1, 3}) EXPECT_LE(levelBalance(g, f, U, k).relative(), 1e-12) << "level " << k;
	}
}

// A mesh that covers a level but for round-off (a plate spanning the section, sigma = 1 - 1e-15)
// leaves it no open cell: the level is blocked, its cells move with the mesh, and no velocity takes
// the level's flux over the round-off area. An opening of a few openTolerance in all is blocked
// too; a real gap carries the swept flux at the velocity the balance gives.
TEST(LevelFlow, AMeshCoveringALevelToRoundOffBlocksIt)
{
	const GridGeometry g = makeTestGrid({{2, 2, 4}}, Vector3d(0.005, 0.005, 0.005), 2);
	const double W = -0.01;
	const auto cover = [&](double sigma, double gap) {
		FluidField f;
		f.resize(g);
		f.meshFraction.assign(std::size_t(g.cellCount()), 0.0);
		f.meshVelocity.assign(std::size_t(g.cellCount()), 0.0);
		forLevel(g, 2, [&](std::int64_t c) { f.meshFraction[c] = sigma, f.meshVelocity[c] = W; });
		f.meshFraction[cellIndex(g, 1, 1, 2)] = 1 - gap;
		return f;
	};
	FlowParameters flow;
	for (const double gap : {1e-15, 2e-9}) { // one cell open by 2e-9: 2e-9 of a cell against 4e-9 of the level
		FluidField f = cover(1 - 1e-15, gap);
		const auto report = sfe::solveLevels(g, flow, f);
		EXPECT_EQ(report.levelsWithoutOpenCell, 1) << gap;
		EXPECT_EQ(report.unsolvedLevels, 1) << gap;
		EXPECT_EQ(report.unsolvedCells, 4) << gap;
		EXPECT_EQ(report.unbalancedLevels, 1) << gap;
		EXPECT_EQ(report.firstUnbalancedLevel, 2) << gap;
		EXPECT_EQ(report.meshFilledCells, 4) << gap;
		forLevel(g, 2, [&](std::int64_t c) { EXPECT_NEAR(f.fluidVelocity[c], W, 1e-15) << gap; });
		for (double u : f.fluidVelocity) EXPECT_LE(std::abs(u), std::abs(W)) << gap;
		for (int k : {0, 1, 3}) EXPECT_LE(levelBalance(g, f, 0, k).relative(), 1e-12) << "level " << k;
	}
	// A gap of 1e-3 of the level: the fluid passes it back at u = -(swept flux) / (open area).
	FluidField f = cover(1.0, 4e-3);
	const auto report = sfe::solveLevels(g, flow, f);
	EXPECT_EQ(report.unsolvedLevels, 0);
	EXPECT_EQ(report.unbalancedLevels, 0);
	const double sweptOverOpen = (3 + (1 - 4e-3)) * W / 4e-3;
	forLevel(g, 2, [&](std::int64_t c) { EXPECT_NEAR(f.fluidVelocity[c], -sweptOverOpen, 1e-9 * std::abs(sweptOverOpen)); });
	EXPECT_LE(levelBalance(g, f, 0, 2).relative(), 1e-12);
}

} // namespace
