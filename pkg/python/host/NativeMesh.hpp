// The source mesh as the native field updates build it. The full step hands over the mesh's facets
// (body ids and their yade.wrapper.Facet shapes) once; each native field update then reads every
// facet's local vertices through YADE's memory (YadeAbi::FacetLayout) and its state through
// getStateValuesFromIds, and sets the model's mesh as the Python path (scene.py,
// updateSourceMesh) does: a world vertex is pos + ori * local, a triangle's velocity along the
// direction is that of its centroid, vel + angVel x (centroid - pos). A facet that is gone, has
// another shape or other local vertices than when handed over, or an erased facet back in the
// scene, leaves the update to Python.
#pragma once

#include "YadeBridge.hpp"

#include <array>
#include <vector>

namespace sfe::py {

class NativeMesh {
public:
	// With the GIL. ids: the facets' body ids, in the mesh's order; shapes: each body's shape;
	// absent: the ids sourceMesh names whose bodies were erased, which must stay so; axis: the
	// direction's index (the model's settings give meshSamples). "" when handed over, else why not (then
	// nothing is). Each facet's local vertices, read through the layout, must be exactly those
	// Python reads of it.
	std::string hand(const YadeNativeBridge& bridge, const boost::python::list& ids, const boost::python::list& shapes, const boost::python::list& absent,
	                 int axis);
	// With the GIL: no mesh, and the shapes let go.
	void clear();
	bool active() const { return abi != nullptr; }
	// Without the GIL: the mesh of the current state into the model; false, with the model's mesh
	// unchanged, when a facet changed since hand().
	bool update(const YadeScene& scene, FluidModel& model) const;

private:
	const YadeAbi* abi {nullptr};
	FacetLayout layout;
	std::vector<boost::python::object> kept; // keeps each facet's shape alive
	std::vector<int> ids, absent;
	std::vector<const void*> shapes;
	std::vector<std::array<double, 9>> local; // each facet's vertices when handed over
	int axis {0};
};

} // namespace sfe::py
