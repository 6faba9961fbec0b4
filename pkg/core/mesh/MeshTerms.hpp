// The mesh terms of a field update (sigma and W of each stored cell): the source mesh measured on
// the stored block, measured again only when the mesh or the cells it was measured on changed, and
// in a distributed run the terms rank 0 measured, shared with the ranks that need them.
#pragma once

#include "MeshSource.hpp"
#include "parallel/HaloLayout.hpp"

#include <cmath>
#include <optional>

namespace sfe {

// The mesh as last measured, and what it was measured from.
struct MeasuredMesh {
	MeshGeometry geometry;
	std::vector<Eigen::Vector3d> vertices;
	Eigen::Vector3d origin {Eigen::Vector3d::Constant(NAN)};
	CellBlock block;
	int samples {0};
	MeshRole role {MeshRole::automatic};
};

// Writes field.meshFraction and field.meshVelocity from `mesh` on field.block (none: clears them and
// the measurement); the velocities are written at every call, as they change while a mesh stands
// still. Returns whether the field's mesh is closed and solid (not a container).
bool updateMeshTerms(const std::optional<SourceMesh>& mesh, int samples, MeshRole role, std::int64_t wholeGridCells, FluidField& field,
                     MeasuredMesh& measured);

// Distributed, with a model that stores the occupied block: rank 0's block covers the mesh, so a
// rank's own block meets sigma > 0 only where it overlaps rank 0's, and the halo brings sigma there
// when the mesh is closed (an open mesh leaves the effective volume as it is). Returns whether any
// rank's mesh is closed and solid. Collective.
bool shareClosedMesh(bool closedMesh, FluidField& field, const HaloLayout& halo, const FieldReducer& reducer);
// Distributed, with a model that stores the whole grid: every rank solves it, so it needs sigma and
// W everywhere. Returns whether any rank's mesh is closed and solid. Collective.
bool shareMesh(bool closedMesh, FluidField& field, const HaloLayout& halo, const FieldReducer& reducer);

} // namespace sfe
