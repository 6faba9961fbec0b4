// The pressure model through sfe::FluidModel (doc/model.md, "The pressure model"): particles that
// vary only along the flow direction give the level model's field and forces, buoyancy included;
// a random group balances every level and is dragged along the fluid's 3-vector; the per-cell
// pressure gradient balances each cell's drag; inflowMask sets what every level carries.
#include "step/FluidModel.hpp"
#include "ChangeSettings.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace {

using Eigen::Vector3d;
using sfe::FlowModel;
using sfe::FluidModel;

double sphereVolume(double r) { return 4.0 / 3.0 * M_PI * r * r * r; }

// Box [0,1] x [0,0.8] x [0,1.2] along z, D = 0.1, cellSizeRelative 2.5.
FluidModel makeModel(const std::vector<double>& radii, FlowModel flowModel)
{
	FluidModel m;
	changeSettings(m, [&](sfe::ModelSettings& s) {
		s.grid.lower = Vector3d(0, 0, 0);
		s.grid.upper = Vector3d(1, 0.8, 1.2);
		s.grid.axis = 2;
		s.grid.cellSizeRelative = 2.5;
		s.referenceDiameter = 0.1;
	});
	std::vector<int> ids(radii.size());
	for (std::size_t p = 0; p < ids.size(); ++p) ids[p] = int(p);
	m.setMembers(ids, radii);
	changeSettings(m, [&](sfe::ModelSettings& s) {
		s.drag.fluid = {1000, 1e-6};
		s.flow.inflowVelocity = 0.05;
		s.flowModel = sfe::flowModelName(flowModel);
	});
	m.buildGrid();
	return m;
}

FluidModel randomModel(unsigned seed, FlowModel flowModel, int n = 300)
{
	std::mt19937 rng(seed);
	std::uniform_real_distribution<double> r(0.01, 0.05), u01(0, 1), v(-0.5, 0.5);
	std::vector<double> radii(n);
	for (double& x : radii) x = r(rng);
	FluidModel m = makeModel(radii, flowModel);
	for (int p = 0; p < n; ++p) {
		m.particles.position[p] = Vector3d(u01(rng), 0.8 * u01(rng), 1.2 * u01(rng));
		m.particles.velocity[p] = Vector3d(v(rng), v(rng), v(rng));
	}
	return m;
}

sfe::LevelReport runStep(FluidModel& m)
{
	m.locate();
	const sfe::LevelReport report = m.updateField();
	m.computeForces();
	return report;
}

// One particle a cell, at the same place in each cell of a level, its radius and velocity (along d)
// set by the level alone.
FluidModel laterallyUniformModel(FlowModel flowModel)
{
	const sfe::GridGeometry g = makeModel({0.05}, flowModel).grid();
	std::vector<double> radii;
	std::vector<Vector3d> position, velocity;
	for (int i = 0; i < g.shape[0]; ++i)
		for (int j = 0; j < g.shape[1]; ++j)
			for (int k = 0; k < g.shape[2]; ++k) {
				radii.push_back(0.02 + 0.006 * k);
				position.push_back(g.origin + Vector3d((i + 0.3) * g.cellSize[0], (j + 0.6) * g.cellSize[1], (k + 0.45) * g.cellSize[2]));
				velocity.push_back(Vector3d(0, 0, 0.03 * (k % 3) - 0.04));
			}
	FluidModel m = makeModel(radii, flowModel);
	m.particles.position = position;
	m.particles.velocity = velocity;
	m.pressureGradientGravity = Vector3d(0, 0, -9.81);
	return m;
}

TEST(PressureModel, LaterallyUniformParticlesGiveTheLevelModelsFieldAndForces)
{
	FluidModel level = laterallyUniformModel(sfe::LevelFlow {}), pressure = laterallyUniformModel(sfe::PressureFlow {});
	runStep(level);
	const sfe::LevelReport report = runStep(pressure);
	EXPECT_EQ(report.unbalancedLevels, 0);
	EXPECT_TRUE(pressure.solveReport()->converged);
	EXPECT_GT(pressure.solveReport()->iterations, 0);
	const sfe::FluidField a = level.expandedField(), b = pressure.expandedField();
	ASSERT_FALSE(b.fluidVelocityVector.empty());
	ASSERT_TRUE(a.fluidVelocityVector.empty());
	double uScale = 0;
	for (double u : a.fluidVelocity) uScale = std::max(uScale, std::abs(u));
	ASSERT_GT(uScale, 0.01);
	for (std::size_t c = 0; c < a.fluidVelocity.size(); ++c) {
		EXPECT_NEAR(b.fluidVelocity[c], a.fluidVelocity[c], 1e-10 * uScale) << "cell " << c;
		EXPECT_NEAR(b.fluidVelocityVector[c][0], 0.0, 1e-10 * uScale);
		EXPECT_NEAR(b.fluidVelocityVector[c][1], 0.0, 1e-10 * uScale);
	}
	double fScale = 0;
	for (const Vector3d& f : level.forces()) fScale = std::max(fScale, f.norm());
	for (std::size_t p = 0; p < level.forces().size(); ++p)
		EXPECT_LT((pressure.forces()[p] - level.forces()[p]).norm(), 1e-9 * fScale) << "particle " << p;
}

TEST(PressureModel, ARandomGroupBalancesEveryLevelAndIsDraggedAlongTheFluidsVector)
{
	FluidModel m = randomModel(7, sfe::PressureFlow {});
	const sfe::LevelReport report = runStep(m);
	EXPECT_EQ(report.unbalancedLevels, 0);
	for (double r : m.levelResiduals()) EXPECT_LT(std::abs(r), 1e-9);
	const sfe::FluidField f = m.expandedField();
	double lateral = 0;
	for (std::size_t c = 0; c < f.fluidVelocity.size(); ++c) {
		ASSERT_EQ(f.fluidVelocity[c], f.fluidVelocityVector[c][2]);
		lateral = std::max(lateral, std::hypot(f.fluidVelocityVector[c][0], f.fluidVelocityVector[c][1]));
	}
	EXPECT_GT(lateral, 1e-3); // the random particles push the fluid sideways
	const sfe::GridGeometry& g = m.grid();
	for (std::size_t p = 0; p < m.particles.size(); ++p) {
		const Vector3d w = f.fluidVelocityVector[g.cellOf(m.particles.position[p])] - m.particles.velocity[p];
		const Vector3d F = m.forces()[p];
		// F = beta w with beta > 0: along the slip of the fluid's 3-vector.
		EXPECT_LT(F.cross(w).norm(), 1e-12 * F.norm() * w.norm()) << "particle " << p;
		EXPECT_GT(F.dot(w), 0.0);
	}
}

TEST(PressureModel, EachCellsPressureGradientBalancesItsDrag)
{
	FluidModel dragOnly = randomModel(11, sfe::PressureFlow {}), buoyant = randomModel(11, sfe::PressureFlow {});
	const Vector3d gravity(0, 0, -9.81);
	buoyant.pressureGradientGravity = gravity;
	runStep(dragOnly);
	runStep(buoyant);
	const sfe::FluidField f = buoyant.expandedField();
	const sfe::GridGeometry& g = buoyant.grid();
	std::vector<Vector3d> cellDrag(f.volumeFraction.size(), Vector3d::Zero());
	for (std::size_t p = 0; p < dragOnly.particles.size(); ++p) cellDrag[g.cellOf(dragOnly.particles.position[p])] += dragOnly.forces()[p];
	for (std::size_t p = 0; p < buoyant.particles.size(); ++p) {
		const std::int64_t c = g.cellOf(buoyant.particles.position[p]);
		const double fluidVolume = g.cellVolume() * (1.0 - f.volumeFraction[c]);
		const Vector3d gradient = 1000.0 * gravity - cellDrag[c] / fluidVolume;
		const Vector3d expected = dragOnly.forces()[p] - sphereVolume(buoyant.particles.radius[p]) * gradient;
		EXPECT_LT((buoyant.forces()[p] - expected).norm(), 1e-12 * expected.norm()) << "particle " << p;
	}
}

TEST(PressureModel, TheInflowMaskSetsWhatEveryLevelCarries)
{
	FluidModel m = randomModel(3, sfe::PressureFlow {}, 150);
	changeSettings(m, [&](sfe::ModelSettings& s) { s.flow.inflowVelocity = 0.2; });
	const sfe::GridGeometry& g = m.grid();
	std::vector<double> mask(std::size_t(g.cellsPerLevel()), 0.0);
	mask[0] = 1.0, mask[1] = 0.5; // one and a half cells of the lower face
	m.setInflowMask(mask);
	runStep(m);
	for (double r : m.levelResiduals()) EXPECT_LT(std::abs(r), 1e-9);
	const sfe::FluidField f = m.expandedField();
	EXPECT_EQ(f.inflowCells, 1.5);
	for (int k = 0; k < g.levelCount(); ++k) {
		double flux = 0;
		g.forEachCellOfLevel(k, [&](std::int64_t c) {
			flux += g.cellArea() * ((1 - f.volumeFraction[c]) * f.fluidVelocity[c] + f.volumeFraction[c] * f.particleVelocity[c][2]);
		});
		EXPECT_NEAR(flux, 0.2 * 1.5 * g.cellArea(), 1e-9 * 0.2 * g.cellArea()) << "level " << k;
	}
	mask.pop_back();
	m.setInflowMask(mask);
	m.locate();
	EXPECT_THROW(m.updateField(), std::invalid_argument);
}

TEST(PressureModel, RigidCellsThatDoNotConserveMassUnbalanceTheirLevels)
{
	// A column of closed cells (every cell holding a particle is closed): moving as one body they
	// conserve mass and every level carries the inflow; stacked at different speeds they do not,
	// and the report names the levels.
	for (const double spread : {0.0, 0.1}) {
		FluidModel m = makeModel(std::vector<double>(4, 0.04), sfe::PressureFlow {});
		changeSettings(m, [&](sfe::ModelSettings& s) {
			s.flow.volumeFractionThreshold = 0.01;
			s.flow.volumeFractionMax = 0.5;
		});
		const sfe::GridGeometry& g = m.grid();
		for (int k = 0; k < 4; ++k) {
			m.particles.position[k] = g.origin + Vector3d(0.5 * g.cellSize[0], 0.5 * g.cellSize[1], (k + 0.5) * g.cellSize[2]);
			m.particles.velocity[k] = Vector3d(0, 0, 0.05 + spread * k);
		}
		const sfe::LevelReport report = runStep(m);
		EXPECT_EQ(report.closedCells, 4);
		if (spread == 0) {
			EXPECT_EQ(report.unbalancedLevels, 0);
		} else {
			EXPECT_GT(report.unbalancedLevels, 0);
			EXPECT_GT(report.worstRelativeResidual, 1e-8);
			EXPECT_GE(report.firstUnbalancedLevel, 0);
		}
	}
}

// A level whose every cell is closed cannot be solved in either model: its cells move with their
// particles, so the field is their mean velocity there (a 3-vector in the pressure model), the
// cells the pressure model cuts off below it move with what fills them (nothing: 0), every value
// and force is finite, and the report counts the cells and levels.
TEST(PressureModel, ABlockedLevelMovesWithItsParticlesInBothModels)
{
	for (const std::string& what : sfe::flowModelNames()) {
		const FlowModel flowModel = sfe::makeFlowModel(what);
		const sfe::GridGeometry g = makeModel({0.05}, flowModel).grid();
		const int blocked = 2;
		std::vector<double> radii;
		std::vector<Vector3d> position, velocity;
		for (int i = 0; i < g.shape[0]; ++i)
			for (int j = 0; j < g.shape[1]; ++j)
				for (int twin = 0; twin < 2; ++twin) { // two particles a cell: the cell's velocity is their volume-weighted mean
					radii.push_back(0.03 + 0.01 * twin);
					position.push_back(g.origin + Vector3d((i + 0.25 + 0.5 * twin) * g.cellSize[0], (j + 0.5) * g.cellSize[1], (blocked + 0.5) * g.cellSize[2]));
					velocity.push_back(Vector3d(0.01 * i - 0.02 * twin, 0.03 * j, 0.02 + 0.05 * twin - 0.01 * i));
				}
		FluidModel m = makeModel(radii, flowModel);
		m.particles.position = position;
		m.particles.velocity = velocity;
		changeSettings(m, [&](sfe::ModelSettings& s) { s.flow.volumeFractionThreshold = 0.01; });
		const sfe::LevelReport report = runStep(m);
		EXPECT_EQ(report.closedCells, g.cellsPerLevel()) << what;
		EXPECT_GT(report.unbalancedLevels, 0) << what;
		const bool pressure = std::holds_alternative<sfe::PressureFlow>(flowModel);
		EXPECT_EQ(report.unsolvedLevels, pressure ? blocked + 1 : 1) << what; // the pressure model cuts off the levels below
		EXPECT_EQ(report.unsolvedCells, pressure ? blocked * g.cellsPerLevel() : 0) << what;
		EXPECT_EQ(m.fieldReport().unsolvedCells, report.unsolvedCells);
		const sfe::FluidField whole = m.expandedField();
		for (std::size_t c = 0; c < whole.fluidVelocity.size(); ++c) ASSERT_TRUE(std::isfinite(whole.fluidVelocity[c])) << what;
		for (const Vector3d& f : m.forces()) ASSERT_TRUE(f.allFinite()) << what;
		for (int i = 0; i < g.shape[0]; ++i)
			for (int j = 0; j < g.shape[1]; ++j) {
				Vector3d momentum = Vector3d::Zero();
				double volume = 0;
				for (std::size_t p = 0; p < radii.size(); ++p)
					if (int((position[p][0] - g.origin[0]) / g.cellSize[0]) == i && int((position[p][1] - g.origin[1]) / g.cellSize[1]) == j)
						momentum += sphereVolume(radii[p]) * velocity[p], volume += sphereVolume(radii[p]);
				const Vector3d mean = momentum / volume;
				const std::int64_t c = g.index(i, j, blocked);
				EXPECT_NEAR(whole.fluidVelocity[c], mean[2], 1e-12 * mean.norm()) << what;
				if (pressure) {
					EXPECT_LE((m.field.fluidVelocityVector[c] - mean).norm(), 1e-12 * mean.norm()) << what;
					for (int k = 0; k < blocked; ++k) EXPECT_EQ(m.field.fluidVelocityVector[g.index(i, j, k)], Vector3d::Zero()) << what;
				}
			}
	}
}

// A mesh that fills a whole level of the pressure model's grid: its cells move with the mesh, the
// cells below it, cut off from the outlet, hold nothing and take 0, and the field stays finite.
TEST(PressureModel, AMeshThatFillsALevelGivesItsVelocity)
{
	const sfe::GridGeometry g = makeModel({0.05}, sfe::PressureFlow {}).grid();
	sfe::FluidField f;
	f.resize(g);
	const auto n = std::size_t(g.cellCount());
	f.meshFraction.assign(n, 0.0);
	f.meshVelocity.assign(n, 0.0);
	const int filled = 3;
	g.forEachCellOfLevel(filled, [&](std::int64_t c) { f.meshFraction[c] = 1.0, f.meshVelocity[c] = 0.2; });
	sfe::FlowParameters flow;
	flow.inflowVelocity = 0.05;
	sfe::PressureFlowSolver solver;
	const sfe::PressureFieldReport report = sfe::solvePressureField(g, flow, {}, f, solver);
	for (const Vector3d& u : f.fluidVelocityVector) ASSERT_TRUE(u.allFinite());
	EXPECT_EQ(report.levels.unsolvedLevels, filled + 1);
	EXPECT_EQ(report.levels.unsolvedCells, (filled + 1) * g.cellsPerLevel());
	EXPECT_GT(report.levels.unbalancedLevels, 0); // the inflow meets a wall that moves
	for (int k = 0; k <= filled; ++k)
		g.forEachCellOfLevel(k, [&](std::int64_t c) {
			EXPECT_EQ(f.fluidVelocityVector[c], k == filled ? Vector3d(0, 0, 0.2) : Vector3d::Zero()) << "level " << k;
		});
}

// A mesh that covers a level but for round-off (sigma = 1 - 1e-15) leaves its cells no fluid, as
// one that fills it does: they move with the mesh, and no cell passes a flux through the round-off.
TEST(PressureModel, AMeshCoveringALevelToRoundOffLeavesItNoFluid)
{
	const sfe::GridGeometry g = makeModel({0.05}, sfe::PressureFlow {}).grid();
	sfe::FluidField f;
	f.resize(g);
	const auto n = std::size_t(g.cellCount());
	f.meshFraction.assign(n, 0.0);
	f.meshVelocity.assign(n, 0.0);
	const int filled = 3;
	const double W = -0.01;
	g.forEachCellOfLevel(filled, [&](std::int64_t c) { f.meshFraction[c] = 1 - 1e-15, f.meshVelocity[c] = W; });
	sfe::FlowParameters flow;
	sfe::PressureFlowSolver solver;
	const sfe::PressureFieldReport report = sfe::solvePressureField(g, flow, {}, f, solver);
	for (const Vector3d& u : f.fluidVelocityVector) {
		ASSERT_TRUE(u.allFinite());
		EXPECT_LE(u.norm(), std::abs(W) * (1 + 1e-12));
	}
	EXPECT_GE(report.levels.unsolvedLevels, 1);
	EXPECT_GT(report.levels.unbalancedLevels, 0); // the walls above and below the moving level stand still
	g.forEachCellOfLevel(filled, [&](std::int64_t c) { EXPECT_LE((f.fluidVelocityVector[c] - Vector3d(0, 0, W)).norm(), 1e-15); });
}

} // namespace
