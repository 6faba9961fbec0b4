// The simplified fluid model on one grid: a particle group, its per-cell statistics, the flow field
// and the drag on each particle. Knows nothing of YADE or Python; a bridge fills the particle state
// and applies the forces. A facade over its parts: the settings (ModelSettings), the scene's inputs,
// the placing of the particles on the grid (here), the field update (FieldUpdate), the forces
// (StepForces), the views over the whole grid (WholeGridField), and what they keep between calls
// (FieldState).
#pragma once

#include "FieldState.hpp"
#include "FieldUpdate.hpp"
#include "LocateReport.hpp"
#include "ModelSettings.hpp"
#include "StepForces.hpp"
#include "flow/FlowModel.hpp"
#include "grid/RegionFractions.hpp"
#include "mesh/MeshSource.hpp"

#include <optional>

namespace sfe {

class FluidModel {
public:
	// Takes the settings whole once they pass ModelSettings::check (else throws, and nothing changes).
	// The flow model in use, named again, is kept as it is, with its own state and its solver's warm
	// start; a new one starts from its defaults. They take effect at the next buildGrid (the grid
	// request) or field update (the rest).
	void apply(const ModelSettings& settings);
	const ModelSettings& settings() const { return applied; }
	// The drag as the forces use it: the settings' options with the scene's terms below.
	const DragSettings& dragSettings() const { return drag; }
	// Gravity's terms, from the scene: -rho_f g for hydrostatic buoyancy, and gravity in implicit
	// drag's other acceleration.
	void setBuoyancyPerVolume(const Eigen::Vector3d& perVolume) { drag.buoyancyPerVolume = perVolume; }
	void setDragGravity(const Eigen::Vector3d& gravity) { drag.gravity = gravity; }
	// The time step the forces of the next step act over [s].
	void setTimeStep(double dt) { drag.timeStep = dt; }
	// How the flow field is found (flow/FlowModel.hpp), with the model's own state (the inflow mask,
	// the solver's warm start): the model settings().flowModel names.
	const FlowModel& flowModel() const { return activeFlow; }
	// The pressure model's inflow per cell of the lowest level, in levelCell order (empty: the whole
	// lower face). Throws for a non-empty mask under a model that reads none.
	void setInflowMask(std::vector<double> mask);
	// The moving mesh that drives the flow; none: the mesh step is skipped.
	std::optional<SourceMesh> sourceMesh;
	const MeshSourceReport& meshReport() const { return state.mesh.geometry.report; }
	// The part of each cell of the whole grid inside the region (empty: every cell wholly inside).
	void setRegionFraction(std::vector<double> fraction);
	// false: store the whole grid (the reference the compact block is tested against).
	bool compactStorage {true};
	// false: the binning and the level solve visit every stored cell, not only those that hold
	// something (OccupiedCells; the reference that skipping the empty cells is tested against).
	bool skipEmptyCells {true};
	// Gravity for buoyancy='pressureGradient'; none: no pressure-gradient force.
	std::optional<Eigen::Vector3d> pressureGradientGravity;
	ParticleSet particles;
	FluidField field;

	// The group; mass (one per member, or empty) is needed by implicit drag and the response time.
	void setMembers(std::vector<int> ids, std::vector<double> radius, std::vector<double> mass = {})
	{
		if (!mass.empty() && mass.size() != ids.size()) throw std::invalid_argument("setMembers: one mass per member is needed");
		particles.setMembers(std::move(ids), std::move(radius), std::move(mass));
	}

	// Sizes the grid from the region box and the group's largest diameter (groupDiameter when given:
	// the largest over the ranks of a distributed group; referenceDiameter overrides both); allocates
	// the fields.
	GridSizing buildGrid(double groupDiameter = 0);
	bool hasGrid() const { return gridBuilt; }
	const GridGeometry& grid() const { return geometry; }
	// Moves the grid rigidly with its region: origin = region lower corner + offset.
	void setRegionOffset(const Eigen::Vector3d& offset);
	// The scene's periodic cell (doc/model.md section 1, periodic cells): periodic along the axes a
	// with cellAxes[a], of length period[a] > 0 there. Taken at the next buildGrid: from then on
	// locateParticle wraps every finite position into [origin[a], origin[a] + period[a]) along those
	// axes, and a grid axis whose region spans the period (to periodicTolerance relative) is
	// periodic. buildGrid refuses a region longer than the period. Default: not periodic.
	void setPeriodicity(const std::array<bool, 3>& cellAxes, const Eigen::Vector3d& period);
	static constexpr double periodicTolerance = 1e-9;
	// The grid's periodic axes (all false before buildGrid).
	const std::array<bool, 3>& periodicAxes() const { return geometry.periodic; }
	// Group particles present and finite but outside the region at the last locate (and restrictTo).
	std::int64_t outsideRegion() const { return state.located.outside; }

	// Cell of each particle from its state (-1 outside the region box, gone, or not finite).
	LocateReport locate();
	// locate() in pieces, for a bridge that places each particle as soon as it has read its state
	// (one pass over the particles instead of two): locateParticle from any thread, each with its
	// own report (or locateRange on a range of them), then finishLocate with the merged report.
	void locateParticle(std::size_t p, LocateReport& report);
	void locateRange(std::size_t first, std::size_t last, LocateReport& report);
	void finishLocate(const LocateReport& report);
	// Drops the particles for which keep[p] == 0 (a non-box region's finer test).
	void restrictTo(const std::vector<std::uint8_t>& keep);
	// The distribution of the calls that follow (nullptr: serial): a distributed run sets its reducer
	// for each step, before the field update and the forces (ReducerScope), and every collective
	// call below reads it.
	void setReducer(const FieldReducer* reducer) { state.reducer = reducer; }
	const FieldReducer* reducer() const { return state.reducer; }
	// Chooses the stored block (the cells holding particles and mesh, padded by one cell), rebuilds
	// the per-cell statistics there and solves the flow (FieldUpdate.hpp). Collective in a
	// distributed run.
	LevelReport updateField();
	// The fields over the whole grid, the cells off the block filled in as empty ones (O(grid): for
	// output, not for the step).
	FluidField expandedField() const;
	// levelFluxResidual over the whole grid's levels (0 for levels off the block). Collective in a
	// distributed run.
	std::vector<double> levelResiduals() const;
	// Per cell of the whole grid, 1 where this rank's fields are the ones to read (WholeGridField.hpp).
	std::vector<std::uint8_t> ownedCells() const;
	// The doubles this rank sent on the halo at the last field update (0 when serial).
	std::size_t haloValues() const
	{
		return (state.halo ? state.halo->haloValues() : 0) + (state.fineHalo ? state.fineHalo->haloValues() : 0);
	}
	// In a distributed run, the particles that have left this rank's block since the last field
	// update: until the next one they see their cells as empty, where a serial run would see the
	// cells of the update (0 when serial).
	std::int64_t particlesOffOwnBlock() const;
	// The forces of a step (its time step set by setTimeStep). Implicit drag takes each particle's
	// other acceleration from gravity, particles.otherForce and the engine's own non-drag forces.
	// Collective in a distributed run (the pressure gradient).
	DragReport computeForces();
	const std::vector<Eigen::Vector3d>& forces() const { return state.forces.force; }
	// The drag alone of the last step's forces: the forces less buoyancy and the pressure force.
	const std::vector<Eigen::Vector3d>& drags() const { return state.forces.drags(); }
	// The last step's forces were taken back (withdrawForces): none was applied.
	void clearForces() { state.forces.clear(); }
	// Whether each particle's force depends on its own state and the field alone (explicit drag, no
	// pressure gradient, which sums the drag of all particles): then a bridge may compute and apply
	// the forces part by part, with beginForces once and computeForcesOf on each part.
	bool forcesAreLocal() const { return !drag.implicit && !pressureGradientGravity; }
	void beginForces();
	// computeForces for the particles [first, last), from any thread; adds to report.
	void computeForcesOf(std::int64_t first, std::int64_t last, DragReport& report);
	// Whether the law reads particles.orientation (Zastawny with a symmetry axis).
	bool needsOrientation() const;
	// The refinement the next field update uses: voidFractionRefinement where the law reads the
	// void fraction with voidfractionCorrection, else 1.
	int refinementInUse() const;
	// dp/dd per level at the last computeForces (empty without buoyancy='pressureGradient'); in the
	// pressure model the level's own balance, for output (the forces use each cell's gradient).
	const std::vector<double>& pressureGradient() const { return state.forces.pressureGradient; }
	// The flow model's linear solve at its last field update; nullptr for a model that solves none.
	const PressureSolveReport* solveReport() const
	{
		return std::visit([](const auto& model) { return model.solveReport(); }, activeFlow);
	}
	// The last field update's report: unsolvedCells and unsolvedLevels say where the fluid velocity
	// is the mean velocity of what fills a cell rather than a solution (LevelReport).
	const LevelReport& fieldReport() const { return state.fieldReport; }

private:
	ModelSettings applied;
	FlowModel activeFlow {LevelFlow {}};
	DragSettings drag; // applied.drag with the scene's terms
	GridGeometry geometry;
	bool gridBuilt {false};
	// The periodic cell as set (setPeriodicity) and as the built grid applies it: wrapPositions is
	// the one test the locate pays when the scene is not periodic.
	std::array<bool, 3> cellAxes {{false, false, false}};
	Eigen::Vector3d cellPeriod {Eigen::Vector3d::Zero()};
	bool wrapPositions {false};
	std::array<bool, 3> wrapAxis {{false, false, false}};
	Eigen::Vector3d wrapPeriod {Eigen::Vector3d::Zero()};
	void wrapPosition(Eigen::Vector3d& x) const;
	// Throws where the flow model cannot run on the grid (the pressure model along a periodic d).
	void checkFlowGrid(const GridGeometry& g) const;
	// Throws where the field lacks what the flow model's drag reads (a model chosen since the last update).
	void checkFieldOfFlowModel() const;
	Eigen::Vector3d offset {Eigen::Vector3d::Zero()};
	RegionFractions region;
	FieldState state;
	// What the forces read, for this step.
	ForceInputs forceInputs(const HaloView* halo) const;
};

// Sets a model's reducer for a scope (a step, or one collective call) and restores the one before.
class ReducerScope {
public:
	ReducerScope(FluidModel& m, const FieldReducer* reducer) : model(m), previous(m.reducer()) { model.setReducer(reducer); }
	~ReducerScope() { model.setReducer(previous); }
	ReducerScope(const ReducerScope&) = delete;
	ReducerScope& operator=(const ReducerScope&) = delete;

private:
	FluidModel& model;
	const FieldReducer* previous;
};

} // namespace sfe
