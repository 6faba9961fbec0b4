// The mesh measurement on meshes it cannot wholly use: degenerate, tiny and non-finite triangles
// are left out and reported by index; what remains is measured as if they were not there.
#include "MeshSource.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace {

using sfe::SourceMesh;
using V = Eigen::Vector3d;

// The 12 triangles of the box [lo, hi], outward or not (the measurement orients them).
void addBox(SourceMesh& mesh, const V& lo, const V& hi)
{
	const V c[8] = {{lo[0], lo[1], lo[2]}, {hi[0], lo[1], lo[2]}, {hi[0], hi[1], lo[2]}, {lo[0], hi[1], lo[2]},
	                {lo[0], lo[1], hi[2]}, {hi[0], lo[1], hi[2]}, {hi[0], hi[1], hi[2]}, {lo[0], hi[1], hi[2]}};
	const int faces[6][4] = {{0, 1, 2, 3}, {4, 5, 6, 7}, {0, 1, 5, 4}, {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}};
	for (const auto& f : faces)
		for (const auto& t : {std::array<int, 3> {f[0], f[1], f[2]}, std::array<int, 3> {f[0], f[2], f[3]}}) {
			for (int k : t) mesh.vertices.push_back(c[k]);
			mesh.velocity.push_back(0.1);
		}
}

void addTriangle(SourceMesh& mesh, const V& a, const V& b, const V& c, double velocity = 0.1)
{
	mesh.vertices.insert(mesh.vertices.end(), {a, b, c});
	mesh.velocity.push_back(velocity);
}

sfe::GridGeometry unitGrid()
{
	sfe::GridGeometry g;
	g.cellSize = V::Constant(0.1);
	g.shape = {{10, 10, 20}};
	return g;
}

const V lo(0.3, 0.3, 0.5), hi(0.7, 0.7, 1.0); // on cell faces: the measured volume is exact

void expectTheBoxAlone(const sfe::MeshGeometry& m)
{
	EXPECT_TRUE(m.report.closed);
	EXPECT_NEAR(m.report.volume, 0.08, 1e-12);
	double sigma = 0;
	for (double f : m.fraction) sigma += f;
	EXPECT_NEAR(sigma * 1e-3, 0.08, 1e-12);
}

TEST(MeshSource, ATriangleWithTwoCoincidentVerticesIsLeftOutByIndex)
{
	SourceMesh mesh;
	addBox(mesh, lo, hi);
	const V c(0.5, 0.5, 1.5);
	addTriangle(mesh, c, c, c + V(0.05, 0, 0));
	const sfe::MeshGeometry m = sfe::measureMesh(unitGrid(), mesh, 4);
	expectTheBoxAlone(m);
	EXPECT_EQ(m.report.degenerateTriangles, (std::vector<std::size_t> {12}));
	EXPECT_TRUE(m.report.nonFiniteTriangles.empty());
}

TEST(MeshSource, ATinyTriangleFarAwayIsLeftOutAndTheBoxStaysClosed)
{
	SourceMesh mesh;
	addBox(mesh, lo, hi);
	const V far(1e7, 0.5, 0.5);
	addTriangle(mesh, far, far + V(0.003, 0, 0), far + V(0, 0.003, 0));
	const sfe::MeshGeometry m = sfe::measureMesh(unitGrid(), mesh, 4);
	expectTheBoxAlone(m);
	EXPECT_EQ(m.report.degenerateTriangles, (std::vector<std::size_t> {12}));
}

TEST(MeshSource, ACollinearTriangleIsLeftOut)
{
	SourceMesh mesh;
	addTriangle(mesh, V(0.1, 0.1, 0.1), V(0.2, 0.2, 0.2), V(0.3, 0.3, 0.3));
	addBox(mesh, lo, hi);
	const sfe::MeshGeometry m = sfe::measureMesh(unitGrid(), mesh, 4);
	expectTheBoxAlone(m);
	EXPECT_EQ(m.report.degenerateTriangles, (std::vector<std::size_t> {0}));
}

TEST(MeshSource, NonFiniteTrianglesAreLeftOutAndGiveNoNaN)
{
	const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
	SourceMesh mesh;
	addBox(mesh, lo, hi);
	addTriangle(mesh, V(nan, 0.5, 0.5), V(0.5, 0.6, 0.5), V(0.5, 0.5, 0.6));
	addTriangle(mesh, V(0.2, 0.2, 0.2), V(0.25, 0.2, 0.2), V(0.2, 0.25, inf));
	addTriangle(mesh, V(0.2, 0.2, 0.2), V(0.25, 0.2, 0.2), V(0.2, 0.25, 0.2), nan); // a NaN velocity
	const sfe::GridGeometry grid = unitGrid();
	const sfe::MeshGeometry m = sfe::measureMesh(grid, mesh, 4);
	expectTheBoxAlone(m);
	EXPECT_EQ(m.report.nonFiniteTriangles, (std::vector<std::size_t> {12, 13, 14}));
	sfe::FluidField field;
	field.resize(grid);
	sfe::applyMeshVelocity(m, mesh, field);
	for (double w : field.meshVelocity) ASSERT_TRUE(std::isfinite(w));
	EXPECT_NEAR(field.meshVelocity[grid.index(5, 5, 7)], 0.1, 1e-15); // inside the box: its mean velocity
}

TEST(MeshSource, AMeshOfOnlyUnusableTrianglesMeasuresNothing)
{
	SourceMesh mesh;
	const V c(0.5, 0.5, 0.5);
	addTriangle(mesh, c, c, c);
	addTriangle(mesh, V(std::nan(""), 0, 0), c, c + V(0.1, 0, 0));
	const sfe::MeshGeometry m = sfe::measureMesh(unitGrid(), mesh, 4);
	EXPECT_FALSE(m.report.closed);
	EXPECT_EQ(m.report.area, 0.0);
	EXPECT_EQ(m.report.degenerateTriangles.size() + m.report.nonFiniteTriangles.size(), 2u);
}

} // namespace
