// The engine's step, written once: read the group's state, place it on the grid, update the field
// when due, compute the forces and hand them on. A bridge to the DEM code supplies only the two ends
// (StateSource and ForceSink); the step itself knows nothing of YADE or Python.
#pragma once

#include "FluidModel.hpp"

#include <cstdint>
#include <vector>

namespace sfe {

// One thread's buffers for a state read (a source may use them for the present particles of a part).
struct ReadScratch {
	std::vector<int> ids;
	std::vector<std::int64_t> slot;
};

// What a state read fills besides position and velocity.
struct ReadRequest {
	bool orientation {false};   // ParticleSet::orientation (the law reads it)
	bool contactForces {false}; // ParticleSet::otherForce (implicit drag)
};

// Where the group's state comes from.
class StateSource {
public:
	virtual ~StateSource() = default;
	// Whether markPresent and read may run on several threads at once, on disjoint ranges. A source
	// that may not gets one call of each over the whole group, from the calling thread.
	virtual bool concurrent() const = 0;
	// Sets ps.present for the particles [first, last); returns how many of them are gone.
	virtual std::int64_t markPresent(ParticleSet& ps, std::int64_t first, std::int64_t last) const = 0;
	// Fills the state of the present particles [first, last).
	virtual void read(ParticleSet& ps, std::int64_t first, std::int64_t last, const ReadRequest& what, ReadScratch& scratch) const = 0;
};

// Where the forces go.
class ForceSink {
public:
	virtual ~ForceSink() = default;
	// Adds force[p] to the body ps.ids[p] of each particle p in [first, last) inside the region.
	// Called from the step's calling thread only, part after part in order.
	virtual void add(const ParticleSet& ps, const std::vector<Eigen::Vector3d>& force, std::int64_t first, std::int64_t last) = 0;
};

// A region finer than its bounding box (a yade.pack predicate): which particles inside the box stay.
class RegionTest {
public:
	virtual ~RegionTest() = default;
	// One flag per group particle (1: keep); called once a step, after placement, from the calling thread.
	virtual std::vector<std::uint8_t> keep(const ParticleSet& ps) const = 0;
};

struct StepRequest {
	bool updateField {false};
	double timeStep {0};                     // [s]
	const FieldReducer* reducer {nullptr};   // a distributed run
	const RegionTest* regionTest {nullptr};  // none: the region is its box
};

struct StepReport {
	LocateReport located;
	bool fieldUpdated {false};
	LevelReport field; // when fieldUpdated
	bool applied {false}; // forces computed and handed on (false: bodies were gone, nothing handed on)
	DragReport drag;      // when applied
	std::int64_t offOwnBlock {0}; // a distributed run between field updates: FluidModel::particlesOffOwnBlock
	bool sourceFellBack {false};  // the state source fell back to a slower read at this step (its bridge says why)
	// Something the caller must report or count: a non-finite state or force, clipped cells, an
	// unbalanced level, a drag law out of range, a particle off its rank's block, or an explicit
	// step above the response time. False at almost every step, so the caller reads nothing else.
	bool attention {false};
};

// One step of the model (its grid built). When bodies are gone it stops before any force, with
// applied false and located.missing set, so that the caller drops them from the group first.
// - With local forces (FluidModel::forcesAreLocal) the forces are computed part by part, each part
//   handed on while the other threads work on the next; between field updates a part is read,
//   placed and given its force in one pass.
// - Otherwise every particle is placed before the field update, and every drag computed before any
//   force is handed on (implicit drag and the pressure gradient sum over the group).
StepReport stepModel(FluidModel& model, const StateSource& source, ForceSink& sink, const StepRequest& request);

// Takes back the forces of the last step (a step that must fail after it handed them on): hands on
// their negatives, to the same bodies, so the sink's sums are as before to round-off. The model's
// forces become zero.
void withdrawForces(FluidModel& model, ForceSink& sink);

} // namespace sfe
