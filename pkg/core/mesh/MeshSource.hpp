// Mesh source term (doc/model.md section 3): the fraction sigma_c of each cell that a moving facet
// mesh occupies, and the mesh velocity W_c along d there. The geometry is CGAL's, kept behind
// this interface (MeshSource.cpp is the only file that includes CGAL).
//   closed (watertight) mesh: sigma_c = interior volume inside the cell / V_c, estimated on an
//     s x s x s grid of sub-cell centres in the cells the surface cuts (Side_of_triangle_mesh);
//     cells the surface does not cut are wholly inside or outside (one test at the centre).
//     Exact when every mesh face lies on sub-cell faces (a box aligned with the cells); otherwise
//     the error of a cut cell is bounded by the sub-cells the surface crosses.
//   open surface: sigma_c = min(1, area of the facet parts inside the cell, projected on the
//     plane normal to d, / A): the fluid the surface sweeps at that level per unit speed.
//   container: a closed mesh with more than half of the whole grid's cell centres inside it holds
//     the fluid (a tank around the region); it is measured as an open surface, its interior is fluid.
//   W_c: the mean facet velocity along d of the facet parts in the cell, weighted by their area in a
//     closed (solid) mesh and by their projected area in a surface that sweeps (open or container),
//     so that sigma_c W_c is the flux the cell's facets sweep; inside a closed mesh, in cells with no
//     facet, the area-weighted mean over the whole mesh.
#pragma once

#include "flow/FluidField.hpp"
#include "Vocabulary.hpp"

#include <vector>

namespace sfe {

struct SourceMesh {
	std::vector<Eigen::Vector3d> vertices; // a triangle soup: 3 consecutive vertices per triangle
	std::vector<double> velocity;          // velocity along d of each triangle [m/s]
	std::size_t triangleCount() const { return velocity.size(); }
};

// What a closed mesh's interior is. automatic: a container when more than half of the whole grid's
// cell centres are inside it, a solid otherwise; solid: the interior is solid whatever its size;
// container: the mesh sweeps like an open surface whatever its shape. An open mesh always sweeps.
enum class MeshRole { automatic, solid, container };
inline constexpr Vocabulary<MeshRole, 3> meshRoles {"meshRole", {{{"auto", MeshRole::automatic}, {"solid", MeshRole::solid}, {"container", MeshRole::container}}}};

struct MeshSourceReport {
	bool measured {false}; // false until a field update measured the mesh: the rest then says nothing of it
	bool closed {false};         // of the mesh itself, whether or not it meets the grid
	bool container {false};      // a closed mesh measured as a container (it sweeps; its interior is fluid)
	bool outsideGrid {false};    // no facet part in a cell of the grid and no cell centre inside the mesh
	double volume {0};           // enclosed volume of a closed mesh [m^3]
	double area {0};             // total facet area [m^2]
	std::int64_t sampledCells {0};
	// Triangles left out, as indices of SourceMesh: a non-finite vertex or velocity; or degenerate,
	// an edge or a height below 1e-8 of the diagonal of the mesh's finite vertices (coincident or
	// collinear vertices, or a triangle too small to tell apart from round-off at the mesh's extent).
	std::vector<std::size_t> nonFiniteTriangles, degenerateTriangles;
};

// The geometric part, which depends on the mesh's position only: it is kept while the mesh and
// the grid stand still, and the velocities are applied to it at every field update.
struct MeshGeometry {
	struct Piece {
		std::int64_t cell;
		std::size_t triangle;
		double area, projected; // projected: on the plane normal to d
		bool outerFace;         // the triangle lies in the grid's lower or upper face
	};
	MeshSourceReport report;
	std::vector<double> fraction;             // sigma_c
	std::vector<Piece> pieces;                // facet area of each triangle in each cell
	std::vector<std::int64_t> interiorCells;  // covered by a closed mesh, but with no facet in them
	std::vector<double> triangleArea;
	// sigma_c is swept projected area (an open surface or a container), not interior volume.
	bool sweeps() const { return !report.closed || report.container; }
};

// samplesPerAxis >= 1. gridCells: the cell count of the whole grid, when `grid` is a block of it
// that holds every cell the mesh meets or encloses (0: grid.cellCount()); the container rule counts
// against it.
MeshGeometry measureMesh(const GridGeometry& grid, const SourceMesh& mesh, int samplesPerAxis, MeshRole role = MeshRole::automatic,
                         std::int64_t gridCells = 0);
// Fills field.meshFraction and field.meshVelocity (W_c) from the geometry and mesh.velocity.
void applyMeshVelocity(const MeshGeometry& geometry, const SourceMesh& mesh, FluidField& field);

} // namespace sfe
