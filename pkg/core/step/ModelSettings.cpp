#include "ModelSettings.hpp"

#include "flow/FlowModel.hpp"

#include <stdexcept>

namespace sfe {

namespace {
	void require(bool holds, const std::string& message)
	{
		if (!holds) throw std::invalid_argument(message);
	}
}

void ModelSettings::check() const
{
	checkLawParameters(law);
	makeFlowModel(flowModel); // throws "flowModel: unknown ..." with the valid names
	require(smoothing >= 0, "smoothing: must be 0 or more passes");
	require(voidFractionRefinement == 1 || voidFractionRefinement == 2, "voidFractionRefinement: accepted values are 1, 2");
	require(meshSamples >= 1, "meshSamples: accepted values are >= 1");
}

} // namespace sfe
