#include "StepForces.hpp"
#include "flow/PressureForceInput.hpp"

#include <stdexcept>

namespace sfe {

namespace {
	void addPressureGradient(const ForceInputs& in, StepForces& out)
	{
		if (!in.pressureGradientGravity) {
			out.pressureGradient.clear();
			return;
		}
		const PressureForceInput pressure {in.grid,          in.field, in.particles, in.levelRegionCells, in.drag.fluid.density, *in.pressureGradientGravity,
		                                   in.drag.interpolation, in.smoothing, in.halo};
		out.pressureGradient = std::visit([&](const auto& model) { return model.addPressureForce(pressure, out.force); }, in.flowModel);
	}

	// Implicit drag's other acceleration: the engine's own non-drag forces (buoyancy, pressure) from
	// the explicit drag of this step (the pressure gradient depends on the drag, and at the terminal
	// velocity the two drags agree), with gravity and the particles' other forces.
	std::vector<Eigen::Vector3d> otherAccelerations(const ForceInputs& in, StepForces& out)
	{
		DragSettings explicitDrag = in.drag;
		explicitDrag.implicit = false;
		assembleDrag(in.law, in.flowModel, explicitDrag, in.grid, in.field, in.particles, nullptr, out.force, &out.drag);
		addPressureGradient(in, out);
		const ParticleSet& particles = in.particles;
		const std::size_t n = particles.size();
		std::vector<Eigen::Vector3d> a(n, Eigen::Vector3d::Zero());
		const bool haveOther = particles.otherForce.size() == n;
		for (std::size_t p = 0; p < n; ++p) {
			const double m = particles.mass.empty() ? 0.0 : particles.mass[p];
			if (!(m > 0) || !particles.inRegion(p)) continue;
			const Eigen::Vector3d own = out.force[p] - out.drag[p];
			a[p] = in.drag.gravity + ((haveOther ? particles.otherForce[p] : Eigen::Vector3d::Zero()) + own) / m;
		}
		return a;
	}
}

DragReport computeForces(const ForceInputs& in, StepForces& out)
{
	const std::vector<Eigen::Vector3d> otherAcceleration = in.drag.implicit ? otherAccelerations(in, out) : std::vector<Eigen::Vector3d>();
	out.dragKept = !in.drag.buoyancyPerVolume.isZero() || in.pressureGradientGravity.has_value();
	const DragReport report = assembleDrag(in.law, in.flowModel, in.drag, in.grid, in.field, in.particles, in.drag.implicit ? &otherAcceleration : nullptr,
	                                       out.force, out.dragKept ? &out.drag : nullptr);
	addPressureGradient(in, out);
	return report;
}

void beginForces(const ForceInputs& in, StepForces& out)
{
	if (!in.local()) throw std::logic_error("FluidModel::beginForces: implicit drag and the pressure gradient need computeForces");
	out.force.resize(in.particles.size());
	out.dragKept = !in.drag.buoyancyPerVolume.isZero();
	if (out.dragKept) out.drag.resize(in.particles.size());
	out.pressureGradient.clear();
}

void computeForcesOf(const ForceInputs& in, std::int64_t first, std::int64_t last, DragReport& report, StepForces& out)
{
	assembleDragRange(in.law, in.flowModel, in.drag, in.grid, in.field, in.particles, nullptr, first, last, out.force,
	                  out.dragKept ? &out.drag : nullptr, report);
}

} // namespace sfe
