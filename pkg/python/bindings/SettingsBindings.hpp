// The model's settings from Python: one dict, keyed by the engine's keywords, converted whole into a
// ModelSettings (FluidModel.apply takes it), and the drag laws' parameter declarations exported.
#pragma once

#include <boost/python.hpp>

#include "step/ModelSettings.hpp"

namespace sfe::py {

// Reads every key a setting needs from `values` (other keys are ignored): the engine's keywords,
// the drag law's own parameters (those its `parameters` declare), and from the region the box
// (lower, upper), axis (0, 1, 2) and maxCells. A missing key or a word no vocabulary holds throws
// std::invalid_argument naming it.
ModelSettings settingsFrom(const boost::python::dict& values);

} // namespace sfe::py
