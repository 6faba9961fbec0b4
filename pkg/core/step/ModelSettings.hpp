// What the user sets of the model, in one value: FluidModel::apply takes it whole and checks it
// whole, so that a step never sees half of a change. What the scene gives (the group, the mesh, the
// periodic cell, the region's offset and fractions, gravity, the time step, the inflow mask) is not
// a setting: FluidModel takes each with its own call.
#pragma once

#include "drag/DragAssembly.hpp"
#include "flow/PressureFlowSolver.hpp"
#include "grid/CellStatistics.hpp"
#include "grid/GridGeometry.hpp"
#include "mesh/MeshSource.hpp"

#include <string>

namespace sfe {

struct ModelSettings {
	// The drag law with its own parameters (each law's `parameters`, DragLaw.hpp).
	DragLaw law {SchillerNaumann {}};
	DragOptions drag;
	FlowParameters flow;
	// The flow model by name (flowModelNames); a model named again keeps its state (FluidModel::apply).
	std::string flowModel {"level"};
	// flowModel='pressure': how its linear system is solved (read by no other model).
	PressureLinearSolver pressureSolver {PressureLinearSolver::automatic};
	BinningMethod binning {BinningMethod::centroid};
	// Passes of FieldSmoothing over the binned sums and the drag the pressure gradient balances (>= 0).
	int smoothing {0};
	// The finer cells of the void fraction the laws that read it see, per axis (FineVoidFraction): 1,
	// the cells'; 2, cells split in two; automaticRefinement, chosen as resolved() says. Used with
	// voidfractionCorrection by such a law only.
	static constexpr int automaticRefinement = 0;
	int voidFractionRefinement {1};
	// Region box, axis, cellSizeRelative and maxCells; its maxDiameter is not read (the group's, or
	// referenceDiameter).
	GridRequest grid;
	// D when the group is empty or to override it (0: the group's largest diameter).
	double referenceDiameter {0};
	// Sub-samples per axis of each cell a closed source mesh cuts (>= 1).
	int meshSamples {4};
	MeshRole meshRole {MeshRole::automatic}; // a closed mesh: solid, or the container of the fluid
	// V_c^eff = the part of the cell inside the region (FluidModel::setRegionFraction) and outside a
	// closed source mesh that is not a container.
	bool volumeCorrection {false};
	// Layers of cells a rank keeps around its own in a distributed run; the field update asks for at
	// least 1 + smoothing (overlap binning spreads a sphere into the next cell).
	int ghostBins {2};

	// Throws std::invalid_argument naming the keyword at fault and what it accepts (what needs the
	// grid or the group is checked where they are: buildGrid, updateField).
	void check() const;

	// Whether the law reads the void fraction at the particle: a law that reads the void fraction,
	// with voidfractionCorrection. Those are the laws of beds, where fields that jump at the cells'
	// faces gather the particles into layers one cell apart.
	bool readsVoidFractionAtParticle() const;
	// These settings with the automatic choices of the fields (fieldInterpolation 'auto',
	// voidFractionRefinement automaticRefinement) made (doc/model.md section 5): where
	// readsVoidFractionAtParticle, the fluid velocity interpolated (trilinear) and, with it, the
	// finer void fraction (2) where its cells hold the largest sphere (finerCellsHoldTheSpheres);
	// the cells' own values (cell, 1: the reference's) for the other laws, whose drag does not
	// follow the packing. A value given explicitly is kept.
	ModelSettings resolved() const;
	// Whether cells split in two are at least the largest sphere's diameter wide: cells of
	// cellSizeRelative 2 or more sized by the group's largest diameter (no referenceDiameter, which
	// may lie below it). A sphere wider than its finer cells would fill them past volumeFractionMax.
	bool finerCellsHoldTheSpheres() const { return referenceDiameter == 0 && grid.cellSizeRelative >= 2; }
	// The refinement a field update uses: voidFractionRefinement where readsVoidFractionAtParticle,
	// else 1 (of resolved settings).
	int refinementInUse() const { return readsVoidFractionAtParticle() ? voidFractionRefinement : 1; }
};

} // namespace sfe
