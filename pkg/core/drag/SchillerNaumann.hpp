// SchillerNaumann: L. Schiller, A. Naumann, Z. Ver. Dtsch. Ing. 77 (1933) 318.
//   C_d = max(0.44, 24/Re (1 + 0.15 Re^0.687)),  Re = d |w| / nu  (interstitial slip, no voidage term)
// The max() form is continuous and switches to 0.44 at Re = 988.95 (as CFDEMcoupling; OpenFOAM
// switches at Re = 1000 instead). It is evaluated as C_d Re, which is finite at Re = 0:
//   beta = (pi/8) rho d * max(0.44 d |w|, 24 nu (1 + 0.15 Re^0.687)),
// so w = 0 gives F = 0, small Re gives Stokes drag 3 pi mu d w, and nu = 0 gives the 0.44 branch.
#pragma once

#include "DragInput.hpp"

#include <Eigen/Core>

namespace sfe {

struct SchillerNaumann {
	static constexpr const char* name = "SchillerNaumann";
	static constexpr const char* description = "a single sphere, by Schiller and Naumann"; // dragLaw's help
	static constexpr bool usesVoidFraction = false;
	static constexpr bool usesOrientation = false;
	static constexpr double newtonCd = 0.44;

	// C_d Re of the viscous branch, 24 (1 + 0.15 Re^0.687), from Re^0.687.
	static double viscousCdReOf(double powered) { return 24.0 * (1.0 + 0.15 * powered); }
	static double viscousCdRe(double Re) { return viscousCdReOf(std::pow(Re, 0.687)); }
	// C_d Re of the whole law; finite for every Re >= 0.
	static double CdRe(double Re) { return std::max(newtonCd * Re, viscousCdRe(Re)); }
	static double Cd(double Re) { return CdRe(Re) / Re; }

	double coefficient(const SlipInput& in, const FluidProperties& fluid, LawDiagnostics&) const
	{
		if (fluid.kinematicViscosity == 0.0) return quarterAreaDensity(in, fluid) / in.diameter * newtonCd * in.diameter * in.slipSpeed;
		return betaOf(in, fluid, std::pow(reynoldsNumber(in, fluid), 0.687));
	}
	// beta of a viscous fluid from Re^0.687: (pi/8) rho d max(0.44 d |w|, nu C_d Re).
	static double betaOf(const SlipInput& in, const FluidProperties& fluid, double powered)
	{
		const double prefactor = quarterAreaDensity(in, fluid) / in.diameter, newton = newtonCd * in.diameter * in.slipSpeed;
		return prefactor * std::max(newton, fluid.kinematicViscosity * viscousCdReOf(powered));
	}

	// coefficient() for up to maxBatch particles at once. Re^0.687 is evaluated on the whole batch as
	// exp(0.687 log Re), which Eigen vectorises with AVX (about 3.7 times faster than std::pow, to
	// 1e-15 relative); without wide vectors std::pow is the faster one and is kept.
	static constexpr bool batched = true;
	static constexpr int maxBatch = 256;
	void coefficients(const SlipInput* in, int count, const FluidProperties& fluid, double* beta, LawDiagnostics& diag) const
	{
		if (fluid.kinematicViscosity == 0.0 || count > maxBatch) {
			for (int k = 0; k < count; ++k) beta[k] = coefficient(in[k], fluid, diag);
			return;
		}
		using Batch = Eigen::Array<double, Eigen::Dynamic, 1, 0, maxBatch, 1>;
		Batch Re(count);
		for (int k = 0; k < count; ++k) Re[k] = reynoldsNumber(in[k], fluid);
#ifdef EIGEN_VECTORIZE_AVX
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized" // GCC 12 on Eigen's AVX-512 tail packets: a false positive
		const Batch powered = (0.687 * Re.log()).exp(); // Re = 0: exp(-inf) = 0
#pragma GCC diagnostic pop
#else
		const Batch powered = Re.pow(0.687);
#endif
		for (int k = 0; k < count; ++k) beta[k] = betaOf(in[k], fluid, powered[k]);
	}
};

} // namespace sfe
