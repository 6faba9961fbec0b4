// constCd: C_d fixed by the user. F = 1/2 rho_f Cd (pi d^2/4) |w| w. No Reynolds number.
#pragma once

#include "DragInput.hpp"

namespace sfe {

struct ConstantCd {
	static constexpr const char* name = "constCd";
	static constexpr bool usesVoidFraction = false;
	static constexpr bool usesOrientation = false;
	static constexpr bool batched = false; // one particle at a time (DragAssembly)

	double Cd {0};

	double coefficient(const SlipInput& in, const FluidProperties& fluid, LawDiagnostics&) const
	{
		return quarterAreaDensity(in, fluid) * Cd * in.slipSpeed;
	}
};

} // namespace sfe
