#include "NativeMesh.hpp"

#include <Eigen/Geometry>

#include <cstring>

namespace sfe::py {

namespace bp = boost::python;

std::string NativeMesh::hand(const YadeNativeBridge& bridge, const bp::list& idList, const bp::list& shapeList, const bp::list& absentList, int meshAxis)
{
	clear();
	const long n = bp::len(idList);
	if (n == 0 || bp::len(shapeList) != n) return "no facet";
	std::vector<std::pair<int, bp::object>> facets;
	for (long k = 0; k < n; ++k) facets.emplace_back(bp::extract<int>(idList[k]), bp::object(shapeList[k]));
	FacetReading& r = bridge.facets;
	if (!r.tried) {
		r.layout = bridge.abi.learnFacetLayout(facets, r.note);
		r.tried = true;
	}
	if (!r.layout.valid()) return r.note;
	const YadeScene scene = bridge.abi.currentScene();
	std::vector<const void*> objects;
	std::vector<std::array<double, 9>> vertices;
	for (const auto& [id, shape] : facets) {
		std::string why;
		const void* object = bridge.abi.facetObject(shape, why);
		if (!object) return why;
		std::array<double, 9> v;
		if (!bridge.abi.facetVertices(r.layout, scene, id, object, v.data())) return "facet " + std::to_string(id) + " could not be read";
		const bp::object python = shape.attr("vertices");
		std::array<double, 9> expected;
		for (int k = 0; k < 9; ++k) expected[k] = bp::extract<double>(python[k / 3][k % 3]);
		if (bp::len(python) != 3 || std::memcmp(expected.data(), v.data(), sizeof v) != 0) {
			r.layout = FacetLayout(); // dropped for good: the learned layout does not hold on the scene's facets
			r.note = "the facet layout read other vertices than Python on facet " + std::to_string(id);
			return r.note;
		}
		objects.push_back(object);
		vertices.push_back(v);
	}
	abi = &bridge.abi;
	layout = r.layout;
	for (auto& f : facets) {
		ids.push_back(f.first);
		kept.push_back(f.second);
	}
	for (long k = 0; k < bp::len(absentList); ++k) absent.push_back(bp::extract<int>(absentList[k]));
	shapes = std::move(objects);
	local = std::move(vertices);
	axis = meshAxis;
	return "";
}

void NativeMesh::clear()
{
	abi = nullptr;
	kept.clear();
	ids.clear();
	absent.clear();
	shapes.clear();
	local.clear();
}

bool NativeMesh::update(const YadeScene& scene, FluidModel& model) const
{
	for (int id : absent)
		if (abi->bodyExists(id, scene)) return false;
	std::array<double, 9> v;
	for (std::size_t k = 0; k < ids.size(); ++k)
		if (!abi->facetVertices(layout, scene, ids[k], shapes[k], v.data()) || std::memcmp(v.data(), local[k].data(), sizeof v) != 0) return false;
	const std::vector<double> state = abi->stateOf(ids); // pos, vel, angVel, ori (x, y, z, w)
	SourceMesh mesh;
	mesh.vertices.reserve(3 * ids.size());
	mesh.velocity.reserve(ids.size());
	for (std::size_t k = 0; k < ids.size(); ++k) {
		const double* s = &state[13 * k];
		const Eigen::Vector3d pos(s[0], s[1], s[2]), vel(s[3], s[4], s[5]), angVel(s[6], s[7], s[8]);
		const Eigen::Quaterniond ori(s[12], s[9], s[10], s[11]);
		Eigen::Vector3d world[3];
		for (int c = 0; c < 3; ++c) world[c] = pos + ori * Eigen::Vector3d(local[k][3 * c], local[k][3 * c + 1], local[k][3 * c + 2]);
		const Eigen::Vector3d centroid = (world[0] + world[1] + world[2]) / 3;
		mesh.velocity.push_back((vel + angVel.cross(centroid - pos))[axis]);
		for (const auto& w : world) mesh.vertices.push_back(w);
	}
	model.sourceMesh = std::move(mesh);
	return true;
}

} // namespace sfe::py
