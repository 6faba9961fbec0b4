// The step pipeline (StepPipeline.hpp, PartScheduler.hpp) with an in-memory scene: the forces it
// hands on equal those of the model's phases called one by one, each body gets its force once and
// in part order from the calling thread, gone bodies stop the step before any force, and a
// non-concurrent source is only ever called from the calling thread.
#include "parallel/PartScheduler.hpp"
#include "step/StepPipeline.hpp"
#include "ChangeSettings.hpp"

#include <gtest/gtest.h>
#include <omp.h>

#include <map>
#include <mutex>
#include <random>
#include <set>
#include <thread>

namespace {

using Eigen::Vector3d;
using sfe::FluidModel;

// A scene of bodies by id: state, existence, and the forces added to it.
struct MemoryScene {
	std::map<int, Vector3d> position, velocity, contactForce;
	std::set<int> gone;
	std::map<int, Vector3d> added;
	std::map<int, int> additions;
};

class MemorySource : public sfe::StateSource {
public:
	MemorySource(const MemoryScene& scene, bool concurrent) : scene(scene), parallel(concurrent) { }
	bool concurrent() const override { return parallel; }
	std::int64_t markPresent(sfe::ParticleSet& ps, std::int64_t first, std::int64_t last) const override
	{
		note();
		std::int64_t gone = 0;
		for (std::int64_t p = first; p < last; ++p) {
			ps.present[p] = !scene.gone.count(ps.ids[p]);
			gone += !ps.present[p];
		}
		return gone;
	}
	void read(sfe::ParticleSet& ps, std::int64_t first, std::int64_t last, const sfe::ReadRequest& what, sfe::ReadScratch&) const override
	{
		note();
		for (std::int64_t p = first; p < last; ++p) {
			if (!ps.present[p]) continue;
			ps.position[p] = scene.position.at(ps.ids[p]);
			ps.velocity[p] = scene.velocity.at(ps.ids[p]);
			if (what.contactForces) ps.otherForce[p] = scene.contactForce.at(ps.ids[p]);
		}
	}
	mutable std::set<std::thread::id> threads; // that called this source

private:
	const MemoryScene& scene;
	bool parallel;
	mutable std::mutex mutex;
	void note() const
	{
		const std::lock_guard<std::mutex> lock(mutex);
		threads.insert(std::this_thread::get_id());
	}
};

class MemorySink : public sfe::ForceSink {
public:
	explicit MemorySink(MemoryScene& scene) : scene(scene) { }
	void add(const sfe::ParticleSet& ps, const std::vector<Vector3d>& force, std::int64_t first, std::int64_t last) override
	{
		threads.insert(std::this_thread::get_id());
		ranges.emplace_back(first, last);
		for (std::int64_t p = first; p < last; ++p)
			if (ps.inRegion(p)) {
				scene.added.emplace(ps.ids[p], Vector3d::Zero()).first->second += force[p]; // Vector3d() is not zero
				++scene.additions[ps.ids[p]];
			}
	}
	std::set<std::thread::id> threads;
	std::vector<std::pair<std::int64_t, std::int64_t>> ranges;

private:
	MemoryScene& scene;
};

// n spheres in the box [0,1] x [0,0.8] x [0,1.2], a tenth of them above it (outside the region).
FluidModel makeModel(int n, MemoryScene& scene, unsigned seed)
{
	std::mt19937 rng(seed);
	std::uniform_real_distribution<double> r(0.005, 0.02), u01(0, 1), v(-0.3, 0.3);
	std::vector<int> ids(n);
	std::vector<double> radius(n), mass(n);
	for (int p = 0; p < n; ++p) {
		ids[p] = 3 * p + 1; // sparse ids, as a scene with walls and clumps has
		radius[p] = r(rng);
		mass[p] = 2500 * 4.0 / 3.0 * M_PI * std::pow(radius[p], 3);
		const double top = p % 10 == 0 ? 1.5 : 1.2 * u01(rng);
		scene.position[ids[p]] = Vector3d(u01(rng), 0.8 * u01(rng), top);
		scene.velocity[ids[p]] = Vector3d(v(rng), v(rng), v(rng));
		scene.contactForce[ids[p]] = Vector3d(0, 0, 1e-4 * u01(rng));
	}
	FluidModel m;
	changeSettings(m, [&](sfe::ModelSettings& s) {
		s.grid.lower = Vector3d(0, 0, 0);
		s.grid.upper = Vector3d(1, 0.8, 1.2);
		s.grid.axis = 2;
		s.grid.cellSizeRelative = 2.5;
	});
	m.setMembers(ids, radius, mass);
	changeSettings(m, [&](sfe::ModelSettings& s) { s.drag.fluid = {1000, 1e-6}; });
	m.setDragGravity(Vector3d(0, 0, -9.81));
	m.buildGrid();
	return m;
}

// The model's phases one by one, as a reference: read everything, locate, update, compute.
std::vector<Vector3d> phaseByPhase(FluidModel& m, const MemoryScene& scene, bool update, double dt)
{
	auto& ps = m.particles;
	ps.otherForce.assign(m.settings().drag.implicit ? ps.size() : 0, Vector3d::Zero());
	for (std::size_t p = 0; p < ps.size(); ++p) {
		ps.present[p] = 1;
		ps.position[p] = scene.position.at(ps.ids[p]);
		ps.velocity[p] = scene.velocity.at(ps.ids[p]);
		if (m.settings().drag.implicit) ps.otherForce[p] = scene.contactForce.at(ps.ids[p]);
	}
	m.locate();
	if (update) m.updateField();
	m.setTimeStep(dt);
	m.computeForces();
	return m.forces();
}

struct Case {
	bool implicit, concurrent;
};

class StepPipeline : public ::testing::TestWithParam<Case> { };

TEST_P(StepPipeline, HandsOnTheForcesOfThePhasesOnceEachInPartOrder)
{
	const Case c = GetParam();
	const double dt = 1e-4;
	MemoryScene scene, reference;
	FluidModel piped = makeModel(3000, scene, 7), phased = makeModel(3000, reference, 7);
	for (FluidModel* m : {&piped, &phased}) changeSettings(*m, [&](sfe::ModelSettings& s) { s.drag.implicit = c.implicit; });
	for (int step = 0; step < 4; ++step) { // a field update, then steps between updates (the fused parts)
		const bool update = step % 2 == 0;
		scene.added.clear(), scene.additions.clear();
		const MemorySource source(scene, c.concurrent);
		MemorySink sink(scene);
		sfe::StepRequest request;
		request.updateField = update;
		request.timeStep = dt;
		const sfe::StepReport r = stepModel(piped, source, sink, request);
		const std::vector<Vector3d> expected = phaseByPhase(phased, reference, update, dt);
		ASSERT_TRUE(r.applied);
		EXPECT_EQ(r.fieldUpdated, update);
		EXPECT_EQ(r.located.inside, 2700);
		EXPECT_EQ(r.drag.inside, 2700);
		EXPECT_FALSE(r.attention);
		std::size_t nonzero = 0;
		for (std::size_t p = 0; p < piped.particles.size(); ++p) {
			const int id = piped.particles.ids[p];
			EXPECT_EQ(piped.forces()[p], expected[p]) << "particle " << p;
			if (p % 10 == 0) {
				EXPECT_EQ(scene.additions.count(id), 0u) << "outside the region: no force";
			} else {
				EXPECT_EQ(scene.additions.at(id), 1);
				EXPECT_EQ(scene.added.at(id), expected[p]);
				nonzero += expected[p].norm() > 0;
			}
		}
		EXPECT_EQ(nonzero, 2700u);
		// Handed on from the calling thread only, part after part, covering the group once.
		EXPECT_EQ(sink.threads, std::set<std::thread::id> {std::this_thread::get_id()});
		std::int64_t next = 0;
		for (const auto& [first, last] : sink.ranges) {
			EXPECT_EQ(first, next);
			next = last;
		}
		EXPECT_EQ(next, 3000);
		if (!c.concurrent) EXPECT_EQ(source.threads, std::set<std::thread::id> {std::this_thread::get_id()});
		if (c.concurrent && !c.implicit && omp_get_max_threads() > 1) EXPECT_GT(sink.ranges.size(), 1u);
		for (auto& [id, x] : scene.position) x += dt * scene.velocity[id], reference.position[id] = x;
	}
}

INSTANTIATE_TEST_SUITE_P(Sources, StepPipeline,
                         ::testing::Values(Case {false, true}, Case {false, false}, Case {true, true}, Case {true, false}));

TEST(StepPipelineGone, BodiesGoneStopTheStepBeforeAnyForce)
{
	for (bool concurrent : {true, false})
		for (bool update : {true, false}) {
			MemoryScene scene;
			FluidModel m = makeModel(1000, scene, 3);
			scene.gone = {m.particles.ids[17], m.particles.ids[900]};
			const MemorySource source(scene, concurrent);
			MemorySink sink(scene);
			sfe::StepRequest request;
			request.updateField = update;
			request.timeStep = 1e-4;
			const sfe::StepReport r = stepModel(m, source, sink, request);
			EXPECT_FALSE(r.applied);
			EXPECT_EQ(r.located.missing, 2);
			EXPECT_TRUE(scene.added.empty());
		}
}

// A region test keeps the lower half of the box: the upper half gets no force.
class LowerHalf : public sfe::RegionTest {
public:
	std::vector<std::uint8_t> keep(const sfe::ParticleSet& ps) const override
	{
		std::vector<std::uint8_t> k(ps.size());
		for (std::size_t p = 0; p < ps.size(); ++p) k[p] = ps.position[p][2] < 0.6;
		return k;
	}
};

TEST(StepPipelineRegion, ARegionTestRestrictsTheForces)
{
	MemoryScene scene;
	FluidModel m = makeModel(1000, scene, 5);
	const MemorySource source(scene, true);
	MemorySink sink(scene);
	const LowerHalf half;
	sfe::StepRequest request;
	request.updateField = true;
	request.timeStep = 1e-4;
	request.regionTest = &half;
	const sfe::StepReport r = stepModel(m, source, sink, request);
	ASSERT_TRUE(r.applied);
	std::int64_t kept = 0;
	for (std::size_t p = 0; p < m.particles.size(); ++p) {
		const int id = m.particles.ids[p];
		const bool inside = p % 10 != 0 && scene.position[id][2] < 0.6;
		EXPECT_EQ(scene.additions.count(id), inside ? 1u : 0u) << p;
		kept += inside;
	}
	EXPECT_GT(kept, 300);
	EXPECT_EQ(r.drag.inside, kept);
}

TEST(PartScheduler, EveryPartWorkedOnceAndHandedOnInOrderByTheCallingThread)
{
	struct Count {
		std::int64_t particles {0};
		void merge(const Count& o) { particles += o.particles; }
	};
	for (std::int64_t n : {0, 1, 63, 64, 1000, 5001}) {
		const std::int64_t partSize = sfe::partSizeFor(n);
		std::vector<std::atomic<int>> worked(n);
		std::vector<std::pair<std::int64_t, std::int64_t>> handed;
		std::set<std::thread::id> handers;
		Count total;
		const std::int64_t gone = sfe::inParts(
		        n, partSize, true, [](std::int64_t, std::int64_t) { return std::int64_t(0); }, total,
		        [&](std::int64_t first, std::int64_t last, Count& mine) {
			        for (std::int64_t p = first; p < last; ++p) worked[p]++;
			        mine.particles += last - first;
		        },
		        [&](std::int64_t first, std::int64_t last) {
			        handed.emplace_back(first, last);
			        handers.insert(std::this_thread::get_id());
		        });
		EXPECT_EQ(gone, 0);
		EXPECT_EQ(total.particles, n);
		for (std::int64_t p = 0; p < n; ++p) EXPECT_EQ(worked[p].load(), 1);
		std::int64_t next = 0;
		for (const auto& [first, last] : handed) {
			EXPECT_EQ(first, next);
			next = last;
		}
		EXPECT_EQ(next, n);
		if (n) EXPECT_EQ(handers, std::set<std::thread::id> {std::this_thread::get_id()});
		// A check that finds bodies gone: no part is worked on.
		Count none;
		bool touched = false;
		EXPECT_EQ(sfe::inParts(
		                  n, partSize, true, [](std::int64_t first, std::int64_t last) { return last - first; }, none,
		                  [&](std::int64_t, std::int64_t, Count&) { touched = true; }, [&](std::int64_t, std::int64_t) { touched = true; }),
		          n);
		EXPECT_FALSE(touched);
	}
}

} // namespace
