// The three-dimensional flow model (PressureFlowSolver): the level model's field where the fields
// vary only along the flow direction, on all three axes; every open cell's mixture balance to
// round-off of the flux scale on random fields (face fluxes summed here); closed cells and a partial
// inflow face; and Maxwell's cylinder, whose interior gradient is 2 / (1 + kappa) of the far field.
#include "flow/LevelFlowSolver.hpp"
#include "flow/PressureFlowSolver.hpp"

#include "TestGrid.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace {

using Eigen::Vector3d;
using sfe::GridGeometry;
using sfe::PressureCells;
using sfe::PressureFlowSolver;


std::array<int, 3> ijkOf(const GridGeometry& g, std::int64_t c)
{
	return {{int(c / (std::int64_t(g.shape[1]) * g.shape[2])), int(c / g.shape[2] % g.shape[1]), int(c % g.shape[2])}};
}

PressureCells emptyCells(const GridGeometry& g)
{
	const auto n = std::size_t(g.cellCount());
	PressureCells cells;
	cells.fluidFraction.assign(n, 1.0);
	cells.resistance.assign(n, 1.0);
	cells.closed.assign(n, 0);
	cells.particleVelocity.assign(n, Vector3d::Zero());
	cells.sourceFlux.assign(n, Vector3d::Zero());
	return cells;
}

// lambda, vbar (along the axis) and resistance from the level alone, as the level model's field holds them.
void setCell(PressureCells& cells, std::int64_t c, double lambda, const Vector3d& vbar, double ratio)
{
	cells.fluidFraction[c] = 1.0 - lambda;
	cells.resistance[c] = 1.0 + lambda * ratio;
	cells.particleVelocity[c] = vbar;
	cells.sourceFlux[c] = lambda * vbar;
}

// Net outward mixture flux of cell c times the face areas, and the sum of the magnitudes.
std::pair<double, double> cellBalance(const GridGeometry& g, const std::vector<double>& flux, std::int64_t c)
{
	double net = 0, scale = 0;
	for (int a = 0; a < 3; ++a)
		for (int side = 0; side < 2; ++side) {
			const double area = g.cellVolume() / g.cellSize[a], f = flux[std::size_t(6 * c + 2 * a + side)];
			net += area * f;
			scale += area * std::abs(f);
		}
	return {net, scale};
}

// ---- the limit case: the level model ----------------------------------------------------------

TEST(PressureFlow, LaterallyUniformFieldsAreTheLevelModelsOnEveryAxis)
{
	for (int axis = 0; axis < 3; ++axis) {
		std::array<int, 3> shape {{4, 5, 3}};
		shape[axis] = 24;
		const GridGeometry g = makeTestGrid(shape, Vector3d(0.03, 0.05, 0.04), axis);
		std::mt19937 rng(10 + axis);
		std::uniform_real_distribution<double> lambda(0.0, 0.55), v(-0.2, 0.2);
		std::vector<double> levelLambda(shape[axis]), levelV(shape[axis]);
		for (int k = 0; k < shape[axis]; ++k) levelLambda[k] = lambda(rng), levelV[k] = v(rng);
		const double U = 0.013, ratio = 10;
		PressureCells cells = emptyCells(g);
		sfe::FluidField f;
		f.resize(g);
		for (std::int64_t c = 0; c < g.cellCount(); ++c) {
			const int k = ijkOf(g, c)[axis];
			Vector3d vbar = Vector3d::Zero();
			vbar[axis] = levelV[k];
			setCell(cells, c, levelLambda[k], vbar, ratio);
			f.volumeFraction[c] = levelLambda[k];
			f.particleVelocity[c] = vbar;
		}
		sfe::FlowParameters flow;
		flow.resistanceRatio = ratio;
		flow.inflowVelocity = U;
		sfe::solveLevels(g, flow, f);
		PressureFlowSolver solver;
		std::vector<Vector3d> u;
		const auto report = solver.solve(g, U, cells, u);
		ASSERT_TRUE(report.converged) << report.relativeResidual;
		EXPECT_EQ(report.unknowns, g.cellCount());
		double scale = 0; // the field's velocity scale
		for (std::int64_t c = 0; c < g.cellCount(); ++c) scale = std::max(scale, std::abs(f.fluidVelocity[c]));
		double worst = 0;
		for (std::int64_t c = 0; c < g.cellCount(); ++c) {
			for (int a = 0; a < 3; ++a)
				if (a != axis) worst = std::max(worst, std::abs(u[c][a]) / scale);
			worst = std::max(worst, std::abs(u[c][axis] - f.fluidVelocity[c]) / scale);
		}
		EXPECT_LT(worst, 1e-10) << "axis " << axis;
	}
}

// ---- the mass balance of every cell -------------------------------------------------------------

TEST(PressureFlow, RandomFieldsBalanceEveryOpenCell)
{
	const GridGeometry g = makeTestGrid({{7, 6, 9}}, Vector3d(0.02, 0.03, 0.025), 2);
	std::mt19937 rng(3);
	std::uniform_real_distribution<double> lambda(0.0, 0.6), v(-0.3, 0.3), u01(0, 1);
	PressureCells cells = emptyCells(g);
	for (std::int64_t c = 0; c < g.cellCount(); ++c) {
		if (u01(rng) < 0.2) continue;
		setCell(cells, c, lambda(rng), Vector3d(v(rng), v(rng), v(rng)), 10);
		cells.sourceFlux[c][2] += 0.05 * v(rng); // a mesh's share along d
	}
	PressureFlowSolver solver;
	std::vector<Vector3d> u;
	const double U = 0.02;
	const auto report = solver.solve(g, U, cells, u);
	ASSERT_TRUE(report.converged);
	EXPECT_GT(report.iterations, 0);
	const auto flux = sfe::faceFluxes(g, U, cells, solver.potential(), solver.solvedCells());
	double scale = 0; // the flux scale: the largest sum of a cell's flux magnitudes
	for (std::int64_t c = 0; c < g.cellCount(); ++c) scale = std::max(scale, cellBalance(g, flux, c).second);
	for (std::int64_t c = 0; c < g.cellCount(); ++c) EXPECT_LE(std::abs(cellBalance(g, flux, c).first), 1e-10 * scale) << c;
	// Whole levels: the mixture's flux through each cross-section between levels is the inflow.
	const double A = g.cellSize[0] * g.cellSize[1];
	for (int k = 0; k + 1 < g.shape[2]; ++k) {
		double through = 0;
		for (int i = 0; i < g.shape[0]; ++i)
			for (int j = 0; j < g.shape[1]; ++j) through += A * flux[std::size_t(6 * g.index(i, j, k) + 5)];
		EXPECT_NEAR(through, U * A * g.cellsPerLevel(), 1e-10 * U * A * g.cellsPerLevel()) << k;
	}
	// A warm start from the converged potential needs (almost) no iteration.
	const auto again = solver.solve(g, U, cells, u);
	EXPECT_LE(again.iterations, 1);
}

TEST(PressureFlow, AKeptFactorAndAWarmStartGiveTheFreshSolvesField)
{
	// A sequence of fields, as the updates of a run bring them: the particles speed up together and
	// move, and a few cells close and open again (the unknowns change, so the factor is rebuilt). A
	// solver that keeps its factor and starts from its last solutions gives, at every update, the
	// field of a fresh solver, to the tolerance; so does a copy of it.
	// With each linear solver, against a fresh incomplete Cholesky solve; the geometric multigrid on
	// a grid above its coarsest, so that it keeps a hierarchy of two grids.
	for (const auto method : {sfe::PressureLinearSolver::incompleteCholesky, sfe::PressureLinearSolver::gamg, sfe::PressureLinearSolver::boomerAMG,
	                          sfe::PressureLinearSolver::geometric}) {
		const bool geometric = method == sfe::PressureLinearSolver::geometric;
		const GridGeometry g = makeTestGrid(geometric ? std::array<int, 3> {{16, 10, 16}} : std::array<int, 3> {{8, 5, 10}}, Vector3d(0.02, 0.03, 0.025), 2);
		std::mt19937 rng(5);
		std::uniform_real_distribution<double> lambda(0.0, 0.5), v(-0.3, 0.3);
		PressureCells cells = emptyCells(g);
		std::vector<double> base(std::size_t(g.cellCount()));
		for (double& l : base) l = lambda(rng);
		PressureFlowSolver kept;
		kept.method = method;
		double iterations = 0;
		for (int update = 0; update < 12; ++update) {
			for (std::int64_t c = 0; c < g.cellCount(); ++c) {
				const double l = base[c] * (1 + 0.02 * std::sin(0.7 * update + c));
				setCell(cells, c, l, Vector3d(v(rng) * 0.1, v(rng) * 0.1, -0.05 * update + 0.01 * v(rng)), 10);
				cells.closed[c] = update % 4 == 3 && c % 37 == 0;
			}
			std::vector<Vector3d> u, fresh;
			const auto report = kept.solve(g, 0.01, cells, u);
			PressureFlowSolver reference;
			reference.method = sfe::PressureLinearSolver::incompleteCholesky;
			reference.solve(g, 0.01, cells, fresh);
			ASSERT_TRUE(report.converged) << update;
			EXPECT_EQ(report.method, method);
			iterations += report.iterations;
			double scale = 0, worst = 0;
			for (std::int64_t c = 0; c < g.cellCount(); ++c) scale = std::max(scale, fresh[c].norm());
			for (std::int64_t c = 0; c < g.cellCount(); ++c) worst = std::max(worst, (u[c] - fresh[c]).norm());
			EXPECT_LT(worst, 1e-8 * scale) << "update " << update;
			if (update == 6) {
				PressureFlowSolver copy(kept);
				std::vector<Vector3d> fromCopy;
				copy.solve(g, 0.01, cells, fromCopy);
				for (std::int64_t c = 0; c < g.cellCount(); ++c) EXPECT_LT((fromCopy[c] - fresh[c]).norm(), 1e-8 * scale);
			}
		}
		EXPECT_GT(iterations, 0);
	}
}

// Multigrid's iterations hardly grow with the grid, the incomplete Cholesky factor's do; the
// automatic choice takes the factor on a small grid and geometric multigrid on a large one.
TEST(PressureFlow, MultigridIterationsHardlyGrowWithTheGrid)
{
	const auto iterations = [](int side, sfe::PressureLinearSolver method, sfe::PressureLinearSolver* used = nullptr) {
		const GridGeometry g = makeTestGrid({{side, side, side}}, Vector3d::Constant(0.01), 2);
		std::mt19937 rng(9);
		std::uniform_real_distribution<double> lambda(0.0, 0.5), v(-0.01, 0.01);
		PressureCells cells = emptyCells(g);
		for (std::int64_t c = 0; c < g.cellCount(); ++c) setCell(cells, c, lambda(rng), Vector3d(v(rng), v(rng), v(rng)), 10);
		PressureFlowSolver solver;
		solver.method = method;
		std::vector<Vector3d> u;
		const auto report = solver.solve(g, 0.01, cells, u);
		EXPECT_TRUE(report.converged);
		if (used) *used = report.method;
		return report.iterations;
	};
	const int gamgSmall = iterations(12, sfe::PressureLinearSolver::gamg), gamgLarge = iterations(48, sfe::PressureLinearSolver::gamg);
	const int icSmall = iterations(12, sfe::PressureLinearSolver::incompleteCholesky),
	          icLarge = iterations(48, sfe::PressureLinearSolver::incompleteCholesky);
	// 12^3 is below the geometric hierarchy's coarsest grid (solved directly): 16^3 has two levels.
	const int gmgSmall = iterations(16, sfe::PressureLinearSolver::geometric), gmgLarge = iterations(48, sfe::PressureLinearSolver::geometric);
	EXPECT_LE(gmgLarge, 2 * gmgSmall) << gmgSmall << " -> " << gmgLarge;
	EXPECT_LT(gmgLarge, icLarge);
	EXPECT_LE(gamgLarge, 2 * gamgSmall) << gamgSmall << " -> " << gamgLarge;
	EXPECT_GT(icLarge, 2 * icSmall) << icSmall << " -> " << icLarge;
	EXPECT_LT(gamgLarge, icLarge);
	sfe::PressureLinearSolver small, large;
	iterations(12, sfe::PressureLinearSolver::automatic, &small);
	iterations(16, sfe::PressureLinearSolver::automatic, &large); // 4 096 unknowns
	EXPECT_EQ(small, sfe::PressureLinearSolver::incompleteCholesky);
	EXPECT_EQ(large, sfe::PressureLinearSolver::geometric);
}

// The geometric multigrid's hierarchy parts a closed plug and wraps the periodic sides: its solve,
// over two grids at least, gives the incomplete Cholesky factor's field.
TEST(PressureFlow, GeometricMultigridGivesTheFactorsFieldWithAPlugAndPeriodicSides)
{
	GridGeometry g = makeTestGrid({{14, 12, 20}}, Vector3d(0.02, 0.025, 0.02), 2);
	g.periodic = {{true, true, false}};
	std::mt19937 rng(3);
	std::uniform_real_distribution<double> lambda(0.0, 0.5), v(-0.02, 0.02);
	PressureCells cells = emptyCells(g);
	for (std::int64_t c = 0; c < g.cellCount(); ++c) setCell(cells, c, lambda(rng), Vector3d(v(rng), v(rng), v(rng)), 10);
	for (int i = 3; i < 9; ++i) // a closed plug across part of levels 8 to 10
		for (int j = 0; j < 12; ++j)
			for (int k = 8; k < 11; ++k) cells.closed[std::size_t(g.index(i, j, k))] = 1;
	std::vector<Vector3d> u, reference;
	PressureFlowSolver gmg, ic;
	gmg.method = sfe::PressureLinearSolver::geometric;
	ic.method = sfe::PressureLinearSolver::incompleteCholesky;
	const auto report = gmg.solve(g, 0.01, cells, u);
	ic.solve(g, 0.01, cells, reference);
	ASSERT_TRUE(report.converged);
	EXPECT_EQ(report.method, sfe::PressureLinearSolver::geometric);
	EXPECT_EQ(report.unknowns, g.cellCount() - 6 * 12 * 3);
	EXPECT_LE(report.iterations, 20);
	double scale = 0, worst = 0;
	for (std::int64_t c = 0; c < g.cellCount(); ++c) scale = std::max(scale, reference[c].norm());
	for (std::int64_t c = 0; c < g.cellCount(); ++c) worst = std::max(worst, (u[c] - reference[c]).norm());
	EXPECT_LT(worst, 1e-8 * scale);
}

// With nothing to solve (every cell closed) the report still names the solver asked for.
TEST(PressureFlow, AReportWithoutUnknownsNamesTheSolverAskedFor)
{
	const GridGeometry g = makeTestGrid({{4, 4, 4}}, Vector3d::Constant(0.02), 2);
	PressureCells cells = emptyCells(g);
	for (std::int64_t c = 0; c < g.cellCount(); ++c) {
		setCell(cells, c, 0.7, Vector3d(0, 0, -0.01), 10);
		cells.closed[c] = 1;
	}
	for (const auto method : {sfe::PressureLinearSolver::geometric, sfe::PressureLinearSolver::gamg, sfe::PressureLinearSolver::incompleteCholesky}) {
		PressureFlowSolver solver;
		solver.method = method;
		std::vector<Vector3d> u;
		const auto report = solver.solve(g, 0.01, cells, u);
		EXPECT_EQ(report.unknowns, 0);
		EXPECT_EQ(report.iterations, 0);
		EXPECT_EQ(report.method, method);
	}
}

// ---- closed cells and a partial inflow ----------------------------------------------------------

TEST(PressureFlow, ClosedCellsMoveWithTheirParticlesAndConductNoFluid)
{
	const GridGeometry g = makeTestGrid({{6, 1, 12}}, Vector3d(0.02, 0.02, 0.02), 2);
	PressureCells cells = emptyCells(g);
	const Vector3d vbar(0.01, 0, -0.02);
	for (int i = 0; i < 3; ++i) // a plug over the left half of levels 5 and 6
		for (int k = 5; k < 7; ++k) {
			const std::int64_t c = g.index(i, 0, k);
			setCell(cells, c, 0.7, vbar, 10);
			cells.closed[c] = 1;
		}
	PressureFlowSolver solver;
	std::vector<Vector3d> u;
	const double U = 0.01;
	const auto report = solver.solve(g, U, cells, u);
	ASSERT_TRUE(report.converged);
	EXPECT_EQ(report.unknowns, g.cellCount() - 6);
	EXPECT_EQ(report.isolatedCells, 0);
	for (int i = 0; i < 3; ++i) EXPECT_EQ(u[g.index(i, 0, 5)], vbar);
	// The fluid goes round the plug: faster beside it than the inflow, and sideways below it.
	EXPECT_GT(u[g.index(4, 0, 5)][2], 1.3 * U);
	EXPECT_GT(u[g.index(2, 0, 3)][0], 0.0);
	const auto flux = sfe::faceFluxes(g, U, cells, solver.potential(), solver.solvedCells());
	double scale = 0;
	for (std::int64_t c = 0; c < g.cellCount(); ++c) scale = std::max(scale, cellBalance(g, flux, c).second);
	for (std::int64_t c = 0; c < g.cellCount(); ++c)
		if (solver.solvedCells()[c]) EXPECT_LE(std::abs(cellBalance(g, flux, c).first), 1e-10 * scale) << c;
}

TEST(PressureFlow, CellsCutOffFromTheOutletMoveWithTheirParticles)
{
	const GridGeometry g = makeTestGrid({{4, 1, 8}}, Vector3d(0.02, 0.02, 0.02), 2);
	PressureCells cells = emptyCells(g);
	for (int i = 0; i < 4; ++i) { // a closed layer across level 4
		setCell(cells, g.index(i, 0, 4), 0.8, Vector3d::Zero(), 10);
		cells.closed[g.index(i, 0, 4)] = 1;
	}
	PressureFlowSolver solver;
	std::vector<Vector3d> u;
	const auto report = solver.solve(g, 0.01, cells, u);
	EXPECT_EQ(report.isolatedCells, 16);
	EXPECT_EQ(report.unknowns, 12);
	EXPECT_EQ(u[g.index(1, 0, 1)], Vector3d::Zero());
}

TEST(PressureFlow, AJetThroughPartOfTheInflowFaceSpreads)
{
	const GridGeometry g = makeTestGrid({{9, 1, 30}}, Vector3d(0.01, 0.01, 0.01), 2);
	PressureCells cells = emptyCells(g);
	cells.inflowMask.assign(9, 0.0);
	cells.inflowMask[4] = 1.0; // the middle cell of the lowest level
	PressureFlowSolver solver;
	std::vector<Vector3d> u;
	const double U = 0.05;
	const auto report = solver.solve(g, U, cells, u);
	ASSERT_TRUE(report.converged);
	const auto flux = sfe::faceFluxes(g, U, cells, solver.potential(), solver.solvedCells());
	for (int k = 0; k + 1 < g.shape[2]; ++k) { // every cross-section carries the jet's flux, U times one cell
		double through = 0;
		for (int i = 0; i < 9; ++i) through += flux[std::size_t(6 * g.index(i, 0, k) + 5)];
		EXPECT_NEAR(through, U, 1e-10 * U) << k;
	}
	EXPECT_GT(u[g.index(4, 0, 0)][2], 3 * u[g.index(0, 0, 0)][2]); // strongest above the jet
	EXPECT_GT(u[g.index(5, 0, 1)][0], 0.0);                         // and spreading out
	EXPECT_LT(u[g.index(3, 0, 1)][0], 0.0);
	EXPECT_NEAR(u[g.index(0, 0, 29)][2], U / 9, 0.02 * U / 9); // uniform far above
}

TEST(PressureFlow, BadInputIsRefused)
{
	const GridGeometry g = makeTestGrid({{2, 2, 2}}, Vector3d(1, 1, 1), 2);
	PressureCells cells = emptyCells(g);
	cells.resistance.pop_back();
	PressureFlowSolver solver;
	std::vector<Vector3d> u;
	EXPECT_THROW(solver.solve(g, 0.1, cells, u), std::invalid_argument);
	cells = emptyCells(g);
	cells.inflowMask.assign(3, 1.0);
	EXPECT_THROW(solver.solve(g, 0.1, cells, u), std::invalid_argument);
}

// ---- Maxwell's cylinder -------------------------------------------------------------------------

// A cylinder of radius a along y, of conductance kappa times the matrix's, in a square of side 30 a
// with a uniform inflow: the gradient of phi inside, over that far away, against 2 / (1 + kappa).
// The walls and the outlet, 15 a from the axis, change it by about (a / 15 a)^2.
double maxwellError(double kappa, int cellsAcross)
{
	const double side = 30.0, a = 1.0, h = side / cellsAcross;
	const GridGeometry g = makeTestGrid({{cellsAcross, 1, cellsAcross}}, Vector3d(h, h, h), 2);
	PressureCells cells = emptyCells(g);
	const double cx = g.origin[0] + side / 2, cz = g.origin[2] + side / 2;
	auto inside = [&](std::int64_t c) {
		const auto ijk = ijkOf(g, c);
		const double x = g.origin[0] + (ijk[0] + 0.5) * h - cx, z = g.origin[2] + (ijk[2] + 0.5) * h - cz;
		return x * x + z * z < a * a;
	};
	for (std::int64_t c = 0; c < g.cellCount(); ++c)
		if (inside(c)) cells.resistance[c] = 1.0 / kappa;
	PressureFlowSolver solver;
	std::vector<Vector3d> u;
	const auto report = solver.solve(g, 1.0, cells, u);
	EXPECT_TRUE(report.converged);
	const auto& phi = solver.potential();
	// The mean gradient along z over the cells whose both z-neighbours lie inside the cylinder's inner half.
	double inner = 0;
	int count = 0;
	for (int i = 0; i < cellsAcross; ++i)
		for (int k = 1; k + 1 < cellsAcross; ++k) {
			const double x = g.origin[0] + (i + 0.5) * h - cx, z = g.origin[2] + (k + 0.5) * h - cz;
			if (x * x + z * z > 0.25 * a * a) continue;
			inner += (phi[g.index(i, 0, k + 1)] - phi[g.index(i, 0, k - 1)]) / (2 * h);
			++count;
		}
	const double far = -1.0; // grad phi = -U / (eps / R) of the matrix, with U = 1
	return std::abs(inner / count / far / (2.0 / (1.0 + kappa)) - 1.0);
}

TEST(PressureFlow, MaxwellsCylinderConverges)
{
	for (double kappa : {0.1, 10.0}) {
		std::vector<double> errors;
		for (int cells : {60, 120, 240}) errors.push_back(maxwellError(kappa, cells)); // a / h = 2, 4, 8
		const double order = std::log(errors[0] / errors.back()) / std::log(240.0 / 60.0);
		std::printf("Maxwell kappa %g: relative errors %.4f %.4f %.4f at a / h = 2, 4, 8; order %.2f\n", kappa, errors[0], errors[1], errors[2], order);
		EXPECT_LT(errors.back(), 0.03) << kappa;
		EXPECT_LT(errors[2], errors[1]) << kappa;
		EXPECT_LT(errors[1], errors[0]) << kappa;
	}
}

} // namespace
