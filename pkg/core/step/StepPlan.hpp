// What the engine's last full step decided of the steps after it, and why each step that enters
// Python does. The host checks the plan once per step: a step the plan allows runs natively; any
// other enters the full step for the first reason that holds, in the order of StepReason.
#pragma once

#include <Eigen/Core>

#include <array>
#include <climits>
#include <string>
#include <vector>

namespace sfe {

// How a step ran: natively, or the reason it entered the full step (or, for report, Python after a
// native step). A reason a full step keeps for the steps after it (StepPlan::stay) comes first.
enum class StepReason : int {
	native,          // stepped wholly in the host's native code
	first,           // no full step has run yet
	unfinished,      // the last full step did not finish (an error)
	waiting,         // nothing to step yet: no particle, or nothing to size the grid by
	pythonBridge,    // the bridge is the Python one
	notPatched,      // the host's loop cannot call the native step
	distributed,     // yade.mpy: the collectives of a step are Python's
	predicateRegion, // the region is a yade.pack predicate, tested in Python
	regionMotion,    // the region moves by a callable regionMotion
	vtkSeries,       // vtkPeriod writes a series from Python
	settings,        // a setting changed
	engines,         // O.engines, or an engine's dead flag, was set from Python
	scene,           // another scene
	bodyCount,       // the scene's body count changed
	gap,             // the iterations did not follow one by one
	fieldUpdate,     // a field update that reads what only Python reads (a deforming cell, a changed or Python-read mesh)
	gravity,         // gravity or the integrators changed, or gravity is read again where no native step can
	periodicCell,    // the periodic cell is read again
	recorder,        // a VTKRecorder writes, and the fields are written beside it
	bodiesGone,      // bodies of the group were erased: the group is read again
	report,          // a native step's report needs a warning, a count or an error
	count_
};

constexpr int stepReasonCount = int(StepReason::count_);
// The names, in the order of StepReason.
const std::vector<std::string>& stepReasonNames();
// Throws std::invalid_argument naming the valid names.
StepReason stepReasonFromName(const std::string& name);

struct StepPlan {
	bool armed {false};
	StepReason unarmed {StepReason::first}; // why a step goes to Python while not armed
	long bodyCount {0};
	long lastIteration {LONG_MIN}; // the last iteration stepped
	long pythonFrom {LONG_MAX};    // from this iteration on, steps go to Python ...
	StepReason pythonFromReason {StepReason::gravity}; // ... for this reason
	long version {0};              // the settings version the plan was made for
	int interval {1};              // the field schedule: updates at multiples of it
	bool updateNeedsPython {false};
	// A region that moves at a constant velocity: its offset at time t is t * regionVelocity.
	bool regionMoves {false};
	Eigen::Vector3d regionVelocity {Eigen::Vector3d::Zero()};

	// Field updates fall on multiples of the interval, so a reloaded or restarted run keeps the schedule.
	static bool fieldDue(long iteration, int interval) { return iteration % interval == 0; }
	// Whether iteration follows last one by one (LONG_MIN: nothing stepped yet).
	static bool follows(long last, long iteration) { return last != LONG_MIN && iteration == last + 1; }

	// The armed plan for the steps after a full one.
	void arm(long bodies, long iteration, int fieldInterval, bool updateInPython, long pythonFromIteration, StepReason pythonFromWhy, long settingsVersion);
	// The steps after this one go to Python, for `why`.
	void stay(StepReason why);
	// native when the step at iteration may run natively in a scene of `bodies` bodies (sameScene:
	// the scene the plan was made in; currentVersion: the settings version now); else why not.
	StepReason reasonAt(long iteration, bool sameScene, long bodies, long currentVersion) const;
};

// Steps counted by how they ran.
struct StepCounts {
	std::array<long, stepReasonCount> n {};
	void add(StepReason r) { ++n[std::size_t(r)]; }
	long operator[](StepReason r) const { return n[std::size_t(r)]; }
};

} // namespace sfe
