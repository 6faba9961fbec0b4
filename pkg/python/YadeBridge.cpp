#include "YadeBridge.hpp"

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

StepReport YadeNativeBridge::step(FluidModel& model, const YadeScene& scene, const StepRequest& request) const
{
	const YadeStateSource source(abi, scene);
	YadeForceSink sink(abi, scene);
	return stepModel(model, source, sink, request);
}

} // namespace sfe::py
