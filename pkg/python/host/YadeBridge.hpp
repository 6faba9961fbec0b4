// The native bridge to a running YADE: the two ends of the step (pkg/core/step/StepPipeline.hpp) on
// YADE's exported functions (YadeAbi). It reads the state of the current scene and adds forces to
// it; it holds no handle of any scene between calls, since the scene holds the engine.
#pragma once

#include "abi/YadeAbi.hpp"

#include "step/StepPipeline.hpp"

namespace sfe::py {

// The group's state from the scene: existence (Body::byId), then pos and vel through the state
// layout when one is given and no orientation is needed, else pos, vel and ori in one call of
// getStateValuesFromIds per part; with implicit drag the contact forces of the step. Concurrent.
class YadeStateSource : public StateSource {
public:
	YadeStateSource(const YadeAbi& abi, const YadeScene& scene, const StateLayout* layout = nullptr) : abi(abi), scene(scene), layout(layout) { }
	bool concurrent() const override { return true; }
	std::int64_t markPresent(ParticleSet& ps, std::int64_t first, std::int64_t last) const override;
	void read(ParticleSet& ps, std::int64_t first, std::int64_t last, const ReadRequest& what, ReadScratch& scratch) const override;

private:
	const YadeAbi& abi;
	const YadeScene& scene;
	const StateLayout* layout;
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

// How the bridge reads pos and vel: through the state layout (YadeAbi::StateLayout) once it is
// learned on the group, else through getStateValuesFromIds.
// - It is learned on a sample of the group (up to 16 bodies spread over it) when the group is new,
//   and while it is not, again after 10 steps, then 20, 40 and so on up to 10 000 (bodies at rest
//   can leave it ambiguous: a body's reference position equals its position until it moves).
// - It is checked against getStateValuesFromIds on that sample whenever the group is new, and on
//   4 bodies, taken in turn over the group, before each field update's read.
// - On any mismatch it is dropped for good (StepReport::sourceFellBack, and `note` says why), and
//   the state is read through the function.
struct StateReading {
	StateLayout layout;
	bool enabled {true};            // false: never learned or used (dropped after a mismatch, or by a benchmark)
	std::uint64_t group {0};        // ParticleSet::generation the layout was learned or checked for
	long stepsSinceAttempt {0}, nextAttempt {0}; // steps since the last attempt to learn, and before the next
	std::size_t nextChecked {0};    // where the next field update's check starts in the group
	std::string note;               // why the function is in use, when it is
	const char* mode() const { return layout.valid() && enabled ? "layout" : "function"; }
};

// How gravity is read: the integrator layout (YadeAbi::IntegratorLayout), learned once, at the first
// full step that watches gravity (GravityWatch), and dropped for good when it reads another value
// than Python on an integrator of the scene; without it gravity is read in Python (note says why).
struct IntegratorReading {
	IntegratorLayout layout;
	bool tried {false};
	std::string note;
};

// How the source mesh is read: the facet layout (YadeAbi::FacetLayout), learned once, on the first
// mesh handed to the native steps (NativeMesh), and dropped for good when it reads other vertices
// than Python on a facet of the scene; without it the mesh is read in Python (note says why).
struct FacetReading {
	FacetLayout layout;
	bool tried {false};
	std::string note;
};

class YadeNativeBridge {
public:
	// See YadeAbi's constructor; omega is a yade.wrapper.Omega.
	YadeNativeBridge(const std::string& wrapperPath, const std::string& libraryFolder, boost::python::object omega) : abi(wrapperPath, libraryFolder, omega) { }
	// One step on the current scene.
	StepReport step(FluidModel& model, const StepRequest& request) const { return step(model, abi.currentScene(), request); }
	StepReport step(FluidModel& model, const YadeScene& scene, const StepRequest& request) const;
	const YadeAbi abi;
	// Held by the step's thread (the stepper's lock, or the GIL for a full step).
	mutable StateReading reading;
	// Touched with the GIL only.
	mutable IntegratorReading integrators;
	mutable FacetReading facets;

private:
	// Before the step's read: learns or checks the layout as StateReading says; true when it was dropped.
	bool prepareLayout(const FluidModel& model, const YadeScene& scene, bool fieldUpdate) const;
};

} // namespace sfe::py
