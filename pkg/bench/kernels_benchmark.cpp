// Google Benchmark micro-benchmarks of the core kernels, per particle or per cell.
// Built by the normal build (target sfcore_benchmarks), run by hand:
//   ./build/sfcore_benchmarks --benchmark_counters_tabular=true
#include "grid/CellStatistics.hpp"
#include "grid/OverlapShares.hpp"
#include "drag/DragAssembly.hpp"
#include "step/FluidModel.hpp"
#include "flow/LevelFlowSolver.hpp"
#include "flow/PressureFlowSolver.hpp"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <random>

namespace {

struct Scene {
	sfe::GridGeometry grid;
	sfe::ParticleSet particles;
	sfe::FluidField field;
};

// n particles of 1 mm at 5% solid fraction in a 1 x 1 x 4 column, cells of 5 diameters (or cellSizeRelative).
Scene makeScene(std::int64_t n, double cellSizeRelative = 5)
{
	Scene s;
	const double d = 1e-3, side = std::cbrt(n * M_PI / 6 * d * d * d / 0.05 / 4);
	sfe::GridRequest r;
	r.lower = Eigen::Vector3d::Zero();
	r.upper = Eigen::Vector3d(side, side, 4 * side);
	r.maxDiameter = d;
	r.cellSizeRelative = cellSizeRelative;
	s.grid = sfe::sizeGrid(r).geometry;
	s.field.resize(s.grid);
	std::mt19937 rng(1);
	std::uniform_real_distribution<double> u(0, 1), v(-0.01, 0.01);
	s.particles.setMembers(std::vector<int>(n), std::vector<double>(n, d / 2));
	for (std::int64_t p = 0; p < n; ++p) {
		s.particles.position[p] = Eigen::Vector3d(u(rng) * side, u(rng) * side, u(rng) * 4 * side);
		s.particles.velocity[p] = Eigen::Vector3d(v(rng), v(rng), v(rng));
		s.particles.cell[p] = s.grid.cellOf(s.particles.position[p]);
	}
	return s;
}

// Args: particles, cellSizeRelative.
void binning(benchmark::State& state, sfe::BinningMethod method)
{
	Scene s = makeScene(state.range(0), double(state.range(1)));
	for (auto _ : state) sfe::binParticles(s.grid, s.particles, 0.9, s.field, method);
	state.counters["ns/particle"] = benchmark::Counter(double(state.iterations() * state.range(0)), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

// The part of overlap binning measured on the threads: each particle's cells and shares. Args as binning's.
void overlapShares(benchmark::State& state)
{
	Scene s = makeScene(state.range(0), double(state.range(1)));
	sfe::OverlapShares shares;
	for (auto _ : state) sfe::measureOverlapShares(s.grid, s.particles, shares);
	state.counters["ns/particle"] = benchmark::Counter(double(state.iterations() * state.range(0)), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

void levelSolve(benchmark::State& state)
{
	Scene s = makeScene(state.range(0));
	sfe::binParticles(s.grid, s.particles, 0.9, s.field);
	sfe::FlowParameters flow;
	for (auto _ : state) benchmark::DoNotOptimize(sfe::solveLevels(s.grid, flow, s.field));
	state.counters["ns/cell"] = benchmark::Counter(double(state.iterations() * s.grid.cellCount()), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

// The pressure model's solve on a cube of `cells` cells with random volume fractions (0 to 0.5) and
// particle velocities; warm: from the last phi of a slightly different field, and the factor or
// multigrid hierarchy kept; cold: from phi = 0, with them built.
void pressureSolve(benchmark::State& state, bool warm, sfe::PressureLinearSolver method)
{
	const int side = int(std::lround(std::cbrt(double(state.range(0)))));
	sfe::GridGeometry g;
	g.shape = {{side, side, side}};
	g.cellSize = Eigen::Vector3d::Constant(0.01);
	const auto n = std::size_t(g.cellCount());
	sfe::PressureCells cells;
	cells.fluidFraction.resize(n);
	cells.resistance.resize(n);
	cells.closed.assign(n, 0);
	cells.particleVelocity.resize(n);
	cells.sourceFlux.resize(n);
	std::mt19937 rng(2);
	std::uniform_real_distribution<double> lambda(0.0, 0.5), v(-0.01, 0.01);
	auto fill = [&] {
		for (std::size_t c = 0; c < n; ++c) {
			const double l = lambda(rng);
			cells.fluidFraction[c] = 1 - l;
			cells.resistance[c] = 1 + 10 * l;
			cells.particleVelocity[c] = Eigen::Vector3d(v(rng), v(rng), v(rng));
			cells.sourceFlux[c] = l * cells.particleVelocity[c];
		}
	};
	fill();
	sfe::PressureFlowSolver solver;
	solver.method = method;
	std::vector<Eigen::Vector3d> u;
	solver.solve(g, 0.01, cells, u);
	double iterations = 0;
	for (auto _ : state) {
		state.PauseTiming();
		for (std::size_t c = 0; c < n; c += 7) cells.sourceFlux[c] *= 1.01; // the next update's field
		sfe::PressureFlowSolver cold;
		cold.method = method;
		state.ResumeTiming();
		iterations += (warm ? solver : cold).solve(g, 0.01, cells, u).iterations;
	}
	state.counters["cells"] = double(n);
	state.counters["iterations"] = iterations / double(state.iterations());
}

void drag(benchmark::State& state, const std::string& lawName)
{
	Scene s = makeScene(state.range(0));
	sfe::binParticles(s.grid, s.particles, 0.9, s.field);
	sfe::solveLevels(s.grid, sfe::FlowParameters {}, s.field);
	sfe::DragLaw law = sfe::makeDragLaw(lawName);
	for (const auto& [name, parameters] : sfe::lawParameters()) // what the law needs given (constCd's Cd)
		if (name == lawName)
			for (const sfe::ParameterDeclaration& p : parameters)
				if (p.defaultValue.unset() && !p.range.optional)
					sfe::setLawParameter(law, p.name, {{}, std::vector<double>(p.range.count, std::max(p.range.lower, 0.0) + 0.44)});
	sfe::DragSettings settings;
	settings.fluid = {1000, 1e-6};
	std::vector<Eigen::Vector3d> force;
	for (auto _ : state) benchmark::DoNotOptimize(sfe::assembleDrag(law, sfe::LevelFlow {}, settings, s.grid, s.field, s.particles, nullptr, force));
	state.counters["ns/particle"] = benchmark::Counter(double(state.iterations() * state.range(0)), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

// The scene's particles in a FluidModel with its grid built and its field updated once.
sfe::FluidModel makeModel(std::int64_t n)
{
	Scene s = makeScene(n);
	sfe::FluidModel m;
	sfe::ModelSettings settings;
	settings.grid.lower = Eigen::Vector3d::Zero();
	settings.grid.upper = s.grid.origin + Eigen::Vector3d(s.grid.shape[0], s.grid.shape[1], s.grid.shape[2]).cwiseProduct(s.grid.cellSize);
	settings.drag.fluid = {1000, 1e-6};
	m.apply(settings);
	m.setMembers(std::vector<int>(n), std::vector<double>(n, 0.5e-3));
	m.buildGrid();
	m.particles.position = s.particles.position;
	m.particles.velocity = s.particles.velocity;
	m.locate();
	m.updateField();
	return m;
}

// Placing each particle in its cell (FluidModel::locate, all threads).
void locate(benchmark::State& state)
{
	sfe::FluidModel m = makeModel(state.range(0));
	for (auto _ : state) benchmark::DoNotOptimize(m.locate());
	state.counters["ns/particle"] = benchmark::Counter(double(state.iterations() * state.range(0)), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

// What the native step does between field updates once the state is read: placement and the
// SchillerNaumann forces, part by part on one thread (the bridge's parts run on every thread).
void betweenUpdates(benchmark::State& state)
{
	sfe::FluidModel m = makeModel(state.range(0));
	const auto n = std::int64_t(m.particles.size());
	m.beginForces();
	for (auto _ : state) {
		sfe::LocateReport located;
		sfe::DragReport drag;
		for (std::int64_t first = 0; first < n; first += 512) {
			const std::int64_t last = std::min(n, first + 512);
			m.locateRange(first, last, located);
			m.computeForcesOf(first, last, drag);
		}
		benchmark::DoNotOptimize(drag);
	}
	state.counters["ns/particle"] = benchmark::Counter(double(state.iterations() * state.range(0)), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

} // namespace

BENCHMARK(locate)->Arg(100000);
BENCHMARK(betweenUpdates)->Arg(10000)->Arg(100000);
BENCHMARK_CAPTURE(binning, centroid, sfe::BinningMethod::centroid)->Args({10000, 5})->Args({100000, 5})->Args({30000, 3})->Args({30000, 2});
BENCHMARK_CAPTURE(binning, overlap, sfe::BinningMethod::overlap)->Args({10000, 5})->Args({30000, 5})->Args({30000, 3})->Args({30000, 2});
BENCHMARK(overlapShares)->Args({30000, 5})->Args({30000, 3})->Args({30000, 2});
BENCHMARK(levelSolve)->Arg(10000)->Arg(100000);
BENCHMARK_CAPTURE(pressureSolve, warmIC, true, sfe::PressureLinearSolver::incompleteCholesky)->Arg(10000)->Arg(100000)->Arg(1000000)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(pressureSolve, coldIC, false, sfe::PressureLinearSolver::incompleteCholesky)->Arg(10000)->Arg(100000)->Arg(1000000)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(pressureSolve, warmGAMG, true, sfe::PressureLinearSolver::gamg)->Arg(10000)->Arg(100000)->Arg(1000000)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(pressureSolve, coldGAMG, false, sfe::PressureLinearSolver::gamg)->Arg(10000)->Arg(100000)->Arg(1000000)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(pressureSolve, warmGMG, true, sfe::PressureLinearSolver::geometric)->Arg(10000)->Arg(100000)->Arg(1000000)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(pressureSolve, coldGMG, false, sfe::PressureLinearSolver::geometric)->Arg(10000)->Arg(100000)->Arg(1000000)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(pressureSolve, warmBoomerAMG, true, sfe::PressureLinearSolver::boomerAMG)->Arg(10000)->Arg(100000)->Arg(1000000)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(pressureSolve, coldBoomerAMG, false, sfe::PressureLinearSolver::boomerAMG)->Arg(10000)->Arg(100000)->Arg(1000000)->Unit(benchmark::kMillisecond);
// One drag benchmark for each registered law.
const bool dragBenchmarksRegistered = [] {
	for (const std::string& law : sfe::dragLawNames()) benchmark::RegisterBenchmark(("drag/" + law).c_str(), drag, law)->Arg(100000);
	return true;
}();
BENCHMARK_MAIN();
