#include "ModelSettings.hpp"

#include "flow/FlowModel.hpp"

#include <stdexcept>
#include <type_traits>
#include <variant>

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
	require(voidFractionRefinement == automaticRefinement || voidFractionRefinement == 1 || voidFractionRefinement == 2,
	        "voidFractionRefinement: accepted values are 'auto', 1, 2");
	require(meshSamples >= 1, "meshSamples: accepted values are >= 1");
}

bool ModelSettings::readsVoidFractionAtParticle() const
{
	return drag.voidfractionCorrection && std::visit([](const auto& l) { return std::decay_t<decltype(l)>::usesVoidFraction; }, law);
}

ModelSettings ModelSettings::resolved() const
{
	ModelSettings s = *this;
	const bool continuous = readsVoidFractionAtParticle();
	if (s.drag.interpolation == FieldInterpolation::automatic) s.drag.interpolation = continuous ? FieldInterpolation::trilinear : FieldInterpolation::cell;
	if (s.voidFractionRefinement == automaticRefinement)
		s.voidFractionRefinement = continuous && s.drag.interpolation == FieldInterpolation::trilinear && finerCellsHoldTheSpheres() ? 2 : 1;
	return s;
}

} // namespace sfe
