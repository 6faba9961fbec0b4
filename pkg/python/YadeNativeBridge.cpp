#include "YadeNativeBridge.hpp"

#include <boost/shared_ptr.hpp>
#include <algorithm>
#include <atomic>
#include <dlfcn.h>
#include <omp.h>
#include <stdexcept>
#include <thread>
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
	using OmegaInstanceFn = void* (*)();
	using GetSceneFn = const boost::shared_ptr<void>& (*)(const void* omega);

	constexpr const char* getStateName = "_ZNK4yade9Subdomain21getStateValuesFromIdsERKSt6vectorIiSaIiEE";
	constexpr const char* lengthName = "_ZN4yade15pyBodyContainer6lengthEv";
	constexpr const char* bodyByIdName = "_ZN4yade4Body4byIdEiPNS_5SceneE";
	constexpr const char* forceAddName = "_ZN4yade16pyForceContainer9force_addElRKN5Eigen6MatrixIdLi3ELi1ELi0ELi3ELi1EEEb";
	constexpr const char* forceGetName = "_ZN4yade16pyForceContainer9force_getElb";
	constexpr const char* omegaInstanceName = "_ZN9SingletonIN4yade5OmegaEE8instanceEv";
	constexpr const char* getSceneName = "_ZNK4yade5Omega8getSceneEv";
	// Boost.Python registers classes under typeid(T).name(); these symbols hold those strings.
	constexpr const char* subdomainTypeName = "_ZTSN4yade9SubdomainE";
	constexpr const char* bodyContainerTypeName = "_ZTSN4yade15pyBodyContainerE";
	constexpr const char* forceContainerTypeName = "_ZTSN4yade16pyForceContainerE";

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
	OmegaInstanceFn omegaInstance {nullptr};
	GetSceneFn getScene {nullptr};
	const char *subdomainType {nullptr}, *bodyContainerType {nullptr}, *forceContainerType {nullptr};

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
		omegaInstance = reinterpret_cast<OmegaInstanceFn>(find(omegaInstanceName, true));
		getScene = reinterpret_cast<GetSceneFn>(find(getSceneName, true));
		subdomainType = static_cast<const char*>(find(subdomainTypeName, true));
		bodyContainerType = static_cast<const char*>(find(bodyContainerTypeName, false));
		forceContainerType = static_cast<const char*>(find(forceContainerTypeName, false));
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

YadeNativeBridge::YadeNativeBridge(const std::string& wrapperPath, const std::string& libyadePath, bp::object subdomainObj)
    : symbols(new YadeSymbols), subdomainObject(subdomainObj)
{
	const auto missing = symbols->load(wrapperPath, libyadePath);
	if (!missing.empty()) {
		std::string list;
		for (const auto& m : missing) list += " " + m;
		throw std::runtime_error("native bridge: missing YADE symbols:" + list);
	}
	subdomain = cppObject(subdomainObj, symbols->subdomainType, "Subdomain");
}

YadeNativeBridge::~YadeNativeBridge() = default;

std::vector<std::string> YadeNativeBridge::missingSymbols(const std::string& wrapperPath, const std::string& libyadePath)
{
	YadeSymbols s;
	return s.load(wrapperPath, libyadePath);
}

// Whether a group body exists: getStateValuesFromIds aborts the process on an erased id.
struct BodyExists {
	BodyByIdFn bodyById;
	void* scene;
	long bodyCount;
	bool operator()(int id) const { return id >= 0 && id < bodyCount && bodyById(id, scene).get() != nullptr; }
};

struct YadeNativeBridge::Handles {
	void* forces;
	BodyExists exists; // of the current scene, with its body count
};

YadeNativeBridge::Handles YadeNativeBridge::handles(const bp::object& bodiesObj, const bp::object& forcesObj) const
{
	void* bodies = cppObject(bodiesObj, symbols->bodyContainerType, "BodyContainer");
	return {cppObject(forcesObj, symbols->forceContainerType, "ForceContainer"),
	        {symbols->bodyById, symbols->getScene(symbols->omegaInstance()).get(), symbols->length(bodies)}};
}

struct PartScratch {
	std::vector<int> ids;
	std::vector<std::int64_t> slot;
};

namespace {
	// Particles per part of a step: a part's state is read in one call and stays in cache until its
	// force_add; up to 512, so that handing a part over costs little, and down to 64 so that a small
	// group still makes about 4 parts a thread (at N = 1e3 two parts left one thread idle).
	std::int64_t partSizeFor(std::int64_t n) { return std::clamp<std::int64_t>(n / (4 * omp_get_max_threads()), 64, 512); }

	struct LocateAndDrag {
		LocateReport located;
		DragReport drag;
		PartScratch scratch;
		void merge(const LocateAndDrag& o) { located.merge(o.located), drag.merge(o.drag); }
	};

	struct ReadOnly {
		PartScratch scratch;
		void merge(const ReadOnly&) { }
	};

	// Marks which group bodies exist (ParticleSet::present; skipped when exists is null) and, if none
	// is gone, runs work(first, last, local) on every part, each thread taking the next part, and
	// apply(first, last) on each part once its work is done. Thread 0 alone applies, in part order,
	// between parts of its own: force_add is slower from two threads at once, and with one thread
	// adding, YADE's per-thread force sums come out as a serial apply makes them. Both phases share
	// one OpenMP region, and a group of one part runs without any: a region's fork and join cost
	// futex calls, more than a small group's whole step (N = 10: 2 us against 14 with two regions).
	// Returns how many bodies are gone; then no part is worked on, so no force is added.
	template <class Local, class Work, class Apply>
	std::int64_t inParts(ParticleSet& ps, const BodyExists* exists, Local& total, Work work, Apply apply)
	{
		const auto n = std::int64_t(ps.size());
		const std::int64_t partSize = partSizeFor(n), parts = (n + partSize - 1) / partSize;
		const std::unique_ptr<std::atomic<bool>[]> done(new std::atomic<bool>[parts]);
		for (std::int64_t k = 0; k < parts; ++k) done[k].store(false, std::memory_order_relaxed);
		std::atomic<std::int64_t> next {0}, missing {0};
		auto region = [&] {
			if (exists) {
				std::int64_t gone = 0;
#pragma omp for schedule(static) nowait
				for (std::int64_t p = 0; p < n; ++p) {
					const bool present = (*exists)(ps.ids[p]);
					ps.present[p] = present;
					gone += !present;
				}
				missing.fetch_add(gone, std::memory_order_relaxed);
#pragma omp barrier
				if (missing.load(std::memory_order_relaxed)) return;
			}
			Local mine;
			const bool applier = omp_get_thread_num() == 0;
			std::int64_t applied = 0;
			auto applyDone = [&] {
				for (; applied < parts && done[applied].load(std::memory_order_acquire); ++applied)
					apply(applied * partSize, std::min(n, (applied + 1) * partSize));
			};
			for (std::int64_t part; (part = next.fetch_add(1, std::memory_order_relaxed)) < parts;) {
				work(part * partSize, std::min(n, (part + 1) * partSize), mine);
				done[part].store(true, std::memory_order_release);
				if (applier) applyDone();
			}
			if (applier)
				for (applyDone(); applied < parts; applyDone()) std::this_thread::yield(); // the last parts of the others
#pragma omp critical(sfeInParts)
			total.merge(mine);
		};
		if (parts > 1) {
#pragma omp parallel
			region();
		} else
			region(); // outside a region the worksharing loop, the barrier and the critical section are those of one thread
		return missing.load();
	}

	void noApply(std::int64_t, std::int64_t) { }
}

void YadeNativeBridge::readState(ParticleSet& ps, std::int64_t first, std::int64_t last, bool orientation, bool contactForces,
                                 PartScratch& scratch, const Handles& h) const
{
	scratch.ids.clear();
	scratch.slot.clear();
	for (std::int64_t p = first; p < last; ++p)
		if (ps.present[p]) scratch.ids.push_back(ps.ids[p]), scratch.slot.push_back(p);
	if (scratch.ids.empty()) return;
	const std::vector<double> state = symbols->getState(subdomain, scratch.ids);
	for (std::size_t k = 0; k < scratch.slot.size(); ++k) {
		const double* s = &state[13 * k];
		const std::int64_t p = scratch.slot[k];
		ps.position[p] = Eigen::Vector3d(s[0], s[1], s[2]);
		ps.velocity[p] = Eigen::Vector3d(s[3], s[4], s[5]);
		if (orientation) ps.orientation[p] = Eigen::Quaterniond(s[12], s[9], s[10], s[11]); // stored as x, y, z, w
		// Implicit drag: the contact forces of this step; unsynced, so one body's thread sums.
		if (contactForces) ps.otherForce[p] = symbols->forceGet(h.forces, ps.ids[p], false);
	}
}

LocateReport YadeNativeBridge::gather(FluidModel& model, bool locate, bp::object bodies, bp::object forces) const
{
	return gatherWith(model, locate, handles(bodies, forces));
}

LocateReport YadeNativeBridge::gatherWith(FluidModel& model, bool locate, const Handles& h) const
{
	ParticleSet& ps = model.particles;
	const bool implicit = model.drag.implicit, orientation = model.needsOrientation();
	if (implicit) ps.otherForce.assign(ps.size(), Eigen::Vector3d::Zero());
	LocateAndDrag done;
	const std::int64_t missing = inParts(
	        ps, &h.exists, done,
	        [&](std::int64_t first, std::int64_t last, LocateAndDrag& mine) {
		        readState(ps, first, last, orientation, implicit, mine.scratch, h);
		        if (locate) model.locateRange(first, last, mine.located);
	        },
	        noApply);
	if (missing) {
		LocateReport gone;
		gone.missing = missing;
		return gone;
	}
	if (locate) model.finishLocate(done.located);
	return done.located;
}

StepReport YadeNativeBridge::step(FluidModel& model, bool updateField, double timeStep, bp::object bodies, bp::object forces)
{
	const Handles h = handles(bodies, forces);
	lastScene = symbols->getScene(symbols->omegaInstance());
	return run(model, updateField, timeStep, h);
}

bp::object YadeNativeBridge::steadyStep(FluidModel& model, bool updateField, double timeStep, long bodyCount, bp::object bodies,
                                        bp::object forces)
{
	const Handles h = handles(bodies, forces);
	if (lastScene.lock().get() != h.exists.scene || h.exists.bodyCount != bodyCount) return bp::object(); // an expired scene locks to null
	return bp::object(run(model, updateField, timeStep, h));
}

StepReport YadeNativeBridge::run(FluidModel& model, bool updateField, double timeStep, const Handles& h) const
{
	if (!model.hasGrid()) throw std::logic_error("native bridge: step before the grid is built");
	StepReport r;
	model.drag.timeStep = timeStep;
	ParticleSet& ps = model.particles;
	const auto n = std::int64_t(ps.size());
	auto applyForces = [&](std::int64_t first, std::int64_t last) { applyRange(model, first, last, h); };
	if (!model.forcesAreLocal() || updateField) {
		// Every particle is placed before the field update, and the implicit drag and the pressure
		// gradient need all the drag before any force.
		r.located = gatherWith(model, true, h);
		if (r.located.missing) return r;
		if (updateField) {
			r.field = model.updateField();
			r.fieldUpdated = true;
		}
		if (!model.forcesAreLocal()) {
			r.drag = model.computeForces();
			applyRange(model, 0, n, h);
		} else {
			model.beginForces();
			inParts(
			        ps, nullptr, r.drag, [&](std::int64_t first, std::int64_t last, DragReport& d) { model.computeForcesOf(first, last, d); },
			        applyForces);
		}
	} else {
		// Between field updates each part is read, placed, given its force and added in one go.
		model.beginForces();
		const bool orientation = model.needsOrientation();
		LocateAndDrag done;
		r.located.missing = inParts(
		        ps, &h.exists, done,
		        [&](std::int64_t first, std::int64_t last, LocateAndDrag& mine) {
			        readState(ps, first, last, orientation, false, mine.scratch, h);
			        model.locateRange(first, last, mine.located);
			        model.computeForcesOf(first, last, mine.drag);
		        },
		        applyForces);
		if (r.located.missing) return r;
		model.finishLocate(done.located);
		r.located = done.located;
		r.drag = done.drag;
	}
	r.applied = true;
	const LevelReport& f = r.field;
	const DragReport& d = r.drag;
	r.attention = r.located.nonFinite || (r.fieldUpdated && (f.clippedCells || f.unbalancedLevels)) || d.nonFinite || d.law.outOfRange
	              || (!model.drag.implicit && timeStep > d.minResponseTime);
	return r;
}

void YadeNativeBridge::apply(const FluidModel& model, bp::object forces) const
{
	Handles h {};
	h.forces = cppObject(forces, symbols->forceContainerType, "ForceContainer");
	applyRange(model, 0, std::int64_t(model.particles.size()), h);
}

void YadeNativeBridge::applyRange(const FluidModel& model, std::int64_t first, std::int64_t last, const Handles& h) const
{
	const ParticleSet& ps = model.particles;
	const auto& f = model.forces();
	for (std::int64_t p = first; p < last; ++p)
		if (ps.inRegion(p)) symbols->forceAdd(h.forces, ps.ids[p], f[p], false);
}

void YadeNativeBridge::floorStep(FluidModel& model, bp::object bodies, bp::object forces) const
{
	const Handles h = handles(bodies, forces);
	ParticleSet& ps = model.particles;
	const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
	ReadOnly none;
	inParts(
	        ps, &h.exists, none,
	        [&](std::int64_t first, std::int64_t last, ReadOnly& mine) { readState(ps, first, last, false, false, mine.scratch, h); },
	        [&](std::int64_t first, std::int64_t last) {
		        for (std::int64_t p = first; p < last; ++p)
			        if (ps.present[p]) symbols->forceAdd(h.forces, ps.ids[p], zero, false);
	        });
}

} // namespace sfe::py
