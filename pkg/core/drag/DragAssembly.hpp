// The one particle loop (doc/model.md sections 5 and 6): fluid state at the particle, slip, the law's
// coefficient, attenuation and buoyancy. The loop is compiled once per law and flow model, so each
// law pays only for what it uses (no Re for constCd, no void-fraction interpolation for a law that
// does not read eps, no orientation without Zastawny), and the fluid velocity at a particle is read
// as the flow model stores it, with no test per particle.
#pragma once

#include "grid/FieldInterpolation.hpp"
#include "flow/FluidField.hpp"
#include "ImplicitDrag.hpp"
#include "step/ParticleSet.hpp"
#include "Vocabulary.hpp"
#include "DragLaw.hpp"
#include "flow/FlowModel.hpp"

#include <algorithm>
#include <optional>

namespace sfe {

// dragIntegration: DragOptions::implicit.
inline constexpr Vocabulary<bool, 2> dragIntegrations {"dragIntegration", {{{"explicit", false}, {"implicit", true}}}};

// What the user chooses of the drag (part of the model's settings, ModelSettings.hpp).
struct DragOptions {
	FluidProperties fluid;
	double attenuate {1};
	bool voidfractionCorrection {true};
	FieldInterpolation interpolation {FieldInterpolation::cell}; // of the fluid velocity (and the pressure gradient)
	bool implicit {false};                                        // dragIntegration='implicit' (ImplicitDrag.hpp)
};

// The options with what the scene gives a step: gravity's terms and the time step.
struct DragSettings : DragOptions {
	Eigen::Vector3d buoyancyPerVolume {Eigen::Vector3d::Zero()}; // -rho_f g for hydrostatic buoyancy
	double timeStep {0};                                          // dt of the step the force acts over [s]
	Eigen::Vector3d gravity {Eigen::Vector3d::Zero()};            // part of the other acceleration, implicit only
};

struct DragReport {
	LawDiagnostics law;
	std::int64_t nonFinite {0}; // particles whose force came out NaN/inf and was set to zero
	std::int64_t inside {0};
	// The smallest particle response time m / (attenuate beta) [s] (infinite when none is defined:
	// no mass, or no drag), against which an explicit step is checked.
	double minResponseTime {INFINITY};
	void merge(const DragReport& o)
	{
		law.outOfRange += o.law.outOfRange, nonFinite += o.nonFinite, inside += o.inside;
		minResponseTime = std::min(minResponseTime, o.minResponseTime);
	}
};

// Writes force[p] (drag and buoyancy) and, when drag is given, drag[p] (drag alone) for every
// particle, zero outside the region or when gone. Each array is written once: the loop is bound by
// memory traffic at large N. With settings.implicit, otherAcceleration[p] is a_o (nullptr: 0);
// particles without a mass get the explicit drag. flowModel is the one that wrote the field.
DragReport assembleDrag(const DragLaw& law, const FlowModel& flowModel, const DragSettings& settings, const GridGeometry& grid, const FluidField& field,
                        const ParticleSet& particles, const std::vector<Eigen::Vector3d>* otherAcceleration,
                        std::vector<Eigen::Vector3d>& force, std::vector<Eigen::Vector3d>* drag = nullptr);
// assembleDrag for the particles [first, last) only, from any thread, into arrays already sized to
// the group; adds to report. For a bridge that applies each part as soon as it is computed.
void assembleDragRange(const DragLaw& law, const FlowModel& flowModel, const DragSettings& settings, const GridGeometry& grid, const FluidField& field,
                       const ParticleSet& particles, const std::vector<Eigen::Vector3d>* otherAcceleration, std::int64_t first,
                       std::int64_t last, std::vector<Eigen::Vector3d>& force, std::vector<Eigen::Vector3d>* drag, DragReport& report);

} // namespace sfe
