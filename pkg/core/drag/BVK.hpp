// BVK: R. Beetstra, M. A. van der Hoef, J. A. M. Kuipers, AIChE J. 53 (2007) 489, the
// monodisperse fit to lattice-Boltzmann drag in random arrays of spheres. With phi = 1 - eps and
//   Re  = eps d |w| / nu                                  (Reynolds number on the superficial slip)
//   F_d = 10 phi/eps^2 + eps^2 (1 + 1.5 sqrt(phi))
//       + 0.413 Re / (24 eps^2) * (1/eps + 3 phi eps + 8.4 Re^-0.343) / (1 + 10^(3 phi) Re^-(1 + 4 phi)/2),
//   F   = 3 pi mu d eps F_d w                              (w = interstitial slip: 3 pi mu d U_s F_d).
// F is the drag without the pressure-gradient force ("model A"), the convention of
// CFDEMcoupling-PFM's BeetstraDrag (dragCoefficient = F_d 3 pi nu rho eps d; model B divides by
// eps) and of MFiX's DRAG_BVK (F_Stokes = 18 mu eps / d^2, per solids volume, model A). It is the
// one that goes with buoyancy='pressureGradient': in a uniform bed the drag per volume is n F =
// eps (-dp/dx), so the Stokes term 10 phi/eps^2 gives the Carman-Kozeny pressure drop
// 180 mu phi^2 U / (eps^3 d^2), near Ergun's 150. Writing 3 pi mu d eps^2 F_d w (an older MFiX)
// would give eps times that pressure drop.
// At eps = 1 it is the law's own single-sphere fit, C_d Re / 24 = 1 + 0.413 Re/24 (1 + 8.4 Re^-0.343)
// / (1 + Re^-1/2): 6% below SchillerNaumann at Re = 1 to 10, 16% above at 100, 68% at 1000.
// Evaluated with mu Re = rho eps d |w| and the last fraction multiplied through by Re^a,
// a = (1 + 4 phi)/2 > 0.343, so that w = 0 (Re = 0) and nu = 0 (Re infinite) are finite.
// eps is clipped by the caller to [1 - volumeFractionMax, 1].
#pragma once

#include "DragInput.hpp"

namespace sfe {

struct BVK {
	static constexpr const char* name = "BVK";
	static constexpr const char* description = "dense suspensions: Beetstra, van der Hoef and Kuipers"; // dragLaw's help
	static constexpr bool usesVoidFraction = true;
	static constexpr bool usesOrientation = false;
	static constexpr bool batched = false; // one particle at a time (DragAssembly)

	// The Re-independent part of F_d (the Stokes-flow drag of the array).
	static double stokesPart(double eps)
	{
		const double phi = 1.0 - eps;
		return 10.0 * phi / (eps * eps) + eps * eps * (1.0 + 1.5 * std::sqrt(phi));
	}
	// (F_d - stokesPart) / Re: 0 at Re = 0, its Re -> infinity limit for an infinite Re.
	static double inertialSlope(double eps, double Re)
	{
		const double phi = 1.0 - eps, a = 0.5 * (1.0 + 4.0 * phi);
		const double prefactor = 0.413 / (24.0 * eps * eps), dense = 1.0 / eps + 3.0 * phi * eps;
		if (std::isinf(Re)) return prefactor * dense;
		const double Ra = std::pow(Re, a);
		return prefactor * (dense * Ra + 8.4 * std::pow(Re, a - 0.343)) / (Ra + std::pow(10.0, 3.0 * phi));
	}
	static double Fd(double eps, double Re) { return stokesPart(eps) + Re * inertialSlope(eps, Re); }

	double coefficient(const SlipInput& in, const FluidProperties& fluid, LawDiagnostics&) const
	{
		const double eps = in.voidFraction;
		const double ReEps = eps * reynoldsNumber(in, fluid);
		// 3 pi mu d eps F_d = 3 pi rho d eps (nu stokesPart + eps d |w| inertialSlope).
		return 3.0 * M_PI * fluid.density * in.diameter * eps
		       * (fluid.kinematicViscosity * stokesPart(eps) + eps * in.diameter * in.slipSpeed * inertialSlope(eps, ReEps));
	}
};

} // namespace sfe
