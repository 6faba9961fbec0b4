#include "StepPipeline.hpp"
#include "parallel/PartScheduler.hpp"

#include <stdexcept>

namespace sfe {

namespace {
	struct PlacedAndDriven {
		LocateReport located;
		DragReport drag;
		ReadScratch scratch;
		void merge(const PlacedAndDriven& o) { located.merge(o.located), drag.merge(o.drag); }
	};

	bool needsAttention(const StepReport& r, const FluidModel& model, double timeStep)
	{
		const LevelReport& f = r.field;
		const DragReport& d = r.drag;
		return r.located.nonFinite || (r.fieldUpdated && (f.clippedCells || f.unbalancedLevels)) || d.nonFinite || d.law.outOfRange
		       || r.offOwnBlock || (!model.dragSettings().implicit && timeStep > d.minResponseTime);
	}
}

StepReport stepModel(FluidModel& model, const StateSource& source, ForceSink& sink, const StepRequest& request)
{
	if (!model.hasGrid()) throw std::logic_error("stepModel: step before the grid is built");
	StepReport r;
	const ReducerScope distributed(model, request.reducer); // for the field update and the forces
	model.setTimeStep(request.timeStep);
	ParticleSet& ps = model.particles;
	const auto n = std::int64_t(ps.size());
	const ReadRequest what {model.needsOrientation(), model.dragSettings().implicit};
	// otherForce is sized to the group exactly when the read fills it.
	if (what.contactForces)
		ps.otherForce.assign(ps.size(), Eigen::Vector3d::Zero());
	else
		ps.otherForce.clear();
	const bool concurrent = source.concurrent();
	if (!concurrent) { // the whole group at once, on this thread; then the parts only place and compute
		r.located.missing = source.markPresent(ps, 0, n);
		if (r.located.missing) return r;
		ReadScratch scratch;
		source.read(ps, 0, n, what, scratch);
	}
	// A source that may not run on several threads gets one part: every call stays on this thread.
	const std::int64_t partSize = concurrent ? partSizeFor(n) : std::max<std::int64_t>(n, 1);
	auto check = [&](std::int64_t first, std::int64_t last) { return source.markPresent(ps, first, last); };
	auto handOn = [&](std::int64_t first, std::int64_t last) { sink.add(ps, model.forces(), first, last); };
	auto nothing = [](std::int64_t, std::int64_t) { };
	PlacedAndDriven done;
	if (!model.forcesAreLocal() || request.updateField || request.regionTest) {
		r.located.missing = inParts(n, partSize, concurrent, check, done,
		                            [&](std::int64_t first, std::int64_t last, PlacedAndDriven& mine) {
			                            if (concurrent) source.read(ps, first, last, what, mine.scratch);
			                            model.locateRange(first, last, mine.located);
		                            },
		                            nothing);
		if (r.located.missing) return r;
		model.finishLocate(done.located);
		r.located = done.located;
		if (request.regionTest) model.restrictTo(request.regionTest->keep(ps));
		if (request.updateField) {
			r.field = model.updateField();
			r.fieldUpdated = true;
		}
		if (!model.forcesAreLocal()) {
			r.drag = model.computeForces();
			handOn(0, n);
		} else {
			model.beginForces();
			inParts(n, partSize, false, check, r.drag,
			        [&](std::int64_t first, std::int64_t last, DragReport& d) { model.computeForcesOf(first, last, d); }, handOn);
		}
	} else {
		model.beginForces();
		r.located.missing = inParts(n, partSize, concurrent, check, done,
		                            [&](std::int64_t first, std::int64_t last, PlacedAndDriven& mine) {
			                            if (concurrent) source.read(ps, first, last, what, mine.scratch);
			                            model.locateRange(first, last, mine.located);
			                            model.computeForcesOf(first, last, mine.drag);
		                            },
		                            handOn);
		if (r.located.missing) return r;
		model.finishLocate(done.located);
		r.located = done.located;
		r.drag = done.drag;
	}
	if (request.reducer && !r.fieldUpdated) r.offOwnBlock = model.particlesOffOwnBlock();
	r.applied = true;
	r.attention = needsAttention(r, model, request.timeStep);
	return r;
}

void withdrawForces(FluidModel& model, ForceSink& sink)
{
	const ParticleSet& ps = model.particles;
	if (model.forces().size() != ps.size()) return; // no forces handed on since the group was read
	std::vector<Eigen::Vector3d> negated(ps.size());
	for (std::size_t p = 0; p < ps.size(); ++p) negated[p] = ps.present[p] ? Eigen::Vector3d(-model.forces()[p]) : Eigen::Vector3d::Zero();
	sink.add(ps, negated, 0, std::int64_t(ps.size()));
	model.clearForces();
}

} // namespace sfe
