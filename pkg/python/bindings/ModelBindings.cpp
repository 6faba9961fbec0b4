// The bindings of FluidModel: its settings (taken whole), the group, the grid and the output fields. Argument and
// array checks here, physics in pkg/core.
#include "Bindings.hpp"
#include "NumpyArrays.hpp"
#include "SettingsBindings.hpp"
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
	// Triangle soup: vertices (3n x 3), velocity along d (n).
	void setSourceMesh(FluidModel& m, const np::ndarray& vertices, const np::ndarray& velocity)
	{
		const std::size_t n = velocity.shape(0);
		const double* x = checkedData<double>(vertices, 3 * n, 3, "vertices");
		const double* w = checkedData<double>(velocity, n, 0, "velocity");
		SourceMesh mesh;
		mesh.velocity.assign(w, w + n);
		for (std::size_t i = 0; i < 3 * n; ++i) mesh.vertices.emplace_back(x[3 * i], x[3 * i + 1], x[3 * i + 2]);
		m.sourceMesh = std::move(mesh);
	}
	void clearSourceMesh(FluidModel& m) { m.sourceMesh.reset(); }
	// The region's part of each cell, of the grid's shape; None: every cell wholly inside.
	void setRegionFraction(FluidModel& m, const bp::object& regionFraction)
	{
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
		return fluidVelocityComponents(m.flowModel()) == 3 ? toNumpy(whole.fluidVelocityVector, shape) : toNumpy(whole.fluidVelocity, shape);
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
	void setBuoyancyPerVolume(FluidModel& m, const bp::object& v) { m.setBuoyancyPerVolume(toVector3(v)); }
	void setMembers(FluidModel& m, const np::ndarray& ids, const np::ndarray& radius, const np::ndarray& mass)
	{
		const std::size_t n = ids.shape(0);
		const int* id = checkedData<int>(ids, n, 0, "ids");
		const double* r = checkedData<double>(radius, n, 0, "radius");
		const double* w = checkedData<double>(mass, n, 0, "mass");
		m.setMembers(std::vector<int>(id, id + n), std::vector<double>(r, r + n), std::vector<double>(w, w + n));
	}
	void setDragGravity(FluidModel& m, const bp::object& g) { m.setDragGravity(toVector3(g)); }
	bool implicitDrag(const FluidModel& m) { return m.dragSettings().implicit; }
	void applySettings(FluidModel& m, const bp::dict& values) { m.apply(settingsFrom(values)); }
	bp::dict buildGrid(FluidModel& m, double groupDiameter)
	{
		const GridSizing s = m.buildGrid(groupDiameter);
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
	// Per cell of the lowest level, in levelCell order; None: the whole lower face.
	void setInflowMask(FluidModel& m, const bp::object& mask)
	{
		if (mask.is_none()) {
			m.setInflowMask({});
			return;
		}
		const np::ndarray a = bp::extract<np::ndarray>(mask);
		const std::size_t n = a.shape(0);
		const double* v = checkedData<double>(a, n, 0, "inflowMask");
		m.setInflowMask(std::vector<double>(v, v + n));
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
		d["preconditioner"] = solved && !r.preconditioner.empty() ? bp::object(r.preconditioner) : bp::object();
		return d;
	}
	np::ndarray effectiveVolume(const FluidModel& m) { return wholeField(m, &FluidField::effectiveVolume); }
	np::ndarray pressureGradient(const FluidModel& m)
	{
		return toNumpy(m.pressureGradient(), {Py_intptr_t(m.pressureGradient().size())});
	}
	np::ndarray ownedCells(const FluidModel& m) { return toNumpy(m.ownedCells(), fieldShape(m)); }
	np::ndarray levelResiduals(FluidModel& m, const bp::object& reducerObject)
	{
		fieldShape(m);
		const auto reducer = reducerOf(reducerObject);
		const ReducerScope distributed(m, reducer ? &*reducer : nullptr);
		const auto r = m.levelResiduals();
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
	// {law: what it is for}, in registry order.
	bp::dict dragLawDescriptionDict()
	{
		bp::dict d;
		for (const auto& [name, description] : dragLawDescriptions()) d[name] = description;
		return d;
	}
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
	// {model: {description, solvesSystem, parameters, unbalancedLevels, unbalancedMeansBlocked}}, as each declares it.
	bp::dict flowModelTraitsDict()
	{
		bp::dict d;
		for (const FlowModelTraits& t : flowModelTraits()) {
			bp::dict one;
			one["description"] = t.description;
			one["solvesSystem"] = t.solvesSystem;
			one["parameters"] = listOf(t.parameters);
			one["unbalancedLevels"] = t.unbalancedLevels;
			one["unbalancedMeansBlocked"] = t.unbalancedMeansBlocked;
			d[t.name] = one;
		}
		return d;
	}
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
	bp::def("dragLawDescriptions", &dragLawDescriptionDict, "{dragLaw: what it is for}: each registered law's description.");
	bp::def("voidFractionLawNames", &voidFractionLawList, "Names of the drag laws that read the void fraction.");
	bp::def("flowModelNames", &flowModelList, "Names of the registered flow models.");
	bp::def("flowModelTraits", &flowModelTraitsDict, "{model: {...}}: what each flow model declares of itself (FlowModel.hpp).");
	bp::def("vocabularies", &vocabularies, "{setting: [words]}: the words each setting the core names by words takes, in order.");
	bp::def("zastawnyShapes", &zastawnyShapeList, "{name: (a0, ..., a8)}: the published Zastawny coefficient sets.");
	bp::class_<FluidModel, boost::noncopyable>("FluidModel", "Core of the simplified fluid model (no YADE inside).")
	        .def("apply", &applySettings, (bp::arg("values")),
	             "Takes the settings whole from {keyword: value} (the engine's values, with the region's lower, upper, the axis and "
	             "maxCells), checked whole: nothing changes when a value is refused.")
	        .def("setRegionOffset", &setRegionOffset)
	        .def("setPeriodicity", &setPeriodicity, (bp::arg("axes"), bp::arg("period")),
	             "The scene's periodic cell, taken at the next buildGrid: axes, 3 bools; period, its 3 lengths [m] (> 0 where periodic).")
	        .def("periodicAxes", &periodicAxes, "The built grid's periodic axes, 3 bools: where the region spans the periodic cell.")
	        .def("outsideRegion", &FluidModel::outsideRegion,
	             "Group particles present and finite but outside the region at the last locate (after the finer test of a non-box region).")
	        .def("setSourceMesh", &setSourceMesh)
	        .def("clearSourceMesh", &clearSourceMesh)
	        .def("setRegionFraction", &setRegionFraction)
	        .def("meshReport", &meshReport)
	        .def("meshFraction", &meshFraction)
	        .def("meshVelocity", &meshVelocity)
	        .def("outputFields", &outputFields)
	        .def("setPressureGradientGravity", &setPressureGradientGravity)
	        .def("effectiveVolume", &effectiveVolume)
	        .def("pressureGradient", &pressureGradient)
	        .def("setBuoyancyPerVolume", &setBuoyancyPerVolume)
	        .def("setMembers", &setMembers, (bp::arg("ids"), bp::arg("radius"), bp::arg("mass")))
	        .def("buildGrid", &buildGrid, (bp::arg("groupDiameter") = 0.0),
	             "Sizes the grid; groupDiameter: the group's largest diameter over the ranks of a distributed run (0: this group's).")
	        .add_property("hasGrid", &FluidModel::hasGrid)
	        .def("setDragGravity", &setDragGravity)
	        .def("implicitDrag", &implicitDrag)
	        .def("forces", &forces)
	        .def("drags", &drags)
	        .def("storedBlock", &storedBlock)
	        .def("ids", &ids)
	        .def("volumeFraction", &volumeFraction)
	        .def("particleVelocity", &particleVelocity)
	        .def("fluidVelocity", &fluidVelocity)
	        .def("setInflowMask", &setInflowMask)
	        .def("solveReport", &solveReport)
	        .def("levelResiduals", &levelResiduals, (bp::arg("reducer") = bp::object()))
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
