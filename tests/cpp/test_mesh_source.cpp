// The mesh measurement on meshes it cannot wholly use: degenerate, tiny and non-finite triangles
// are left out and reported by index; what remains is measured as if they were not there.
#include "mesh/MeshSource.hpp"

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

// The container rule (doc/model.md section 3): a closed mesh with more than half of the grid's cell
// centres inside it holds the fluid, and sweeps as an open surface does.
namespace {

// Triangles 2 and 3 of addBox are the upper face (z = hi): the lid.
void moveLid(SourceMesh& mesh, double velocity)
{
	for (double& w : mesh.velocity) w = 0;
	mesh.velocity[2] = mesh.velocity[3] = velocity;
}

double fractionSum(const sfe::MeshGeometry& m)
{
	double sum = 0;
	for (double f : m.fraction) sum += f;
	return sum;
}

} // namespace

TEST(MeshSource, ABoxAroundTheGridIsAContainerWhoseLidSweepsItsLevel)
{
	// x from mid-column 0 to beyond the grid, the lid mid-level 15: 9 x 10 x 16 of 2000 centres inside
	SourceMesh mesh;
	addBox(mesh, V(0.05, -0.05, -0.05), V(1.05, 1.05, 1.55));
	moveLid(mesh, -0.2);
	const sfe::GridGeometry grid = unitGrid();
	const sfe::MeshGeometry m = sfe::measureMesh(grid, mesh, 4);
	EXPECT_TRUE(m.report.closed);
	EXPECT_TRUE(m.report.container);
	EXPECT_FALSE(m.report.outsideGrid);
	EXPECT_NEAR(m.report.volume, 1.0 * 1.1 * 1.6, 1e-12);
	EXPECT_EQ(m.report.sampledCells, 0);
	EXPECT_TRUE(m.interiorCells.empty());
	sfe::FluidField field;
	field.resize(grid);
	sfe::applyMeshVelocity(m, mesh, field);
	for (int i = 0; i < 10; ++i)
		for (int j = 0; j < 10; ++j)
			for (int k = 0; k < 20; ++k) {
				const std::int64_t c = grid.index(i, j, k);
				const double swept = k != 15 ? 0.0 : i == 0 ? 0.5 : 1.0; // the lid covers half of column 0
				ASSERT_NEAR(m.fraction[c], swept, 1e-12) << i << ' ' << j << ' ' << k;
				// the wall at x = 0.05 shares column 0 with the lid but sweeps nothing: W is the lid's
				if (k == 15) ASSERT_NEAR(field.meshVelocity[c], -0.2, 1e-12) << i << ' ' << j;
			}
	EXPECT_NEAR(fractionSum(m), 95, 1e-9);
}

TEST(MeshSource, AContainersWallInTheGridsLowerFaceSweepsNothing)
{
	SourceMesh mesh;
	addBox(mesh, V(-0.05, -0.05, 0.0), V(1.05, 1.05, 1.55));
	const sfe::MeshGeometry m = sfe::measureMesh(unitGrid(), mesh, 4);
	EXPECT_TRUE(m.report.container);
	EXPECT_NEAR(fractionSum(m), 100, 1e-9); // the lid's level alone
}

TEST(MeshSource, MeshRoleSolidKeepsTheInteriorOfABoxAroundTheGrid)
{
	SourceMesh mesh;
	addBox(mesh, V(-0.05, -0.05, -0.05), V(1.05, 1.05, 1.55));
	const sfe::MeshGeometry m = sfe::measureMesh(unitGrid(), mesh, 4, sfe::MeshRole::solid);
	EXPECT_TRUE(m.report.closed);
	EXPECT_FALSE(m.report.container);
	// levels 0..14 wholly inside, the lid's level half: the grid's part of the box, 1 x 1 x 1.55 m^3
	EXPECT_NEAR(fractionSum(m) * 1e-3, 1.55, 1e-12);
	EXPECT_NEAR(m.fraction[unitGrid().index(5, 5, 3)], 1.0, 0);
}

TEST(MeshSource, TheContainerRuleCountsTheWholeGridsCells)
{
	// the box holds every centre of a 10 x 10 x 5 block, a quarter of a 2000-cell grid
	SourceMesh mesh;
	addBox(mesh, V(-0.05, -0.05, -0.05), V(1.05, 1.05, 0.55));
	sfe::GridGeometry block = unitGrid();
	block.shape = {{10, 10, 5}};
	EXPECT_TRUE(sfe::measureMesh(block, mesh, 4).report.container);
	const sfe::MeshGeometry m = sfe::measureMesh(block, mesh, 4, sfe::MeshRole::automatic, 2000);
	EXPECT_FALSE(m.report.container);
	EXPECT_NEAR(fractionSum(m), 500, 1e-9);
	// and a small closed mesh forced to be a container sweeps by its projected area
	SourceMesh small;
	addBox(small, V(0.3, 0.3, 0.55), V(0.7, 0.7, 0.95));
	const sfe::MeshGeometry forced = sfe::measureMesh(unitGrid(), small, 4, sfe::MeshRole::container);
	EXPECT_TRUE(forced.report.container);
	EXPECT_NEAR(fractionSum(forced), 2 * 16, 1e-9); // its lower and upper faces, 4 x 4 cells each, mid-level
}

TEST(MeshSource, AClosedCylinderOutsideTheGridIsReportedClosedAndOutside)
{
	// a 10-segment closed cylinder (40 triangles, as yade.geom.facetCylinder makes), axis along x
	SourceMesh mesh;
	const int segments = 10;
	const double r = 0.05, x0 = 1.2, x1 = 1.4; // beyond the grid's x = 1
	const V centre(0, 0.5, 0.5);
	for (int s = 0; s < segments; ++s) {
		const double a = 2 * M_PI * s / segments, b = 2 * M_PI * (s + 1) / segments;
		const V p(0, r * std::cos(a), r * std::sin(a)), q(0, r * std::cos(b), r * std::sin(b));
		const V lo0 = centre + V(x0, 0, 0), hi0 = centre + V(x1, 0, 0);
		addTriangle(mesh, lo0 + p, lo0 + q, hi0 + q);
		addTriangle(mesh, lo0 + p, hi0 + q, hi0 + p);
		addTriangle(mesh, lo0, lo0 + q, lo0 + p);
		addTriangle(mesh, hi0, hi0 + p, hi0 + q);
	}
	const double prism = segments / 2.0 * r * r * std::sin(2 * M_PI / segments) * (x1 - x0);
	for (auto role : {sfe::MeshRole::automatic, sfe::MeshRole::solid, sfe::MeshRole::container}) {
		const sfe::MeshGeometry m = sfe::measureMesh(unitGrid(), mesh, 4, role);
		EXPECT_TRUE(m.report.closed);
		EXPECT_TRUE(m.report.outsideGrid);
		EXPECT_FALSE(m.report.container && role != sfe::MeshRole::container);
		EXPECT_NEAR(m.report.volume, prism, 1e-12);
		EXPECT_GT(m.report.area, 0);
		EXPECT_EQ(fractionSum(m), 0);
	}
	// moved half into the grid: inside, and measured
	for (auto& v : mesh.vertices) v[0] -= 0.3;
	const sfe::MeshGeometry in = sfe::measureMesh(unitGrid(), mesh, 4);
	EXPECT_FALSE(in.report.outsideGrid);
	EXPECT_GT(fractionSum(in), 0);
}
