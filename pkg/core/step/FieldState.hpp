// What the field update and the forces keep between calls besides the field itself: the caches of
// their inputs, their last results, and the distribution of the calls in progress.
#pragma once

#include "LocateReport.hpp"
#include "StepForces.hpp"
#include "flow/LevelFlowSolver.hpp"
#include "grid/EffectiveVolume.hpp"
#include "mesh/MeshTerms.hpp"
#include "parallel/HaloLayout.hpp"

#include <optional>
#include <stdexcept>

namespace sfe {

struct FieldState {
	LocateReport located;                // of the last locate (restrictTo included)
	MeasuredMesh mesh;                   // the source mesh as the last field update measured it
	EffectiveVolumeKey effectiveVolume;  // what the stored effective volume was built from
	bool closedMesh {false};             // the last field update's mesh is closed and solid, on any rank
	std::optional<HaloLayout> halo;      // of the last field update of a distributed run
	std::optional<HaloLayout> fineHalo;  // the same on the finer cells of the void fraction (voidFractionRefinement > 1)
	LevelReport fieldReport;             // of the last field update
	StepForces forces;                   // of the last step
	// The distribution of the calls in progress (nullptr: serial). Set for a step, before its field
	// update and its forces (FluidModel::setReducer); every collective call reads it here.
	const FieldReducer* reducer {nullptr};

	// The halo of the distributed calls (none when serial).
	std::optional<HaloView> haloView() const
	{
		if (!reducer) return std::nullopt;
		if (!halo) throw std::logic_error("FluidModel: a distributed step before the distributed field update");
		return HaloView(*halo, *reducer);
	}
};

} // namespace sfe
