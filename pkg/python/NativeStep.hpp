// The engine's step as YADE's loop calls it, once the engine is patched (YadeAbi::patchEngine):
// with nothing changed since the last step it runs wholly in C++, with no GIL; otherwise it enters
// Python, through PyGILState_Ensure, for the engine's full step.
//
// A full step (Python) arms the stepper with what it found: the scene, its body count, the
// iteration, the field schedule and the settings version. The next native step runs only while all
// of these still hold and the step needs nothing of Python: then it reads the state, updates the
// field when due, and adds the forces. Python is entered when the scene, its body count or the
// iteration's continuity changed, a setting was set (invalidate), a field update needs Python (a
// source mesh, gravity), bodies were found gone, or the step's report needs attention (warnings,
// assertions, errors).
#pragma once

#include "YadeBridge.hpp"

#include <atomic>
#include <climits>
#include <mutex>

namespace sfe::py {

class NativeStepper {
public:
	// engine: the SimplifiedFluidEngine that owns this stepper; held without a reference.
	explicit NativeStepper(boost::python::object engine) : engine(engine.ptr()) { }
	~NativeStepper() { YadeAbi::releasePatch(patch); }
	NativeStepper(const NativeStepper&) = delete;
	NativeStepper& operator=(const NativeStepper&) = delete;

	// Patches the owning engine, once; "" when patched (or already), else why it was refused.
	// host: the PyRunner whose C++ object YADE's loop calls, when not the engine itself (the plain
	// PyRunner of a reloaded scene, which the engine was rebuilt from). Then the stepper keeps its
	// engine alive for good: the host's lifetime is the scene's, which nothing here can observe, and
	// a released stepper would turn the host's steps into errors.
	std::string patchEngine(boost::python::object bridge, boost::python::object host);
	bool patched() const { return patch != nullptr; }

	// From the full step (with the GIL): the next steps may run natively on model and bridge while
	// the current scene keeps bodyCount bodies, the iterations follow lastIteration one by one, and
	// the settings version is unchanged. A field update goes to Python when updateNeedsPython, and
	// every iteration from pythonFrom on does too.
	void arm(boost::python::object model, boost::python::object bridge, long bodyCount, long lastIteration, int interval, bool updateNeedsPython,
	         long pythonFrom);
	void disarm();
	bool armed() const { return plan.armed; }
	// A setting changed (from any thread): the next step is a full one.
	void invalidate() { version.fetch_add(1, std::memory_order_acq_rel); }

	// YADE's loop, without the GIL.
	void action();
	const StepReport& lastReport() const { return report; }
	long lastIteration() const { return plan.lastIteration; }
	long nativeSteps() const { return steps; }
	// Held by every native step: what reads the model from another thread takes it too.
	std::mutex stepping;

private:
	PyObject* engine;
	EnginePatch* patch {nullptr};
	boost::python::object patchedWith; // the bridge whose YadeAbi patched the engine
	boost::python::object keptEngine;  // the engine, while it steps for a host other than itself
	struct Plan {
		bool armed {false};
		boost::python::object modelObject, bridgeObject; // keep the two alive (touched with the GIL only)
		FluidModel* model {nullptr};
		const YadeNativeBridge* bridge {nullptr};
		boost::weak_ptr<void> scene;
		long bodyCount {0}, lastIteration {LONG_MIN}, pythonFrom {LONG_MAX}, version {0};
		int interval {1};
		bool updateNeedsPython {false};
	} plan;
	std::atomic<long> version {0};
	StepReport report;
	long steps {0};
	bool stepNatively();
	void callPython(const char* method);
};

} // namespace sfe::py
