// The three-dimensional flow model (doc/model.md, "The pressure model"): one potential phi per cell
// of the grid, the interstitial fluid velocity u = -(1/R) grad phi, and per open cell the balance of
// the mixture's flux over its six faces,
//   sum_f A_f [ eps_f u_f.n_f + s_f.n_f ] = 0,    s = lambda vbar + sigma W (the particles' and mesh's flux),
// on cell-centred finite volumes:
//   - an interior face conducts the fluid with the harmonic mean of the two cells' eps/R, and carries
//     the mean of the two cells' carried flux: s, and for a cell whose fluid moves with its particles
//     (a closed one) s + eps vbar; a face of such a cell conducts no fluid, and between it and a
//     solved cell the face moves with it, carrying its flux alone;
//   - the region's faces are walls, except the two normal to the flow direction d: the lower takes
//     the inflow U (superficial, times inflowMask), the upper is open (phi = 0 on the face).
//     A periodic lateral axis of the grid has no walls: its two end faces are one interior face
//     between the last and the first cell. The flow direction itself must not be periodic.
// The system is symmetric positive definite on the open cells connected to the upper face through
// open cells; the others (closed, cut off from it, or with no fluid) move with cells.particleVelocity.
//
// The cell velocity comes from the face fluxes: along each axis, the mean of the mixture's flux
// through the cell's two faces, less the cell's own s, over eps. Where the fields vary only along d
// this is the level model's u = (U - s.d) / eps, exactly.
#pragma once

#include "grid/GridGeometry.hpp"
#include "Vocabulary.hpp"

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace sfe {

// The inputs of a solve, per cell of the grid in GridGeometry::index order.
struct PressureCells {
	std::vector<double> fluidFraction;         // eps_c
	std::vector<double> resistance;            // R_c = 1 + lambda_c * resistanceRatio (>= 1)
	std::vector<std::uint8_t> closed;          // 1: no fluid conductance (lambda_c >= volumeFractionThreshold)
	std::vector<Eigen::Vector3d> particleVelocity; // vbar_c [m/s]: the fluid's velocity where it is not solved (FluidField::contentVelocity off closed cells)
	std::vector<Eigen::Vector3d> sourceFlux;   // s_c = lambda_c vbar_c + sigma_c W_c e_d [m/s]
	std::vector<double> inflowMask;            // per cell of the lowest level, in levelCell order, in [0, 1]; empty: 1
};

// How the linear system is solved: Eigen's conjugate gradient with an incomplete Cholesky factor
// (no library beyond Eigen; its iterations grow with the grid), or PETSc's with multigrid
// (PetscSystemSolver), algebraic (PETSc's smoothed aggregation or hypre's BoomerAMG) or geometric
// (PETSc's PCMG on the grid's cells halved), whose iterations hardly grow. All reach the same
// tolerance, so the fields agree to it. automatic: the factor below multigridFromUnknowns
// unknowns, where multigrid's setup costs more than it saves, and geometric multigrid from there
// (in the engine, whose field changes from step to step, its solves took a sixth to a twentieth of
// the factor's iterations and less time from 2 000 unknowns, and less time than smoothed
// aggregation's, whose hierarchy costs more to build and more to apply).
enum class PressureLinearSolver { automatic, incompleteCholesky, gamg, boomerAMG, geometric };
inline constexpr Vocabulary<PressureLinearSolver, 5> pressureSolvers {
        "pressureSolver",
        {{{"auto", PressureLinearSolver::automatic}, {"IC", PressureLinearSolver::incompleteCholesky}, {"GAMG", PressureLinearSolver::gamg},
          {"BoomerAMG", PressureLinearSolver::boomerAMG}, {"GMG", PressureLinearSolver::geometric}}}};
constexpr std::int64_t multigridFromUnknowns = 2000;

struct PressureSolveReport {
	int iterations {0};
	double relativeResidual {0};  // of the linear system, |b - K phi| / |b|
	bool converged {true};
	std::int64_t unknowns {0};      // open cells connected to the upper face
	std::int64_t isolatedCells {0}; // open cells cut off from it, moving with their particles
	PressureLinearSolver method {PressureLinearSolver::incompleteCholesky}; // the one that solved it
	std::string preconditioner; // 'IC', or PETSc's name of the one it used ('mg', 'gamg', 'hypre'); empty: no solve
};

// The outward flux of the mixture through each face of each cell, per unit area [m/s]: six per
// cell, in the order -x, +x, -y, +y, -z, +z, from the potential phi (of every cell; unused where
// a cell is closed or isolated). A wall face carries 0; the lower face of d carries -U m.
std::vector<double> faceFluxes(const GridGeometry& grid, double inflowVelocity, const PressureCells& cells, const std::vector<double>& phi,
                               const std::vector<std::uint8_t>& solved);

class PressureFlowSolver {
public:
	PressureLinearSolver method {PressureLinearSolver::automatic};

	PressureFlowSolver();
	~PressureFlowSolver();
	// A copy keeps the last solutions (its warm start) but builds its own factor at its first solve.
	PressureFlowSolver(const PressureFlowSolver& other);
	PressureFlowSolver& operator=(const PressureFlowSolver& other);

	// Solves for phi, warm-started from the last two solves on a grid of the same shape, to a relative
	// residual of `tolerance` (by `method`: the incomplete Cholesky factor is in the grid's own
	// order, faster to build and to apply there than a reordered one; the factor or the multigrid
	// hierarchy is kept from solve to solve while it serves), and
	// writes the fluid velocity of every cell: vbar where the fluid moves with the particles.
	PressureSolveReport solve(const GridGeometry& grid, double inflowVelocity, const PressureCells& cells, std::vector<Eigen::Vector3d>& fluidVelocity,
	                          double tolerance = 1e-10);
	const std::vector<double>& potential() const { return phi; }
	// 1 for the cells whose phi the last solve found (open and connected to the upper face).
	const std::vector<std::uint8_t>& solvedCells() const { return solved; }

private:
	std::vector<double> phi, phiBefore; // the last solution and the one before it (empty: none yet)
	std::vector<std::uint8_t> solved;
	std::array<int, 3> shapeOfPhi {{0, 0, 0}};
	// The matrix, the conjugate gradient and its incomplete Cholesky factor (or PETSc's solver),
	// kept between solves; the factor serves solves of the same unknowns and is rebuilt when they
	// change or when the iterations have grown by a quarter since the last rebuild.
	struct KeptSolve;
	std::unique_ptr<KeptSolve> kept;
};

} // namespace sfe
