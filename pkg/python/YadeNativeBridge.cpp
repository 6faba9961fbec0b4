#include "YadeNativeBridge.hpp"

#include <boost/shared_ptr.hpp>
#include <dlfcn.h>
#include <omp.h>
#include <stdexcept>
#include <typeinfo>

namespace sfe::py {

namespace bp = boost::python;

namespace {
	// The Itanium ABI passes `this` as the first argument (after a hidden return slot), so a member
	// function is called through a free-function pointer of this shape.
	using GetStateFn = std::vector<double> (*)(const void* self, const std::vector<int>& ids);
	using LengthFn = long (*)(void* self);
	// Body::byId(id, scene) returns a reference to the container's pointer: no reference count.
	using BodyByIdFn = const boost::shared_ptr<void>& (*)(int id, void* scene);
	using ForceAddFn = void (*)(void* self, long id, const Eigen::Vector3d& f, bool permanent);
	using ForceGetFn = Eigen::Vector3d (*)(void* self, long id, bool sync);

	constexpr const char* getStateName = "_ZNK4yade9Subdomain21getStateValuesFromIdsERKSt6vectorIiSaIiEE";
	constexpr const char* lengthName = "_ZN4yade15pyBodyContainer6lengthEv";
	constexpr const char* bodyByIdName = "_ZN4yade4Body4byIdEiPNS_5SceneE";
	constexpr const char* forceAddName = "_ZN4yade16pyForceContainer9force_addElRKN5Eigen6MatrixIdLi3ELi1ELi0ELi3ELi1EEEb";
	constexpr const char* forceGetName = "_ZN4yade16pyForceContainer9force_getElb";
	// Boost.Python registers classes under typeid(T).name(); these symbols hold those strings.
	constexpr const char* subdomainTypeName = "_ZTSN4yade9SubdomainE";
	constexpr const char* bodyContainerTypeName = "_ZTSN4yade15pyBodyContainerE";
	constexpr const char* forceContainerTypeName = "_ZTSN4yade16pyForceContainerE";
	constexpr const char* sceneTypeName = "_ZTSN4yade5SceneE";

	// A std::type_info carrying only a name: Boost.Python (BOOST_PYTHON_TYPE_ID_NAME on GCC) keys its
	// registry by that name, so this finds YADE's registration without YADE's headers.
	struct NamedType : std::type_info {
		explicit NamedType(const char* mangled) : std::type_info(mangled) { }
	};

	struct Library {
		void* handle {nullptr};
		explicit Library(const std::string& path) : handle(dlopen(path.c_str(), RTLD_LAZY | RTLD_NOLOAD)) { }
		~Library()
		{
			if (handle) dlclose(handle);
		}
		void* find(const char* name) const { return handle ? dlsym(handle, name) : nullptr; }
	};
}

struct YadeSymbols {
	GetStateFn getState {nullptr};
	LengthFn length {nullptr};
	BodyByIdFn bodyById {nullptr};
	ForceAddFn forceAdd {nullptr};
	ForceGetFn forceGet {nullptr};
	const char *subdomainType {nullptr}, *bodyContainerType {nullptr}, *forceContainerType {nullptr}, *sceneType {nullptr};

	std::vector<std::string> load(const std::string& wrapperPath, const std::string& libyadePath)
	{
		const Library wrapper(wrapperPath), libyade(libyadePath);
		std::vector<std::string> missing;
		auto find = [&](const char* name, bool alsoLibyade) {
			void* s = wrapper.find(name);
			if (!s && alsoLibyade) s = libyade.find(name);
			if (!s) missing.push_back(name);
			return s;
		};
		getState = reinterpret_cast<GetStateFn>(find(getStateName, true));
		length = reinterpret_cast<LengthFn>(find(lengthName, false));
		bodyById = reinterpret_cast<BodyByIdFn>(find(bodyByIdName, true));
		forceAdd = reinterpret_cast<ForceAddFn>(find(forceAddName, false));
		forceGet = reinterpret_cast<ForceGetFn>(find(forceGetName, false));
		subdomainType = static_cast<const char*>(find(subdomainTypeName, true));
		bodyContainerType = static_cast<const char*>(find(bodyContainerTypeName, false));
		forceContainerType = static_cast<const char*>(find(forceContainerTypeName, false));
		sceneType = static_cast<const char*>(find(sceneTypeName, true));
		if (!wrapper.handle) missing.insert(missing.begin(), "library not loaded: " + wrapperPath);
		return missing; // the libraries stay loaded by YADE; the pointers remain valid
	}
};

namespace {
	void* cppObject(const bp::object& o, const char* typeName, const char* what)
	{
		const NamedType type(typeName);
		const bp::converter::registration* reg = bp::converter::registry::query(bp::type_info(type));
		void* p = reg ? bp::converter::get_lvalue_from_python(o.ptr(), *reg) : nullptr;
		if (!p) throw std::runtime_error(std::string("native bridge: the object passed as ") + what + " is not a YADE " + what);
		return p;
	}
}

YadeNativeBridge::YadeNativeBridge(const std::string& wrapperPath, const std::string& libyadePath) : symbols(new YadeSymbols)
{
	const auto missing = symbols->load(wrapperPath, libyadePath);
	if (!missing.empty()) {
		std::string list;
		for (const auto& m : missing) list += " " + m;
		throw std::runtime_error("native bridge: missing YADE symbols:" + list);
	}
}

YadeNativeBridge::~YadeNativeBridge() = default;

std::vector<std::string> YadeNativeBridge::missingSymbols(const std::string& wrapperPath, const std::string& libyadePath)
{
	YadeSymbols s;
	return s.load(wrapperPath, libyadePath);
}

void YadeNativeBridge::bind(bp::object bodiesObj, bp::object forcesObj, bp::object subdomainObj, bp::object sceneObj)
{
	bodies = cppObject(bodiesObj, symbols->bodyContainerType, "BodyContainer");
	forces = cppObject(forcesObj, symbols->forceContainerType, "ForceContainer");
	subdomain = cppObject(subdomainObj, symbols->subdomainType, "Subdomain");
	scene = cppObject(sceneObj, symbols->sceneType, "Scene");
	bodiesObject = bodiesObj;
	forcesObject = forcesObj;
	subdomainObject = subdomainObj;
	sceneObject = sceneObj;
}

bool YadeNativeBridge::boundTo(bp::object sceneObj) const
{
	// The bound scene is kept alive by sceneObject, so a new scene never has its address.
	return scene && cppObject(sceneObj, symbols->sceneType, "Scene") == scene;
}

LocateReport YadeNativeBridge::gather(FluidModel& model, bool locate) const
{
	if (!bodies) throw std::logic_error("native bridge: gather before bind");
	ParticleSet& ps = model.particles;
	const auto n = std::int64_t(ps.size());
	const long bodyCount = symbols->length(bodies);
	const bool implicit = model.drag.implicit;
	if (implicit) ps.otherForce.assign(n, Eigen::Vector3d::Zero());
	LocateReport report;
	// Parallel chunks: the state read scales with threads, and touches no Python object. Each
	// thread reads its share in blocks, so the state YADE returns stays small enough to come from
	// the heap and the cache (one large read per thread was a fresh mmap, page faults included).
	constexpr std::int64_t block = 1024;
#pragma omp parallel
	{
		const int threads = omp_get_num_threads(), t = omp_get_thread_num();
		const std::int64_t begin = n * t / threads, end = n * (t + 1) / threads;
		LocateReport mine;
		std::vector<int> ids;
		std::vector<std::int64_t> slot;
		ids.reserve(block);
		slot.reserve(block);
		for (std::int64_t first = begin; first < end; first += block) {
			const std::int64_t last = std::min(end, first + block);
			ids.clear();
			slot.clear();
			for (std::int64_t p = first; p < last; ++p) {
				const int id = ps.ids[p];
				const bool present = id >= 0 && id < bodyCount && symbols->bodyById(id, scene).get() != nullptr;
				ps.present[p] = present;
				if (!present) {
					if (!locate) ++mine.missing; // else locateParticle counts it
					continue;
				}
				ids.push_back(id);
				slot.push_back(p);
			}
			if (!ids.empty()) {
				const std::vector<double> state = symbols->getState(subdomain, ids);
				for (std::size_t k = 0; k < slot.size(); ++k) {
					const double* s = &state[13 * k];
					const std::int64_t p = slot[k];
					ps.position[p] = Eigen::Vector3d(s[0], s[1], s[2]);
					ps.velocity[p] = Eigen::Vector3d(s[3], s[4], s[5]);
					ps.orientation[p] = Eigen::Quaterniond(s[12], s[9], s[10], s[11]); // stored as x, y, z, w
					// Implicit drag: the contact forces of this step; unsynced, so one body's thread sums.
					if (implicit) ps.otherForce[p] = symbols->forceGet(forces, ps.ids[p], false);
				}
			}
			if (locate)
				for (std::int64_t p = first; p < last; ++p) model.locateParticle(p, mine);
		}
#pragma omp critical(sfeGather)
		report.merge(mine);
	}
	if (locate) model.finishLocate(report);
	return report;
}

StepReport YadeNativeBridge::step(FluidModel& model, bool updateField, double timeStep) const
{
	StepReport r;
	r.located = gather(model, true);
	if (r.located.missing) return r;
	if (updateField) {
		r.field = model.updateField();
		r.fieldUpdated = true;
	}
	model.drag.timeStep = timeStep;
	r.drag = model.computeForces();
	apply(model);
	r.applied = true;
	return r;
}

void YadeNativeBridge::apply(const FluidModel& model) const
{
	const ParticleSet& ps = model.particles;
	const auto& f = model.forces();
	for (std::size_t p = 0; p < ps.size(); ++p)
		if (ps.inRegion(p)) symbols->forceAdd(forces, ps.ids[p], f[p], false);
}

void YadeNativeBridge::floorStep(FluidModel& model) const
{
	gather(model, false);
	const ParticleSet& ps = model.particles;
	const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
	for (std::size_t p = 0; p < ps.size(); ++p)
		if (ps.present[p]) symbols->forceAdd(forces, ps.ids[p], zero, false);
}

} // namespace sfe::py
