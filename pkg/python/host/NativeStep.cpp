#include "NativeStep.hpp"

#include <stdexcept>

namespace sfe::py {

namespace bp = boost::python;

namespace {
	void actionOf(void* owner) { static_cast<NativeStepper*>(owner)->action(); }

	// The pending Python exception as "Type: message", cleared.
	std::string takePythonError()
	{
		PyObject *type = nullptr, *value = nullptr, *traceback = nullptr;
		PyErr_Fetch(&type, &value, &traceback);
		PyErr_NormalizeException(&type, &value, &traceback);
		std::string text = type ? reinterpret_cast<PyTypeObject*>(type)->tp_name : "error";
		if (value) {
			if (PyObject* s = PyObject_Str(value)) {
				if (const char* c = PyUnicode_AsUTF8(s)) text += std::string(": ") + c;
				Py_DECREF(s);
			}
		}
		Py_XDECREF(type);
		Py_XDECREF(value);
		Py_XDECREF(traceback);
		PyErr_Clear();
		return text;
	}
}

std::string NativeStepper::patchEngine(bp::object bridgeObject, bp::object host)
{
	if (patch) return "";
	const YadeNativeBridge& bridge = bp::extract<const YadeNativeBridge&>(bridgeObject);
	const bp::object self(bp::handle<>(bp::borrowed(engine)));
	const bool hosted = !host.is_none() && host.ptr() != engine;
	const PatchResult r = bridge.abi.patchEngine(hosted ? host : self, &actionOf, this);
	if (!r.patch) return r.refusal;
	patch = r.patch;
	patchedWith = bridgeObject;
	if (hosted) keptEngine = self;
	return "";
}

void NativeStepper::arm(bp::object modelObj, bp::object bridgeObj, long bodyCount, long lastIteration, int interval, bool updateNeedsPython,
                        long pythonFrom, const std::string& pythonFromReason, bp::object regionVelocity)
{
	const StepReason why = stepReasonFromName(pythonFromReason);
	changedFor.store(stepReasonCount, std::memory_order_release);
	plan.arm(bodyCount, lastIteration, interval, updateNeedsPython, pythonFrom, why, version.load(std::memory_order_acquire));
	plan.regionMoves = !regionVelocity.is_none();
	if (plan.regionMoves)
		for (int a = 0; a < 3; ++a) plan.regionVelocity[a] = bp::extract<double>(regionVelocity[a]);
	modelObject = modelObj;
	bridgeObject = bridgeObj;
	model = &bp::extract<FluidModel&>(modelObj)();
	bridge = &bp::extract<const YadeNativeBridge&>(bridgeObj)();
	scene = bridge->abi.currentScene().weak;
}

std::string NativeStepper::watchGravity(bp::object bridgeObj, bp::list integrators, bp::list seen)
{
	const YadeNativeBridge& b = bp::extract<const YadeNativeBridge&>(bridgeObj);
	std::string refusal = gravity.watch(b, integrators, seen);
	gravityBridge = refusal.empty() ? bridgeObj : bp::object();
	return refusal;
}

std::string NativeStepper::handMesh(bp::object bridgeObj, bp::list ids, bp::list shapes, bp::list absent, int axis)
{
	const YadeNativeBridge& b = bp::extract<const YadeNativeBridge&>(bridgeObj);
	std::string refusal = mesh.hand(b, ids, shapes, absent, axis);
	meshBridge = refusal.empty() ? bridgeObj : bp::object();
	return refusal;
}

void NativeStepper::stay(const std::string& reason)
{
	const StepReason why = stepReasonFromName(reason);
	disarm();
	plan.stay(why);
}

void NativeStepper::disarm()
{
	plan.stay(StepReason::unfinished);
	model = nullptr;
	bridge = nullptr;
	gravity.clear();
	mesh.clear();
	modelObject = bridgeObject = gravityBridge = meshBridge = bp::object();
}

void NativeStepper::invalidate(const std::string& why)
{
	const int reason = int(stepReasonFromName(why));
	int earlier = changedFor.load(std::memory_order_acquire);
	while (reason < earlier && !changedFor.compare_exchange_weak(earlier, reason, std::memory_order_acq_rel)) {
	}
	version.fetch_add(1, std::memory_order_acq_rel);
}

StepReason NativeStepper::stepNatively()
{
	if (!plan.armed) return plan.unarmed;
	const YadeAbi& abi = bridge->abi;
	const YadeScene current = abi.currentScene();
	const long iteration = abi.iteration();
	// A scene that died locks to null, so a new scene at the same address is never taken for it.
	const bool sameScene = scene.lock().get() == current.scene;
	const StepReason why = plan.reasonAt(iteration, sameScene, current.bodyCount, version.load(std::memory_order_acquire));
	if (why == StepReason::settings) {
		const int changed = changedFor.load(std::memory_order_acquire);
		return changed < stepReasonCount ? StepReason(changed) : why;
	}
	if (why != StepReason::native) return why;
	if (gravity.active() && gravity.changed()) return StepReason::gravity;
	StepRequest request;
	request.updateField = StepPlan::fieldDue(iteration, plan.interval);
	request.timeStep = abi.timeStep();
	{
		const std::lock_guard<std::mutex> lock(stepping);
		// A facet changed since the mesh was handed over: the full step reads the mesh.
		if (request.updateField && mesh.active() && !mesh.update(current, *model)) return StepReason::fieldUpdate;
		if (plan.regionMoves) model->setRegionOffset(abi.time() * plan.regionVelocity); // as Scene.regionOffset gives it in Python
		report = bridge->step(*model, current, request);
		// Facets the measurement left out are named (and counted) in Python, as after a full step's update.
		const MeshSourceReport& measured = model->meshReport();
		if (report.fieldUpdated && mesh.active() && (!measured.nonFiniteTriangles.empty() || !measured.degenerateTriangles.empty()))
			report.attention = true;
	}
	if (!report.applied) return StepReason::bodiesGone; // bodies are gone: the full step drops them and steps again
	plan.lastIteration = iteration;
	counts.add(StepReason::native);
	if (report.attention) {
		counts.add(StepReason::report);
		callPython("afterNativeStep");
	}
	return StepReason::native;
}

void NativeStepper::action()
{
	const StepReason why = stepNatively();
	if (why == StepReason::native) return;
	counts.add(why);
	lastEntered = why;
	callPython("step");
}

void NativeStepper::callPython(const char* method)
{
	const PyGILState_STATE gil = PyGILState_Ensure();
	std::string error;
	try {
		bp::call_method<void>(stepper, method);
	} catch (const bp::error_already_set&) {
		error = takePythonError();
	}
	PyGILState_Release(gil);
	if (!error.empty()) throw std::runtime_error(error);
}

} // namespace sfe::py
