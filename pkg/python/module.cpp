// Boost.Python bindings of the core (_simplifiedfluid). Thin by design: argument and array checks
// here, physics in pkg/core, user-facing attributes and docs in py/simplifiedfluid.
#include "NumpyArrays.hpp"
#include "YadeNativeBridge.hpp"

#include "../core/FluidModel.hpp"

#include <optional>
#include <stdexcept>

namespace sfe::py {

namespace {
	Eigen::Vector3d toVector3(const bp::object& o)
	{
		if (bp::len(o) != 3) throw std::invalid_argument("expected 3 numbers");
		return Eigen::Vector3d(bp::extract<double>(o[0]), bp::extract<double>(o[1]), bp::extract<double>(o[2]));
	}
	bp::tuple fromVector3(const Eigen::Vector3d& v) { return bp::make_tuple(v[0], v[1], v[2]); }

	std::vector<Py_intptr_t> fieldShape(const FluidModel& m)
	{
		if (!m.hasGrid()) throw std::runtime_error("the grid is not built yet: it is sized at the engine's first step");
		const auto& s = m.grid().shape;
		return {s[0], s[1], s[2]};
	}

	void setDragLaw(FluidModel& m, const std::string& name) { m.law = makeDragLaw(name); }
	std::string getDragLaw(const FluidModel& m) { return dragLawName(m.law); }
	void setCd(FluidModel& m, double cd)
	{
		if (auto* law = std::get_if<ConstantCd>(&m.law)) law->Cd = cd;
	}
	void setZastawnyCoefficients(FluidModel& m, const bp::object& coefficients)
	{
		auto* law = std::get_if<Zastawny>(&m.law);
		if (!law) return;
		if (bp::len(coefficients) != 9) throw std::invalid_argument("zastawnyCoefficients: expected 9 numbers a0..a8");
		for (int i = 0; i < 9; ++i) law->a[i] = bp::extract<double>(coefficients[i]);
	}
	void setFluid(FluidModel& m, double density, double viscosity, double attenuate)
	{
		m.drag.fluid.density = density;
		m.drag.fluid.kinematicViscosity = viscosity;
		m.drag.attenuate = attenuate;
	}
	void setVoidfractionCorrection(FluidModel& m, bool on) { m.drag.voidfractionCorrection = on; }
	void setBinning(FluidModel& m, const std::string& method)
	{
		if (method == "centroid")
			m.binning = BinningMethod::centroid;
		else if (method == "overlap")
			m.binning = BinningMethod::overlap;
		else
			throw std::invalid_argument("volumeFractionMethod: unknown '" + method + "'; valid: centroid, overlap");
	}
	void setRegionOffset(FluidModel& m, const bp::object& v) { m.setRegionOffset(toVector3(v)); }
	void setReferenceDiameter(FluidModel& m, double d) { m.referenceDiameter = d; }
	// Triangle soup: vertices (3n x 3), velocity along d (n).
	void setSourceMesh(FluidModel& m, const np::ndarray& vertices, const np::ndarray& velocity, int samples)
	{
		const std::size_t n = velocity.shape(0);
		const double* x = checkedData<double>(vertices, 3 * n, 3, "vertices");
		const double* w = checkedData<double>(velocity, n, 0, "velocity");
		SourceMesh mesh;
		mesh.velocity.assign(w, w + n);
		for (std::size_t i = 0; i < 3 * n; ++i) mesh.vertices.emplace_back(x[3 * i], x[3 * i + 1], x[3 * i + 2]);
		m.sourceMesh = std::move(mesh);
		m.meshSamples = samples;
	}
	void clearSourceMesh(FluidModel& m) { m.sourceMesh.reset(); }
	void setVolumeCorrection(FluidModel& m, bool on, const bp::object& regionFraction)
	{
		m.volumeCorrection = on;
		if (regionFraction.is_none()) {
			if (m.hasGrid()) m.setRegionFraction({});
			return;
		}
		const np::ndarray a = bp::extract<np::ndarray>(regionFraction);
		const std::size_t n = m.hasGrid() ? m.grid().cellCount() : 0;
		if (a.get_nd() != 3 || std::size_t(a.shape(0) * a.shape(1) * a.shape(2)) != n)
			throw std::invalid_argument("volumeCorrection: region fractions must have the grid's shape");
		const double* f = checkedData<double>(a.reshape(bp::make_tuple(Py_intptr_t(n))), n, 0, "regionFraction");
		m.setRegionFraction(std::vector<double>(f, f + n));
	}
	void setCompactStorage(FluidModel& m, bool on) { m.compactStorage = on; }
	void setGhostBins(FluidModel& m, int layers) { m.ghostBins = layers; }
	// The stored block, as (lower cell, upper cell) of the whole grid, both included.
	bp::tuple storedBlock(const FluidModel& m)
	{
		const CellBlock& b = m.field.block;
		return bp::make_tuple(bp::make_tuple(b.lo[0], b.lo[1], b.lo[2]), bp::make_tuple(b.hi[0], b.hi[1], b.hi[2]));
	}
	bp::dict meshReport(const FluidModel& m)
	{
		bp::dict d;
		const MeshSourceReport& r = m.meshReport();
		d["closed"] = r.closed;
		d["volume"] = r.volume;
		d["area"] = r.area;
		d["sampledCells"] = r.sampledCells;
		return d;
	}
	// A whole-grid field: the stored block expanded, the cells off it filled in as empty ones.
	template <class Member> np::ndarray wholeField(const FluidModel& m, Member member)
	{
		const auto shape = fieldShape(m);
		return toNumpy(m.expandedField().*member, shape);
	}
	// A mesh field of an expanded field, or zeros when there is no source mesh (then not stored).
	np::ndarray meshArray(const FluidField& whole, std::vector<double> FluidField::*member, const std::vector<Py_intptr_t>& shape)
	{
		return whole.hasMesh() ? toNumpy(whole.*member, shape) : toNumpy(std::vector<double>(whole.volumeFraction.size(), 0.0), shape);
	}
	np::ndarray meshField(const FluidModel& m, std::vector<double> FluidField::*member)
	{
		const auto shape = fieldShape(m);
		return meshArray(m.expandedField(), member, shape);
	}
	np::ndarray meshFraction(const FluidModel& m) { return meshField(m, &FluidField::meshFraction); }
	np::ndarray meshVelocity(const FluidModel& m) { return meshField(m, &FluidField::meshVelocity); }
	// The fields written to VTK, from a single expansion of the block.
	bp::dict outputFields(const FluidModel& m)
	{
		const auto shape = fieldShape(m);
		const FluidField whole = m.expandedField();
		bp::dict d;
		d["volumeFraction"] = toNumpy(whole.volumeFraction, shape);
		d["particleVelocity"] = toNumpy(whole.particleVelocity, shape);
		d["fluidVelocity"] = toNumpy(whole.fluidVelocity, shape);
		d["effectiveVolume"] = toNumpy(whole.effectiveVolume, shape);
		d["meshFraction"] = meshArray(whole, &FluidField::meshFraction, shape);
		return d;
	}
	void setPressureGradientGravity(FluidModel& m, const bp::object& g)
	{
		if (g.is_none())
			m.pressureGradientGravity.reset();
		else
			m.pressureGradientGravity = toVector3(g);
	}
	void setBuoyancyPerVolume(FluidModel& m, const bp::object& v) { m.drag.buoyancyPerVolume = toVector3(v); }
	void setSymmetryAxis(FluidModel& m, const bp::object& v)
	{
		if (v.is_none())
			m.drag.symmetryAxis.reset();
		else
			m.drag.symmetryAxis = toVector3(v);
	}
	void setFlow(FluidModel& m, double resistanceRatio, double threshold, double lambdaMax, double inflow)
	{
		m.flow.resistanceRatio = resistanceRatio;
		m.flow.volumeFractionThreshold = threshold;
		m.flow.volumeFractionMax = lambdaMax;
		m.flow.inflowVelocity = inflow;
	}
	void setGridRequest(FluidModel& m, const bp::object& lower, const bp::object& upper, int axis, double cellSizeRelative, long maxCells)
	{
		m.gridRequest.lower = toVector3(lower);
		m.gridRequest.upper = toVector3(upper);
		m.gridRequest.axis = axis;
		m.gridRequest.cellSizeRelative = cellSizeRelative;
		m.gridRequest.maxCells = maxCells;
	}
	void setMembers(FluidModel& m, const np::ndarray& ids, const np::ndarray& radius, const np::ndarray& mass)
	{
		const std::size_t n = ids.shape(0);
		const int* id = checkedData<int>(ids, n, 0, "ids");
		const double* r = checkedData<double>(radius, n, 0, "radius");
		const double* w = checkedData<double>(mass, n, 0, "mass");
		m.setMembers(std::vector<int>(id, id + n), std::vector<double>(r, r + n), std::vector<double>(w, w + n));
	}
	// Python bridge, implicit drag: the force YADE holds for each member (n x 3).
	void setOtherForces(FluidModel& m, const np::ndarray& forces)
	{
		const std::size_t n = m.particles.size();
		const double* f = checkedData<double>(forces, n, 3, "otherForces");
		m.particles.otherForce.resize(n);
		for (std::size_t p = 0; p < n; ++p) m.particles.otherForce[p] = Eigen::Vector3d(f[3 * p], f[3 * p + 1], f[3 * p + 2]);
	}
	void setDragGravity(FluidModel& m, const bp::object& g) { m.drag.gravity = toVector3(g); }
	bool implicitDrag(const FluidModel& m) { return m.drag.implicit; }
	void setDragIntegration(FluidModel& m, const std::string& mode)
	{
		if (mode != "explicit" && mode != "implicit") throw std::invalid_argument("dragIntegration: unknown '" + mode + "'; valid: explicit, implicit");
		m.drag.implicit = mode == "implicit";
	}
	bp::dict buildGrid(FluidModel& m)
	{
		const GridSizing s = m.buildGrid();
		bp::dict d;
		d["requestedSize"] = s.requestedSize;
		d["raisedToDiameter"] = s.raisedToDiameter;
		return d;
	}
	// State from the Python bridge: pos, vel (n x 3), ori (n x 4, x y z w), present (n, uint8).
	void setState(FluidModel& m, const np::ndarray& pos, const np::ndarray& vel, const np::ndarray& ori, const np::ndarray& present)
	{
		ParticleSet& ps = m.particles;
		const std::size_t n = ps.size();
		const double* x = checkedData<double>(pos, n, 3, "pos");
		const double* v = checkedData<double>(vel, n, 3, "vel");
		const double* q = checkedData<double>(ori, n, 4, "ori");
		const auto* ok = checkedData<std::uint8_t>(present, n, 0, "present");
		for (std::size_t p = 0; p < n; ++p) {
			ps.present[p] = ok[p];
			ps.position[p] = Eigen::Vector3d(x[3 * p], x[3 * p + 1], x[3 * p + 2]);
			ps.velocity[p] = Eigen::Vector3d(v[3 * p], v[3 * p + 1], v[3 * p + 2]);
			ps.orientation[p] = Eigen::Quaterniond(q[4 * p + 3], q[4 * p], q[4 * p + 1], q[4 * p + 2]);
		}
	}
	void restrictTo(FluidModel& m, const np::ndarray& keep)
	{
		const auto* k = checkedData<std::uint8_t>(keep, m.particles.size(), 0, "keep");
		m.restrictTo(std::vector<std::uint8_t>(k, k + m.particles.size()));
	}
	// A FieldReducer that calls a Python object (simplifiedfluid.distributed.MpiReducer: mpi4py on
	// YADE's mpy.comm): sum(a) and max(a) reduce the numpy array a in place, allgather(a) returns
	// every rank's a, exchange(send, receive) swaps arrays point to point. Runs with the GIL held.
	class PythonReducer : public FieldReducer {
	public:
		explicit PythonReducer(bp::object reducer) : object(std::move(reducer)) { }
		void sum(double* values, std::size_t count) const override { object.attr("sum")(view(values, count)); }
		void max(double* values, std::size_t count) const override { object.attr("max")(view(values, count)); }
		int rank() const override { return bp::extract<int>(object.attr("rank")); }
		int size() const override { return bp::extract<int>(object.attr("size")); }
		std::vector<double> allgather(const double* values, std::size_t count) const override
		{
			const np::ndarray all = bp::extract<np::ndarray>(object.attr("allgather")(view(const_cast<double*>(values), count)));
			const std::size_t n = count * size();
			const double* a = checkedData<double>(all, n, 0, "allgather");
			return std::vector<double>(a, a + n);
		}
		void exchange(const std::vector<std::vector<double>>& send, std::vector<std::vector<double>>& receive) const override
		{
			bp::list out, in;
			for (std::size_t r = 0; r < send.size(); ++r) {
				out.append(view(const_cast<double*>(send[r].data()), send[r].size()));
				in.append(view(receive[r].data(), receive[r].size()));
			}
			object.attr("exchange")(out, in);
		}

	private:
		bp::object object;
		static np::ndarray view(double* values, std::size_t count)
		{
			return np::from_data(values, np::dtype::get_builtin<double>(), bp::make_tuple(Py_intptr_t(count)), bp::make_tuple(sizeof(double)),
			                     bp::object());
		}
	};
	std::optional<PythonReducer> reducerOf(const bp::object& reducer)
	{
		return reducer.is_none() ? std::nullopt : std::optional<PythonReducer>(PythonReducer(reducer));
	}

	LevelReport updateField(FluidModel& m, const bp::object& reducerObject)
	{
		const auto reducer = reducerOf(reducerObject);
		return m.updateField(reducer ? &*reducer : nullptr);
	}
	DragReport computeForces(FluidModel& m, double timeStep, const bp::object& reducerObject)
	{
		m.drag.timeStep = timeStep;
		const auto reducer = reducerOf(reducerObject);
		return m.computeForces(reducer ? &*reducer : nullptr);
	}
	std::int64_t gatherState(const YadeNativeBridge& b, FluidModel& m, bp::object bodies, bp::object forces) { return b.gather(m, false, bodies, forces).missing; }
	std::int64_t outOfRange(const DragReport& r) { return r.law.outOfRange; }
	template <class Struct, class Member> void readonly(bp::class_<Struct>& c, const char* name, Member Struct::*member, const char* doc)
	{
		c.add_property(name, bp::make_getter(member, bp::return_value_policy<bp::return_by_value>()), doc);
	}
	np::ndarray forces(const FluidModel& m)
	{
		if (m.forces().size() != m.particles.size()) return toNumpy(std::vector<Eigen::Vector3d>(m.particles.size(), Eigen::Vector3d::Zero()), {Py_intptr_t(m.particles.size())});
		return toNumpy(m.forces(), {Py_intptr_t(m.particles.size())});
	}
	np::ndarray positions(const FluidModel& m) { return toNumpy(m.particles.position, {Py_intptr_t(m.particles.size())}); }
	// 1 for the group particles whose centre is in the region at the last locate.
	np::ndarray inRegion(const FluidModel& m)
	{
		std::vector<std::uint8_t> in(m.particles.size());
		for (std::size_t p = 0; p < in.size(); ++p) in[p] = m.particles.inRegion(p);
		return toNumpy(in, {Py_intptr_t(in.size())});
	}
	np::ndarray ids(const FluidModel& m) { return toNumpy(m.particles.ids, {Py_intptr_t(m.particles.size())}); }
	np::ndarray volumeFraction(const FluidModel& m) { return wholeField(m, &FluidField::volumeFraction); }
	np::ndarray particleVelocity(const FluidModel& m) { return wholeField(m, &FluidField::particleVelocity); }
	np::ndarray fluidVelocity(const FluidModel& m) { return wholeField(m, &FluidField::fluidVelocity); }
	np::ndarray effectiveVolume(const FluidModel& m) { return wholeField(m, &FluidField::effectiveVolume); }
	np::ndarray pressureGradient(const FluidModel& m)
	{
		return toNumpy(m.pressureGradient(), {Py_intptr_t(m.pressureGradient().size())});
	}
	np::ndarray ownedCells(const FluidModel& m) { return toNumpy(m.ownedCells(), fieldShape(m)); }
	np::ndarray levelResiduals(const FluidModel& m, const bp::object& reducerObject)
	{
		fieldShape(m);
		const auto reducer = reducerOf(reducerObject);
		const auto r = m.levelResiduals(reducer ? &*reducer : nullptr);
		return toNumpy(r, {Py_intptr_t(r.size())});
	}
	bp::tuple gridShape(const FluidModel& m)
	{
		const auto s = fieldShape(m);
		return bp::make_tuple(s[0], s[1], s[2]);
	}
	bp::tuple gridOrigin(const FluidModel& m)
	{
		fieldShape(m);
		return fromVector3(m.grid().origin);
	}
	bp::tuple cellSize(const FluidModel& m)
	{
		fieldShape(m);
		return fromVector3(m.grid().cellSize);
	}
	std::size_t memberCount(const FluidModel& m) { return m.particles.size(); }
	double maxDiameter(const FluidModel& m) { return m.particles.maxDiameter(); }

	bp::list dragLawList()
	{
		bp::list l;
		for (const auto& n : dragLawNames()) l.append(n);
		return l;
	}
	bp::list missingSymbols(const std::string& wrapperPath, const std::string& libyadePath)
	{
		bp::list l;
		for (const auto& n : YadeNativeBridge::missingSymbols(wrapperPath, libyadePath)) l.append(n);
		return l;
	}

	void translateInvalidArgument(const std::invalid_argument& e) { PyErr_SetString(PyExc_ValueError, e.what()); }
	void translateLengthError(const std::length_error& e) { PyErr_SetString(PyExc_ValueError, e.what()); }
	void translateLogicError(const std::logic_error& e) { PyErr_SetString(PyExc_RuntimeError, e.what()); }
}

} // namespace sfe::py

BOOST_PYTHON_MODULE(_simplifiedfluid)
{
	using namespace sfe::py;
	using sfe::FluidModel;
	Py_Initialize();
	np::initialize();
	bp::register_exception_translator<std::logic_error>(&translateLogicError);
	bp::register_exception_translator<std::invalid_argument>(&translateInvalidArgument);
	bp::register_exception_translator<std::length_error>(&translateLengthError);

	bp::def("dragLawNames", &dragLawList, "Names of the registered drag laws.");
	bp::def("missingYadeSymbols", &missingSymbols, (bp::arg("wrapperPath"), bp::arg("libyadePath")),
	        "Symbols the native bridge needs that the loaded YADE libraries do not export.");

	bp::class_<sfe::LocateReport> located("LocateReport", "Where the group's particles are, at a step.", bp::no_init);
	readonly(located, "missing", &sfe::LocateReport::missing, "bodies gone from the scene");
	readonly(located, "nonFinite", &sfe::LocateReport::nonFinite, "particles with a NaN or infinite position or velocity");
	readonly(located, "inside", &sfe::LocateReport::inside, "particles in the region");
	bp::class_<sfe::LevelReport> level("LevelReport", "The field update: volume fractions and the level solve.", bp::no_init);
	readonly(level, "clippedCells", &sfe::LevelReport::clippedCells, "cells clipped to volumeFractionMax");
	readonly(level, "closedCells", &sfe::LevelReport::closedCells, "closed cells");
	readonly(level, "levelsWithoutOpenCell", &sfe::LevelReport::levelsWithoutOpenCell, "levels where no open cell carries fluid");
	readonly(level, "unbalancedLevels", &sfe::LevelReport::unbalancedLevels, "of those, the ones that cannot conserve mass");
	readonly(level, "firstUnbalancedLevel", &sfe::LevelReport::firstUnbalancedLevel, "the first of them, -1 if none");
	readonly(level, "worstRelativeResidual", &sfe::LevelReport::worstRelativeResidual, "its relative mass-balance residual");
	bp::class_<sfe::DragReport> drag("DragReport", "The forces of a step.", bp::no_init);
	drag.add_property("outOfRange", &outOfRange, "particles outside the law's validity");
	readonly(drag, "nonFinite", &sfe::DragReport::nonFinite, "forces that came out NaN or infinite and were set to zero");
	readonly(drag, "inside", &sfe::DragReport::inside, "particles that got a force");
	readonly(drag, "minResponseTime", &sfe::DragReport::minResponseTime, "the smallest m / beta [s]");
	bp::class_<StepReport> step("StepReport", "One native step (YadeNativeBridge.step).", bp::no_init);
	readonly(step, "located", &StepReport::located, "LocateReport");
	readonly(step, "fieldUpdated", &StepReport::fieldUpdated, "whether the field was updated");
	readonly(step, "field", &StepReport::field, "LevelReport, when fieldUpdated");
	readonly(step, "applied", &StepReport::applied, "forces added (False: bodies were gone, nothing added)");
	readonly(step, "drag", &StepReport::drag, "DragReport, when applied");
	readonly(step, "attention", &StepReport::attention, "something in the reports to warn of or count (else nothing to read)");

	bp::class_<FluidModel, boost::noncopyable>("FluidModel", "Core of the simplified fluid model (no YADE inside).")
	        .add_property("dragLaw", &getDragLaw, &setDragLaw)
	        .def("setCd", &setCd)
	        .def("setZastawnyCoefficients", &setZastawnyCoefficients)
	        .def("setFluid", &setFluid, (bp::arg("density"), bp::arg("viscosity"), bp::arg("attenuate")))
	        .def("setVoidfractionCorrection", &setVoidfractionCorrection)
	        .def("setBinning", &setBinning)
	        .def("setRegionOffset", &setRegionOffset)
	        .def("setReferenceDiameter", &setReferenceDiameter)
	        .def("setSourceMesh", &setSourceMesh)
	        .def("clearSourceMesh", &clearSourceMesh)
	        .def("setVolumeCorrection", &setVolumeCorrection)
	        .def("meshReport", &meshReport)
	        .def("meshFraction", &meshFraction)
	        .def("meshVelocity", &meshVelocity)
	        .def("outputFields", &outputFields)
	        .def("setPressureGradientGravity", &setPressureGradientGravity)
	        .def("effectiveVolume", &effectiveVolume)
	        .def("pressureGradient", &pressureGradient)
	        .def("setBuoyancyPerVolume", &setBuoyancyPerVolume)
	        .def("setSymmetryAxis", &setSymmetryAxis)
	        .def("setFlow", &setFlow, (bp::arg("resistanceRatio"), bp::arg("threshold"), bp::arg("volumeFractionMax"), bp::arg("inflowVelocity")))
	        .def("setGridRequest", &setGridRequest, (bp::arg("lower"), bp::arg("upper"), bp::arg("axis"), bp::arg("cellSizeRelative"), bp::arg("maxCells")))
	        .def("setMembers", &setMembers, (bp::arg("ids"), bp::arg("radius"), bp::arg("mass")))
	        .def("buildGrid", &buildGrid)
	        .add_property("hasGrid", &FluidModel::hasGrid)
	        .def("setState", &setState)
	        .def("locate", &FluidModel::locate)
	        .def("restrictTo", &restrictTo)
	        .def("updateField", &updateField, (bp::arg("reducer") = bp::object()))
	        .def("computeForces", &computeForces, (bp::arg("timeStep"), bp::arg("reducer") = bp::object()))
	        .def("setOtherForces", &setOtherForces)
	        .def("setDragGravity", &setDragGravity)
	        .def("implicitDrag", &implicitDrag)
	        .def("setDragIntegration", &setDragIntegration)
	        .def("forces", &forces)
	        .def("positions", &positions)
	        .def("inRegion", &inRegion)
	        .def("setCompactStorage", &setCompactStorage)
	        .def("storedBlock", &storedBlock)
	        .def("ids", &ids)
	        .def("volumeFraction", &volumeFraction)
	        .def("particleVelocity", &particleVelocity)
	        .def("fluidVelocity", &fluidVelocity)
	        .def("levelResiduals", &levelResiduals, (bp::arg("reducer") = bp::object()))
	        .def("setGhostBins", &setGhostBins)
	        .def("haloValues", &FluidModel::haloValues)
	        .def("particlesOffOwnBlock", &FluidModel::particlesOffOwnBlock)
	        .def("ownedCells", &ownedCells)
	        .def("gridShape", &gridShape)
	        .def("gridOrigin", &gridOrigin)
	        .def("cellSize", &cellSize)
	        .def("memberCount", &memberCount)
	        .def("maxDiameter", &maxDiameter);

	bp::class_<YadeNativeBridge, boost::noncopyable>(
	        "YadeNativeBridge", "Direct calls into the loaded YADE libraries; bodies and forces are O.bodies and O.forces, for the call only.",
	        bp::init<std::string, std::string, bp::object>((bp::arg("wrapperPath"), bp::arg("libyadePath"), bp::arg("subdomain"))))
	        .def("gather", &gatherState, "gather(model, bodies, forces): reads the group's state; returns the number of bodies that are gone.")
	        .def("step", &YadeNativeBridge::step, (bp::arg("model"), bp::arg("updateField"), bp::arg("timeStep"), bp::arg("bodies"), bp::arg("forces")))
	        .def("steadyStep", &YadeNativeBridge::steadyStep,
	             (bp::arg("model"), bp::arg("updateField"), bp::arg("timeStep"), bp::arg("bodyCount"), bp::arg("bodies"), bp::arg("forces")))
	        .def("apply", &YadeNativeBridge::apply, (bp::arg("model"), bp::arg("forces")))
	        .def("floorStep", &YadeNativeBridge::floorStep, (bp::arg("model"), bp::arg("bodies"), bp::arg("forces")));
}
