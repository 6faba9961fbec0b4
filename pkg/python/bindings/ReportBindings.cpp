// The reports of a step, read-only in Python.
#include "Bindings.hpp"
#include "NumpyArrays.hpp"

#include "step/StepPipeline.hpp"

namespace sfe::py {

namespace {
	std::int64_t outOfRange(const DragReport& r) { return r.law.outOfRange; }
	template <class Struct, class Member> void readonly(bp::class_<Struct>& c, const char* name, Member Struct::*member, const char* doc)
	{
		c.add_property(name, bp::make_getter(member, bp::return_value_policy<bp::return_by_value>()), doc);
	}
}

void registerReports()
{
	bp::class_<LocateReport> located("LocateReport", "Where the group's particles are, at a step.", bp::no_init);
	readonly(located, "missing", &LocateReport::missing, "bodies gone from the scene");
	readonly(located, "nonFinite", &LocateReport::nonFinite, "particles with a NaN or infinite position or velocity");
	readonly(located, "inside", &LocateReport::inside, "particles in the region");
	readonly(located, "outside", &LocateReport::outside, "particles present and finite but outside the region box");
	bp::class_<LevelReport> level("LevelReport", "The field update: volume fractions and the level solve.", bp::no_init);
	readonly(level, "clippedCells", &LevelReport::clippedCells, "cells clipped to volumeFractionMax");
	readonly(level, "closedCells", &LevelReport::closedCells, "closed cells");
	readonly(level, "levelsWithoutOpenCell", &LevelReport::levelsWithoutOpenCell, "levels where no open cell carries fluid");
	readonly(level, "unbalancedLevels", &LevelReport::unbalancedLevels, "of those, the ones that cannot conserve mass");
	readonly(level, "unsolvedCells", &LevelReport::unsolvedCells, "cells that no balance or closure solves, moving with what fills them");
	readonly(level, "unsolvedLevels", &LevelReport::unsolvedLevels, "levels where no cell's fluid velocity comes from the balance");
	readonly(level, "firstUnbalancedLevel", &LevelReport::firstUnbalancedLevel, "the first of them, -1 if none");
	readonly(level, "worstRelativeResidual", &LevelReport::worstRelativeResidual, "its relative mass-balance residual");
	readonly(level, "meshFilledCells", &LevelReport::meshFilledCells, "cells of the unbalanced levels the source mesh fills");
	readonly(level, "thresholdClosedCells", &LevelReport::thresholdClosedCells,
	         "cells of the unbalanced levels at or above volumeFractionThreshold");
	bp::class_<DragReport> drag("DragReport", "The forces of a step.", bp::no_init);
	drag.add_property("outOfRange", &outOfRange, "particles outside the law's validity");
	readonly(drag, "nonFinite", &DragReport::nonFinite, "forces that came out NaN or infinite and were set to zero");
	readonly(drag, "inside", &DragReport::inside, "particles that got a force");
	readonly(drag, "minResponseTime", &DragReport::minResponseTime, "the smallest m / beta [s]");
	bp::class_<StepReport> step("StepReport", "One step of the model (stepModel), on either bridge.", bp::no_init);
	readonly(step, "located", &StepReport::located, "LocateReport");
	readonly(step, "fieldUpdated", &StepReport::fieldUpdated, "whether the field was updated");
	readonly(step, "field", &StepReport::field, "LevelReport, when fieldUpdated");
	readonly(step, "applied", &StepReport::applied, "forces added (False: bodies were gone, nothing added)");
	readonly(step, "drag", &StepReport::drag, "DragReport, when applied");
	readonly(step, "offOwnBlock", &StepReport::offOwnBlock, "a distributed run between field updates: particles off this rank's block");
	readonly(step, "sourceFellBack", &StepReport::sourceFellBack, "the state source fell back to a slower read at this step (its bridge says why)");
	readonly(step, "attention", &StepReport::attention, "something in the reports to warn of or count (else nothing to read)");

}

} // namespace sfe::py
