#include "GravityWatch.hpp"

#include <algorithm>
#include <cstring>

namespace sfe::py {

namespace bp = boost::python;

std::string GravityWatch::watch(const YadeNativeBridge& bridge, const bp::list& integrators, const bp::list& seen)
{
	clear();
	IntegratorReading& r = bridge.integrators;
	if (!r.tried) {
		r.layout = bridge.abi.learnIntegratorLayout(r.note);
		r.tried = true;
	}
	if (!r.layout.valid()) return r.note;
	std::vector<bp::object> objects;
	std::vector<Watched> found;
	const long n = bp::len(integrators);
	if (bp::len(seen) != n) return "the integrators and what was read of them differ in number";
	for (long k = 0; k < n; ++k) {
		bp::object integrator = integrators[k];
		std::string why;
		const void* object = bridge.abi.integratorObject(integrator, why);
		if (!object) return why;
		const Eigen::Vector3d gravityNow = bridge.abi.gravityOf(object);
		const bool deadNow = bridge.abi.deadFlag(r.layout, object);
		const bp::object g = integrator.attr("gravity");
		Eigen::Vector3d python;
		for (int a = 0; a < 3; ++a) python[a] = bp::extract<double>(g[a]);
		const bool pythonDead = bp::extract<bool>(integrator.attr("dead"));
		if (std::memcmp(python.data(), gravityNow.data(), sizeof python) != 0 || pythonDead != deadNow) {
			r.layout = IntegratorLayout(); // dropped for good: the learned layout does not hold on the scene's integrators
			r.note = "computeAccel or the integrator layout read another gravity or dead flag than Python on a NewtonIntegrator of O.engines";
			return r.note;
		}
		const bp::object then = seen[k];
		Watched w {object, Eigen::Vector3d::Zero(), bp::extract<bool>(then[1])};
		for (int a = 0; a < 3; ++a) w.gravity[a] = bp::extract<double>(then[0][a]);
		objects.push_back(integrator);
		found.push_back(w);
	}
	bridge.abi.engines(engines);
	if (engines.empty()) return "O.engines could not be read";
	std::vector<const void*> exact; // O.engines' exact NewtonIntegrators now
	for (const void* e : engines) {
		if (bridge.abi.isIntegrator(e)) exact.push_back(e);
	}
	changedBefore = exact.size() != found.size()
	                || !std::equal(exact.begin(), exact.end(), found.begin(), [](const void* e, const Watched& w) { return e == w.object; });
	abi = &bridge.abi;
	layout = r.layout;
	kept = std::move(objects);
	watched = std::move(found);
	return "";
}

void GravityWatch::clear()
{
	abi = nullptr;
	kept.clear();
	watched.clear();
	engines.clear();
}

bool GravityWatch::changed() const
{
	if (changedBefore) return true;
	abi->engines(current);
	if (current != engines) return true;
	for (const Watched& w : watched) {
		const Eigen::Vector3d gravity = abi->gravityOf(w.object);
		const bool dead = abi->deadFlag(layout, w.object);
		if (dead != w.dead || std::memcmp(gravity.data(), w.gravity.data(), sizeof gravity) != 0) return true;
	}
	return false;
}

} // namespace sfe::py
