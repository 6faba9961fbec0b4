// The native bridge to a running YADE: the two ends of the step (pkg/core/StepPipeline.hpp) on
// YADE's exported functions (YadeAbi). It reads the state of the current scene and adds forces to
// it; it holds no handle of any scene between calls, since the scene holds the engine.
#pragma once

#include "YadeAbi.hpp"

#include "../core/StepPipeline.hpp"

namespace sfe::py {

// The group's state from the scene: existence (Body::byId), then pos, vel and ori in one call of
// getStateValuesFromIds per part, and with implicit drag the contact forces of the step. Concurrent.
class YadeStateSource : public StateSource {
public:
	YadeStateSource(const YadeAbi& abi, const YadeScene& scene) : abi(abi), scene(scene) { }
	bool concurrent() const override { return true; }
	std::int64_t markPresent(ParticleSet& ps, std::int64_t first, std::int64_t last) const override;
	void read(ParticleSet& ps, std::int64_t first, std::int64_t last, const ReadRequest& what, ReadScratch& scratch) const override;

private:
	const YadeAbi& abi;
	const YadeScene& scene;
};

// force_add for each particle in the region (never permanent).
class YadeForceSink : public ForceSink {
public:
	YadeForceSink(const YadeAbi& abi, const YadeScene& scene) : abi(abi), scene(scene) { }
	void add(const ParticleSet& ps, const std::vector<Eigen::Vector3d>& force, std::int64_t first, std::int64_t last) override;

private:
	const YadeAbi& abi;
	const YadeScene& scene;
};

class YadeNativeBridge {
public:
	// See YadeAbi's constructor; omega is a yade.wrapper.Omega.
	YadeNativeBridge(const std::string& wrapperPath, const std::string& libraryFolder, boost::python::object omega) : abi(wrapperPath, libraryFolder, omega) { }
	// One step on the current scene.
	StepReport step(FluidModel& model, const StepRequest& request) const { return step(model, abi.currentScene(), request); }
	StepReport step(FluidModel& model, const YadeScene& scene, const StepRequest& request) const;
	const YadeAbi abi;
};

} // namespace sfe::py
