// The Python bridge: the two ends of the step (pkg/core/step/StepPipeline.hpp) on a Python object that
// uses YADE's public Python API (simplifiedfluid.bridges.PythonBridge), and a region test on a
// Python predicate. Everything here runs with the GIL held, on the step's calling thread.
#pragma once

#include "bindings/NumpyArrays.hpp"

#include "step/StepPipeline.hpp"

namespace sfe::py {

// bridge.readState(ids, contactForces) -> (present uint8 (n), state (n x 10: pos, vel, ori x y z w),
// contact forces (n x 3) or None), read once for the whole group by markPresent.
class PythonStateSource : public StateSource {
public:
	explicit PythonStateSource(bp::object bridge) : bridge(std::move(bridge)) { }
	bool concurrent() const override { return false; }
	std::int64_t markPresent(ParticleSet& ps, std::int64_t first, std::int64_t last) const override;
	void read(ParticleSet& ps, std::int64_t first, std::int64_t last, const ReadRequest& what, ReadScratch& scratch) const override;

private:
	bp::object bridge;
	mutable bp::object state, contactForces; // of the last markPresent
};

// bridge.addForces(ids (k), forces (k x 3)): the particles of a part inside the region.
class PythonForceSink : public ForceSink {
public:
	explicit PythonForceSink(bp::object bridge) : bridge(std::move(bridge)) { }
	void add(const ParticleSet& ps, const std::vector<Eigen::Vector3d>& force, std::int64_t first, std::int64_t last) override;

private:
	bp::object bridge;
};

// test(positions (n x 3), inRegion (n, uint8)) -> keep (n, uint8).
class PythonRegionTest : public RegionTest {
public:
	explicit PythonRegionTest(bp::object test) : test(std::move(test)) { }
	std::vector<std::uint8_t> keep(const ParticleSet& ps) const override;

private:
	bp::object test;
};

} // namespace sfe::py
