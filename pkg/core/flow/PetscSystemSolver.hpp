// The pressure model's linear system solved with PETSc (Debian's libpetsc-real): the conjugate
// gradient (KSPCG) preconditioned by algebraic multigrid, PETSc's own smoothed aggregation (PCGAMG)
// or hypre's BoomerAMG (PCHYPRE). Multigrid makes the iterations nearly independent of the grid's
// size, where an incomplete Cholesky factor needs more of them the finer the grid.
//
// How PETSc starts: on the first solve that asks for it, once per process, with PETSc's signal
// handlers off (YADE keeps its own) and every object on PETSC_COMM_SELF. PETSc initialises MPI if
// nothing has (a serial yade: MPI as a singleton); under yade.mpy mpi4py has, and PETSc takes it as
// it is. A scene that never solves with PETSc never starts it.
//
// The matrix is kept between solves: of the same pattern its values are copied in place. The
// preconditioner is kept too, and rebuilt when the pattern changes or when the iterations have
// grown by a quarter since it was built, as the incomplete Cholesky factor is. The options prefix
// "sfe_pressure_" lets PETSC_OPTIONS override any of it (for example -sfe_pressure_ksp_monitor).
#pragma once

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <memory>

namespace sfe {

enum class PetscPreconditioner { gamg, hypre };

struct PetscSolveReport {
	int iterations {0};
	bool converged {false};
	bool rebuilt {false}; // the preconditioner was built for this solve
};

class PetscSystemSolver {
public:
	PetscSystemSolver();
	~PetscSystemSolver();
	PetscSystemSolver(const PetscSystemSolver&) = delete;
	PetscSystemSolver& operator=(const PetscSystemSolver&) = delete;

	// Solves K x = b to |b - K x| <= tolerance |b| (the true residual's norm), K symmetric positive
	// definite given by its lower triangle; x holds the initial guess on entry.
	PetscSolveReport solve(const Eigen::SparseMatrix<double>& lowerK, const Eigen::VectorXd& b, Eigen::VectorXd& x, double tolerance,
	                       PetscPreconditioner preconditioner);

private:
	struct State;
	std::unique_ptr<State> state;
};

} // namespace sfe
