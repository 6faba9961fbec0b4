#include "YadeBridge.hpp"

#include <algorithm>

namespace sfe::py {

namespace bp = boost::python;

std::int64_t YadeStateSource::markPresent(ParticleSet& ps, std::int64_t first, std::int64_t last) const
{
	std::int64_t gone = 0;
	for (std::int64_t p = first; p < last; ++p) {
		const bool present = abi.bodyExists(ps.ids[p], scene);
		ps.present[p] = present;
		gone += !present;
	}
	return gone;
}

void YadeStateSource::read(ParticleSet& ps, std::int64_t first, std::int64_t last, const ReadRequest& what, ReadScratch& scratch) const
{
	if (layout && !what.orientation) {
		for (std::int64_t p = first; p < last; ++p) {
			if (!ps.present[p]) continue;
			abi.readThroughLayout(*layout, scene, ps.ids[p], ps.position[p], ps.velocity[p]);
			if (what.contactForces) ps.otherForce[p] = abi.forceOf(scene, ps.ids[p]);
		}
		return;
	}
	scratch.ids.clear();
	scratch.slot.clear();
	scratch.ids.reserve(last - first);
	scratch.slot.reserve(last - first);
	for (std::int64_t p = first; p < last; ++p)
		if (ps.present[p]) scratch.ids.push_back(ps.ids[p]), scratch.slot.push_back(p);
	if (scratch.ids.empty()) return;
	const std::vector<double> state = abi.stateOf(scratch.ids);
	for (std::size_t k = 0; k < scratch.slot.size(); ++k) {
		const double* s = &state[13 * k];
		const std::int64_t p = scratch.slot[k];
		ps.position[p] = Eigen::Vector3d(s[0], s[1], s[2]);
		ps.velocity[p] = Eigen::Vector3d(s[3], s[4], s[5]);
		if (what.orientation) ps.orientation[p] = Eigen::Quaterniond(s[12], s[9], s[10], s[11]); // stored as x, y, z, w
		// Implicit drag: the contact forces of this step; unsynced, so one body's thread sums.
		if (what.contactForces) ps.otherForce[p] = abi.forceOf(scene, ps.ids[p]);
	}
}

void YadeForceSink::add(const ParticleSet& ps, const std::vector<Eigen::Vector3d>& force, std::int64_t first, std::int64_t last)
{
	for (std::int64_t p = first; p < last; ++p)
		if (ps.inRegion(p)) abi.addForce(scene, ps.ids[p], force[p]);
}

namespace {
	constexpr std::size_t learnedOn = 16, checkedOn = 4;
	constexpr long firstWait = 10, longestWait = 10000; // steps between attempts while no layout is learned

	// count existing bodies of the group, spread over it from `start`, or fewer if fewer exist.
	std::vector<int> spreadSample(const YadeAbi& abi, const YadeScene& scene, const ParticleSet& ps, std::size_t count, std::size_t start)
	{
		std::vector<int> sample;
		const std::size_t n = ps.size();
		for (std::size_t k = 0; k < n && sample.size() < count; ++k) {
			const int id = ps.ids[(start + k * std::max<std::size_t>(1, n / count)) % n];
			if (abi.bodyExists(id, scene) && std::find(sample.begin(), sample.end(), id) == sample.end()) sample.push_back(id);
		}
		return sample;
	}
}

bool YadeNativeBridge::prepareLayout(const FluidModel& model, const YadeScene& scene, bool fieldUpdate) const
{
	StateReading& r = reading;
	if (!r.enabled || model.particles.size() == 0) return false;
	const ParticleSet& ps = model.particles;
	const bool newGroup = r.group != ps.generation;
	if (r.layout.valid() && (newGroup || fieldUpdate)) {
		const std::vector<int> sample = newGroup ? spreadSample(abi, scene, ps, learnedOn, 0) : spreadSample(abi, scene, ps, checkedOn, r.nextChecked);
		r.nextChecked += 1 + ps.size() / 7; // a stride prime to most group sizes, so that the checks cover the group
		r.group = ps.generation;
		const int body = abi.layoutMismatch(r.layout, scene, sample);
		if (body < 0) return false;
		r.layout = StateLayout();
		r.enabled = false;
		r.note = "the state layout stopped matching getStateValuesFromIds on body " + std::to_string(body);
		return true;
	}
	if (!r.layout.valid() && (newGroup || ++r.stepsSinceAttempt >= r.nextAttempt)) {
		r.nextAttempt = newGroup ? firstWait : std::min(longestWait, 2 * r.nextAttempt);
		r.stepsSinceAttempt = 0;
		r.group = ps.generation;
		r.layout = abi.learnStateLayout(spreadSample(abi, scene, ps, learnedOn, 0), r.note);
	}
	return false;
}

StepReport YadeNativeBridge::step(FluidModel& model, const YadeScene& scene, const StepRequest& request) const
{
	const bool dropped = prepareLayout(model, scene, request.updateField);
	const bool throughLayout = reading.enabled && reading.layout.valid();
	const YadeStateSource source(abi, scene, throughLayout ? &reading.layout : nullptr);
	YadeForceSink sink(abi, scene);
	StepReport report = stepModel(model, source, sink, request);
	if (dropped) report.sourceFellBack = report.attention = true;
	return report;
}

} // namespace sfe::py
