#include "DragLaw.hpp"

#include "NamedAlternatives.hpp"

namespace sfe {

std::vector<std::string> dragLawNames() { return alternativeNames<DragLaw>(); }

DragLaw makeDragLaw(const std::string& name) { return alternativeNamed<DragLaw>(name, "dragLaw"); }

std::string dragLawName(const DragLaw& law) { return alternativeName(law); }

} // namespace sfe
