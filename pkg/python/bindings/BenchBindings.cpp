// The module _simplifiedfluid_bench: what only the benchmarks and tests call
// (simplifiedfluid.benchmarking). Built beside _simplifiedfluid and not installed; it works on the
// models and bridges that module made, which Boost.Python's registry hands to it.
#include "Bindings.hpp"
#include "host/YadeBridge.hpp"

#include <boost/python/module.hpp>

#include "parallel/PartScheduler.hpp"

namespace sfe::py {

namespace bp = boost::python;

namespace {
	struct Nothing {
		ReadScratch scratch;
		void merge(const Nothing&) { }
	};

	// The bridge floor: the state read and a zero force on every group particle, in the step's parts
	// and threads, as the engine's step does them.
	void floorStep(const YadeNativeBridge& bridge, FluidModel& model)
	{
		const YadeScene scene = bridge.abi.currentScene();
		const StateReading& reading = bridge.reading;
		const YadeStateSource source(bridge.abi, scene, reading.enabled && reading.layout.valid() ? &reading.layout : nullptr);
		ParticleSet& ps = model.particles;
		const auto n = std::int64_t(ps.size());
		const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
		Nothing none;
		inParts(
		        n, partSizeFor(n), true, [&](std::int64_t first, std::int64_t last) { return source.markPresent(ps, first, last); }, none,
		        [&](std::int64_t first, std::int64_t last, Nothing& mine) { source.read(ps, first, last, ReadRequest(), mine.scratch); },
		        [&](std::int64_t first, std::int64_t last) {
			        for (std::int64_t p = first; p < last; ++p)
				        if (ps.present[p]) bridge.abi.addForce(scene, ps.ids[p], zero);
		        });
	}

	void setCompactStorage(FluidModel& m, bool on) { m.compactStorage = on; }
	void setSkipEmptyCells(FluidModel& m, bool on) { m.skipEmptyCells = on; }

	// Off: the state is read through getStateValuesFromIds only (the reference the layout is measured
	// against); on: learned again at the next step.
	void setStateLayout(const YadeNativeBridge& b, bool on)
	{
		b.reading = StateReading();
		b.reading.enabled = on;
	}

	// Moves the learned pos offset by `bytes`, so that the next check finds a mismatch (a test of the fallback).
	void shiftStateLayout(const YadeNativeBridge& b, int bytes)
	{
		if (!b.reading.layout.valid()) throw std::runtime_error("benchShiftStateLayout: no layout is learned");
		b.reading.layout.pos += bytes;
	}

	// A PyRunner whose step, called by YADE's loop without Python like the engine's native step, is
	// the floor of an engine's group. Keeps the bridge and the model alive; the runner must not
	// outlive it in a scene that steps.
	class FloorEngine {
	public:
		FloorEngine(const bp::object& runner, bp::object bridge, bp::object model)
		    : bridgeObject(bridge), modelObject(model), bridge(bp::extract<const YadeNativeBridge&>(bridge)), model(bp::extract<FluidModel&>(model))
		{
			const PatchResult r = this->bridge.abi.patchEngine(runner, &action, this);
			if (!r.patch) throw std::runtime_error("FloorEngine: " + r.refusal);
			patch = r.patch;
		}
		~FloorEngine() { YadeAbi::releasePatch(patch); }

	private:
		bp::object bridgeObject, modelObject;
		const YadeNativeBridge& bridge;
		FluidModel& model;
		EnginePatch* patch {nullptr};
		static void action(void* owner)
		{
			auto* self = static_cast<FloorEngine*>(owner);
			floorStep(self->bridge, self->model);
		}
	};
}

}

BOOST_PYTHON_MODULE(_simplifiedfluid_bench)
{
	using namespace sfe::py;
	bp::class_<FloorEngine, boost::noncopyable>("BenchFloorEngine", "Patches a PyRunner so that YADE's loop runs the bridge floor natively.",
	                                            bp::init<bp::object, bp::object, bp::object>((bp::arg("runner"), bp::arg("bridge"), bp::arg("model"))));
	bp::def("benchFloorStep", &floorStep, (bp::arg("bridge"), bp::arg("model")),
	        "The native bridge's floor: read the group's state and add a zero force, in the step's parts.");
	bp::def("benchSetCompactStorage", &setCompactStorage, (bp::arg("model"), bp::arg("on")),
	        "False: store the whole grid (the reference the compact block is measured against).");
	bp::def("benchSetSkipEmptyCells", &setSkipEmptyCells, (bp::arg("model"), bp::arg("on")),
	        "False: the binning and the level solve visit every stored cell (the reference skipping the empty ones is measured against).");
	bp::def("benchSetStateLayout", &setStateLayout, (bp::arg("bridge"), bp::arg("on")),
	        "False: read the state through getStateValuesFromIds only; True: learn the layout again.");
	bp::def("benchShiftStateLayout", &shiftStateLayout, (bp::arg("bridge"), bp::arg("bytes")),
	        "Moves the learned pos offset, so that the next check of the layout fails.");
}
