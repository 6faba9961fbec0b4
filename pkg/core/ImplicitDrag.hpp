// dragIntegration='implicit' (MODEL.md section 7). Over one step the drag is taken from the exact
// solution of
//   m dv/dt = beta (u - v) + m a_o,      beta frozen, tau = m / beta,
// where a_o is the particle's other (non-drag) acceleration: gravity, contacts, buoyancy. YADE does
// not hand those forces to an engine, so a_o is measured from the last step,
//   a_o = (v_n - v_{n-1}) / dt_{n-1} - F_{n-1} / m,
// which is exact while the other forces stay constant. The force whose step gives that solution is
//   F = q beta w + m a_o (q - 1),        q = (1 - exp(-x)) / x,  x = dt / tau.
// With a_o = 0 (the first step, no history) this is MODEL.md's m w (1 - exp(-dt/tau)) / dt. It is
// stable for any dt / tau; F -> beta w as dt / tau -> 0; and v = const only where beta w = -m a_o,
// the terminal velocity, at any dt / tau (MODEL.md's form alone settles at g dt / (1 - exp(-x))).
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <vector>

namespace sfe {

inline Eigen::Vector3d exponentialDrag(double mass, double beta, const Eigen::Vector3d& w, const Eigen::Vector3d& otherAcceleration,
                                       double timeStep)
{
	const double x = timeStep * beta / mass;
	const double q = x < 1e-8 ? 1.0 - 0.5 * x : -std::expm1(-x) / x;
	return q * beta * w + mass * (q - 1.0) * otherAcceleration;
}

// The velocity and drag of each particle at one step, for the a_o of the next.
struct DragStepRecord {
	std::int64_t iteration {-2};
	double timeStep {0};
	std::vector<Eigen::Vector3d> velocity, drag;
};

// The last two recorded steps: computing the forces of a step again (same iteration) reuses the
// step before it, and any gap in the iterations drops the history.
struct DragHistory {
	DragStepRecord previous, current;

	// The record of iteration - 1 (nullptr: none), after moving on to `iteration`.
	const DragStepRecord* before(std::int64_t iteration, std::size_t particles)
	{
		if (current.iteration == iteration - 1) previous = std::move(current), current = DragStepRecord();
		const bool valid = previous.iteration == iteration - 1 && previous.velocity.size() == particles && previous.timeStep > 0;
		return valid ? &previous : nullptr;
	}
	void record(std::int64_t iteration, double timeStep, const std::vector<Eigen::Vector3d>& velocity, const std::vector<Eigen::Vector3d>& drag)
	{
		current.iteration = iteration;
		current.timeStep = timeStep;
		current.velocity = velocity;
		current.drag = drag;
	}
	void clear() { previous = current = DragStepRecord(); }
};

} // namespace sfe
