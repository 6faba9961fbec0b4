// Zastawny: M. Zastawny, G. Mallouppas, F. Zhao, B. van Wachem, Int. J. Multiphase Flow 39 (2012) 227.
//   C_D    = C_D0 + (C_D90 - C_D0) sin^a0(phi)
//   C_D0   = a1 / Re^a2 + a3 / Re^a4,   C_D90 = a5 / Re^a6 + a7 / Re^a8
// Re and the area on the volume-equivalent diameter, phi = angle between the symmetry axis and w.
// Stated validity 0.1 <= Re <= 300. Outside it the law is extended and the particle counted:
// below 0.1 C_D Re is held at its value at 0.1 (linear, Stokes-like drag), above 300 C_D is held
// at its value at 300 (quadratic drag). w = 0 gives F = 0 and is not counted.
#pragma once

#include "Vocabulary.hpp"
#include "DragInput.hpp"
#include "LawParameter.hpp"

#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <optional>

namespace sfe {

struct Zastawny {
	static constexpr const char* name = "Zastawny";
	static constexpr const char* description = "non-spherical particles, by the coefficients a0..a8"; // dragLaw's help
	static constexpr bool usesVoidFraction = false;
	static constexpr bool usesOrientation = true;
	static constexpr bool batched = false; // one particle at a time (DragAssembly)
	static constexpr double minRe = 0.1, maxRe = 300.0;

	using Coefficients = std::array<double, 9>; // a0 .. a8
	// Ellipsoid aspect ratio 5:4 ("ellipsoid 2"), verified in two sources.
	static constexpr Coefficients ellipsoid5to4 {{1.95, 18.12, 1.023, 4.26, 0.384, 21.52, 0.990, 2.86, 0.260}};
	// Ellipsoid aspect ratio 5:2, from one source.
	static constexpr Coefficients ellipsoid5to2 {{2.0, 5.1, 0.48, 15.52, 1.05, 24.68, 0.98, 3.19, 0.21}};

	Coefficients a {ellipsoid5to4};
	// In the particle frame, rotated by its orientation; none: phi = 0 (spheres).
	std::optional<Eigen::Vector3d> symmetryAxis;

	static const LawParameters<Zastawny, 2> parameters;

	double Cd(double Re, double sinAngle) const
	{
		const double cd0 = a[1] / std::pow(Re, a[2]) + a[3] / std::pow(Re, a[4]);
		const double cd90 = a[5] / std::pow(Re, a[6]) + a[7] / std::pow(Re, a[8]);
		return cd0 + (cd90 - cd0) * std::pow(sinAngle, a[0]);
	}

	double coefficient(const SlipInput& in, const FluidProperties& fluid, LawDiagnostics& diag) const
	{
		if (in.slipSpeed == 0.0) return 0.0;
		const double Re = reynoldsNumber(in, fluid);
		const double prefactor = quarterAreaDensity(in, fluid); // (pi/8) rho d^2
		if (Re < minRe) {
			++diag.outOfRange;
			// C_D |w| = C_D Re nu / d with C_D Re frozen at Re = minRe.
			return prefactor * Cd(minRe, in.sinAngle) * minRe * fluid.kinematicViscosity / in.diameter;
		}
		if (Re > maxRe) {
			++diag.outOfRange;
			return prefactor * Cd(maxRe, in.sinAngle) * in.slipSpeed;
		}
		return prefactor * Cd(Re, in.sinAngle) * in.slipSpeed;
	}
};

// The published coefficient sets, by the name zastawnyCoefficients takes.
inline constexpr Vocabulary<Zastawny::Coefficients, 2> zastawnyShapes {
        "zastawnyCoefficients", {{{"ellipsoid5:4", Zastawny::ellipsoid5to4}, {"ellipsoid5:2", Zastawny::ellipsoid5to2}}}};

inline const LawParameters<Zastawny, 2> Zastawny::parameters {{
        {{"zastawnyCoefficients", {"ellipsoid5:4", {}}, {9, -INFINITY, true, false, zastawnyShapes.names(), false, "a0..a8"},
          "Zastawny a0..a8 in C_d = C_d0 + (C_d90 - C_d0) sin^a0 phi, C_d0 = a1/Re^a2 + a3/Re^a4, C_d90 = a5/Re^a6 + a7/Re^a8 "
          "(valid for 0.1 <= Re <= 300): the published sets 'ellipsoid5:4' and 'ellipsoid5:2' (ellipsoids of aspect ratio 5:4 and "
          "5:2, simplifiedfluid.ZASTAWNY_SHAPES) or 9 numbers [-]."},
         [](Zastawny& law, const ParameterValue& v) {
	         if (!v.word.empty())
		         law.a = zastawnyShapes.parse(v.word);
	         else
		         std::copy(v.numbers.begin(), v.numbers.end(), law.a.begin());
         },
         [](const Zastawny& law) { return ParameterValue {{}, {law.a.begin(), law.a.end()}}; }},
        {{"symmetryAxis", {}, {3, -INFINITY, true, true, {}, true, "(x, y, z)"},
          "Zastawny: the particle's symmetry axis in its own frame, rotated by its orientation; phi is the angle between it and "
          "the slip. None: phi = 0 for every particle, the axis along the slip (C_d0, not a sphere's drag)."},
         [](Zastawny& law, const ParameterValue& v) {
	         law.symmetryAxis = v.unset() ? std::nullopt : std::optional<Eigen::Vector3d>(Eigen::Vector3d(v.numbers[0], v.numbers[1], v.numbers[2]));
         },
         [](const Zastawny& law) {
	         if (!law.symmetryAxis) return ParameterValue {};
	         const Eigen::Vector3d& x = *law.symmetryAxis;
	         return ParameterValue {{}, {x[0], x[1], x[2]}};
         }},
}};

} // namespace sfe
