#include "DragAssembly.hpp"
#include "grid/FieldInterpolation.hpp"
#include "grid/FineVoidFraction.hpp"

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

	// One chunk of at most chunkSize particles [first, last), the fluid velocity read as the flow model Flow stores it.
	template <class Law, class Flow>
	void assembleChunk(const Law& law, const DragSettings& s, const GridGeometry& grid, const FluidField& field,
	                   const ParticleSet& particles, const std::vector<Eigen::Vector3d>* otherAcceleration, std::int64_t first,
	                   std::int64_t last, std::vector<Eigen::Vector3d>& force, std::vector<Eigen::Vector3d>* dragOut, DragReport& total)
	{
		// Counted in a local, merged once: through the caller's reference every particle would
		// reload and store the counters, as a force store might alias them.
		DragReport report;
		SlipInput in[chunkSize];
		Eigen::Vector3d slip[chunkSize];
		std::int64_t which[chunkSize];
		double beta[chunkSize];
		int count = 0;
		for (std::int64_t p = first; p < last; ++p) {
			const std::int64_t c = particles.cell[p];
			if (c == ParticleSet::outsideRegion) {
				force[p].setZero();
				if (dragOut) (*dragOut)[p].setZero();
				continue;
			}
			const bool stored = c >= 0; // else an empty cell off the stored block
			Eigen::Vector3d w = -particles.velocity[p];
			double fineEps = 0; // the finer void fraction, when there is one
			if (field.hasFineVoidFraction()) {
				const Eigen::Vector3d& x = particles.position[p];
				fineEps = fineVoidFractionAt(field, x, ParticleSet::volumeOf(particles.radius[p]), grid.cellVolume());
				Flow::addFluxAt(grid, field, x, fineEps, w);
			} else if (s.interpolation == FieldInterpolation::trilinear)
				Flow::addVelocityAt(grid, field, particles.position[p], w);
			else
				Flow::addVelocityOfCell(grid, field, c, particles.level[p], w);
			SlipInput& i = in[count];
			i = SlipInput();
			i.diameter = 2 * particles.radius[p];
			i.slipSpeed = w.norm();
			if constexpr (Law::usesVoidFraction) {
				i.voidFraction = fineEps > 0 ? fineEps
				               : s.voidfractionCorrection ? interpolateVoidFraction(grid, field, particles.position[p])
				                                          : 1.0 - (stored ? field.volumeFraction[c] : 0.0);
			}
			if constexpr (Law::usesOrientation) {
				if (law.symmetryAxis && i.slipSpeed > 0) {
					const Eigen::Vector3d axis = particles.orientation[p] * *law.symmetryAxis;
					i.sinAngle = std::min(1.0, axis.cross(w).norm() / (axis.norm() * i.slipSpeed));
				}
			}
			slip[count] = w;
			which[count++] = p;
		}
		report.inside += count;
		coefficients(law, in, count, s.fluid, beta, report.law);
		for (int k = 0; k < count; ++k) {
			const std::int64_t p = which[k];
			const Eigen::Vector3d& w = slip[k];
			const double b = s.attenuate * beta[k];
			const double m = particles.mass.empty() ? 0.0 : particles.mass[p];
			if (m > 0 && b > 0) report.minResponseTime = std::min(report.minResponseTime, m / b);
			Eigen::Vector3d drag = b * w;
			if (s.implicit && m > 0) {
				const Eigen::Vector3d a = otherAcceleration ? (*otherAcceleration)[p] : Eigen::Vector3d::Zero();
				drag = exponentialDrag(m, b, w, a.allFinite() ? a : Eigen::Vector3d::Zero(), s.timeStep);
			}
			Eigen::Vector3d f = drag + s.buoyancyPerVolume * ParticleSet::volumeOf(particles.radius[p]);
			if (!f.allFinite()) {
				++report.nonFinite;
				f.setZero();
				drag.setZero();
			}
			force[p] = f;
			if (dragOut) (*dragOut)[p] = drag;
		}
		total.merge(report);
	}

	template <class Law, class Flow>
	void assembleRange(const Law& law, const DragSettings& s, const GridGeometry& grid, const FluidField& field,
	                   const ParticleSet& particles, const std::vector<Eigen::Vector3d>* otherAcceleration, std::int64_t first,
	                   std::int64_t last, std::vector<Eigen::Vector3d>& force, std::vector<Eigen::Vector3d>* dragOut, DragReport& report)
	{
		for (std::int64_t begin = first; begin < last; begin += chunkSize)
			assembleChunk<Law, Flow>(law, s, grid, field, particles, otherAcceleration, begin, std::min(last, begin + chunkSize), force, dragOut, report);
	}

	void checkSettings(const DragSettings& settings)
	{
		if (settings.implicit && !(settings.timeStep > 0)) throw std::invalid_argument("dragIntegration='implicit' needs a positive time step");
	}
}

DragReport assembleDrag(const DragLaw& law, const FlowModel& flowModel, const DragSettings& settings, const GridGeometry& grid, const FluidField& field,
                        const ParticleSet& particles, const std::vector<Eigen::Vector3d>* otherAcceleration,
                        std::vector<Eigen::Vector3d>& force, std::vector<Eigen::Vector3d>* drag)
{
	checkSettings(settings);
	const auto n = std::int64_t(particles.size());
	force.resize(n);
	if (drag) drag->resize(n);
	const std::int64_t chunks = (n + chunkSize - 1) / chunkSize;
	DragReport report;
	std::visit(
	        [&](const auto& l, const auto& flow) {
		        using Law = std::decay_t<decltype(l)>;
		        using Flow = std::decay_t<decltype(flow)>;
#pragma omp parallel
		        {
			        DragReport mine;
#pragma omp for schedule(static) nowait
			        for (std::int64_t chunk = 0; chunk < chunks; ++chunk)
				        assembleChunk<Law, Flow>(l, settings, grid, field, particles, otherAcceleration, chunk * chunkSize,
				                      std::min(n, (chunk + 1) * chunkSize), force, drag, mine);
#pragma omp critical(sfeDragReport)
			        report.merge(mine);
		        }
	        },
	        law, flowModel);
	return report;
}

void assembleDragRange(const DragLaw& law, const FlowModel& flowModel, const DragSettings& settings, const GridGeometry& grid, const FluidField& field,
                       const ParticleSet& particles, const std::vector<Eigen::Vector3d>* otherAcceleration, std::int64_t first,
                       std::int64_t last, std::vector<Eigen::Vector3d>& force, std::vector<Eigen::Vector3d>* drag, DragReport& report)
{
	checkSettings(settings);
	std::visit(
	        [&](const auto& l, const auto& flow) {
		        assembleRange<std::decay_t<decltype(l)>, std::decay_t<decltype(flow)>>(l, settings, grid, field, particles, otherAcceleration, first,
		                                                                                last, force, drag, report);
	        },
	        law, flowModel);
}

} // namespace sfe
