// The simplified fluid model on one grid: a particle group, its per-cell statistics, the level
// flow field and the drag on each particle. Knows nothing of YADE or Python; a bridge fills the
// particle state and applies the forces.
#pragma once

#include "CellStatistics.hpp"
#include "DragAssembly.hpp"
#include "LevelFlowSolver.hpp"

namespace sfe {

struct LocateReport {
	std::int64_t missing {0};   // bodies gone from the scene
	std::int64_t nonFinite {0}; // position or velocity NaN/inf: no drag, not binned
	std::int64_t inside {0};
};

class FluidModel {
public:
	DragLaw law {SchillerNaumann {}};
	DragSettings drag;
	FlowParameters flow;
	GridRequest gridRequest; // region box, axis and cellSizeRelative; maxDiameter from the group
	ParticleSet particles;
	FluidField field;

	void setMembers(std::vector<int> ids, std::vector<double> radius) { particles.setMembers(std::move(ids), std::move(radius)); }

	// Sizes the grid from the region box and the group's largest diameter; allocates the fields.
	GridSizing buildGrid();
	bool hasGrid() const { return gridBuilt; }
	const GridGeometry& grid() const { return geometry; }

	// Cell of each particle from its state (-1 outside the region box, gone, or not finite).
	LocateReport locate();
	// Drops the particles for which keep[p] == 0 (a non-box region's finer test).
	void restrictTo(const std::vector<std::uint8_t>& keep);
	// Rebuilds the per-cell statistics and solves the levels.
	LevelReport updateField();
	DragReport computeForces();
	const std::vector<Eigen::Vector3d>& forces() const { return lastForce; }

private:
	GridGeometry geometry;
	bool gridBuilt {false};
	std::vector<Eigen::Vector3d> lastForce;
};

} // namespace sfe
