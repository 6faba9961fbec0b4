// The distributed field update (HaloLayout): ranks as threads of this process, each with the
// particles of its own slab, exchange the halo and sum the level totals through a FieldReducer
// on shared memory. Against one serial model holding every particle: the same fields on each
// rank's owned cells, the same forces on each particle, the same pressure gradient, balanced
// levels, one owner per cell, and a halo smaller than the stored block.
#include "step/FluidModel.hpp"
#include "ChangeSettings.hpp"

#include <climits>
#include <gtest/gtest.h>

#include <condition_variable>
#include <mutex>
#include <random>
#include <thread>

namespace {

using Eigen::Vector3d;
using sfe::FluidModel;

// The collectives of `size` ranks run as threads: each deposits its data, all meet at a barrier,
// each reads what it needs, and all meet again before the slots are reused.
class SharedMemoryRanks {
public:
	explicit SharedMemoryRanks(int size) : size(size), slots(size), mail(size, std::vector<std::vector<double>>(size)) { }
	const int size;
	std::vector<std::vector<double>> slots;
	std::vector<std::vector<std::vector<double>>> mail; // [from][to]
	int collectives {0};
	void barrier()
	{
		std::unique_lock<std::mutex> lock(mutex);
		const int generation = passed;
		if (++arrived == size) {
			arrived = 0;
			++passed;
			cv.notify_all();
		} else
			cv.wait(lock, [&] { return passed != generation; });
	}

private:
	std::mutex mutex;
	std::condition_variable cv;
	int arrived {0}, passed {0};
};

class ThreadReducer : public sfe::FieldReducer {
public:
	ThreadReducer(SharedMemoryRanks& ranks, int rank) : ranks(ranks), me(rank) { }
	void sum(double* v, std::size_t n) const override
	{
		combine(v, n, [](double a, double b) { return a + b; });
	}
	void max(double* v, std::size_t n) const override
	{
		combine(v, n, [](double a, double b) { return std::max(a, b); });
	}
	int rank() const override { return me; }
	int size() const override { return ranks.size; }
	std::vector<double> allgather(const double* v, std::size_t n) const override
	{
		ranks.slots[me].assign(v, v + n);
		ranks.barrier();
		std::vector<double> all;
		for (const auto& s : ranks.slots) all.insert(all.end(), s.begin(), s.end());
		ranks.barrier();
		return all;
	}
	void exchange(const std::vector<std::vector<double>>& send, std::vector<std::vector<double>>& receive) const override
	{
		for (int r = 0; r < ranks.size; ++r) ranks.mail[me][r] = send[r];
		ranks.barrier();
		for (int r = 0; r < ranks.size; ++r) {
			EXPECT_EQ(ranks.mail[r][me].size(), receive[r].size()) << "the overlap is the same seen from both sides";
			receive[r] = ranks.mail[r][me];
		}
		for (int r = 0; r < ranks.size; ++r) sent += send[r].size();
		ranks.barrier();
	}
	mutable std::size_t sent {0};

private:
	SharedMemoryRanks& ranks;
	int me;
	template <class Op> void combine(double* v, std::size_t n, Op op) const
	{
		ranks.slots[me].assign(v, v + n);
		ranks.barrier();
		for (std::size_t i = 0; i < n; ++i) {
			double x = ranks.slots[0][i];
			for (int r = 1; r < ranks.size; ++r) x = op(x, ranks.slots[r][i]);
			v[i] = x;
		}
		ranks.barrier();
	}
};

struct Options {
	const char* law {"DiFelice"};
	sfe::BinningMethod binning {sfe::BinningMethod::centroid};
	bool implicit {false};
	int ghostBins {2};
	bool closedMesh {false}; // a closed box on rank 0 across both slabs, volumeCorrection on every rank
	double lift {0};         // raises the column: the lowest levels lie in no rank's block, the master's one cell too
	bool continuous {false}; // fieldInterpolation trilinear and the finer void fraction, exchanged on its own halo
};

// The closed box [lo, hi] as a triangle soup, outward normals, moving up at 0.05 m/s.
sfe::SourceMesh box(const Vector3d& lo, const Vector3d& hi)
{
	const auto v = [&](int i, int j, int k) { return Vector3d(i ? hi[0] : lo[0], j ? hi[1] : lo[1], k ? hi[2] : lo[2]); };
	const int faces[12][3][3] = {{{0, 0, 0}, {0, 0, 1}, {0, 1, 1}}, {{0, 0, 0}, {0, 1, 1}, {0, 1, 0}}, {{1, 0, 0}, {1, 1, 0}, {1, 1, 1}},
	                             {{1, 0, 0}, {1, 1, 1}, {1, 0, 1}}, {{0, 0, 0}, {1, 0, 0}, {1, 0, 1}}, {{0, 0, 0}, {1, 0, 1}, {0, 0, 1}},
	                             {{0, 1, 0}, {0, 1, 1}, {1, 1, 1}}, {{0, 1, 0}, {1, 1, 1}, {1, 1, 0}}, {{0, 0, 0}, {0, 1, 0}, {1, 1, 0}},
	                             {{0, 0, 0}, {1, 1, 0}, {1, 0, 0}}, {{0, 0, 1}, {1, 0, 1}, {1, 1, 1}}, {{0, 0, 1}, {1, 1, 1}, {0, 1, 1}}};
	sfe::SourceMesh m;
	for (const auto& f : faces)
		for (const auto& c : f) m.vertices.push_back(v(c[0], c[1], c[2]));
	m.velocity.assign(12, 0.05);
	return m;
}

// The box of Options::closedMesh: over the top of the column, in cells that hold its highest spheres.
sfe::SourceMesh topBox() { return box(Vector3d(0.2, 0.1, 1.22), Vector3d(0.8, 0.4, 1.9)); }

struct Particles {
	std::vector<int> ids;
	std::vector<double> radius, mass;
	std::vector<Vector3d> position, velocity;
};

// A column 1 x 0.5 x 2 (axis z) with 600 spheres of D <= 0.1, closer packed at the bottom.
Particles column(unsigned seed)
{
	Particles s;
	std::mt19937 rng(seed);
	std::uniform_real_distribution<double> r(0.015, 0.05), u(0, 1), v(-0.1, 0.1);
	for (int p = 0; p < 600; ++p) {
		s.ids.push_back(p);
		s.radius.push_back(p == 0 ? 0.05 : r(rng));
		s.mass.push_back(2500 * sfe::ParticleSet::volumeOf(s.radius.back()));
		s.position.emplace_back(0.05 + 0.9 * u(rng), 0.05 + 0.4 * u(rng), 1.6 * u(rng) * u(rng) + 0.05);
		s.velocity.emplace_back(v(rng), v(rng), v(rng) - 0.05);
	}
	return s;
}

void configure(FluidModel& m, const Options& o)
{
	changeSettings(m, [&](sfe::ModelSettings& s) {
		s.grid.lower = Vector3d::Zero();
		s.grid.upper = Vector3d(1, 0.5, 2);
		s.grid.cellSizeRelative = 1;
		s.referenceDiameter = 0.1; // every rank sizes the same grid (the engine reduces D with a max)
		s.law = sfe::makeDragLaw(o.law);
		s.binning = o.binning;
		s.drag.fluid = {1000, 1e-6};
		s.drag.implicit = o.implicit;
		if (o.continuous) {
			s.drag.interpolation = sfe::FieldInterpolation::trilinear;
			s.voidFractionRefinement = 2;
		}
	});
	m.setTimeStep(1e-3);
	m.setDragGravity(Vector3d(0, 0, -9.81));
	changeSettings(m, [&](sfe::ModelSettings& s) {
		s.flow.inflowVelocity = 0.02;
		s.flow.volumeFractionThreshold = 0.4; // some closed cells at the bottom
	});
	m.pressureGradientGravity = Vector3d(0, 0, -9.81);
	changeSettings(m, [&](sfe::ModelSettings& s) {
		s.ghostBins = o.ghostBins;
		s.volumeCorrection = o.closedMesh;
	});
}

void load(FluidModel& m, const Particles& s, const std::vector<std::size_t>& members)
{
	std::vector<int> ids;
	std::vector<double> radius, mass;
	for (std::size_t p : members) ids.push_back(s.ids[p]), radius.push_back(s.radius[p]), mass.push_back(s.mass[p]);
	m.setMembers(ids, radius, mass);
	for (std::size_t k = 0; k < members.size(); ++k) {
		m.particles.position[k] = s.position[members[k]];
		m.particles.velocity[k] = s.velocity[members[k]];
	}
}

double relDiff(double a, double b, double scale) { return std::abs(a - b) / std::max(scale, 1e-300); }

void expectDistributedMatchesSerial(const Options& o, unsigned seed, int workers)
{
	Particles s = column(seed);
	for (Vector3d& x : s.position) x[2] += o.lift;
	std::vector<std::size_t> all(s.ids.size());
	for (std::size_t p = 0; p < all.size(); ++p) all[p] = p;
	FluidModel serial;
	configure(serial, o);
	load(serial, s, all);
	if (o.closedMesh) serial.sourceMesh = topBox();
	serial.buildGrid();
	serial.locate();
	serial.updateField();
	serial.computeForces();
	const sfe::FluidField reference = serial.expandedField();

	// Rank 0 holds no particle (as mpy's master); the workers hold slabs along x.
	const int size = workers + 1;
	SharedMemoryRanks ranks(size);
	std::vector<FluidModel> models(size);
	std::vector<std::vector<std::size_t>> members(size);
	for (std::size_t p = 0; p < all.size(); ++p) members[1 + std::min(workers - 1, int(s.position[p][0] * workers))].push_back(p);
	std::vector<std::vector<double>> residuals(size);
	std::vector<std::size_t> haloSent(size);
	std::vector<std::thread> threads;
	for (int r = 0; r < size; ++r)
		threads.emplace_back([&, r] {
			ThreadReducer reducer(ranks, r);
			FluidModel& m = models[r];
			configure(m, o);
			load(m, s, members[r]);
			if (o.closedMesh && r == 0) m.sourceMesh = topBox(); // the master measures the mesh
			m.buildGrid();
			m.locate();
			const sfe::ReducerScope distributed(m, &reducer);
			m.updateField();
			m.computeForces();
			residuals[r] = m.levelResiduals();
			haloSent[r] = reducer.sent;
		});
	for (auto& t : threads) t.join();

	const std::string what = std::string(o.law) + (o.binning == sfe::BinningMethod::overlap ? " overlap" : "") + (o.implicit ? " implicit" : "")
	                         + (o.closedMesh ? " closed mesh" : "") + (o.lift > 0 ? " lifted" : "") + (o.continuous ? " continuous" : "") + " ghostBins " + std::to_string(o.ghostBins) + " workers "
	                         + std::to_string(workers);
	if (o.closedMesh) { // the interior leaves cells that hold spheres, including some the workers do not own
		ASSERT_TRUE(serial.meshReport().closed) << what;
		int cut = 0;
		for (std::size_t c = 0; c < reference.effectiveVolume.size(); ++c)
			cut += reference.particleVolume[c] > 0 && reference.effectiveVolume[c] < serial.grid().cellVolume() * (1 - 1e-9);
		EXPECT_GT(cut, 5) << what;
	}
	// Fields on the owned cells; every cell has one owner.
	std::vector<int> owners(reference.volumeFraction.size(), 0);
	double worst = 0, uScale = 0;
	for (double u : reference.fluidVelocity) uScale = std::max(uScale, std::abs(u));
	for (int r = 0; r < size; ++r) {
		const sfe::FluidField f = models[r].expandedField();
		const auto owned = models[r].ownedCells();
		for (std::size_t c = 0; c < owned.size(); ++c) {
			if (!owned[c]) continue;
			++owners[c];
			worst = std::max(worst, std::abs(f.volumeFraction[c] - reference.volumeFraction[c]));
			worst = std::max(worst, relDiff(f.fluidVelocity[c], reference.fluidVelocity[c], uScale));
			worst = std::max(worst, (f.particleVelocity[c] - reference.particleVelocity[c]).norm());
			worst = std::max(worst, relDiff(f.effectiveVolume[c], reference.effectiveVolume[c], serial.grid().cellVolume()));
			EXPECT_EQ(f.closed[c], reference.closed[c]) << what << " cell " << c;
		}
		for (double x : residuals[r]) EXPECT_LT(std::abs(x), 1e-12) << what << " rank " << r;
	}
	EXPECT_LT(worst, 1e-12) << what;
	for (int n : owners) ASSERT_EQ(n, 1) << what;
	// Forces, particle by particle, and the pressure gradient of every level on every rank.
	double fScale = 0;
	for (const Vector3d& f : serial.forces()) fScale = std::max(fScale, f.norm());
	ASSERT_GT(fScale, 0) << what;
	double worstForce = 0;
	for (int r = 1; r < size; ++r)
		for (std::size_t k = 0; k < members[r].size(); ++k)
			worstForce = std::max(worstForce, (models[r].forces()[k] - serial.forces()[members[r][k]]).norm() / fScale);
	EXPECT_LT(worstForce, 1e-12) << what;
	for (int r = 0; r < size; ++r) {
		ASSERT_EQ(models[r].pressureGradient().size(), serial.pressureGradient().size());
		for (std::size_t k = 0; k < serial.pressureGradient().size(); ++k)
			EXPECT_LT(relDiff(models[r].pressureGradient()[k], serial.pressureGradient()[k], std::abs(serial.pressureGradient()[k])), 1e-12)
			        << what << " rank " << r << " level " << k;
	}
	// The halo: the workers send only their overlaps, the master nothing. With two workers in slabs
	// 5 cells wide and 2 ghost layers, the overlap is at most x = 3..6 of the 10 x 5 x 20 cells (less
	// where the two blocks' levels differ): 4 doubles for each of its cells.
	// With the closed mesh the master also sends its sigma (1 double a cell) where its block meets a worker's.
	const sfe::CellBlock& stored = models[1].field.block;
	EXPECT_EQ(haloSent[0] > 0, o.closedMesh) << what;
	EXPECT_EQ(haloSent[0], models[0].haloValues()) << what;
	for (int r = 1; r < size; ++r) {
		EXPECT_GT(haloSent[r], 0u) << what;
		EXPECT_EQ(haloSent[r], models[r].haloValues()) << what;
		if (workers == 2 && o.ghostBins == 2 && !o.closedMesh && !o.continuous) {
			const int levels = stored.hi[2] - stored.lo[2] + 1, rows = stored.hi[1] - stored.lo[1] + 1;
			EXPECT_LE(haloSent[r], std::size_t(4 * 4 * rows * levels)) << what;
			EXPECT_GT(haloSent[r], std::size_t(4 * 4 * rows * levels) / 2) << what;
			EXPECT_LT(haloSent[r], std::size_t(4 * stored.grid.cellCount())) << what;
		}
	}
	// Each worker stores its own block only: the cells of its spheres padded by ghostBins, not the
	// union of the blocks; the master, without a mesh, one cell.
	for (int r = 1; r < size; ++r) {
		std::array<int, 3> lo {{INT_MAX, INT_MAX, INT_MAX}}, hi {{-1, -1, -1}}, ijk;
		for (std::size_t p : members[r]) {
			ASSERT_TRUE(serial.grid().indicesOf(s.position[p], ijk));
			for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], ijk[a]), hi[a] = std::max(hi[a], ijk[a]);
		}
		for (int a = 0; a < 3; ++a)
			lo[a] = std::max(0, lo[a] - o.ghostBins), hi[a] = std::min(serial.grid().shape[a] - 1, hi[a] + o.ghostBins);
		EXPECT_EQ(models[r].field.block.lo, lo) << what << " rank " << r;
		EXPECT_EQ(models[r].field.block.hi, hi) << what << " rank " << r;
	}
	if (!o.closedMesh) EXPECT_EQ(models[0].field.block.grid.cellCount(), 1) << what;
	// A sphere of worker 1 that crosses into the far slab before the next update is counted as off
	// its rank's own block (the warning of the engine); the others stay on it.
	for (int r = 0; r < size; ++r) EXPECT_EQ(models[r].particlesOffOwnBlock(), 0) << what << " rank " << r;
	models[1].particles.position[0][0] = 0.97;
	models[1].locate();
	EXPECT_EQ(models[1].particlesOffOwnBlock(), 1) << what;
	EXPECT_EQ(serial.particlesOffOwnBlock(), 0) << what;
}

TEST(HaloExchange, DistributedFieldUpdateMatchesSerial)
{
	std::vector<Options> cases;
	for (const char* law : {"DiFelice", "SchillerNaumann"}) {
		Options o;
		o.law = law;
		cases.push_back(o);
	}
	Options overlap;
	overlap.binning = sfe::BinningMethod::overlap;
	cases.push_back(overlap);
	Options implicit;
	implicit.implicit = true;
	cases.push_back(implicit);
	Options wide;
	wide.ghostBins = 4;
	cases.push_back(wide);
	Options mesh;
	mesh.closedMesh = true;
	cases.push_back(mesh);
	Options lifted;
	lifted.lift = 0.3;
	cases.push_back(lifted);
	Options continuous; // DiFelice reads the finer void fraction
	continuous.continuous = true;
	cases.push_back(continuous);
	Options continuousOverlap = continuous;
	continuousOverlap.binning = sfe::BinningMethod::overlap;
	continuousOverlap.ghostBins = 1;
	cases.push_back(continuousOverlap);
	for (const Options& o : cases)
		for (int workers : {2, 3})
			for (unsigned seed : {1u, 2u}) expectDistributedMatchesSerial(o, seed, workers);
}

TEST(HaloExchange, RefusesTooFewGhostBins)
{
	Options o;
	o.ghostBins = 0;
	SharedMemoryRanks ranks(1);
	ThreadReducer reducer(ranks, 0);
	FluidModel m;
	configure(m, o);
	load(m, column(1), {0, 1, 2});
	m.buildGrid();
	m.locate();
	m.setReducer(&reducer);
	EXPECT_THROW(m.updateField(), std::invalid_argument);
	m.setReducer(nullptr);
}

} // namespace

// Smoothing passes would need the neighbours' sums beyond each rank's block: refused, naming it.
TEST(HaloExchange, RefusesSmoothing)
{
	Options o;
	SharedMemoryRanks ranks(1);
	ThreadReducer reducer(ranks, 0);
	FluidModel m;
	configure(m, o);
	changeSettings(m, [](sfe::ModelSettings& s) { s.smoothing = 1; });
	load(m, column(1), {0, 1, 2});
	m.buildGrid();
	m.locate();
	m.setReducer(&reducer);
	try {
		m.updateField();
		ADD_FAILURE() << "no refusal";
	} catch (const std::invalid_argument& e) {
		EXPECT_EQ(std::string(e.what()).rfind("smoothing: a distributed run (yade.mpy) takes 0 only", 0), 0u) << e.what();
	}
	m.setReducer(nullptr);
}
