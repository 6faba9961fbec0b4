// The set of drag laws. Adding a law means adding its header (name, description, parameters), one
// entry to DragLaw below and its table in tests/cpp/test_drag_laws.cpp. The registry of names (and
// the "valid: ..." list in errors), of descriptions and of the laws' parameters (each law's static
// `parameters`, LawParameter.hpp) is built from this variant; the host's attribute rows, help(),
// the reference command's styles and the benchmarks are built from the registry.
#pragma once

#include "BVK.hpp"
#include "ConstantCd.hpp"
#include "DiFelice.hpp"
#include "Gidaspow.hpp"
#include "SchillerNaumann.hpp"
#include "Zastawny.hpp"

#include <string>
#include <utility>
#include <variant>
#include <vector>

namespace sfe {

using DragLaw = std::variant<SchillerNaumann, DiFelice, Zastawny, ConstantCd, BVK, Gidaspow>;

// Names of the laws, in registry order.
std::vector<std::string> dragLawNames();
// Each law's name with what it is for, in a few words (its `description`), in registry order.
std::vector<std::pair<std::string, std::string>> dragLawDescriptions();
// Default-constructed law by name; throws std::invalid_argument "dragLaw: unknown 'X'; valid: ...".
DragLaw makeDragLaw(const std::string& name);
std::string dragLawName(const DragLaw& law);

// Each law's name with the parameters it declares (none for a law that declares no `parameters`),
// in registry order.
using LawParameterTable = std::vector<std::pair<std::string, std::vector<ParameterDeclaration>>>;
LawParameterTable lawParameters();
// Checks `value` against the law's declaration of `name` and sets it. Throws std::invalid_argument
// naming the keyword: a value out of its range, or a keyword the law does not declare.
void setLawParameter(DragLaw& law, const std::string& name, const ParameterValue& value);
// The law's value of `name` (unset where it holds none); throws as setLawParameter for a keyword
// the law does not declare.
ParameterValue lawParameter(const DragLaw& law, const std::string& name);
// Checks every parameter the law declares against its range (a required one not given, too).
void checkLawParameters(const DragLaw& law);

} // namespace sfe
