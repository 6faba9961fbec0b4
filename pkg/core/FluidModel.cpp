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
	binParticles(geometry, particles, flow.volumeFractionMax, field, binning);
	if (sourceMesh)
		meshReport = computeMeshSource(geometry, *sourceMesh, meshSamples, field);
	else {
		field.meshFraction.clear();
		field.meshVelocity.clear();
	}
	return solveLevels(geometry, flow, field);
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
