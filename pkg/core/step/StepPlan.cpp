#include "StepPlan.hpp"

#include <stdexcept>

namespace sfe {

const std::vector<std::string>& stepReasonNames()
{
	static const std::vector<std::string> names {"native",       "first",       "unfinished", "waiting",    "pythonBridge",
	                                             "notPatched",   "distributed", "predicateRegion", "regionMotion", "vtkSeries",
	                                             "settings",     "engines",     "scene",      "bodyCount",  "gap",        "fieldUpdate",
	                                             "gravity",      "periodicCell", "recorder",   "bodiesGone", "report"};
	return names;
}

StepReason stepReasonFromName(const std::string& name)
{
	const auto& names = stepReasonNames();
	for (std::size_t k = 0; k < names.size(); ++k)
		if (names[k] == name) return StepReason(k);
	std::string valid;
	for (const auto& n : names) valid += (valid.empty() ? "" : ", ") + n;
	throw std::invalid_argument("step reason: unknown '" + name + "'; valid: " + valid);
}

void StepPlan::arm(long bodies, long iteration, int fieldInterval, bool updateInPython, long pythonFromIteration, StepReason pythonFromWhy,
                   long settingsVersion)
{
	if (fieldInterval < 1) throw std::invalid_argument("StepPlan::arm: the field interval must be at least 1");
	armed = true;
	bodyCount = bodies;
	lastIteration = iteration;
	interval = fieldInterval;
	updateNeedsPython = updateInPython;
	pythonFrom = pythonFromIteration;
	pythonFromReason = pythonFromWhy;
	version = settingsVersion;
}

void StepPlan::stay(StepReason why)
{
	armed = false;
	unarmed = why;
}

StepReason StepPlan::reasonAt(long iteration, bool sameScene, long bodies, long currentVersion) const
{
	if (!armed) return unarmed;
	if (currentVersion != version) return StepReason::settings;
	if (!sameScene) return StepReason::scene;
	if (bodies != bodyCount) return StepReason::bodyCount;
	if (!follows(lastIteration, iteration)) return StepReason::gap;
	if (iteration >= pythonFrom) return pythonFromReason;
	if (updateNeedsPython && fieldDue(iteration, interval)) return StepReason::fieldUpdate;
	return StepReason::native;
}

} // namespace sfe
