// The bindings of FluidModel: settings, the group, the grid and the output fields. Argument and
// array checks here, physics in pkg/core.
#include "Bindings.hpp"
#include "NumpyArrays.hpp"
#include "host/PythonReducer.hpp"

#include "step/FluidModel.hpp"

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
		auto* law = std::get_if<ConstantCd>(&m.law);
		if (!law) throw std::invalid_argument("Cd: only dragLaw='constCd' has a drag coefficient (the law is '" + dragLawName(m.law) + "')");
		law->Cd = cd;
	}
	void setZastawnyCoefficients(FluidModel& m, const bp::object& coefficients)
	{
		auto* law = std::get_if<Zastawny>(&m.law);
		if (!law) throw std::invalid_argument("zastawnyCoefficients: only dragLaw='Zastawny' has them (the law is '" + dragLawName(m.law) + "')");
		bp::extract<std::string> name(coefficients);
		if (name.check()) {
			law->a = zastawnyShapes.parse(name());
			return;
		}
		if (bp::len(coefficients) != 9) throw std::invalid_argument("zastawnyCoefficients: expected a published set's name or 9 numbers a0..a8");
		for (int i = 0; i < 9; ++i) law->a[i] = bp::extract<double>(coefficients[i]);
	}
	void setFluid(FluidModel& m, double density, double viscosity, double attenuate)
	{
		m.drag.fluid.density = density;
		m.drag.fluid.kinematicViscosity = viscosity;
		m.drag.attenuate = attenuate;
	}
	void setVoidfractionCorrection(FluidModel& m, bool on) { m.drag.voidfractionCorrection = on; }
	void setVoidFractionRefinement(FluidModel& m, int r)
	{
		if (r != 1 && r != 2) throw std::invalid_argument("voidFractionRefinement: accepted values are 1, 2");
		m.voidFractionRefinement = r;
	}
	void setSmoothing(FluidModel& m, int passes)
	{
		if (passes < 0) throw std::invalid_argument("smoothing: must be 0 or more passes");
		m.smoothing = passes;
	}
	void setFieldInterpolation(FluidModel& m, const std::string& how) { m.drag.interpolation = fieldInterpolations.parse(how); }
	void setBinning(FluidModel& m, const std::string& method) { m.binning = binningMethods.parse(method); }
	void setRegionOffset(FluidModel& m, const bp::object& v) { m.setRegionOffset(toVector3(v)); }
	// The scene's periodic cell: 3 bools (periodic along x, y, z) and its 3 lengths [m].
	void setPeriodicity(FluidModel& m, const bp::object& axes, const bp::object& period)
	{
		if (bp::len(axes) != 3) throw std::invalid_argument("periodicity: expected 3 bools, one per axis");
		const std::array<bool, 3> a {{bp::extract<bool>(axes[0]), bp::extract<bool>(axes[1]), bp::extract<bool>(axes[2])}};
		m.setPeriodicity(a, toVector3(period));
	}
	bp::tuple periodicAxes(const FluidModel& m)
	{
		const auto& a = m.periodicAxes();
		return bp::make_tuple(a[0], a[1], a[2]);
	}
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
	void setMeshRole(FluidModel& m, const std::string& role) { m.meshRole = meshRoles.parse(role); }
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
		d["measured"] = r.measured;
		d["closed"] = r.closed;
		d["container"] = r.container;
		d["outsideGrid"] = r.outsideGrid;
		d["volume"] = r.volume;
		d["area"] = r.area;
		d["sampledCells"] = r.sampledCells;
		for (auto [name, indices] : {std::pair {"nonFiniteTriangles", &r.nonFiniteTriangles}, {"degenerateTriangles", &r.degenerateTriangles}}) {
			bp::list l;
			for (std::size_t t : *indices) l.append(t);
			d[name] = l;
		}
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
	// u per cell: (nx, ny, nz) along d for a flow model of one component (level), (nx, ny, nz, 3)
	// for one of three (pressure).
	np::ndarray fluidVelocityArray(const FluidModel& m, const FluidField& whole, const std::vector<Py_intptr_t>& shape)
	{
		return fluidVelocityComponents(m.flowModel) == 3 ? toNumpy(whole.fluidVelocityVector, shape) : toNumpy(whole.fluidVelocity, shape);
	}
	// The fields written to VTK, from a single expansion of the block.
	bp::dict outputFields(const FluidModel& m)
	{
		const auto shape = fieldShape(m);
		const FluidField whole = m.expandedField();
		bp::dict d;
		d["volumeFraction"] = toNumpy(whole.volumeFraction, shape);
		d["particleVelocity"] = toNumpy(whole.particleVelocity, shape);
		d["fluidVelocity"] = fluidVelocityArray(m, whole, shape);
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
	void setDragGravity(FluidModel& m, const bp::object& g) { m.drag.gravity = toVector3(g); }
	bool implicitDrag(const FluidModel& m) { return m.drag.implicit; }
	void setDragIntegration(FluidModel& m, const std::string& mode) { m.drag.implicit = dragIntegrations.parse(mode); }
	bp::dict buildGrid(FluidModel& m)
	{
		const GridSizing s = m.buildGrid();
		bp::dict d;
		d["requestedSize"] = s.requestedSize;
		d["raisedToDiameter"] = s.raisedToDiameter;
		return d;
	}
	np::ndarray forces(const FluidModel& m)
	{
		if (m.forces().size() != m.particles.size()) return toNumpy(std::vector<Eigen::Vector3d>(m.particles.size(), Eigen::Vector3d::Zero()), {Py_intptr_t(m.particles.size())});
		return toNumpy(m.forces(), {Py_intptr_t(m.particles.size())});
	}
	np::ndarray drags(const FluidModel& m)
	{
		if (m.drags().size() != m.particles.size()) return toNumpy(std::vector<Eigen::Vector3d>(m.particles.size(), Eigen::Vector3d::Zero()), {Py_intptr_t(m.particles.size())});
		return toNumpy(m.drags(), {Py_intptr_t(m.particles.size())});
	}
	np::ndarray ids(const FluidModel& m) { return toNumpy(m.particles.ids, {Py_intptr_t(m.particles.size())}); }
	np::ndarray volumeFraction(const FluidModel& m) { return wholeField(m, &FluidField::volumeFraction); }
	np::ndarray particleVelocity(const FluidModel& m) { return wholeField(m, &FluidField::particleVelocity); }
	np::ndarray fluidVelocity(const FluidModel& m)
	{
		const auto shape = fieldShape(m);
		return fluidVelocityArray(m, m.expandedField(), shape);
	}
	// Set at every configuration, whatever the model: a model other than the pressure model reads none.
	void setPressureSolver(FluidModel& m, const std::string& name)
	{
		const PressureLinearSolver method = pressureSolvers.parse(name);
		if (auto* pressure = std::get_if<PressureFlow>(&m.flowModel)) pressure->solver.method = method;
	}
	// Per cell of the lowest level, in levelCell order; None: the whole lower face (and no mask for a
	// model that reads none).
	void setInflowMask(FluidModel& m, const bp::object& mask)
	{
		auto* pressure = std::get_if<PressureFlow>(&m.flowModel);
		if (mask.is_none()) {
			if (pressure) pressure->inflowMask.clear();
			return;
		}
		if (!pressure)
			throw std::invalid_argument("inflowMask: only flowModel='pressure' reads it (the model is '" + flowModelName(m.flowModel) + "')");
		const np::ndarray a = bp::extract<np::ndarray>(mask);
		const std::size_t n = a.shape(0);
		const double* v = checkedData<double>(a, n, 0, "inflowMask");
		pressure->inflowMask.assign(v, v + n);
	}
	bp::dict solveReport(const FluidModel& m)
	{
		const PressureSolveReport* solved = m.solveReport();
		const PressureSolveReport r = solved ? *solved : PressureSolveReport {};
		bp::dict d;
		d["iterations"] = r.iterations;
		d["relativeResidual"] = r.relativeResidual;
		d["converged"] = r.converged;
		d["unknowns"] = r.unknowns;
		d["isolatedCells"] = r.isolatedCells;
		d["solver"] = solved ? bp::object(pressureSolvers.nameOf(r.method)) : bp::object();
		return d;
	}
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
	std::int64_t clippedCells(const FluidModel& m) { return m.field.clippedCells; }
	std::int64_t unsolvedCells(const FluidModel& m) { return m.fieldReport().unsolvedCells; }
	std::int64_t unsolvedLevels(const FluidModel& m) { return m.fieldReport().unsolvedLevels; }
	double maxDiameter(const FluidModel& m) { return m.particles.maxDiameter(); }

	bp::list listOf(const std::vector<std::string>& names)
	{
		bp::list l;
		for (const auto& n : names) l.append(n);
		return l;
	}
	bp::list dragLawList() { return listOf(dragLawNames()); }
	// {setting: [its words, in order]} for every setting the core names by words.
	bp::dict vocabularies()
	{
		bp::dict d;
		d["dragLaw"] = listOf(dragLawNames());
		d["flowModel"] = listOf(flowModelNames());
		d[binningMethods.setting] = listOf(binningMethods.names());
		d[fieldInterpolations.setting] = listOf(fieldInterpolations.names());
		d[pressureSolvers.setting] = listOf(pressureSolvers.names());
		d[meshRoles.setting] = listOf(meshRoles.names());
		d[dragIntegrations.setting] = listOf(dragIntegrations.names());
		d[zastawnyShapes.setting] = listOf(zastawnyShapes.names());
		return d;
	}
	// {name: (a0, ..., a8)}: the published Zastawny coefficient sets.
	bp::dict zastawnyShapeList()
	{
		bp::dict d;
		for (const auto& [name, a] : zastawnyShapes.words) d[name] = bp::make_tuple(a[0], a[1], a[2], a[3], a[4], a[5], a[6], a[7], a[8]);
		return d;
	}
	bp::list flowModelList() { return listOf(flowModelNames()); }
	// The laws whose coefficient reads the void fraction (voidfractionCorrection, voidFractionRefinement).
	bp::list voidFractionLawList()
	{
		bp::list l;
		for (const auto& n : dragLawNames())
			if (std::visit([](const auto& law) { return std::decay_t<decltype(law)>::usesVoidFraction; }, makeDragLaw(n))) l.append(n);
		return l;
	}
}

void registerModel()
{
	bp::def("dragLawNames", &dragLawList, "Names of the registered drag laws.");
	bp::def("voidFractionLawNames", &voidFractionLawList, "Names of the drag laws that read the void fraction.");
	bp::def("flowModelNames", &flowModelList, "Names of the registered flow models.");
	bp::def("vocabularies", &vocabularies, "{setting: [words]}: the words each setting the core names by words takes, in order.");
	bp::def("zastawnyShapes", &zastawnyShapeList, "{name: (a0, ..., a8)}: the published Zastawny coefficient sets.");
	bp::class_<FluidModel, boost::noncopyable>("FluidModel", "Core of the simplified fluid model (no YADE inside).")
	        .add_property("dragLaw", &getDragLaw, &setDragLaw)
	        .def("setCd", &setCd)
	        .def("setZastawnyCoefficients", &setZastawnyCoefficients)
	        .def("setFluid", &setFluid, (bp::arg("density"), bp::arg("viscosity"), bp::arg("attenuate")))
	        .def("setVoidfractionCorrection", &setVoidfractionCorrection)
	        .def("setFieldInterpolation", &setFieldInterpolation)
	        .def("setSmoothing", &setSmoothing)
	        .def("setVoidFractionRefinement", &setVoidFractionRefinement)
	        .def("setBinning", &setBinning)
	        .def("setRegionOffset", &setRegionOffset)
	        .def("setPeriodicity", &setPeriodicity, (bp::arg("axes"), bp::arg("period")),
	             "The scene's periodic cell, taken at the next buildGrid: axes, 3 bools; period, its 3 lengths [m] (> 0 where periodic).")
	        .def("periodicAxes", &periodicAxes, "The built grid's periodic axes, 3 bools: where the region spans the periodic cell.")
	        .def("outsideRegion", &FluidModel::outsideRegion,
	             "Group particles present and finite but outside the region at the last locate (after the finer test of a non-box region).")
	        .def("setReferenceDiameter", &setReferenceDiameter)
	        .def("setSourceMesh", &setSourceMesh)
	        .def("clearSourceMesh", &clearSourceMesh)
	        .def("setMeshRole", &setMeshRole)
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
	        .def("setDragGravity", &setDragGravity)
	        .def("implicitDrag", &implicitDrag)
	        .def("setDragIntegration", &setDragIntegration)
	        .def("forces", &forces)
	        .def("drags", &drags)
	        .def("storedBlock", &storedBlock)
	        .def("ids", &ids)
	        .def("volumeFraction", &volumeFraction)
	        .def("particleVelocity", &particleVelocity)
	        .def("fluidVelocity", &fluidVelocity)
	        .def("setFlowModel", &FluidModel::setFlowModel)
	        .def("setPressureSolver", &setPressureSolver)
	        .def("setInflowMask", &setInflowMask)
	        .def("solveReport", &solveReport)
	        .def("levelResiduals", &levelResiduals, (bp::arg("reducer") = bp::object()))
	        .def("setGhostBins", &setGhostBins)
	        .def("haloValues", &FluidModel::haloValues)
	        .def("particlesOffOwnBlock", &FluidModel::particlesOffOwnBlock)
	        .def("ownedCells", &ownedCells)
	        .def("gridShape", &gridShape)
	        .def("gridOrigin", &gridOrigin)
	        .def("cellSize", &cellSize)
	        .def("memberCount", &memberCount)
	        .def("clippedCells", &clippedCells)
	        .def("unsolvedCells", &unsolvedCells)
	        .def("unsolvedLevels", &unsolvedLevels)
	        .def("maxDiameter", &maxDiameter)
	        .def("needsOrientation", &FluidModel::needsOrientation);
}

} // namespace sfe::py
