#include "MeshSource.hpp"

#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Side_of_triangle_mesh.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/intersections.h>
#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <stdexcept>

namespace sfe {

namespace {
	using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
	// Clipping a triangle to a cell builds new points; with cell faces through triangle vertices or
	// edges (a plate on cell boundaries) inexact constructions drop whole pieces, so exact ones are used.
	using ExactKernel = CGAL::Exact_predicates_exact_constructions_kernel;
	using Point = Kernel::Point_3;
	using Mesh = CGAL::Surface_mesh<Point>;
	using Tree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, CGAL::AABB_face_graph_triangle_primitive<Mesh>>>;
	namespace PMP = CGAL::Polygon_mesh_processing;

	Point toPoint(const Eigen::Vector3d& v) { return Point(v[0], v[1], v[2]); }

	// Facet bodies carry their own copies of shared vertices, equal only to round-off: merge them
	// on a grid of tolerance 1e-9 of the mesh size so that a closed mesh is recognised. A triangle
	// the merge could collapse is left out, and none of its points enters the soup: an isolated
	// point would make the surface's volume components undefined.
	struct Soup {
		std::vector<Point> points;
		std::vector<std::array<std::size_t, 3>> triangles;
		std::vector<std::size_t> sourceTriangle; // which input triangle each soup triangle is
	};
	constexpr double mergeTolerance = 1e-9, smallestSize = 10 * mergeTolerance; // of the mesh's diagonal

	bool finiteTriangle(const SourceMesh& mesh, std::size_t t)
	{
		return std::isfinite(mesh.velocity[t]) && mesh.vertices[3 * t].allFinite() && mesh.vertices[3 * t + 1].allFinite()
		        && mesh.vertices[3 * t + 2].allFinite();
	}

	// Its shortest edge and its height on the longest one are both above `size`.
	bool measurable(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c, double size)
	{
		const double ab = (b - a).norm(), bc = (c - b).norm(), ca = (a - c).norm();
		const double longest = std::max({ab, bc, ca});
		return std::min({ab, bc, ca}) > size && (b - a).cross(c - a).norm() / longest > size;
	}

	Soup mergeVertices(const SourceMesh& mesh, MeshSourceReport& report)
	{
		Eigen::AlignedBox3d box;
		for (std::size_t t = 0; t < mesh.triangleCount(); ++t)
			if (finiteTriangle(mesh, t))
				for (int k = 0; k < 3; ++k) box.extend(mesh.vertices[3 * t + k]);
		const double diagonal = box.isEmpty() ? 0.0 : box.diagonal().norm();
		const double tolerance = mergeTolerance * std::max(diagonal, 1e-300);
		std::map<std::array<long long, 3>, std::size_t> index;
		Soup soup;
		for (std::size_t t = 0; t < mesh.triangleCount(); ++t) {
			if (!finiteTriangle(mesh, t)) {
				report.nonFiniteTriangles.push_back(t);
				continue;
			}
			const Eigen::Vector3d* v = &mesh.vertices[3 * t];
			std::array<std::array<long long, 3>, 3> keys;
			for (int k = 0; k < 3; ++k)
				for (int a = 0; a < 3; ++a) keys[k][a] = std::llround(v[k][a] / tolerance);
			if (!measurable(v[0], v[1], v[2], smallestSize * diagonal) || keys[0] == keys[1] || keys[1] == keys[2] || keys[0] == keys[2]) {
				report.degenerateTriangles.push_back(t);
				continue;
			}
			std::array<std::size_t, 3> tri;
			for (int k = 0; k < 3; ++k) {
				auto [it, added] = index.emplace(keys[k], soup.points.size());
				if (added) soup.points.push_back(toPoint(v[k]));
				tri[k] = it->second;
			}
			soup.triangles.push_back(tri);
			soup.sourceTriangle.push_back(t);
		}
		return soup;
	}

	CGAL::Iso_cuboid_3<Kernel> cellBox(const GridGeometry& g, int i, int j, int k)
	{
		const Eigen::Vector3d lo = g.origin + g.cellSize.cwiseProduct(Eigen::Vector3d(i, j, k));
		return CGAL::Iso_cuboid_3<Kernel>(toPoint(lo), toPoint(lo + g.cellSize));
	}

	ExactKernel::Point_3 toExact(const Point& p) { return ExactKernel::Point_3(p.x(), p.y(), p.z()); }
	Eigen::Vector3d toVector(const ExactKernel::Point_3& p) { return Eigen::Vector3d(CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z())); }

	// Area of the part of a triangle inside a box, and that area projected along `axis`.
	std::pair<double, double> clippedArea(const Kernel::Triangle_3& triangle, const CGAL::Iso_cuboid_3<Kernel>& box, int axis)
	{
		const ExactKernel::Triangle_3 exactTriangle(toExact(triangle.vertex(0)), toExact(triangle.vertex(1)), toExact(triangle.vertex(2)));
		const CGAL::Iso_cuboid_3<ExactKernel> exactBox(toExact(box.min()), toExact(box.max()));
		const auto result = CGAL::intersection(exactTriangle, exactBox);
		if (!result) return {0, 0};
		std::vector<Eigen::Vector3d> polygon;
		if (const auto* tri = boost::get<ExactKernel::Triangle_3>(&*result))
			for (int k = 0; k < 3; ++k) polygon.push_back(toVector(tri->vertex(k)));
		else if (const auto* points = boost::get<std::vector<ExactKernel::Point_3>>(&*result))
			for (const auto& p : *points) polygon.push_back(toVector(p));
		if (polygon.size() < 3) return {0, 0};
		Eigen::Vector3d twiceArea = Eigen::Vector3d::Zero(); // the polygon is convex and planar
		for (std::size_t n = 1; n + 1 < polygon.size(); ++n) twiceArea += (polygon[n] - polygon[0]).cross(polygon[n + 1] - polygon[0]);
		return {0.5 * twiceArea.norm(), 0.5 * std::abs(twiceArea[axis])};
	}

	// Range of cells overlapping [lo, hi], clamped to the grid; false if none.
	bool cellRange(const GridGeometry& g, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, std::array<int, 3>& first, std::array<int, 3>& last)
	{
		for (int a = 0; a < 3; ++a) {
			first[a] = std::max(0, int(std::floor((lo[a] - g.origin[a]) / g.cellSize[a])));
			last[a] = std::min(g.shape[a] - 1, int(std::floor((hi[a] - g.origin[a]) / g.cellSize[a])));
			if (first[a] > last[a]) return false;
		}
		return true;
	}
}

MeshGeometry measureMesh(const GridGeometry& grid, const SourceMesh& mesh, int samplesPerAxis, MeshRole role, std::int64_t gridCells)
{
	if (samplesPerAxis < 1) throw std::invalid_argument("meshSamples: must be >= 1");
	const auto nCells = std::size_t(grid.cellCount());
	if (gridCells <= 0) gridCells = grid.cellCount();
	MeshGeometry result;
	result.report.measured = true;
	result.fraction.assign(nCells, 0.0);
	result.triangleArea.assign(mesh.triangleCount(), 0.0);
	const Soup soup = mergeVertices(mesh, result.report);
	result.report.outsideGrid = true; // until a facet part or an enclosed cell centre is found
	if (soup.triangles.empty()) return result;

	// A container's wall in the grid's lower or upper face (normal to d) has the fluid on one side
	// only: it sweeps none of the cells it touches, and leaves them their fluid.
	const int axis = grid.axis;
	const double lowerFace = grid.origin[axis], upperFace = grid.origin[axis] + grid.shape[axis] * grid.cellSize[axis];
	const double faceTolerance = 1e-9 * grid.cellSize[axis];
	const auto inOuterFace = [&](const Kernel::Triangle_3& t) {
		for (const double face : {lowerFace, upperFace}) {
			bool all = true;
			for (int v = 0; v < 3; ++v) all = all && std::abs(t.vertex(v)[axis] - face) <= faceTolerance;
			if (all) return true;
		}
		return false;
	};
	std::vector<double> projectedInside(nCells, 0.0); // the projected area less the grid's outer faces'
	std::vector<std::uint8_t> hasFacet(nCells, 0);
	for (std::size_t n = 0; n < soup.triangles.size(); ++n) {
		const auto& tri = soup.triangles[n];
		const Kernel::Triangle_3 triangle(soup.points[tri[0]], soup.points[tri[1]], soup.points[tri[2]]);
		const std::size_t source = soup.sourceTriangle[n];
		result.triangleArea[source] = std::sqrt(triangle.squared_area());
		result.report.area += result.triangleArea[source];
		const auto bbox = triangle.bbox();
		std::array<int, 3> first, last;
		if (!cellRange(grid, Eigen::Vector3d(bbox.xmin(), bbox.ymin(), bbox.zmin()), Eigen::Vector3d(bbox.xmax(), bbox.ymax(), bbox.zmax()), first, last))
			continue;
		const bool outerFace = inOuterFace(triangle);
		for (int i = first[0]; i <= last[0]; ++i)
			for (int j = first[1]; j <= last[1]; ++j)
				for (int k = first[2]; k <= last[2]; ++k) {
					const auto [a, p] = clippedArea(triangle, cellBox(grid, i, j, k), axis);
					if (a <= 0) continue;
					const std::int64_t c = grid.index(i, j, k);
					result.pieces.push_back({c, source, a, p, outerFace});
					if (!outerFace) projectedInside[c] += p;
					hasFacet[c] = 1;
				}
	}
	if (!result.pieces.empty()) result.report.outsideGrid = false;

	std::vector<Point> points = soup.points;
	std::vector<std::array<std::size_t, 3>> triangles = soup.triangles;
	Mesh surface;
	const bool oriented = PMP::orient_polygon_soup(points, triangles);
	if (oriented) PMP::polygon_soup_to_polygon_mesh(points, triangles, surface);
	result.report.closed = oriented && !surface.is_empty() && CGAL::is_closed(surface);

	const double A = grid.cellArea();
	if (!result.report.closed) { // open surface: the projected area it sweeps; as a container's walls, a
		// part in the grid's lower or upper face (a floor, a ceiling) sweeps none of its level
		for (auto& piece : result.pieces)
			if (piece.outerFace) piece.projected = 0;
		for (std::size_t c = 0; c < nCells; ++c) result.fraction[c] = std::min(1.0, projectedInside[c] / A);
		return result;
	}
	PMP::orient_to_bound_a_volume(surface);
	result.report.volume = PMP::volume(surface);
	Tree tree(faces(surface).first, faces(surface).second, surface);
	tree.accelerate_distance_queries();
	const CGAL::Side_of_triangle_mesh<Mesh, Kernel> inside(tree);
	const auto centreInside = [&](int i, int j, int k) {
		const Eigen::Vector3d lo = grid.origin + grid.cellSize.cwiseProduct(Eigen::Vector3d(i, j, k));
		return inside(toPoint(lo + 0.5 * grid.cellSize)) == CGAL::ON_BOUNDED_SIDE;
	};
	const auto box = PMP::bbox(surface);
	std::array<int, 3> first, last;
	const bool meetsGrid = cellRange(grid, Eigen::Vector3d(box.xmin(), box.ymin(), box.zmin()), Eigen::Vector3d(box.xmax(), box.ymax(), box.zmax()), first, last);
	// The role. Cell centres inside the mesh are within its bounding box, so when the box holds at
	// most half of the grid's cells the mesh is a solid with no test; otherwise the centres are
	// tested until the count is decided either way.
	bool container = role == MeshRole::container;
	if (role == MeshRole::automatic && meetsGrid) {
		std::int64_t candidates = 1;
		for (int a = 0; a < 3; ++a) candidates *= last[a] - first[a] + 1;
		std::int64_t in = 0, out = 0;
		for (int i = first[0]; i <= last[0] && 2 * in <= gridCells && 2 * (candidates - out) > gridCells; ++i)
			for (int j = first[1]; j <= last[1]; ++j)
				for (int k = first[2]; k <= last[2]; ++k) ++(centreInside(i, j, k) ? in : out);
		container = 2 * in > gridCells;
	}
	if (container) { // the fluid is inside: the mesh sweeps as an open surface does
		result.report.container = true;
		for (auto& piece : result.pieces)
			if (piece.outerFace) piece.projected = 0;
		for (std::size_t c = 0; c < nCells; ++c) result.fraction[c] = std::min(1.0, projectedInside[c] / A);
		// No facet part in the grid: the grid is wholly inside the mesh or wholly outside it.
		if (result.report.outsideGrid && meetsGrid) result.report.outsideGrid = !centreInside(first[0], first[1], first[2]);
		return result;
	}
	if (!meetsGrid) return result;
	const int s = samplesPerAxis;
	for (int i = first[0]; i <= last[0]; ++i)
		for (int j = first[1]; j <= last[1]; ++j)
			for (int k = first[2]; k <= last[2]; ++k) {
				const std::int64_t c = grid.index(i, j, k);
				const Eigen::Vector3d lo = grid.origin + grid.cellSize.cwiseProduct(Eigen::Vector3d(i, j, k));
				double fraction;
				if (!tree.do_intersect(cellBox(grid, i, j, k))) {
					fraction = inside(toPoint(lo + 0.5 * grid.cellSize)) == CGAL::ON_BOUNDED_SIDE ? 1.0 : 0.0;
				} else {
					++result.report.sampledCells;
					int count = 0;
					for (int a = 0; a < s; ++a)
						for (int b = 0; b < s; ++b)
							for (int d = 0; d < s; ++d) {
								const Eigen::Vector3d x = lo + grid.cellSize.cwiseProduct(Eigen::Vector3d(a + 0.5, b + 0.5, d + 0.5) / s);
								count += inside(toPoint(x)) == CGAL::ON_BOUNDED_SIDE;
							}
					fraction = double(count) / (s * s * s);
				}
				result.fraction[c] = fraction;
				if (fraction > 0) result.report.outsideGrid = false;
				if (fraction > 0 && !hasFacet[c]) result.interiorCells.push_back(c);
			}
	return result;
}

void applyMeshVelocity(const MeshGeometry& geometry, const SourceMesh& mesh, FluidField& field)
{
	const std::size_t nCells = geometry.fraction.size();
	field.meshFraction = geometry.fraction;
	field.meshVelocity.assign(nCells, 0.0);
	// A sweeping surface weighs its pieces by projected area, the measure sigma_c counts; a cell whose
	// pieces all lie along d (sigma_c = 0) takes their area-weighted mean, which carries no flux.
	const bool sweeps = geometry.sweeps();
	std::vector<double> area(nCells, 0.0), weight(nCells, 0.0), weighted(nCells, 0.0);
	for (const auto& piece : geometry.pieces) {
		area[piece.cell] += piece.area;
		field.meshVelocity[piece.cell] += piece.area * mesh.velocity[piece.triangle];
		if (!sweeps) continue;
		weight[piece.cell] += piece.projected;
		weighted[piece.cell] += piece.projected * mesh.velocity[piece.triangle];
	}
	for (std::size_t c = 0; c < nCells; ++c)
		if (weight[c] > 0)
			field.meshVelocity[c] = weighted[c] / weight[c];
		else if (area[c] > 0)
			field.meshVelocity[c] /= area[c];
	double totalArea = 0, totalAreaVelocity = 0;
	for (std::size_t t = 0; t < mesh.triangleCount(); ++t) {
		if (geometry.triangleArea[t] == 0) continue; // left out (its velocity may be NaN)
		totalArea += geometry.triangleArea[t];
		totalAreaVelocity += geometry.triangleArea[t] * mesh.velocity[t];
	}
	const double meanVelocity = totalArea > 0 ? totalAreaVelocity / totalArea : 0.0;
	for (std::int64_t c : geometry.interiorCells) field.meshVelocity[c] = meanVelocity;
}

} // namespace sfe
