#include "PythonBridge.hpp"

namespace sfe::py {

std::int64_t PythonStateSource::markPresent(ParticleSet& ps, std::int64_t first, std::int64_t last) const
{
	if (first != 0 || last != std::int64_t(ps.size())) throw std::logic_error("PythonStateSource: reads the whole group at once");
	const std::size_t n = ps.size();
	const bp::tuple read = bp::extract<bp::tuple>(bridge.attr("readState")(toNumpy(ps.ids, {Py_intptr_t(n)}), ps.otherForce.size() == n));
	const auto* present = checkedData<std::uint8_t>(bp::extract<np::ndarray>(read[0]), n, 0, "present");
	state = read[1];
	contactForces = read[2];
	std::int64_t gone = 0;
	for (std::size_t p = 0; p < n; ++p) {
		ps.present[p] = present[p];
		gone += !present[p];
	}
	return gone;
}

void PythonStateSource::read(ParticleSet& ps, std::int64_t, std::int64_t, const ReadRequest& what, ReadScratch&) const
{
	const std::size_t n = ps.size();
	const double* s = checkedData<double>(bp::extract<np::ndarray>(state), n, 10, "state");
	const double* f = what.contactForces ? checkedData<double>(bp::extract<np::ndarray>(contactForces), n, 3, "contactForces") : nullptr;
	for (std::size_t p = 0; p < n; ++p) {
		if (!ps.present[p]) continue;
		const double* x = s + 10 * p;
		ps.position[p] = Eigen::Vector3d(x[0], x[1], x[2]);
		ps.velocity[p] = Eigen::Vector3d(x[3], x[4], x[5]);
		if (what.orientation) ps.orientation[p] = Eigen::Quaterniond(x[9], x[6], x[7], x[8]);
		if (f) ps.otherForce[p] = Eigen::Vector3d(f[3 * p], f[3 * p + 1], f[3 * p + 2]);
	}
	state = contactForces = bp::object();
}

void PythonForceSink::add(const ParticleSet& ps, const std::vector<Eigen::Vector3d>& force, std::int64_t first, std::int64_t last)
{
	std::vector<int> ids;
	std::vector<Eigen::Vector3d> forces;
	for (std::int64_t p = first; p < last; ++p)
		if (ps.inRegion(p)) ids.push_back(ps.ids[p]), forces.push_back(force[p]);
	if (ids.empty()) return;
	bridge.attr("addForces")(toNumpy(ids, {Py_intptr_t(ids.size())}), toNumpy(forces, {Py_intptr_t(forces.size())}));
}

std::vector<std::uint8_t> PythonRegionTest::keep(const ParticleSet& ps) const
{
	const std::size_t n = ps.size();
	std::vector<std::uint8_t> inRegion(n);
	for (std::size_t p = 0; p < n; ++p) inRegion[p] = ps.inRegion(p);
	const np::ndarray kept = bp::extract<np::ndarray>(test(toNumpy(ps.position, {Py_intptr_t(n)}), toNumpy(inRegion, {Py_intptr_t(n)})));
	const auto* k = checkedData<std::uint8_t>(kept, n, 0, "keep");
	return std::vector<std::uint8_t>(k, k + n);
}

} // namespace sfe::py
