// Everything this project knows of YADE's binary interface, in one place. Debian's yade-double
// 2023.02a ships no C++ headers, so YADE is reached through:
//   - functions its libraries export, looked up by their mangled names in the loaded libraries;
//   - objects found through Boost.Python's converter registry, by the type names YADE exports;
//   - two facts about YADE's Python proxies, checked at run time before any use: pyForceContainer
//     and pyBodyContainer each hold exactly one shared_ptr (to the Scene, to its BodyContainer);
//   - PyRunner's exported vtable, of which a copy with the `action` and `isActivated` slots
//     replaced lets YADE's engine loop call this project's step directly;
//   - where a body's position and velocity lie in memory (StateLayout), found at run time on the
//     scene's own bodies by matching what getStateValuesFromIds returns, checked against it again
//     and only ever read;
//   - a NewtonIntegrator's gravity, as its exported computeAccel returns it (no force, unit mass),
//     and where Engine keeps its dead flag (IntegratorLayout), found on a NewtonIntegrator of this
//     process's own by toggling the flag from Python, checked against Python's reads of each
//     integrator before use and only ever read. These symbols are optional: without them gravity
//     is read in Python;
//   - where a Body keeps its Shape and a Facet its vertices (FacetLayout), the one learned on a
//     Facet of this process's own by setting distinctive vertices from Python, the other on the
//     scene's facets by matching the object Boost.Python gives for body.shape; both checked
//     against Python's reads of each facet before use and only ever read. Optional likewise:
//     without them the source mesh is read in Python.
// Every call here needs no GIL, except those said to be made with it. No other file names a mangled
// symbol.
#pragma once

#include <Eigen/Core>
#include <boost/python.hpp>
#include <boost/shared_ptr.hpp>
#include <boost/weak_ptr.hpp>
#include <memory>
#include <string>
#include <vector>

namespace sfe::py {

struct YadeSymbols; // the resolved function pointers and type names

// The current scene, for one call: never kept between calls, so it never keeps a scene alive.
struct YadeScene {
	void* scene {nullptr};
	boost::weak_ptr<void> weak;                // to tell a later call whether the scene is still this one
	boost::shared_ptr<void> forceContainer;    // laid out as YADE's pyForceContainer (one shared_ptr to the Scene)
	boost::shared_ptr<void> bodyContainer;     // laid out as YADE's pyBodyContainer (one shared_ptr to the BodyContainer)
	long bodyCount {0};                        // len(O.bodies): erased bodies included
};

// Offsets in bytes: Body::state (a shared_ptr<State>) in the Body, State::pos and State::vel in the
// State. Valid only when all three were found.
struct StateLayout {
	std::ptrdiff_t state {-1}, pos {-1}, vel {-1};
	bool valid() const { return state >= 0 && pos >= 0 && vel >= 0; }
};

// Offsets in bytes, in an object that is exactly a yade::NewtonIntegrator: its gravity (3 doubles,
// the first place computeAccel's gravity appears; it bounds the search for the flag) and
// Engine::dead (a bool). Valid only when both were found.
struct IntegratorLayout {
	std::ptrdiff_t gravity {-1}, dead {-1};
	bool valid() const { return gravity >= 0 && dead >= 0; }
};

// Offsets in bytes: Body::shape (a shared_ptr<Shape>) in a Body, and Facet::vertices (a
// std::vector of 3 Vector3r) in an object that is exactly a yade::Facet. Valid only when both were found.
struct FacetLayout {
	std::ptrdiff_t shape {-1}, vertices {-1};
	bool valid() const { return shape >= 0 && vertices >= 0; }
};

// What YADE's loop calls, through a patched engine, in place of PyRunner::action; owner is what
// patchEngine was given. An exception it throws reaches O.step() and O.run() as RuntimeError.
using NativeAction = void (*)(void* owner);
// The vtable copy of one patched engine (see YadeAbi::patchEngine).
struct EnginePatch;
struct PatchResult {
	EnginePatch* patch {nullptr}; // null: refused
	std::string refusal;          // why, when refused
};

class YadeAbi {
public:
	// Resolves the symbols in the loaded libraries: wrapper.so (yade.wrapper's file) and the folder
	// of libyade.so. Throws std::runtime_error naming every missing one, or the proxy layout that
	// does not hold. omega: a yade.wrapper.Omega, kept for its exported accessors.
	YadeAbi(const std::string& wrapperPath, const std::string& libraryFolder, boost::python::object omega);
	~YadeAbi();
	YadeAbi(const YadeAbi&) = delete;
	YadeAbi& operator=(const YadeAbi&) = delete;
	// The missing symbols (empty: all there), without throwing.
	static std::vector<std::string> missingSymbols(const std::string& wrapperPath, const std::string& libraryFolder);

	YadeScene currentScene() const;
	long iteration() const; // O.iter
	double timeStep() const; // O.dt
	double time() const;     // O.time
	// Whether body id exists in the scene (getStateValuesFromIds aborts the process on an erased id).
	bool bodyExists(int id, const YadeScene& s) const;
	// pos, vel, angVel, ori (x, y, z, w): 13 doubles a body, of the current scene.
	std::vector<double> stateOf(const std::vector<int>& ids) const;
	void addForce(const YadeScene& s, int id, const Eigen::Vector3d& f) const;

	// The layout that holds on every body of `sample` (existing bodies of the current scene): the one
	// set of offsets at which each body's State, exactly a yade::State, holds the pos and vel that
	// getStateValuesFromIds returns. Memory is probed with process_vm_readv, which fails instead of
	// faulting. Invalid, with why set, when no single set of offsets fits (bodies at rest may leave
	// the velocity ambiguous: learning again once they move settles it).
	StateLayout learnStateLayout(const std::vector<int>& sample, std::string& why) const;
	// The first body of sample for which the layout does not read exactly what getStateValuesFromIds
	// returns, or -1.
	int layoutMismatch(const StateLayout& layout, const YadeScene& s, const std::vector<int>& sample) const;
	// pos and vel of the existing body id, read through the layout.
	void readThroughLayout(const StateLayout& layout, const YadeScene& s, int id, Eigen::Vector3d& pos, Eigen::Vector3d& vel) const;
	// The force summed so far in this step, unsynced (the contact forces, before the engine's own).
	Eigen::Vector3d forceOf(const YadeScene& s, int id) const;

	// The optional symbols of the integrator read that the loaded libraries lack (empty: all there).
	const std::vector<std::string>& missingIntegratorSymbols() const { return integratorMissing; }
	// With the GIL. The layout of a NewtonIntegrator, learned on one made here for the purpose: its
	// gravity set from Python to two distinctive values in turn must be what computeAccel returns
	// and appear in the object both times, and its dead flag set to false, true and false must change
	// exactly one byte before the gravity, from 0 to 1 and back. Memory is probed with
	// process_vm_readv. Invalid, with why set, otherwise.
	IntegratorLayout learnIntegratorLayout(std::string& why) const;
	// With the GIL. The C++ object of a yade.wrapper.NewtonIntegrator when it is exactly one (its
	// vptr is NewtonIntegrator's vtable), else null with why set. The caller keeps `integrator` alive
	// for as long as it reads the object.
	const void* integratorObject(const boost::python::object& integrator, std::string& why) const;
	// The gravity of an integrator object (integratorObject), through NewtonIntegrator::computeAccel.
	Eigen::Vector3d gravityOf(const void* integrator) const;
	// Whether an object of O.engines (engines()) is exactly a yade::NewtonIntegrator; probed.
	bool isIntegrator(const void* engine) const;
	// Its dead flag, read through the layout.
	bool deadFlag(const IntegratorLayout& layout, const void* integrator) const;
	// The C++ objects of O.engines in order, as YADE's loop will run them (pyOmega::engines_get);
	// without the GIL. Empty when the symbol is missing.
	void engines(std::vector<const void*>& out) const;

	// With the GIL. The facet layout: Facet::vertices on a Facet made here, whose vertices set from
	// Python to two distinctive triangles in turn must be found both times at one offset as a
	// vector (begin, end = begin + 9 doubles) holding them; Body::shape on facets, pairs (body id,
	// yade.wrapper.Facet of that body's shape) of existing bodies of the current scene, the offset
	// at which every body holds its shape's object. Where memory beyond the object matches too, the
	// first offset is the object's own member (the object is contiguous from offset 0). Invalid,
	// with why set, when nothing fits.
	FacetLayout learnFacetLayout(const std::vector<std::pair<int, boost::python::object>>& facets, std::string& why) const;
	// With the GIL. The C++ object of a yade.wrapper.Facet when it is exactly one, else null with why.
	const void* facetObject(const boost::python::object& facet, std::string& why) const;
	// Without the GIL. The local vertices (9 doubles) of body id of the current scene, when it exists
	// and its shape is still `facet` (a facetObject the caller keeps alive); the vertices are
	// probed with process_vm_readv. False otherwise.
	bool facetVertices(const FacetLayout& layout, const YadeScene& s, int id, const void* facet, double* out) const;

	// Makes YADE's loop call action(owner) for the engine's step, and treat the engine as active at
	// every iteration (its dead flag still holds). Refused, with nothing changed, unless the object is
	// exactly a PyRunner (its vptr is PyRunner's exported vtable + 2), that vtable's size is known and
	// each of PyRunner::action and PeriodicEngine::isActivated stands in exactly one slot. The
	// vtable copy is made for this engine and lives as long as the process, since the object may
	// outlive its owner; its destructor slots stay YADE's.
	PatchResult patchEngine(const boost::python::object& engine, NativeAction action, void* owner) const;
	// The owner is gone: the engine's action then throws, naming the engine.
	static void releasePatch(EnginePatch* patch);

private:
	std::unique_ptr<YadeSymbols> symbols;
	boost::python::object omegaObject; // keeps the pyOmega alive; it holds no scene
	void* omega {nullptr};
	boost::python::object subdomainObject; // a Subdomain of this process's own, for its exported state read
	const void* subdomain {nullptr};
	std::vector<std::string> integratorMissing; // the integrator read's symbols that are missing
	std::vector<std::string> facetMissing;      // the facet read's symbols that are missing
	void checkProxyLayouts() const;
};

} // namespace sfe::py
