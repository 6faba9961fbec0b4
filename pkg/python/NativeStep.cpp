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

void NativeStepper::arm(bp::object model, bp::object bridge, long bodyCount, long lastIteration, int interval, bool updateNeedsPython,
                        long pythonFrom)
{
	if (interval < 1) throw std::invalid_argument("NativeStepper.arm: interval must be at least 1");
	plan.modelObject = model;
	plan.bridgeObject = bridge;
	plan.model = &bp::extract<FluidModel&>(model)();
	plan.bridge = &bp::extract<const YadeNativeBridge&>(bridge)();
	plan.scene = plan.bridge->abi.currentScene().weak;
	plan.bodyCount = bodyCount;
	plan.lastIteration = lastIteration;
	plan.interval = interval;
	plan.updateNeedsPython = updateNeedsPython;
	plan.pythonFrom = pythonFrom;
	plan.version = version.load(std::memory_order_acquire);
	plan.armed = true;
}

void NativeStepper::disarm()
{
	plan.armed = false;
	plan.model = nullptr;
	plan.bridge = nullptr;
	plan.modelObject = plan.bridgeObject = bp::object();
}

bool NativeStepper::stepNatively()
{
	if (!plan.armed || version.load(std::memory_order_acquire) != plan.version) return false;
	const YadeAbi& abi = plan.bridge->abi;
	const YadeScene scene = abi.currentScene();
	const long iteration = abi.iteration();
	// A scene that died locks to null, so a new scene at the same address is never taken for it.
	if (plan.scene.lock().get() != scene.scene || scene.bodyCount != plan.bodyCount || iteration != plan.lastIteration + 1
	    || iteration >= plan.pythonFrom)
		return false;
	StepRequest request;
	request.updateField = iteration % plan.interval == 0;
	if (request.updateField && plan.updateNeedsPython) return false;
	request.timeStep = abi.timeStep();
	{
		const std::lock_guard<std::mutex> lock(stepping);
		report = plan.bridge->step(*plan.model, scene, request);
	}
	if (!report.applied) return false; // bodies are gone: the full step drops them and steps again
	plan.lastIteration = iteration;
	++steps;
	if (report.attention) callPython("_afterNativeStep");
	return true;
}

void NativeStepper::action()
{
	if (!stepNatively()) callPython("_step");
}

void NativeStepper::callPython(const char* method)
{
	const PyGILState_STATE gil = PyGILState_Ensure();
	std::string error;
	try {
		bp::call_method<void>(engine, method);
	} catch (const bp::error_already_set&) {
		error = takePythonError();
	}
	PyGILState_Release(gil);
	if (!error.empty()) throw std::runtime_error(error);
}

} // namespace sfe::py
