#include "MeshTerms.hpp"

namespace sfe {

namespace {
	// The closed flag of any rank: 1 where it holds.
	bool anyRank(bool closedMesh, const FieldReducer& reducer)
	{
		double closed = closedMesh ? 1.0 : 0.0;
		reducer.max(&closed, 1);
		return closed > 0;
	}
	// A rank without the mesh adds zeros to rank 0's terms, which owns the mesh cells.
	void zeroTermsOffRankZero(FluidField& field)
	{
		if (field.hasMesh()) return;
		const auto n = std::size_t(field.block.grid.cellCount());
		field.meshFraction.assign(n, 0.0);
		field.meshVelocity.assign(n, 0.0);
	}
}

bool updateMeshTerms(const std::optional<SourceMesh>& mesh, int samples, MeshRole role, std::int64_t wholeGridCells, FluidField& field,
                     MeasuredMesh& measured)
{
	if (!mesh) {
		field.meshFraction.clear();
		field.meshVelocity.clear();
		measured.geometry = MeshGeometry();
		measured.vertices.clear();
		return false;
	}
	const GridGeometry& stored = field.block.grid;
	if (mesh->vertices != measured.vertices || stored.origin != measured.origin || !(field.block == measured.block) || samples != measured.samples
	    || role != measured.role || measured.geometry.fraction.size() != std::size_t(stored.cellCount())) {
		// The stored block holds every cell the mesh meets or encloses (the field update's block),
		// so the container rule counts the whole grid's cells from it.
		measured.geometry = measureMesh(stored, *mesh, samples, role, wholeGridCells);
		measured.vertices = mesh->vertices;
		measured.origin = stored.origin;
		measured.block = field.block;
		measured.samples = samples;
		measured.role = role;
	}
	applyMeshVelocity(measured.geometry, *mesh, field);
	return field.hasMesh() && measured.geometry.report.closed && !measured.geometry.report.container;
}

bool shareClosedMesh(bool closedMesh, FluidField& field, const HaloLayout& halo, const FieldReducer& reducer)
{
	if (!anyRank(closedMesh, reducer)) return closedMesh;
	zeroTermsOffRankZero(field);
	halo.completeCellSums(reducer, field.meshFraction); // 1 double a shared cell, the others adding 0
	return true;
}

bool shareMesh(bool closedMesh, FluidField& field, const HaloLayout& halo, const FieldReducer& reducer)
{
	const bool closed = anyRank(closedMesh, reducer);
	zeroTermsOffRankZero(field);
	halo.completeCellSums(reducer, field.meshFraction);
	halo.completeCellSums(reducer, field.meshVelocity);
	return closed;
}

} // namespace sfe
