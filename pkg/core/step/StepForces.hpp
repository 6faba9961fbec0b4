// The forces of a step (drag, buoyancy, the pressure force) and the computation of them from the
// field: explicit or implicit drag (ImplicitDrag.hpp), hydrostatic buoyancy, and the pressure force
// of buoyancy='pressureGradient', which sums the drag of all particles.
#pragma once

#include "drag/DragAssembly.hpp"
#include "flow/FlowModel.hpp"
#include "parallel/HaloLayout.hpp"

#include <optional>
#include <vector>

namespace sfe {

// What a step adds to each particle. force: drag, buoyancy and the pressure force. drag: the drag
// alone, after a step that sets dragKept (it adds buoyancy or a pressure force); else the drag is
// `force` (implicit drag's explicit pass also writes it, before the forces are computed).
struct StepForces {
	std::vector<Eigen::Vector3d> force, drag;
	bool dragKept {false};
	// dp/dd per level (empty without buoyancy='pressureGradient').
	std::vector<double> pressureGradient;

	const std::vector<Eigen::Vector3d>& drags() const { return dragKept ? drag : force; }
	// The forces were taken back: none was applied.
	void clear()
	{
		std::fill(force.begin(), force.end(), Eigen::Vector3d::Zero());
		std::fill(drag.begin(), drag.end(), Eigen::Vector3d::Zero());
	}
};

// What the forces of a step read.
struct ForceInputs {
	const DragLaw& law;
	const FlowModel& flowModel; // the one that wrote the field
	const DragSettings& drag;
	const GridGeometry& grid; // the whole grid
	const FluidField& field;
	const ParticleSet& particles;
	const std::vector<double>& levelRegionCells; // per level of the whole grid; empty: every cell of the level
	const std::optional<Eigen::Vector3d>& pressureGradientGravity;
	int smoothing;
	const HaloView* halo; // a distributed run; nullptr when serial

	// Each particle's force depends on its own state and the field alone (explicit drag, no pressure
	// gradient): then the forces may be computed part by part (beginForces, computeForcesOf).
	bool local() const { return !drag.implicit && !pressureGradientGravity; }
};

// Every particle's force, at once. Collective with a halo (the pressure gradient).
DragReport computeForces(const ForceInputs& in, StepForces& out);
// Sizes the forces for computeForcesOf; throws std::logic_error where the forces are not local.
void beginForces(const ForceInputs& in, StepForces& out);
// The forces of the particles [first, last), from any thread, after beginForces; adds to report.
void computeForcesOf(const ForceInputs& in, std::int64_t first, std::int64_t last, DragReport& report, StepForces& out);

} // namespace sfe
