// DiFelice: R. Di Felice, Int. J. Multiphase Flow 20 (1994) 153; the form of Zhou et al.,
// J. Fluid Mech. 661 (2010) 482, as written by CFDEMcoupling (model A) and MFiX:
//   Re_eps = eps d |w| / nu                       (Reynolds number on the superficial slip)
//   C_d0   = (0.63 + 4.8 / sqrt(Re_eps))^2          (Dallavalle single-sphere drag)
//   chi    = 3.7 - 0.65 exp(-(1.5 - log10 Re_eps)^2 / 2)
//   F      = 1/2 rho_f C_d0 (pi d^2/4) eps^(2 - chi) |w| w       (w = interstitial slip)
// Evaluated without 1/sqrt(Re):  nu C_d0 Re_eps = (0.63 sqrt(eps d |w|) + 4.8 sqrt(nu))^2, so
//   beta = (pi/8) rho d (0.63 sqrt(eps d |w|) + 4.8 sqrt(nu))^2 eps^(1 - chi),
// finite at w = 0 and at nu = 0. chi -> 3.7 at both ends of Re_eps. At eps = 1 it is the
// Dallavalle law. eps is clipped by the caller to [1 - volumeFractionMax, 1].
#pragma once

#include "DragInput.hpp"

namespace sfe {

struct DiFelice {
	static constexpr const char* name = "DiFelice";
	static constexpr const char* description = "Dallavalle's single sphere with Di Felice's void-fraction exponent"; // dragLaw's help
	static constexpr bool usesVoidFraction = true;
	static constexpr bool usesOrientation = false;
	static constexpr bool batched = false; // one particle at a time (DragAssembly)

	static double chi(double ReEps)
	{
		if (!(ReEps > 0.0) || std::isinf(ReEps)) return 3.7;
		const double t = 1.5 - std::log10(ReEps);
		return 3.7 - 0.65 * std::exp(-0.5 * t * t);
	}
	static double singleSphereCd(double Re)
	{
		const double s = 0.63 + 4.8 / std::sqrt(Re);
		return s * s;
	}

	double coefficient(const SlipInput& in, const FluidProperties& fluid, LawDiagnostics&) const
	{
		const double eps = in.voidFraction;
		const double s = 0.63 * std::sqrt(eps * in.diameter * in.slipSpeed) + 4.8 * std::sqrt(fluid.kinematicViscosity);
		const double ReEps = eps * reynoldsNumber(in, fluid);
		return quarterAreaDensity(in, fluid) / in.diameter * s * s * std::pow(eps, 1.0 - chi(ReEps));
	}
};

} // namespace sfe
