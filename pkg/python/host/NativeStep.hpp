// The engine's step as YADE's loop calls it, once the engine is patched (YadeAbi::patchEngine):
// with nothing changed since the last step it runs wholly in C++, with no GIL; otherwise it enters
// Python, through PyGILState_Ensure, for the engine's full step.
//
// A full step (Python) arms the stepper's StepPlan (pkg/core/step/StepPlan.hpp) with what it found: the
// scene, its body count, the iteration, the field schedule and the settings version, or keeps the
// steps after it in Python for a reason. Each step asks the plan once: a step it allows reads the
// state, updates the field when due and adds the forces; any other enters the full step, and the
// reason is counted (StepCounts), as is each native step whose report needs Python (warnings,
// assertions, errors).
#pragma once

#include "GravityWatch.hpp"
#include "NativeMesh.hpp"
#include "YadeBridge.hpp"

#include "step/StepPlan.hpp"

#include <atomic>
#include <mutex>

namespace sfe::py {

class NativeStepper {
public:
	// engine: the SimplifiedFluidEngine whose step this is, the object YADE's loop calls; stepper: the
	// Python object whose step() is the full step and whose afterNativeStep() reports a native step
	// that needs Python. Both own this stepper, and are held without a reference.
	NativeStepper(boost::python::object engine, boost::python::object stepper) : engine(engine.ptr()), stepper(stepper.ptr()) { }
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
	// every iteration from pythonFrom on does too, for pythonFromReason. regionVelocity: None, or the
	// constant velocity (vx, vy, vz) of the region, which the native steps then move.
	void arm(boost::python::object model, boost::python::object bridge, long bodyCount, long lastIteration, int interval, bool updateNeedsPython,
	         long pythonFrom, const std::string& pythonFromReason, boost::python::object regionVelocity);
	// From the full step: the native steps read gravity (GravityWatch) of integrators, every
	// NewtonIntegrator of O.engines in order, and go to Python for StepReason::gravity when O.engines
	// or any of them differs from seen, what the model was configured with: (gravity, dead) each.
	// "" when watched, else why not: then the full step reads gravity again itself.
	std::string watchGravity(boost::python::object bridge, boost::python::list integrators, boost::python::list seen);
	bool watchesGravity() const { return gravity.active(); }
	// From the full step, after arm: the native field updates build the source mesh of the facets
	// ids (their shapes: shapes; absent: the erased ids sourceMesh names) themselves (NativeMesh),
	// along axis. "" when they do, else why not: then the field updates
	// with the mesh go to Python.
	std::string handMesh(boost::python::object bridge, boost::python::list ids, boost::python::list shapes, boost::python::list absent, int axis);
	bool buildsMesh() const { return mesh.active(); }
	// Why the last step that entered the full step did (a StepReason's name).
	std::string enteredFor() const { return stepReasonNames()[std::size_t(lastEntered)]; }
	// From the full step: the steps after it go to Python for `reason` (a StepReason's name).
	void stay(const std::string& reason);
	// At the start of a full step: until it arms or stays, the plan says the step did not finish.
	void disarm();
	bool armed() const { return plan.armed; }
	// A step that entered the full step through the PyRunner's command, not through this stepper.
	void countCommandStep(const std::string& reason) { counts.add(stepReasonFromName(reason)); }
	const StepCounts& stepCounts() const { return counts; }
	// A setting changed (from any thread), or what `why` names: the next step is a full one, counted
	// for the first reason, in StepReason's order, of those given since the plan was armed.
	void invalidate(const std::string& why = "settings");

	// YADE's loop, without the GIL.
	void action();
	const StepReport& lastReport() const { return report; }
	long lastIteration() const { return plan.lastIteration; }
	long nativeSteps() const { return counts[StepReason::native]; }
	// Held by every native step: what reads the model from another thread takes it too.
	std::mutex stepping;

private:
	PyObject* engine;
	PyObject* stepper;
	EnginePatch* patch {nullptr};
	boost::python::object patchedWith; // the bridge whose YadeAbi patched the engine
	boost::python::object keptEngine;  // the engine, while it steps for a host other than itself
	StepPlan plan;
	// While armed: what the plan steps on, kept alive (touched with the GIL only).
	boost::python::object modelObject, bridgeObject;
	FluidModel* model {nullptr};
	const YadeNativeBridge* bridge {nullptr};
	boost::weak_ptr<void> scene;
	std::atomic<long> version {0};
	std::atomic<int> changedFor {stepReasonCount}; // why the version changed since arm; stepReasonCount: not yet
	StepReport report;
	StepCounts counts;
	GravityWatch gravity;
	boost::python::object gravityBridge; // the bridge whose YadeAbi the watch reads through
	NativeMesh mesh;
	boost::python::object meshBridge; // the bridge whose YadeAbi the mesh reads through
	StepReason lastEntered {StepReason::first};
	// native when the step ran natively, else why it must enter the full step.
	StepReason stepNatively();
	void callPython(const char* method);
};

} // namespace sfe::py
