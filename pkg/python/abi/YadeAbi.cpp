#include "YadeAbi.hpp"

#include <algorithm>
#include <iterator>
#include <array>
#include <cstring>
#include <dlfcn.h>
#include <link.h>
#include <sys/uio.h>
#include <unistd.h>
#include <stdexcept>
#include <typeinfo>

namespace sfe::py {

namespace bp = boost::python;

namespace {
	// The Itanium ABI passes `this` as the first argument, after a hidden result slot for a class
	// returned by value, so a member function is called through a free-function pointer of this shape.
	using GetStateFn = std::vector<double> (*)(const void* subdomain, const std::vector<int>& ids);
	using LengthFn = long (*)(void* bodyContainer);
	using BodyByIdFn = const boost::shared_ptr<void>& (*)(int id, void* scene); // a reference: no count moves
	using ForceAddFn = void (*)(void* forceContainer, long id, const Eigen::Vector3d& f, bool permanent);
	using ForceGetFn = Eigen::Vector3d (*)(void* forceContainer, long id, bool sync);
	using OmegaInstanceFn = void* (*)();
	using GetSceneFn = const boost::shared_ptr<void>& (*)(const void* omega);
	using IterationFn = long (*)(void* pyOmega);
	using TimeStepFn = double (*)(void* pyOmega);
	using TimeFn = double (*)(void* pyOmega);
	using ContainerGetFn = void (*)(void* result, void* pyOmega); // returns a proxy by value
	using EnginesGetFn = void (*)(void* result, void* pyOmega);   // returns a std::vector<shared_ptr<Engine>> by value
	using ComputeAccelFn = Eigen::Vector3d (*)(const void* integrator, const Eigen::Vector3d& force, const double& mass, int blockedDOFs);

	struct Symbol {
		const char* name;
		enum Where { wrapper, libyade, common, dem } where;
	};
	constexpr Symbol getStateName {"_ZNK4yade9Subdomain21getStateValuesFromIdsERKSt6vectorIiSaIiEE", Symbol::libyade};
	constexpr Symbol lengthName {"_ZN4yade15pyBodyContainer6lengthEv", Symbol::wrapper};
	constexpr Symbol bodyByIdName {"_ZN4yade4Body4byIdEiPNS_5SceneE", Symbol::libyade};
	constexpr Symbol forceAddName {"_ZN4yade16pyForceContainer9force_addElRKN5Eigen6MatrixIdLi3ELi1ELi0ELi3ELi1EEEb", Symbol::wrapper};
	constexpr Symbol forceGetName {"_ZN4yade16pyForceContainer9force_getElb", Symbol::wrapper};
	constexpr Symbol omegaInstanceName {"_ZN9SingletonIN4yade5OmegaEE8instanceEv", Symbol::libyade};
	constexpr Symbol getSceneName {"_ZNK4yade5Omega8getSceneEv", Symbol::libyade};
	constexpr Symbol iterationName {"_ZN4yade7pyOmega4iterEv", Symbol::wrapper};
	constexpr Symbol timeStepName {"_ZN4yade7pyOmega6dt_getEv", Symbol::wrapper};
	constexpr Symbol timeName {"_ZN4yade7pyOmega4timeEv", Symbol::wrapper};
	constexpr Symbol bodiesGetName {"_ZN4yade7pyOmega10bodies_getEv", Symbol::wrapper};
	constexpr Symbol forcesGetName {"_ZN4yade7pyOmega10forces_getEv", Symbol::wrapper};
	constexpr Symbol pyRunnerVtableName {"_ZTVN4yade8PyRunnerE", Symbol::common};
	constexpr Symbol stateVtableName {"_ZTVN4yade5StateE", Symbol::libyade};
	// The integrator read's symbols: optional, since without them gravity is read in Python.
	constexpr Symbol enginesGetName {"_ZN4yade7pyOmega11engines_getEv", Symbol::wrapper};
	constexpr Symbol newtonVtableName {"_ZTVN4yade16NewtonIntegratorE", Symbol::dem};
	constexpr Symbol newtonTypeName {"_ZTSN4yade16NewtonIntegratorE", Symbol::dem};
	constexpr Symbol computeAccelName {"_ZN4yade16NewtonIntegrator12computeAccelERKN5Eigen6MatrixIdLi3ELi1ELi0ELi3ELi1EEERKdi", Symbol::dem};
	// The facet read's symbols: optional, since without them the source mesh is read in Python.
	constexpr Symbol facetVtableName {"_ZTVN4yade5FacetE", Symbol::common};
	constexpr Symbol facetTypeName {"_ZTSN4yade5FacetE", Symbol::common};
	constexpr const char* pyRunnerActionName = "_ZN4yade8PyRunner6actionEv";
	constexpr const char* isActivatedName = "_ZN4yade14PeriodicEngine11isActivatedEv";
	// Boost.Python registers classes under typeid(T).name(); these symbols hold those strings.
	constexpr Symbol subdomainTypeName {"_ZTSN4yade9SubdomainE", Symbol::libyade};
	constexpr Symbol pyOmegaTypeName {"_ZTSN4yade7pyOmegaE", Symbol::wrapper};
	constexpr Symbol pyRunnerTypeName {"_ZTSN4yade8PyRunnerE", Symbol::common};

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

	void* cppObject(const bp::object& o, const char* typeName, const char* what)
	{
		const NamedType type(typeName);
		const bp::converter::registration* reg = bp::converter::registry::query(bp::type_info(type));
		void* p = reg ? bp::converter::get_lvalue_from_python(o.ptr(), *reg) : nullptr;
		if (!p) throw std::runtime_error(std::string("YADE bridge: the object passed as ") + what + " is not a YADE " + what);
		return p;
	}

	// The name of the exported function a vtable slot points to ("" if none).
	std::string symbolAt(void* address)
	{
		Dl_info info;
		return dladdr(address, &info) && info.dli_sname && info.dli_saddr == address ? info.dli_sname : "";
	}
}

struct YadeSymbols {
	GetStateFn getState {nullptr};
	LengthFn length {nullptr};
	BodyByIdFn bodyById {nullptr};
	ForceAddFn forceAdd {nullptr};
	ForceGetFn forceGet {nullptr};
	OmegaInstanceFn omegaInstance {nullptr};
	GetSceneFn getScene {nullptr};
	IterationFn iteration {nullptr};
	TimeStepFn timeStep {nullptr};
	TimeFn time {nullptr};
	ContainerGetFn bodiesGet {nullptr}, forcesGet {nullptr};
	void** pyRunnerVtable {nullptr}; // offset-to-top, RTTI, then the slots
	void** stateVtable {nullptr};    // a yade::State's vptr is stateVtable + 2
	const char *subdomainType {nullptr}, *pyOmegaType {nullptr}, *pyRunnerType {nullptr};
	EnginesGetFn enginesGet {nullptr};
	ComputeAccelFn computeAccel {nullptr};
	void** facetVtable {nullptr}; // a yade::Facet's vptr is facetVtable + 2
	const char* facetType {nullptr};
	void** newtonVtable {nullptr}; // a yade::NewtonIntegrator's vptr is newtonVtable + 2
	const char* newtonType {nullptr};

	// The optional symbols of the integrator read; the missing ones.
	std::vector<std::string> loadIntegrator(const std::string& wrapperPath, const std::string& folder)
	{
		const Library wrapper(wrapperPath), dem(folder + "/libpkg_dem.so");
		std::vector<std::string> missing;
		auto find = [&](const Symbol& s) {
			void* p = (s.where == Symbol::wrapper ? wrapper : dem).find(s.name);
			if (!p) missing.push_back(s.name);
			return p;
		};
		enginesGet = reinterpret_cast<EnginesGetFn>(find(enginesGetName));
		newtonVtable = static_cast<void**>(find(newtonVtableName));
		newtonType = static_cast<const char*>(find(newtonTypeName));
		computeAccel = reinterpret_cast<ComputeAccelFn>(find(computeAccelName));
		if (!dem.handle) missing.insert(missing.begin(), "library not loaded: " + folder + "/libpkg_dem.so");
		return missing;
	}

	// The optional symbols of the facet read; the missing ones.
	std::vector<std::string> loadFacet(const std::string& folder)
	{
		const Library common(folder + "/libpkg_common.so");
		std::vector<std::string> missing;
		auto find = [&](const Symbol& s) {
			void* p = common.find(s.name);
			if (!p) missing.push_back(s.name);
			return p;
		};
		facetVtable = static_cast<void**>(find(facetVtableName));
		facetType = static_cast<const char*>(find(facetTypeName));
		if (!common.handle) missing.insert(missing.begin(), "library not loaded: " + folder + "/libpkg_common.so");
		return missing;
	}

	std::vector<std::string> load(const std::string& wrapperPath, const std::string& folder)
	{
		const Library wrapper(wrapperPath), libyade(folder + "/libyade.so"), common(folder + "/libpkg_common.so");
		std::vector<std::string> missing;
		auto find = [&](const Symbol& s) {
			const Library& lib = s.where == Symbol::wrapper ? wrapper : s.where == Symbol::libyade ? libyade : common;
			void* p = lib.find(s.name);
			if (!p && s.where == Symbol::libyade) p = wrapper.find(s.name);
			if (!p) missing.push_back(s.name);
			return p;
		};
		getState = reinterpret_cast<GetStateFn>(find(getStateName));
		length = reinterpret_cast<LengthFn>(find(lengthName));
		bodyById = reinterpret_cast<BodyByIdFn>(find(bodyByIdName));
		forceAdd = reinterpret_cast<ForceAddFn>(find(forceAddName));
		forceGet = reinterpret_cast<ForceGetFn>(find(forceGetName));
		omegaInstance = reinterpret_cast<OmegaInstanceFn>(find(omegaInstanceName));
		getScene = reinterpret_cast<GetSceneFn>(find(getSceneName));
		iteration = reinterpret_cast<IterationFn>(find(iterationName));
		timeStep = reinterpret_cast<TimeStepFn>(find(timeStepName));
		time = reinterpret_cast<TimeFn>(find(timeName));
		bodiesGet = reinterpret_cast<ContainerGetFn>(find(bodiesGetName));
		forcesGet = reinterpret_cast<ContainerGetFn>(find(forcesGetName));
		pyRunnerVtable = static_cast<void**>(find(pyRunnerVtableName));
		stateVtable = static_cast<void**>(find(stateVtableName));
		subdomainType = static_cast<const char*>(find(subdomainTypeName));
		pyOmegaType = static_cast<const char*>(find(pyOmegaTypeName));
		pyRunnerType = static_cast<const char*>(find(pyRunnerTypeName));
		if (!common.handle) missing.insert(missing.begin(), "library not loaded: " + folder + "/libpkg_common.so");
		if (!libyade.handle) missing.insert(missing.begin(), "library not loaded: " + folder + "/libyade.so");
		if (!wrapper.handle) missing.insert(missing.begin(), "library not loaded: " + wrapperPath);
		return missing; // the libraries stay loaded by YADE; the pointers remain valid
	}
};

YadeAbi::YadeAbi(const std::string& wrapperPath, const std::string& folder, bp::object omegaObj) : symbols(new YadeSymbols), omegaObject(omegaObj)
{
	const auto missing = symbols->load(wrapperPath, folder);
	if (!missing.empty()) {
		std::string list;
		for (const auto& m : missing) list += " " + m;
		throw std::runtime_error("YADE bridge: missing YADE symbols:" + list);
	}
	integratorMissing = symbols->loadIntegrator(wrapperPath, folder);
	facetMissing = symbols->loadFacet(folder);
	omega = cppObject(omegaObj, symbols->pyOmegaType, "Omega");
	subdomainObject = bp::import("yade.wrapper").attr("Subdomain")();
	subdomain = cppObject(subdomainObject, symbols->subdomainType, "Subdomain");
	checkProxyLayouts();
}

YadeAbi::~YadeAbi() = default;

std::vector<std::string> YadeAbi::missingSymbols(const std::string& wrapperPath, const std::string& folder)
{
	YadeSymbols s;
	return s.load(wrapperPath, folder);
}

namespace {
	// A proxy returned by value into a buffer: the bytes it wrote (those that differ from both fills).
	std::size_t bytesWritten(ContainerGetFn get, void* pyOmega, std::array<unsigned char, 64>& kept)
	{
		alignas(16) std::array<unsigned char, 64> a, b;
		a.fill(0xa5), b.fill(0x5a);
		get(a.data(), pyOmega);
		get(b.data(), pyOmega);
		std::size_t written = 0;
		for (std::size_t i = 0; i < a.size(); ++i)
			if (a[i] != 0xa5 || b[i] != 0x5a) written = i + 1;
		std::memcpy(kept.data(), a.data(), a.size());
		reinterpret_cast<boost::shared_ptr<void>*>(b.data())->~shared_ptr(); // releases the second copy
		return written;
	}
}

void YadeAbi::checkProxyLayouts() const
{
	// The proxies this bridge builds itself are shared_ptrs; YADE's must be exactly that: 16 bytes
	// written, the first word the scene (pyForceContainer) or a body container of the right length.
	const boost::shared_ptr<void>& scene = symbols->getScene(symbols->omegaInstance());
	alignas(16) std::array<unsigned char, 64> forces, bodies;
	const std::size_t forceBytes = bytesWritten(symbols->forcesGet, omega, forces);
	auto* forceProxy = reinterpret_cast<boost::shared_ptr<void>*>(forces.data());
	const bool forcesOk = forceBytes == sizeof(boost::shared_ptr<void>) && forceProxy->get() == scene.get();
	forceProxy->~shared_ptr();
	const std::size_t bodyBytes = bytesWritten(symbols->bodiesGet, omega, bodies);
	auto* bodyProxy = reinterpret_cast<boost::shared_ptr<void>*>(bodies.data());
	const bool bodiesOk = bodyBytes == sizeof(boost::shared_ptr<void>) && bodyProxy->get() != nullptr;
	bodyProxy->~shared_ptr();
	if (!forcesOk || !bodiesOk)
		throw std::runtime_error("YADE bridge: YADE's pyForceContainer or pyBodyContainer is not one shared_ptr (wrote " + std::to_string(forceBytes)
		                         + " and " + std::to_string(bodyBytes) + " bytes)");
}

YadeScene YadeAbi::currentScene() const
{
	YadeScene s;
	const boost::shared_ptr<void>& scene = symbols->getScene(symbols->omegaInstance());
	s.scene = scene.get();
	s.weak = scene;
	s.forceContainer = scene;
	alignas(16) unsigned char bodies[sizeof(boost::shared_ptr<void>)];
	symbols->bodiesGet(bodies, omega);
	auto* proxy = reinterpret_cast<boost::shared_ptr<void>*>(bodies);
	s.bodyContainer = std::move(*proxy);
	proxy->~shared_ptr();
	s.bodyCount = symbols->length(&s.bodyContainer);
	return s;
}

long YadeAbi::iteration() const { return symbols->iteration(omega); }

double YadeAbi::timeStep() const { return symbols->timeStep(omega); }

double YadeAbi::time() const { return symbols->time(omega); }

bool YadeAbi::bodyExists(int id, const YadeScene& s) const { return id >= 0 && id < s.bodyCount && symbols->bodyById(id, s.scene).get() != nullptr; }

std::vector<double> YadeAbi::stateOf(const std::vector<int>& ids) const { return symbols->getState(subdomain, ids); }

void YadeAbi::addForce(const YadeScene& s, int id, const Eigen::Vector3d& f) const
{
	symbols->forceAdd(const_cast<boost::shared_ptr<void>*>(&s.forceContainer), id, f, false);
}

Eigen::Vector3d YadeAbi::forceOf(const YadeScene& s, int id) const
{
	return symbols->forceGet(const_cast<boost::shared_ptr<void>*>(&s.forceContainer), id, false);
}

// ---- the state layout ---------------------------------------------------------------------------

namespace {
	constexpr std::size_t bodyProbe = 512, stateProbe = 1024; // bytes searched in a Body and in its State

	// Up to `bytes` bytes at address into out (a shorter read where the memory ends); the count read.
	std::size_t probe(const void* address, void* out, std::size_t bytes)
	{
		if (!address) return 0;
		iovec local {out, bytes}, remote {const_cast<void*>(address), bytes};
		const ssize_t got = process_vm_readv(getpid(), &local, 1, &remote, 1, 0);
		return got > 0 ? std::size_t(got) : 0;
	}

	// The offsets (multiples of 8) in `bytes` at which three doubles equal v exactly.
	std::vector<std::ptrdiff_t> offsetsOf(const std::vector<unsigned char>& bytes, std::size_t valid, const double* v)
	{
		std::vector<std::ptrdiff_t> found;
		for (std::size_t o = 0; o + 3 * sizeof(double) <= valid; o += sizeof(double))
			if (std::memcmp(bytes.data() + o, v, 3 * sizeof(double)) == 0) found.push_back(std::ptrdiff_t(o));
		return found;
	}

	const char* stateIn(const void* body, std::ptrdiff_t offset) { return *reinterpret_cast<const char* const*>(static_cast<const char*>(body) + offset); }
}

StateLayout YadeAbi::learnStateLayout(const std::vector<int>& sample, std::string& why) const
{
	if (sample.empty()) return why = "no body to learn the layout on", StateLayout();
	const std::vector<double> values = stateOf(sample);
	const void* const stateVptr = symbols->stateVtable + 2;
	const YadeScene scene = currentScene();
	std::vector<StateLayout> candidates; // those that hold on the bodies seen so far
	std::vector<std::size_t> stateOffsets; // where the first body holds a pointer to a yade::State
	for (std::size_t k = 0; k < sample.size(); ++k) {
		const void* body = symbols->bodyById(sample[k], scene.scene).get();
		std::vector<unsigned char> bodyBytes(bodyProbe), stateBytes(stateProbe);
		const std::size_t bodyValid = probe(body, bodyBytes.data(), bodyProbe);
		if (k == 0) // every word of the first body; the others only where it held a State
			for (std::size_t o = 0; o + sizeof(void*) <= bodyValid; o += sizeof(void*)) stateOffsets.push_back(o);
		std::vector<StateLayout> holding;
		for (std::size_t o : stateOffsets) {
			if (o + sizeof(void*) > bodyValid) continue;
			const void* state = *reinterpret_cast<const void* const*>(bodyBytes.data() + o);
			const void* vptr = nullptr;
			if (probe(state, &vptr, sizeof vptr) != sizeof vptr || vptr != stateVptr) continue; // not exactly a yade::State
			const std::size_t stateValid = probe(state, stateBytes.data(), stateProbe);
			for (std::ptrdiff_t pos : offsetsOf(stateBytes, stateValid, &values[13 * k]))
				for (std::ptrdiff_t vel : offsetsOf(stateBytes, stateValid, &values[13 * k + 3]))
					if (vel != pos) holding.push_back({std::ptrdiff_t(o), pos, vel});
		}
		if (k == 0) { // the next bodies are searched only where the first held its State
			stateOffsets.clear();
			for (const StateLayout& h : holding)
				if (std::find(stateOffsets.begin(), stateOffsets.end(), std::size_t(h.state)) == stateOffsets.end()) stateOffsets.push_back(std::size_t(h.state));
			candidates = holding;
		} else
			candidates.erase(std::remove_if(candidates.begin(), candidates.end(),
			                                [&](const StateLayout& c) {
				                                return std::none_of(holding.begin(), holding.end(), [&](const StateLayout& h) {
					                                return h.state == c.state && h.pos == c.pos && h.vel == c.vel;
				                                });
			                                }),
			                 candidates.end());
		if (candidates.empty()) return why = "no offsets hold for body " + std::to_string(sample[k]), StateLayout();
	}
	if (candidates.size() > 1) return why = std::to_string(candidates.size()) + " sets of offsets fit the bodies", StateLayout();
	why.clear();
	return candidates.front();
}

int YadeAbi::layoutMismatch(const StateLayout& layout, const YadeScene& s, const std::vector<int>& sample) const
{
	if (!layout.valid()) return sample.empty() ? -1 : sample.front();
	const std::vector<double> values = stateOf(sample);
	for (std::size_t k = 0; k < sample.size(); ++k) {
		Eigen::Vector3d pos, vel;
		readThroughLayout(layout, s, sample[k], pos, vel);
		if (std::memcmp(pos.data(), &values[13 * k], sizeof pos) || std::memcmp(vel.data(), &values[13 * k + 3], sizeof vel)) return sample[k];
	}
	return -1;
}

void YadeAbi::readThroughLayout(const StateLayout& layout, const YadeScene& s, int id, Eigen::Vector3d& pos, Eigen::Vector3d& vel) const
{
	const char* state = stateIn(symbols->bodyById(id, s.scene).get(), layout.state);
	std::memcpy(pos.data(), state + layout.pos, sizeof pos);
	std::memcpy(vel.data(), state + layout.vel, sizeof vel);
}

// ---- the integrator layout ---------------------------------------------------------------------

namespace {
	constexpr std::size_t integratorProbe = 2048; // bytes searched in a NewtonIntegrator
	// Gravity values no default or user scene holds, so that their one place in the object is unambiguous.
	constexpr double firstGravity[3] = {-1.0123456789012345e-3, 7.654321098765432e2, -3.2109876543210987e-7};
	constexpr double secondGravity[3] = {4.4444444444444443e-5, -2.7182818284590451e1, 9.8765432109876543e3};

	bp::tuple gravityTuple(const double* g) { return bp::make_tuple(g[0], g[1], g[2]); }

	// The C++ object of a Python object registered under typeName whose vptr is exactly vtable + 2; else null.
	const void* exactObject(const bp::object& o, const char* typeName, void* const* vtable)
	{
		const NamedType type(typeName);
		const bp::converter::registration* reg = bp::converter::registry::query(bp::type_info(type));
		const void* object = reg ? bp::converter::get_lvalue_from_python(o.ptr(), *reg) : nullptr;
		const void* vptr = nullptr;
		return object && probe(object, &vptr, sizeof vptr) == sizeof vptr && vptr == vtable + 2 ? object : nullptr;
	}

	// The two offsets lists' common offsets: a place that held each of two values in turn.
	std::vector<std::ptrdiff_t> common(const std::vector<std::ptrdiff_t>& a, const std::vector<std::ptrdiff_t>& b)
	{
		std::vector<std::ptrdiff_t> both;
		std::set_intersection(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(both));
		return both;
	}
}

IntegratorLayout YadeAbi::learnIntegratorLayout(std::string& why) const
{
	if (!integratorMissing.empty()) return why = "YADE does not export " + integratorMissing.front(), IntegratorLayout();
	bp::object own = bp::import("yade.wrapper").attr("NewtonIntegrator")();
	const void* object = integratorObject(own, why);
	if (!object) return IntegratorLayout();
	std::vector<unsigned char> bytes(integratorProbe);
	// The offsets holding g once Python set it, provided computeAccel returns exactly g.
	auto offsetsWith = [&](const double* g) {
		own.attr("gravity") = gravityTuple(g);
		const Eigen::Vector3d read = gravityOf(object);
		if (std::memcmp(read.data(), g, sizeof read) != 0) return std::vector<std::ptrdiff_t>();
		return offsetsOf(bytes, probe(object, bytes.data(), bytes.size()), g);
	};
	const std::vector<std::ptrdiff_t> both = common(offsetsWith(firstGravity), offsetsWith(secondGravity));
	if (both.empty()) return why = "a NewtonIntegrator's gravity, as computeAccel returns it, is nowhere in the object", IntegratorLayout();
	IntegratorLayout layout;
	// Copies the conversion left on the heap after the object may hold the value too; the object's
	// own member comes first, since the object starts at offset 0 and is contiguous.
	layout.gravity = both.front();
	// Engine::dead belongs to a base of NewtonIntegrator, so it lies before the gravity, within the object.
	const std::size_t span = std::size_t(layout.gravity);
	std::vector<unsigned char> live(span), dead(span), again(span);
	auto snapshot = [&](bool value, std::vector<unsigned char>& out) {
		own.attr("dead") = value;
		return probe(object, out.data(), out.size()) == out.size();
	};
	if (!snapshot(false, live) || !snapshot(true, dead) || !snapshot(false, again)) return why = "a NewtonIntegrator could not be read", IntegratorLayout();
	std::vector<std::ptrdiff_t> changed;
	for (std::size_t o = sizeof(void*); o < span; ++o)
		if (live[o] != dead[o] || live[o] != again[o]) changed.push_back(std::ptrdiff_t(o));
	if (changed.size() != 1 || live[changed[0]] != 0 || dead[changed[0]] != 1 || again[changed[0]] != 0)
		return why = "setting a NewtonIntegrator's dead flag changed " + std::to_string(changed.size()) + " bytes, not one from 0 to 1 and back", IntegratorLayout();
	layout.dead = changed.front();
	why.clear();
	return layout;
}

Eigen::Vector3d YadeAbi::gravityOf(const void* integrator) const
{
	const Eigen::Vector3d noForce(-0.0, -0.0, -0.0); // -0.0 / 1 + g is exactly g, for g = +0.0 and -0.0 too
	const double unitMass = 1.0;
	return symbols->computeAccel(integrator, noForce, unitMass, 0);
}

const void* YadeAbi::integratorObject(const bp::object& integrator, std::string& why) const
{
	if (!integratorMissing.empty()) return why = "YADE does not export " + integratorMissing.front(), nullptr;
	const void* object = exactObject(integrator, symbols->newtonType, symbols->newtonVtable);
	if (!object) why = "an integrator is not exactly a yade::NewtonIntegrator (its vtable differs)";
	return object;
}

bool YadeAbi::isIntegrator(const void* engine) const
{
	const void* vptr = nullptr;
	return symbols->newtonVtable && probe(engine, &vptr, sizeof vptr) == sizeof vptr && vptr == symbols->newtonVtable + 2;
}

bool YadeAbi::deadFlag(const IntegratorLayout& layout, const void* integrator) const
{
	unsigned char flag;
	std::memcpy(&flag, static_cast<const char*>(integrator) + layout.dead, 1);
	return flag != 0;
}

void YadeAbi::engines(std::vector<const void*>& out) const
{
	out.clear();
	if (!symbols->enginesGet) return;
	using Engines = std::vector<boost::shared_ptr<void>>; // laid out as std::vector<shared_ptr<Engine>>
	alignas(Engines) unsigned char result[sizeof(Engines)];
	symbols->enginesGet(result, omega);
	auto* list = reinterpret_cast<Engines*>(result);
	for (const auto& e : *list) out.push_back(e.get());
	list->~Engines();
}

// ---- the facet layout --------------------------------------------------------------------------

namespace {
	constexpr std::size_t facetProbe = 1024; // bytes searched in a Facet
	constexpr std::size_t triangleBytes = 9 * sizeof(double);
	constexpr double firstTriangle[9] = {1.0123456789012345e-2, -2.3456789012345678e-1, 3.4567890123456789e0,
	                                     -4.5678901234567890e-2, 5.6789012345678901e-1, -6.7890123456789012e0,
	                                     7.8901234567890123e-2, -8.9012345678901234e-1, 9.0123456789012345e0};
	constexpr double secondTriangle[9] = {-9.8765432109876543e-3, 8.7654321098765432e-1, -7.6543210987654321e0,
	                                      6.5432109876543210e-3, -5.4321098765432109e-1, 4.3210987654321098e0,
	                                      -3.2109876543210987e-3, 2.1098765432109876e-1, -1.0987654321098765e0};

	bp::list triangleList(const double* v)
	{
		bp::list l;
		for (int k = 0; k < 3; ++k) l.append(bp::make_tuple(v[3 * k], v[3 * k + 1], v[3 * k + 2]));
		return l;
	}

	// The offsets in bytes (multiples of 8) holding a vector (begin, end) of exactly the 9 doubles v.
	std::vector<std::ptrdiff_t> vectorsOf(const std::vector<unsigned char>& bytes, std::size_t valid, const double* v)
	{
		std::vector<std::ptrdiff_t> found;
		for (std::size_t o = 0; o + 2 * sizeof(char*) <= valid; o += sizeof(char*)) {
			const char *begin, *end;
			std::memcpy(&begin, bytes.data() + o, sizeof begin);
			std::memcpy(&end, bytes.data() + o + sizeof begin, sizeof end);
			double held[9];
			if (end - begin == std::ptrdiff_t(triangleBytes) && probe(begin, held, triangleBytes) == triangleBytes
			    && std::memcmp(held, v, triangleBytes) == 0)
				found.push_back(std::ptrdiff_t(o));
		}
		return found;
	}
}

const void* YadeAbi::facetObject(const bp::object& facet, std::string& why) const
{
	if (!facetMissing.empty()) return why = "YADE does not export " + facetMissing.front(), nullptr;
	const void* object = exactObject(facet, symbols->facetType, symbols->facetVtable);
	if (!object) why = "a facet's shape is not exactly a yade::Facet (its vtable differs)";
	return object;
}

FacetLayout YadeAbi::learnFacetLayout(const std::vector<std::pair<int, bp::object>>& facets, std::string& why) const
{
	if (!facetMissing.empty()) return why = "YADE does not export " + facetMissing.front(), FacetLayout();
	if (facets.empty()) return why = "no facet to learn the layout on", FacetLayout();
	bp::object own = bp::import("yade.wrapper").attr("Facet")();
	const void* object = facetObject(own, why);
	if (!object) return FacetLayout();
	std::vector<unsigned char> bytes(facetProbe);
	auto offsetsWith = [&](const double* v) {
		own.attr("vertices") = triangleList(v);
		return vectorsOf(bytes, probe(object, bytes.data(), bytes.size()), v);
	};
	const std::vector<std::ptrdiff_t> both = common(offsetsWith(firstTriangle), offsetsWith(secondTriangle));
	if (both.empty()) return why = "a Facet's vertices, as Python set them, are nowhere in the object", FacetLayout();
	FacetLayout layout;
	layout.vertices = both.front(); // the object's own member comes first (see learnIntegratorLayout)
	const YadeScene scene = currentScene();
	std::vector<std::ptrdiff_t> shapes; // where every body so far holds its shape's object
	for (std::size_t k = 0; k < facets.size(); ++k) {
		const void* facet = facetObject(facets[k].second, why);
		if (!facet) return FacetLayout();
		if (!bodyExists(facets[k].first, scene)) return why = "facet " + std::to_string(facets[k].first) + " does not exist", FacetLayout();
		std::vector<unsigned char> body(bodyProbe);
		const std::size_t valid = probe(symbols->bodyById(facets[k].first, scene.scene).get(), body.data(), body.size());
		std::vector<std::ptrdiff_t> holding;
		for (std::size_t o = 0; o + sizeof(void*) <= valid; o += sizeof(void*))
			if (std::memcmp(body.data() + o, &facet, sizeof facet) == 0) holding.push_back(std::ptrdiff_t(o));
		if (k == 0)
			shapes = holding;
		else
			shapes.erase(std::remove_if(shapes.begin(), shapes.end(),
			                            [&](std::ptrdiff_t o) { return std::find(holding.begin(), holding.end(), o) == holding.end(); }),
			             shapes.end());
	}
	if (shapes.empty()) return why = "the facets' bodies hold their shape's object at no common offset", FacetLayout();
	layout.shape = shapes.front(); // the body's own member comes first: what lies beyond the body may hold it too
	why.clear();
	return layout;
}

bool YadeAbi::facetVertices(const FacetLayout& layout, const YadeScene& s, int id, const void* facet, double* out) const
{
	if (!bodyExists(id, s)) return false;
	const char* body = static_cast<const char*>(symbols->bodyById(id, s.scene).get());
	const void* shape;
	std::memcpy(&shape, body + layout.shape, sizeof shape);
	if (shape != facet) return false;
	const char *begin, *end;
	std::memcpy(&begin, static_cast<const char*>(facet) + layout.vertices, sizeof begin);
	std::memcpy(&end, static_cast<const char*>(facet) + layout.vertices + sizeof begin, sizeof end);
	return end - begin == std::ptrdiff_t(triangleBytes) && probe(begin, out, triangleBytes) == triangleBytes;
}

// ---- the patched engine ------------------------------------------------------------------------

namespace {
	constexpr std::size_t maxVtableEntries = 32;
}

struct EnginePatch {
	void* entries[maxVtableEntries]; // offset-to-top, RTTI, slots: the engine's vptr is entries + 2
	NativeAction action;
	void* owner; // null once released
};

namespace {
	EnginePatch* patchOf(void* engine) { return reinterpret_cast<EnginePatch*>(*static_cast<void***>(engine) - 2); }

	void patchedAction(void* engine)
	{
		EnginePatch* patch = patchOf(engine);
		if (!patch->owner)
			throw std::runtime_error("SimplifiedFluidEngine: this engine's native state was released; put a new SimplifiedFluidEngine in O.engines");
		patch->action(patch->owner);
	}

	bool alwaysActive(void*) { return true; }
}

PatchResult YadeAbi::patchEngine(const bp::object& engine, NativeAction action, void* owner) const
{
	const NamedType type(symbols->pyRunnerType);
	const bp::converter::registration* reg = bp::converter::registry::query(bp::type_info(type));
	void* object = reg ? bp::converter::get_lvalue_from_python(engine.ptr(), *reg) : nullptr;
	if (!object) return {nullptr, "the engine is not a YADE PyRunner"};
	void** vtable = symbols->pyRunnerVtable;
	Dl_info info;
	const ElfW(Sym)* sym = nullptr;
	const std::size_t entries = dladdr1(vtable, &info, (void**)&sym, RTLD_DL_SYMENT) && sym ? sym->st_size / sizeof(void*) : 0;
	if (entries < 3 || entries > maxVtableEntries) return {nullptr, "PyRunner's vtable has an unknown size (" + std::to_string(entries) + " entries)"};
	if (*static_cast<void***>(object) != vtable + 2) return {nullptr, "the engine's C++ object is not exactly a PyRunner (its vtable differs)"};
	int actionSlot = -1, activatedSlot = -1;
	for (std::size_t i = 2; i < entries; ++i) {
		const std::string name = symbolAt(vtable[i]);
		for (auto [wanted, slot] : {std::pair<const char*, int*> {pyRunnerActionName, &actionSlot}, {isActivatedName, &activatedSlot}})
			if (name == wanted) {
				if (*slot >= 0) return {nullptr, std::string(wanted) + " stands in two slots of PyRunner's vtable"};
				*slot = int(i);
			}
	}
	if (actionSlot < 0 || activatedSlot < 0) return {nullptr, "PyRunner's vtable lacks PyRunner::action or PeriodicEngine::isActivated"};
	auto* patch = new EnginePatch; // never freed: the object may outlive every owner
	std::memcpy(patch->entries, vtable, entries * sizeof(void*));
	patch->entries[actionSlot] = reinterpret_cast<void*>(&patchedAction);
	patch->entries[activatedSlot] = reinterpret_cast<void*>(&alwaysActive);
	patch->action = action;
	patch->owner = owner;
	*static_cast<void***>(object) = patch->entries + 2;
	return {patch, ""};
}

void YadeAbi::releasePatch(EnginePatch* patch)
{
	if (patch) patch->owner = nullptr;
}

} // namespace sfe::py
