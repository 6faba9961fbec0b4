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

std::vector<FlowModelTraits> flowModelTraits()
{
	std::vector<FlowModelTraits> traits;
	for (const std::string& name : flowModelNames())
		traits.push_back(std::visit(
		        [&](const auto& m) {
			        using Model = std::decay_t<decltype(m)>;
			        return FlowModelTraits {name, Model::description, Model::solvesSystem, {Model::parameters.begin(), Model::parameters.end()},
			                                Model::unbalancedLevels, Model::unbalancedMeansBlocked};
		        },
		        makeFlowModel(name)));
	return traits;
}

int fluidVelocityComponents(const FlowModel& model)
{
	return std::visit([](const auto& m) { return std::decay_t<decltype(m)>::velocityComponents; }, model);
}

} // namespace sfe
