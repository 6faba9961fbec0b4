#include "FlowModel.hpp"

#include "NamedAlternatives.hpp"

namespace sfe {

std::vector<std::string> flowModelNames() { return alternativeNames<FlowModel>(); }

FlowModel makeFlowModel(const std::string& name) { return alternativeNamed<FlowModel>(name, "flowModel"); }

std::string flowModelName(const FlowModel& model) { return alternativeName(model); }

FlowStorage flowStorage(const FlowModel& model)
{
	return std::visit([](const auto& m) { return std::decay_t<decltype(m)>::storage; }, model);
}

int fluidVelocityComponents(const FlowModel& model)
{
	return std::visit([](const auto& m) { return std::decay_t<decltype(m)>::velocityComponents; }, model);
}

} // namespace sfe
