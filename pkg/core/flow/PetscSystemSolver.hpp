// The pressure model's linear system solved with PETSc (Debian's libpetsc-real): the conjugate
// gradient (KSPCG) preconditioned by multigrid, algebraic (PETSc's own smoothed aggregation,
// PCGAMG, or hypre's BoomerAMG, PCHYPRE) or geometric (PCMG on the grid's cells halved, with the
// grids and prolongations of CellHierarchy, Galerkin coarse operators, one symmetric Gauss-Seidel
// sweep before and after each correction, and a direct solve on the coarsest grid). Multigrid makes
// the iterations nearly independent of the grid's size, where an incomplete Cholesky factor needs
// more of them the finer the grid; the geometric hierarchy is built from the cells' places alone,
// so it costs far less to set up than an algebraic one.
//
// How PETSc starts: on the first solve that asks for it, once per process, with PETSc's signal
// handlers off (YADE keeps its own) and every object on PETSC_COMM_SELF. PETSc initialises MPI if
// nothing has (a serial yade: MPI as a singleton); under yade.mpy mpi4py has, and PETSc takes it as
// it is. A scene that never solves with PETSc never starts it.
//
// The matrix is kept between solves: of the same pattern its values are copied in place. The
// preconditioner is kept too, and rebuilt when the pattern changes or when the iterations have
// grown by a quarter since it was built, as the incomplete Cholesky factor is. The options prefix
// "sfe_pressure_" lets PETSC_OPTIONS override PETSc's options (for example -sfe_pressure_ksp_monitor),
// but not the tolerance and the iteration limit, set at every solve, nor the geometric levels.
#pragma once

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <array>
#include <memory>
#include <string>
#include <vector>

namespace sfe {

enum class PetscPreconditioner { gamg, hypre, geometric };

// Where the unknowns sit, for the geometric preconditioner: each row's cell (i, j, k) on a grid of
// `shape` cells, periodic along the axes so marked.
struct UnknownCells {
	std::array<int, 3> shape {{0, 0, 0}};
	std::array<bool, 3> periodic {{false, false, false}};
	std::vector<std::array<int, 3>> cells;
};

struct PetscSolveReport {
	int iterations {0};
	bool converged {false};
	bool rebuilt {false}; // the preconditioner was built for this solve
	std::string preconditioner; // PETSc's name of the one used ('mg', 'gamg', 'hypre'; PETSC_OPTIONS may change it)
};

class PetscSystemSolver {
public:
	PetscSystemSolver();
	~PetscSystemSolver();
	PetscSystemSolver(const PetscSystemSolver&) = delete;
	PetscSystemSolver& operator=(const PetscSystemSolver&) = delete;

	// Solves K x = b to |b - K x| <= tolerance |b| (the true residual's norm), K symmetric positive
	// definite given by its lower triangle; x holds the initial guess on entry. The geometric
	// preconditioner needs the unknowns' cells (the others ignore them).
	PetscSolveReport solve(const Eigen::SparseMatrix<double>& lowerK, const Eigen::VectorXd& b, Eigen::VectorXd& x, double tolerance,
	                       PetscPreconditioner preconditioner, const UnknownCells* places = nullptr);

private:
	struct State;
	std::unique_ptr<State> state;
	static PetscSolveReport solveWith(State& s, const Eigen::SparseMatrix<double>& lowerK, const Eigen::VectorXd& b, Eigen::VectorXd& x,
	                                  double tolerance, PetscPreconditioner preconditioner, const UnknownCells* places);
};

} // namespace sfe
