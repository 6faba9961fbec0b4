// The set of drag laws. Adding a law means adding its header and one entry to DragLaw below; the
// registry of names (and the "valid: ..." list in errors) is built from this variant.
#pragma once

#include "BVK.hpp"
#include "ConstantCd.hpp"
#include "DiFelice.hpp"
#include "Gidaspow.hpp"
#include "SchillerNaumann.hpp"
#include "Zastawny.hpp"

#include <string>
#include <variant>
#include <vector>

namespace sfe {

using DragLaw = std::variant<SchillerNaumann, DiFelice, Zastawny, ConstantCd, BVK, Gidaspow>;

// Names of the laws, in registry order.
std::vector<std::string> dragLawNames();
// Default-constructed law by name; throws std::invalid_argument "dragLaw: unknown 'X'; valid: ...".
DragLaw makeDragLaw(const std::string& name);
std::string dragLawName(const DragLaw& law);

} // namespace sfe
