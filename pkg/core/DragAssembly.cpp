#include "DragAssembly.hpp"
#include "VoidFractionInterpolation.hpp"

#include <stdexcept>

namespace sfe {

namespace {
	// Particles go through the law in chunks, so a law with a batch form (SchillerNaumann's Re^0.687,
	// vectorised where the CPU allows) evaluates a whole chunk at once; the others loop.
	constexpr int chunkSize = 128;

	template <class Law> void coefficients(const Law& law, const SlipInput* in, int count, const FluidProperties& fluid, double* beta, LawDiagnostics& diag)
	{
		if constexpr (Law::batched)
			law.coefficients(in, count, fluid, beta, diag);
		else
			for (int k = 0; k < count; ++k) beta[k] = law.coefficient(in[k], fluid, diag);
	}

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
		const std::int64_t chunks = (n + chunkSize - 1) / chunkSize;
#pragma omp parallel for reduction(+ : outOfRange, nonFinite, inside) reduction(min : minTau) schedule(static)
		for (std::int64_t chunk = 0; chunk < chunks; ++chunk) {
			SlipInput in[chunkSize];
			Eigen::Vector3d slip[chunkSize];
			std::int64_t which[chunkSize];
			double beta[chunkSize];
			int count = 0;
			for (std::int64_t p = chunk * chunkSize; p < std::min(n, (chunk + 1) * chunkSize); ++p) {
				const std::int64_t c = particles.cell[p];
				if (c == ParticleSet::outsideRegion) {
					force[p].setZero();
					if (dragOut) (*dragOut)[p].setZero();
					continue;
				}
				const bool stored = c >= 0; // else an empty cell off the stored block
				Eigen::Vector3d w = -particles.velocity[p];
				w[grid.axis] += stored ? field.fluidVelocity[c] : field.emptyCellVelocityOfLevel(particles.level[p]);
				SlipInput& i = in[count];
				i = SlipInput();
				i.diameter = 2 * particles.radius[p];
				i.slipSpeed = w.norm();
				if constexpr (Law::usesVoidFraction) {
					i.voidFraction = s.voidfractionCorrection ? interpolateVoidFraction(grid, field, particles.position[p])
					                                          : 1.0 - (stored ? field.volumeFraction[c] : 0.0);
				}
				if constexpr (Law::usesOrientation) {
					if (s.symmetryAxis && i.slipSpeed > 0) {
						const Eigen::Vector3d axis = particles.orientation[p] * *s.symmetryAxis;
						i.sinAngle = std::min(1.0, axis.cross(w).norm() / (axis.norm() * i.slipSpeed));
					}
				}
				slip[count] = w;
				which[count++] = p;
			}
			inside += count;
			LawDiagnostics diag;
			coefficients(law, in, count, s.fluid, beta, diag);
			outOfRange += diag.outOfRange;
			for (int k = 0; k < count; ++k) {
				const std::int64_t p = which[k];
				const Eigen::Vector3d& w = slip[k];
				const double b = s.attenuate * beta[k];
				const double m = particles.mass.empty() ? 0.0 : particles.mass[p];
				if (m > 0 && b > 0) minTau = std::min(minTau, m / b);
				Eigen::Vector3d drag = b * w;
				if (s.implicit && m > 0) {
					const Eigen::Vector3d a = otherAcceleration ? (*otherAcceleration)[p] : Eigen::Vector3d::Zero();
					drag = exponentialDrag(m, b, w, a.allFinite() ? a : Eigen::Vector3d::Zero(), s.timeStep);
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
