// The Boost.Python module _simplifiedfluid. Thin by design: argument and array checks in the
// bindings, physics in pkg/core, user-facing attributes and docs in py/simplifiedfluid.
#include "Bindings.hpp"
#include "NumpyArrays.hpp"

#include <stdexcept>

namespace {
void translateInvalidArgument(const std::invalid_argument& e) { PyErr_SetString(PyExc_ValueError, e.what()); }
void translateLengthError(const std::length_error& e) { PyErr_SetString(PyExc_ValueError, e.what()); }
void translateLogicError(const std::logic_error& e) { PyErr_SetString(PyExc_RuntimeError, e.what()); }
}

BOOST_PYTHON_MODULE(_simplifiedfluid)
{
	namespace bp = boost::python;
	Py_Initialize();
	boost::python::numpy::initialize();
	bp::register_exception_translator<std::logic_error>(&translateLogicError);
	bp::register_exception_translator<std::invalid_argument>(&translateInvalidArgument);
	bp::register_exception_translator<std::length_error>(&translateLengthError);
	sfe::py::registerReports();
	sfe::py::registerSettings();
	sfe::py::registerModel();
	sfe::py::registerBridges();
}
