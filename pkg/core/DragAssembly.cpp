#include "DragAssembly.hpp"
#include "VoidFractionInterpolation.hpp"

#include <stdexcept>

namespace sfe {

namespace {
	template <class Law>
	DragReport assemble(const Law& law, const DragSettings& s, const GridGeometry& grid, const FluidField& field,
	                    const ParticleSet& particles, const std::vector<Eigen::Vector3d>* otherAcceleration,
	                    std::vector<Eigen::Vector3d>& force, std::vector<Eigen::Vector3d>* dragOut)
	{
		const auto n = std::int64_t(particles.size());
		force.resize(n);
		if (dragOut) dragOut->resize(n);
		std::int64_t outOfRange = 0, nonFinite = 0, inside = 0;
		double minTau = INFINITY;
#pragma omp parallel for reduction(+ : outOfRange, nonFinite, inside) reduction(min : minTau) schedule(static)
		for (std::int64_t p = 0; p < n; ++p) {
			const std::int64_t c = particles.cell[p];
			if (c == ParticleSet::outsideRegion) {
				force[p].setZero();
				if (dragOut) (*dragOut)[p].setZero();
				continue;
			}
			++inside;
			const bool stored = c >= 0; // else an empty cell off the stored block
			Eigen::Vector3d w = -particles.velocity[p];
			w[grid.axis] += stored ? field.fluidVelocity[c] : field.emptyCellVelocityOfLevel(particles.level[p]);
			SlipInput in;
			in.diameter = 2 * particles.radius[p];
			in.slipSpeed = w.norm();
			if constexpr (Law::usesVoidFraction) {
				in.voidFraction = s.voidfractionCorrection ? interpolateVoidFraction(grid, field, particles.position[p])
				                                           : 1.0 - (stored ? field.volumeFraction[c] : 0.0);
			}
			if constexpr (Law::usesOrientation) {
				if (s.symmetryAxis && in.slipSpeed > 0) {
					const Eigen::Vector3d axis = particles.orientation[p] * *s.symmetryAxis;
					in.sinAngle = std::min(1.0, axis.cross(w).norm() / (axis.norm() * in.slipSpeed));
				}
			}
			LawDiagnostics diag;
			const double beta = s.attenuate * law.coefficient(in, s.fluid, diag);
			outOfRange += diag.outOfRange;
			const double m = particles.mass.empty() ? 0.0 : particles.mass[p];
			if (m > 0 && beta > 0) minTau = std::min(minTau, m / beta);
			Eigen::Vector3d drag = beta * w;
			if (s.implicit && m > 0) {
				const Eigen::Vector3d a = otherAcceleration ? (*otherAcceleration)[p] : Eigen::Vector3d::Zero();
				drag = exponentialDrag(m, beta, w, a.allFinite() ? a : Eigen::Vector3d::Zero(), s.timeStep);
			}
			Eigen::Vector3d f = drag + s.buoyancyPerVolume * ParticleSet::volumeOf(particles.radius[p]);
			if (!f.allFinite()) {
				++nonFinite;
				f.setZero();
				drag.setZero();
			}
			force[p] = f;
			if (dragOut) (*dragOut)[p] = drag;
		}
		DragReport report;
		report.law.outOfRange = outOfRange;
		report.nonFinite = nonFinite;
		report.inside = inside;
		report.minResponseTime = minTau;
		return report;
	}
}

DragReport assembleDrag(const DragLaw& law, const DragSettings& settings, const GridGeometry& grid, const FluidField& field,
                        const ParticleSet& particles, const std::vector<Eigen::Vector3d>* otherAcceleration,
                        std::vector<Eigen::Vector3d>& force, std::vector<Eigen::Vector3d>* drag)
{
	if (settings.implicit && !(settings.timeStep > 0)) throw std::invalid_argument("dragIntegration='implicit' needs a positive time step");
	return std::visit([&](const auto& l) { return assemble(l, settings, grid, field, particles, otherAcceleration, force, drag); }, law);
}

} // namespace sfe
