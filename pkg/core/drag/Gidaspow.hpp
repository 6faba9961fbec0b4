// Gidaspow: D. Gidaspow, Multiphase Flow and Fluidization, Academic Press (1994); Ergun's
// packed-bed law in dense regions, Wen and Yu's in dilute ones, switched at eps = 0.8 as MFiX's
// GIDASPOW and CFDEMcoupling's GidaspowDrag do (Ergun for eps <= 0.8). Per unit volume, phi = 1 - eps:
//   eps <= 0.8:  beta = 150 phi^2 mu / (eps d^2) + 1.75 phi rho |w| / d
//   eps >  0.8:  beta = 3/4 C_d eps phi rho |w| / d  eps^-2.65,
//                C_d = SchillerNaumann on Re_eps = eps d |w| / nu (its max() form, see SchillerNaumann.hpp;
//                MFiX switches to 0.44 at Re_eps = 1000 instead, CFDEMcoupling never)
// and per particle beta_p = beta V_p / phi, F = beta_p w (w = interstitial slip):
//   Ergun:   beta_p = (pi/6) rho d (150 phi nu / eps + 1.75 d |w|)
//   Wen-Yu:  beta_p = (pi/8) rho d^2 C_d |w| eps^-1.65.
// beta is the drag without the pressure-gradient force ("model A": MFiX's F_gs = DgA EP_s,
// CFDEMcoupling's dragCoefficient = V_p betaP, model B dividing by eps), which goes with
// buoyancy='pressureGradient': in a uniform bed n F = beta w = eps (-dp/dx), so the Ergun branch
// gives exactly Ergun's pressure drop 150 mu phi^2 U / (eps^3 d^2) + 1.75 rho phi U^2 / (eps^3 d), U = eps w.
// The switch is discontinuous as published: at eps = 0.8 Wen-Yu is 0.867 times Ergun in Stokes
// flow and 0.268 times in the Newton regime. The caller clips eps to [1 - volumeFractionMax, 1];
// at eps = 1 Wen-Yu is SchillerNaumann.
#pragma once

#include "DragInput.hpp"
#include "SchillerNaumann.hpp"

namespace sfe {

struct Gidaspow {
	static constexpr const char* name = "Gidaspow";
	static constexpr const char* description = "dense suspensions: Ergun below eps = 0.8, Wen-Yu above"; // dragLaw's help
	static constexpr bool usesVoidFraction = true;
	static constexpr bool usesOrientation = false;
	static constexpr bool batched = false; // one particle at a time (DragAssembly)
	static constexpr double switchVoidFraction = 0.8;

	double coefficient(const SlipInput& in, const FluidProperties& fluid, LawDiagnostics&) const
	{
		const double eps = in.voidFraction, d = in.diameter, w = in.slipSpeed, nu = fluid.kinematicViscosity;
		if (eps <= switchVoidFraction)
			return M_PI / 6.0 * fluid.density * d * (150.0 * (1.0 - eps) * nu / eps + 1.75 * d * w);
		// C_d |w| = max(0.44 |w|, nu C_d Re_eps / (eps d)); nu = 0 leaves the Newton branch.
		const double newton = SchillerNaumann::newtonCd * w;
		const double cdSlip = nu == 0.0 ? newton : std::max(newton, nu / (eps * d) * SchillerNaumann::viscousCdRe(eps * d * w / nu));
		return quarterAreaDensity(in, fluid) * cdSlip * std::pow(eps, -1.65);
	}
};

} // namespace sfe
