// A test's change of a model's settings: the model's settings, changed by `change`, applied whole.
#pragma once

#include "step/FluidModel.hpp"

template <class Change> void changeSettings(sfe::FluidModel& model, Change change)
{
	sfe::ModelSettings settings = model.settings();
	change(settings);
	model.apply(settings);
}

// The law named, with `Cd` when it is constCd (the one law whose parameter has no default).
inline sfe::DragLaw lawWithCd(const std::string& name, double Cd)
{
	sfe::DragLaw law = sfe::makeDragLaw(name);
	if (auto* c = std::get_if<sfe::ConstantCd>(&law)) c->Cd = Cd;
	return law;
}
