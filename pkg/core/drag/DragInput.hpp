// What a drag law sees of one particle. Every law returns beta [N s/m] with F = beta * w, so the
// particle loop is written once (DragAssembly) and a law never touches the scene.
#pragma once

#include <cmath>
#include <cstdint>

namespace sfe {

struct FluidProperties {
	double density {0};            // rho_f [kg/m^3]
	double kinematicViscosity {0}; // nu [m^2/s]
};

struct SlipInput {
	double diameter {0};     // d [m]: sphere diameter, or volume-equivalent diameter
	double slipSpeed {0};    // |w| = |u_f - v_p| [m/s]
	double voidFraction {1}; // eps [-] at the particle
	double sinAngle {0};     // sin(phi), phi = angle between the symmetry axis and w
};

// Counts what a law did outside its stated validity (reported through the verbosity rule).
struct LawDiagnostics {
	std::int64_t outOfRange {0};
};

// Re = d |w| / nu; infinite for an inviscid fluid with slip, zero without slip.
inline double reynoldsNumber(const SlipInput& in, const FluidProperties& fluid)
{
	if (in.slipSpeed == 0.0) return 0.0;
	if (fluid.kinematicViscosity == 0.0) return INFINITY;
	return in.diameter * in.slipSpeed / fluid.kinematicViscosity;
}

// pi/8 rho_f d^2: the prefactor of F = 1/2 rho_f C_d (pi d^2 / 4) |w| w = (pi/8) rho d^2 C_d |w| w.
inline double quarterAreaDensity(const SlipInput& in, const FluidProperties& fluid)
{
	return 0.125 * M_PI * fluid.density * in.diameter * in.diameter;
}

} // namespace sfe
