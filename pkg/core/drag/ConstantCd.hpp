// constCd: C_d fixed by the user. F = 1/2 rho_f Cd (pi d^2/4) |w| w. No Reynolds number.
#pragma once

#include "DragInput.hpp"
#include "LawParameter.hpp"

namespace sfe {

struct ConstantCd {
	static constexpr const char* name = "constCd";
	static constexpr const char* description = "a fixed drag coefficient Cd"; // dragLaw's help
	static constexpr bool usesVoidFraction = false;
	static constexpr bool usesOrientation = false;
	static constexpr bool batched = false; // one particle at a time (DragAssembly)

	double Cd {0}; // 0: not given (the law has no default; it must be given)

	static inline const LawParameters<ConstantCd, 1> parameters {{
	        {{"Cd", {}, positiveNumbers(1), "Drag coefficient for 'constCd' [-]; required by that law."},
	         [](ConstantCd& law, const ParameterValue& v) { law.Cd = v.numbers[0]; },
	         [](const ConstantCd& law) { return law.Cd > 0 ? ParameterValue {{}, {law.Cd}} : ParameterValue {}; }},
	}};

	double coefficient(const SlipInput& in, const FluidProperties& fluid, LawDiagnostics&) const
	{
		return quarterAreaDensity(in, fluid) * Cd * in.slipSpeed;
	}
};

} // namespace sfe
