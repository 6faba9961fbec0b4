// What the native steps watch of the scene's gravity: the NewtonIntegrators of O.engines, their
// gravity through NewtonIntegrator::computeAccel and their dead flag through YADE's memory
// (YadeAbi::IntegratorLayout). The full step hands over every
// NewtonIntegrator in O.engines and what it read of each; a native step goes to Python, for StepReason::gravity, when
// O.engines holds other engines than then, or any of those integrators has another gravity or dead
// flag than then. The first live one among them is the gravity the model was configured with, so
// that a native step either steps with the scene's gravity or hands the step to Python.
#pragma once

#include "YadeBridge.hpp"

#include <vector>

namespace sfe::py {

class GravityWatch {
public:
	// With the GIL. Watches integrators (a list of yade.wrapper.NewtonIntegrator, those of O.engines
	// in order) on the bridge's layout; "" when watched, else why not (then nothing is watched). Each
	// integrator is read through the layout and must give exactly the gravity and dead flag Python
	// reads of it now. seen: each one's (gravity, dead) when the model was configured with them, the
	// values the native steps compare with; where O.engines' exact NewtonIntegrators are not
	// integrators any more, the first native step goes to Python.
	std::string watch(const YadeNativeBridge& bridge, const boost::python::list& integrators, const boost::python::list& seen);
	// With the GIL: watches nothing, and lets the integrators go.
	void clear();
	bool active() const { return abi != nullptr; }
	// Without the GIL: whether O.engines or the watched integrators changed since watch().
	bool changed() const;

private:
	struct Watched {
		const void* object;
		Eigen::Vector3d gravity;
		bool dead;
	};
	const YadeAbi* abi {nullptr};
	IntegratorLayout layout;
	std::vector<boost::python::object> kept; // keeps each watched integrator alive
	std::vector<Watched> watched;
	std::vector<const void*> engines; // O.engines' objects when watched
	bool changedBefore {false};       // O.engines changed between the model's read and the watch
	mutable std::vector<const void*> current;
};

} // namespace sfe::py
