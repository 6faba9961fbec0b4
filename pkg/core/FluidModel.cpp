#include "FluidModel.hpp"

#include <stdexcept>

namespace sfe {

GridSizing FluidModel::buildGrid()
{
	GridRequest request = gridRequest;
	request.maxDiameter = referenceDiameter > 0 ? referenceDiameter : particles.maxDiameter();
	if (!(request.maxDiameter > 0))
		throw std::invalid_argument("grid: the group has no particle with a positive radius and no referenceDiameter is set, so the cell size is undefined");
	const GridSizing sizing = sizeGrid(request);
	geometry = sizing.geometry;
	geometry.origin += offset;
	field.resize(geometry);
	gridBuilt = true;
	return sizing;
}

void FluidModel::setRegionOffset(const Eigen::Vector3d& newOffset)
{
	offset = newOffset;
	if (gridBuilt) geometry.origin = gridRequest.lower + offset;
}

LocateReport FluidModel::locate()
{
	if (!gridBuilt) throw std::logic_error("FluidModel::locate before buildGrid");
	const auto n = std::int64_t(particles.size());
	std::int64_t missing = 0, nonFinite = 0, inside = 0;
#pragma omp parallel for reduction(+ : missing, nonFinite, inside) schedule(static)
	for (std::int64_t p = 0; p < n; ++p) {
		std::int64_t c = -1;
		if (!particles.present[p])
			++missing;
		else if (!particles.position[p].allFinite() || !particles.velocity[p].allFinite())
			++nonFinite;
		else
			c = geometry.cellOf(particles.position[p]);
		particles.cell[p] = c;
		inside += c >= 0;
	}
	LocateReport report;
	report.missing = missing;
	report.nonFinite = nonFinite;
	report.inside = inside;
	return report;
}

void FluidModel::restrictTo(const std::vector<std::uint8_t>& keep)
{
	if (keep.size() != particles.size()) throw std::invalid_argument("restrictTo: one flag per group particle is needed");
	for (std::size_t p = 0; p < keep.size(); ++p)
		if (!keep[p]) particles.cell[p] = -1;
}

LevelReport FluidModel::updateField()
{
	if (!sourceMesh) {
		field.meshFraction.clear();
		field.meshVelocity.clear();
		meshGeometry = MeshGeometry();
		lastMeshVertices.clear();
	} else {
		if (sourceMesh->vertices != lastMeshVertices || geometry.origin != lastMeshOrigin || meshSamples != lastMeshSamples
		    || meshGeometry.fraction.size() != std::size_t(geometry.cellCount())) {
			meshGeometry = measureMesh(geometry, *sourceMesh, meshSamples);
			lastMeshVertices = sourceMesh->vertices;
			lastMeshOrigin = geometry.origin;
			lastMeshSamples = meshSamples;
		}
		applyMeshVelocity(meshGeometry, *sourceMesh, field); // velocities change while a mesh stands still
	}
	updateEffectiveVolume();
	binParticles(geometry, particles, flow.volumeFractionMax, field, binning);
	return solveLevels(geometry, flow, field);
}

void FluidModel::updateEffectiveVolume()
{
	const std::int64_t n = geometry.cellCount();
	if (volumeCorrection && !regionFraction.empty() && std::int64_t(regionFraction.size()) != n)
		throw std::invalid_argument("volumeCorrection: the region fractions do not match the grid");
	field.regionFraction = volumeCorrection ? regionFraction : std::vector<double>();
	field.meshInEffectiveVolume = volumeCorrection && field.hasMesh() && meshGeometry.report.closed;
	for (std::int64_t c = 0; c < n; ++c) field.effectiveVolume[c] = geometry.cellVolume() * field.openFraction(c);
}

DragReport FluidModel::computeForces()
{
	const DragReport report = assembleDrag(law, drag, geometry, field, particles, lastForce);
	if (pressureGradientGravity) {
		lastPressureGradient = levelPressureGradient(geometry, field, particles, lastForce, drag.fluid.density,
		                                             (*pressureGradientGravity)[geometry.axis]);
		addPressureForce(geometry, particles, lastPressureGradient, lastForce);
	} else
		lastPressureGradient.clear();
	return report;
}

} // namespace sfe
