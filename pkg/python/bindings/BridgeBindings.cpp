// The step on either bridge, the native bridge itself and the native step.
#include "Bindings.hpp"
#include "host/NativeStep.hpp"
#include "host/PythonBridge.hpp"
#include "host/PythonReducer.hpp"

#include <optional>

namespace sfe::py {

namespace {
	// The request of a step from Python: reducer (a distributed run) and regionTest (a predicate
	// region, see PythonRegionTest) may be None.
	struct PythonRequest {
		std::optional<PythonReducer> reducer;
		std::optional<PythonRegionTest> regionTest;
		StepRequest request;
		PythonRequest(bool updateField, double timeStep, const bp::object& reducerObject, const bp::object& regionTestObject)
		    : reducer(reducerOf(reducerObject))
		{
			if (!regionTestObject.is_none()) regionTest.emplace(regionTestObject);
			request.updateField = updateField;
			request.timeStep = timeStep;
			request.reducer = reducer ? &*reducer : nullptr;
			request.regionTest = regionTest ? &*regionTest : nullptr;
		}
	};

	StepReport stepNative(const YadeNativeBridge& bridge, FluidModel& model, bool updateField, double timeStep, const bp::object& reducer,
	                      const bp::object& regionTest)
	{
		const PythonRequest r(updateField, timeStep, reducer, regionTest);
		return bridge.step(model, r.request);
	}

	StepReport stepWithPython(FluidModel& model, const bp::object& bridge, bool updateField, double timeStep, const bp::object& reducer,
	                          const bp::object& regionTest)
	{
		const PythonRequest r(updateField, timeStep, reducer, regionTest);
		const PythonStateSource source(bridge);
		PythonForceSink sink(bridge);
		return stepModel(model, source, sink, r.request);
	}

	void withdrawNative(const YadeNativeBridge& bridge, FluidModel& model)
	{
		const YadeScene scene = bridge.abi.currentScene();
		YadeForceSink sink(bridge.abi, scene);
		withdrawForces(model, sink);
	}

	void withdrawWithPython(FluidModel& model, const bp::object& bridge)
	{
		PythonForceSink sink(bridge);
		withdrawForces(model, sink);
	}

	bp::list missingSymbols(const std::string& wrapperPath, const std::string& libraryFolder)
	{
		bp::list l;
		for (const auto& n : YadeAbi::missingSymbols(wrapperPath, libraryFolder)) l.append(n);
		return l;
	}

	std::string stateReadMode(const YadeNativeBridge& b) { return b.reading.mode(); }
	std::string stateReadNote(const YadeNativeBridge& b) { return b.reading.note; }
	std::string gravityReadNote(const YadeNativeBridge& b) { return b.integrators.note; }
	std::string meshReadNote(const YadeNativeBridge& b) { return b.facets.note; }

	// Holds NativeStepper::stepping, released by __exit__, for reading the model from another thread
	// while YADE steps. It waits without the GIL: a native step never takes the GIL while holding it.
	struct SteppingLock {
		NativeStepper* stepper;
		std::unique_lock<std::mutex> lock;
		explicit SteppingLock(NativeStepper& s) : stepper(&s) { }
	};
	std::shared_ptr<SteppingLock> holdStepping(NativeStepper& s) { return std::make_shared<SteppingLock>(s); }
	void enterLock(SteppingLock& l)
	{
		Py_BEGIN_ALLOW_THREADS;
		l.lock = std::unique_lock<std::mutex>(l.stepper->stepping);
		Py_END_ALLOW_THREADS;
	}
	void exitLock(SteppingLock& l, const bp::object&, const bp::object&, const bp::object&)
	{
		if (l.lock.owns_lock()) l.lock.unlock();
	}

	// {name: count} of every StepReason (stepReasonNames), native included.
	bp::dict stepCounts(const NativeStepper& s)
	{
		bp::dict d;
		const auto& names = stepReasonNames();
		for (std::size_t k = 0; k < names.size(); ++k) d[names[k]] = s.stepCounts()[StepReason(k)];
		return d;
	}

	bp::list reasonNames()
	{
		bp::list l;
		for (const auto& n : stepReasonNames()) l.append(n);
		return l;
	}
}

bool followsLast(const bp::object& last, long iteration)
{
	return StepPlan::follows(last.is_none() ? LONG_MIN : bp::extract<long>(last)(), iteration);
}

void registerBridges()
{
	const auto stepArgs = (bp::arg("updateField"), bp::arg("timeStep"), bp::arg("reducer") = bp::object(), bp::arg("regionTest") = bp::object());
	bp::def("stepWithPython", &stepWithPython, (bp::arg("model"), bp::arg("bridge"), stepArgs),
	        "One step of the model on a Python bridge (readState and addForces); returns a StepReport.");
	bp::def("withdrawWithPython", &withdrawWithPython, (bp::arg("model"), bp::arg("bridge")),
	        "Takes back the forces of the model's last step through a Python bridge (addForces of their negatives).");
	bp::def("stepReasonNames", &reasonNames, "How a step may run: 'native', then each reason to enter Python (StepPlan.hpp).");
	// The plan's two rules of the schedule, for the full step: one rule for both drivers.
	bp::def("fieldDue", &StepPlan::fieldDue, (bp::arg("iteration"), bp::arg("interval")),
	        "Whether the field is updated at iteration: at multiples of the interval (StepPlan::fieldDue).");
	bp::def("followsLast", &followsLast, (bp::arg("last"), bp::arg("iteration")),
	        "Whether iteration follows the last one stepped one by one; last None: nothing stepped yet (StepPlan::follows).");
	bp::def("missingYadeSymbols", &missingSymbols, (bp::arg("wrapperPath"), bp::arg("libraryFolder")),
	        "Symbols the native bridge needs that the loaded YADE libraries do not export.");

	bp::class_<YadeNativeBridge, boost::noncopyable>(
	        "YadeNativeBridge", "Direct calls into the loaded YADE libraries, on the current scene; keeps no handle of any scene.",
	        bp::init<std::string, std::string, bp::object>((bp::arg("wrapperPath"), bp::arg("libraryFolder"), bp::arg("omega"))))
	        .def("step", &stepNative, (bp::arg("model"), stepArgs), "One step of the model on the current scene; returns a StepReport.")
	        .def("withdraw", &withdrawNative, bp::arg("model"), "Takes back the forces of the model's last step from the current scene.")
	        .add_property("stateRead", &stateReadMode, "'layout': pos and vel are read through YADE's memory layout; 'function': through getStateValuesFromIds.")
	        .add_property("stateReadNote", &stateReadNote, "Why the function is in use, when it is ('' before the first attempt).")
	        .add_property("gravityReadNote", &gravityReadNote, "Why gravity is not read through the integrator layout, when it is not.")
	        .add_property("meshReadNote", &meshReadNote, "Why the source mesh is not read through the facet layout, when it is not.");

	bp::class_<SteppingLock, std::shared_ptr<SteppingLock>, boost::noncopyable>("SteppingLock", bp::no_init)
	        .def("__enter__", &enterLock)
	        .def("__exit__", &exitLock);
	bp::class_<NativeStepper, boost::noncopyable>("NativeStepper", "The engine's step as YADE's loop calls it (NativeStep.hpp).",
	                                              bp::init<bp::object, bp::object>((bp::arg("engine"), bp::arg("stepper"))))
	        .def("patchEngine", &NativeStepper::patchEngine, (bp::arg("bridge"), bp::arg("host") = bp::object()),
	             "Patches the owning engine, or the PyRunner host YADE calls in its place; '' when patched, else why it was refused.")
	        .add_property("patched", &NativeStepper::patched)
	        .def("arm", &NativeStepper::arm,
	             (bp::arg("model"), bp::arg("bridge"), bp::arg("bodyCount"), bp::arg("lastIteration"), bp::arg("interval"), bp::arg("updateNeedsPython"),
	              bp::arg("pythonFrom"), bp::arg("pythonFromReason"), bp::arg("regionVelocity") = bp::object()))
	        .def("watchGravity", &NativeStepper::watchGravity, (bp::arg("bridge"), bp::arg("integrators"), bp::arg("seen")),
	             "The native steps read the gravity and dead flag of integrators (every NewtonIntegrator of O.engines, in order) and "
	             "go to Python when O.engines or any of them differs from seen ((gravity, dead) of each); '' when watched, else why not.")
	        .add_property("watchesGravity", &NativeStepper::watchesGravity)
	        .def("handMesh", &NativeStepper::handMesh, (bp::arg("bridge"), bp::arg("ids"), bp::arg("shapes"), bp::arg("absent"), bp::arg("axis")),
	             "After arm: the native field updates build the source mesh of the facets ids (shapes: their Facet shapes; absent: "
	             "the erased ids sourceMesh names) themselves; '' when they do, else why not.")
	        .add_property("buildsMesh", &NativeStepper::buildsMesh)
	        .add_property("enteredFor", &NativeStepper::enteredFor, "Why the last step that entered the full step did (stepReasonNames).")
	        .def("stay", &NativeStepper::stay, bp::arg("reason"), "The steps after this full one go to Python, for reason (stepReasonNames).")
	        .def("countCommandStep", &NativeStepper::countCommandStep, bp::arg("reason"),
	             "Counts a full step that YADE ran through the PyRunner's command, for reason.")
	        .def("stepCounts", &stepCounts, "{reason: count}: the steps run natively ('native') and those that entered Python, by reason.")
	        .def("disarm", &NativeStepper::disarm)
	        .add_property("armed", &NativeStepper::armed)
	        .def("invalidate", &NativeStepper::invalidate, bp::arg("reason") = "settings",
	             "The next step is a full one, counted for reason ('settings', 'engines', 'periodicCell', ...).")
	        .def("lastReport", &NativeStepper::lastReport, bp::return_value_policy<bp::copy_const_reference>())
	        .add_property("lastIteration", &NativeStepper::lastIteration)
	        .add_property("nativeSteps", &NativeStepper::nativeSteps)
	        .def("reading", &holdStepping, "A context manager that holds off the native step while the model is read.");
}

} // namespace sfe::py
