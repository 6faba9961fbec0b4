// dragIntegration='implicit' (doc/model.md section 7). Over one step the drag is taken from the exact
// solution of
//   m dv/dt = beta (u - v) + m a_o,      beta frozen, tau = m / beta,
// where a_o is the particle's other (non-drag) acceleration of this step: gravity, the forces YADE
// already holds for the body when the engine runs (contacts), and the engine's own buoyancy and
// pressure force. The force whose step gives that solution is
//   F = q beta w + m a_o (q - 1),        q = (1 - exp(-x)) / x,  x = dt / tau.
// With a_o = 0 this is the form m w (1 - exp(-dt/tau)) / dt. It is stable for any dt / tau;
// F -> beta w as dt / tau -> 0; and v = const only where beta w = -m a_o, the terminal velocity, at
// any dt / tau (that form alone settles at g dt / (1 - exp(-x)) under gravity).
#pragma once

#include <Eigen/Core>
#include <cmath>

namespace sfe {

inline Eigen::Vector3d exponentialDrag(double mass, double beta, const Eigen::Vector3d& w, const Eigen::Vector3d& otherAcceleration,
                                       double timeStep)
{
	const double x = timeStep * beta / mass;
	const double q = x < 1e-8 ? 1.0 - 0.5 * x : -std::expm1(-x) / x;
	return q * beta * w + mass * (q - 1.0) * otherAcceleration;
}

} // namespace sfe
