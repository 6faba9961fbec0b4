// Native path to a running YADE (Debian yade-double 2023.02a ships no headers). The functions
// are looked up by their mangled names in the already loaded wrapper.so and libyade.so, and the
// objects they act on are found through Boost.Python's converter registry by type name:
//   Subdomain::getStateValuesFromIds(ids)  -> pos, vel, angVel, ori (13 doubles per body),
//                                            reads the current scene, needs no GIL
//   pyBodyContainer::length, Body::byId    -> existence check (an erased id is a null pointer;
//                                            getStateValuesFromIds would abort on it); byId
//                                            returns a reference, so no reference count moves
//   pyForceContainer::force_add            -> adds the drag, from OpenMP thread 0 only (it is slower
//                                            from 2 threads at once)
//   pyForceContainer::force_get            -> implicit drag only: the contact forces of the step
//   Singleton<Omega>::instance, Omega::getScene -> the current scene, for Body::byId
// The handles O.bodies and O.forces come with every call and are not kept: held between steps, they
// would keep their scene alive (pyForceContainer holds the Scene, pyBodyContainer its bodies), and
// the scene holds this engine, so a discarded scene would never be freed.
#pragma once

#include "../core/FluidModel.hpp"

#include <boost/python.hpp>
#include <boost/weak_ptr.hpp>
#include <string>
#include <vector>

namespace sfe::py {

struct YadeSymbols; // resolved function pointers and type names
struct PartScratch; // one thread's buffers for a state read

struct StepReport {
	LocateReport located;
	bool fieldUpdated {false};
	LevelReport field; // when fieldUpdated
	bool applied {false}; // forces computed and added (false: bodies were gone)
	DragReport drag;      // when applied
	// Something the caller must report or count: a non-finite state or force, clipped cells, an
	// unbalanced level, a drag law out of range, or an explicit step above the response time.
	// False at almost every step, so the caller reads nothing else of the report.
	bool attention {false};
};

class YadeNativeBridge {
public:
	// Loads the symbols from the given shared objects (already loaded in this process). Throws
	// std::runtime_error naming every missing symbol. subdomain: a yade.wrapper.Subdomain of the
	// caller's own, whose exported member function reads the state.
	YadeNativeBridge(const std::string& wrapperPath, const std::string& libyadePath, boost::python::object subdomain);
	~YadeNativeBridge();
	// The missing symbols (empty: all there), without throwing.
	static std::vector<std::string> missingSymbols(const std::string& wrapperPath, const std::string& libyadePath);

	// bodies, forces: O.bodies and O.forces of the current scene, for this call only.
	// Fills present, position, velocity and orientation of every group particle; when bodies are
	// gone it reads none and only counts them (missing). With locate (the grid built) it also places
	// each particle (FluidModel::locateParticle) right after reading it: one pass instead of two.
	LocateReport gather(FluidModel& model, bool locate, boost::python::object bodies, boost::python::object forces) const;
	// A whole step of the native path in one call: gather and locate, the field when due, the forces
	// and force_add. When bodies are gone it stops before any force, so the caller drops them first.
	// With local forces (FluidModel::forcesAreLocal) the particles go through in parts, each part's
	// force added while the other threads work on the next ones; between field updates a part is
	// read, placed and given its force in one pass. Remembers the scene (weakly) for steadyStep.
	StepReport step(FluidModel& model, bool updateField, double timeStep, boost::python::object bodies, boost::python::object forces);
	// step, for a caller that already holds a steady group: nothing (None) when the current scene
	// is not the one of the last step or its body count is not bodyCount, so that the caller
	// refreshes first.
	boost::python::object steadyStep(FluidModel& model, bool updateField, double timeStep, long bodyCount, boost::python::object bodies,
	                                 boost::python::object forces);
	// force_add for every particle inside the region.
	void apply(const FluidModel& model, boost::python::object forces) const;
	// The bridge floor: a state read and a zero force on every group particle, in the step's parts.
	void floorStep(FluidModel& model, boost::python::object bodies, boost::python::object forces) const;

private:
	struct Handles; // behind one call's O.forces, and the existence test of the current scene's bodies
	std::unique_ptr<YadeSymbols> symbols;
	boost::python::object subdomainObject; // keeps the caller's Subdomain alive
	const void* subdomain {nullptr};
	boost::weak_ptr<void> lastScene; // of the last step: a weak reference, so it never keeps a scene alive
	Handles handles(const boost::python::object& bodies, const boost::python::object& forces) const;
	StepReport run(FluidModel& model, bool updateField, double timeStep, const Handles& h) const;
	LocateReport gatherWith(FluidModel& model, bool locate, const Handles& h) const;
	// force_add for the particles [first, last) inside the region.
	void applyRange(const FluidModel& model, std::int64_t first, std::int64_t last, const Handles& h) const;
	// The state of the present particles [first, last), in one call of getStateValuesFromIds.
	void readState(ParticleSet& ps, std::int64_t first, std::int64_t last, bool orientation, bool contactForces, PartScratch& scratch,
	               const Handles& h) const;
};

} // namespace sfe::py
