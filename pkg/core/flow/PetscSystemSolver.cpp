#include "PetscSystemSolver.hpp"
#include "ReusedPreconditioner.hpp"

#include <petscksp.h>

#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

namespace sfe {

namespace {
	void check(PetscErrorCode code, const char* what)
	{
		if (code) throw std::runtime_error(std::string("pressureSolver: PETSc's ") + what + " failed (PETSc error " + std::to_string(int(code)) + ")");
	}

	void startPetsc()
	{
		PetscBool started = PETSC_FALSE;
		check(PetscInitialized(&started), "PetscInitialized");
		if (started) return;
		check(PetscOptionsSetValue(nullptr, "-no_signal_handler", nullptr), "PetscOptionsSetValue");
		check(PetscInitializeNoArguments(), "PetscInitialize");
		// Errors come back as codes, which check() turns into exceptions, not as PETSc's own reports.
		check(PetscPushErrorHandler(PetscReturnErrorHandler, nullptr), "PetscPushErrorHandler");
	}
}

struct PetscSystemSolver::State {
	Mat K {nullptr};
	Vec b {nullptr}, x {nullptr};
	KSP ksp {nullptr};
	std::vector<PetscInt> rowStart, columns; // K's pattern (the whole symmetric matrix, CSR)
	PetscPreconditioner preconditioner {PetscPreconditioner::gamg};
	int iterationsAfterBuild {0};
	bool rebuildNext {true};

	void release()
	{
		if (ksp) KSPDestroy(&ksp);
		if (K) MatDestroy(&K);
		if (b) VecDestroy(&b);
		if (x) VecDestroy(&x);
		rowStart.clear();
		columns.clear();
	}
	~State() { release(); }
};

PetscSystemSolver::PetscSystemSolver() : state(std::make_unique<State>()) { }
PetscSystemSolver::~PetscSystemSolver() = default;

PetscSolveReport PetscSystemSolver::solve(const Eigen::SparseMatrix<double>& lowerK, const Eigen::VectorXd& bIn, Eigen::VectorXd& xInOut,
                                          double tolerance, PetscPreconditioner preconditioner)
{
	startPetsc();
	State& s = *state;
	Eigen::SparseMatrix<double, Eigen::RowMajor, PetscInt> full = lowerK.selfadjointView<Eigen::Lower>();
	full.makeCompressed();
	const PetscInt n = PetscInt(full.rows()), nonZeros = PetscInt(full.nonZeros());
	const PetscInt* outer = full.outerIndexPtr();
	const PetscInt* inner = full.innerIndexPtr();
	const bool samePattern = s.K && PetscInt(s.rowStart.size()) == n + 1 && std::equal(outer, outer + n + 1, s.rowStart.begin())
	                         && PetscInt(s.columns.size()) == nonZeros && std::equal(inner, inner + nonZeros, s.columns.begin());
	PetscSolveReport report;
	if (samePattern) {
		PetscScalar* values = nullptr;
		check(MatSeqAIJGetArray(s.K, &values), "MatSeqAIJGetArray");
		std::copy(full.valuePtr(), full.valuePtr() + nonZeros, values);
		check(MatSeqAIJRestoreArray(s.K, &values), "MatSeqAIJRestoreArray"); // marks K as changed
	} else {
		s.release();
		s.rowStart.assign(outer, outer + n + 1);
		s.columns.assign(inner, inner + nonZeros);
		check(MatCreate(PETSC_COMM_SELF, &s.K), "MatCreate");
		check(MatSetSizes(s.K, n, n, n, n), "MatSetSizes");
		check(MatSetType(s.K, MATSEQAIJ), "MatSetType");
		check(MatSeqAIJSetPreallocationCSR(s.K, s.rowStart.data(), s.columns.data(), full.valuePtr()), "MatSeqAIJSetPreallocationCSR");
		check(MatSetOption(s.K, MAT_SYMMETRIC, PETSC_TRUE), "MatSetOption");
		check(MatSetOption(s.K, MAT_SPD, PETSC_TRUE), "MatSetOption");
		check(VecCreateSeq(PETSC_COMM_SELF, n, &s.b), "VecCreateSeq");
		check(VecDuplicate(s.b, &s.x), "VecDuplicate");
		check(KSPCreate(PETSC_COMM_SELF, &s.ksp), "KSPCreate");
		check(KSPSetOptionsPrefix(s.ksp, "sfe_pressure_"), "KSPSetOptionsPrefix");
		check(KSPSetType(s.ksp, KSPCG), "KSPSetType");
		// The true residual, as the incomplete Cholesky solve measures it.
		check(KSPSetNormType(s.ksp, KSP_NORM_UNPRECONDITIONED), "KSPSetNormType");
		check(KSPSetInitialGuessNonzero(s.ksp, PETSC_TRUE), "KSPSetInitialGuessNonzero");
		s.rebuildNext = true;
	}
	if (preconditioner != s.preconditioner || !samePattern) {
		PC pc = nullptr;
		check(KSPGetPC(s.ksp, &pc), "KSPGetPC");
		if (preconditioner == PetscPreconditioner::hypre) {
			check(PCSetType(pc, PCHYPRE), "PCSetType");
			check(PCHYPRESetType(pc, "boomeramg"), "PCHYPRESetType");
		} else
			check(PCSetType(pc, PCGAMG), "PCSetType");
		check(KSPSetFromOptions(s.ksp), "KSPSetFromOptions");
		s.preconditioner = preconditioner;
		s.rebuildNext = true;
	}
	check(KSPSetOperators(s.ksp, s.K, s.K), "KSPSetOperators");
	check(KSPSetReusePreconditioner(s.ksp, s.rebuildNext ? PETSC_FALSE : PETSC_TRUE), "KSPSetReusePreconditioner");
	check(KSPSetTolerances(s.ksp, tolerance, 0.0, PETSC_DEFAULT, std::max<PetscInt>(1000, 10 * n)), "KSPSetTolerances");
	PetscScalar* v = nullptr;
	check(VecGetArray(s.b, &v), "VecGetArray");
	std::copy(bIn.data(), bIn.data() + n, v);
	check(VecRestoreArray(s.b, &v), "VecRestoreArray");
	check(VecGetArray(s.x, &v), "VecGetArray");
	std::copy(xInOut.data(), xInOut.data() + n, v);
	check(VecRestoreArray(s.x, &v), "VecRestoreArray");
	check(KSPSolve(s.ksp, s.b, s.x), "KSPSolve");
	PetscInt iterations = 0;
	KSPConvergedReason reason = KSP_CONVERGED_ITERATING;
	check(KSPGetIterationNumber(s.ksp, &iterations), "KSPGetIterationNumber");
	check(KSPGetConvergedReason(s.ksp, &reason), "KSPGetConvergedReason");
	const PetscScalar* solution = nullptr;
	check(VecGetArrayRead(s.x, &solution), "VecGetArrayRead");
	std::copy(solution, solution + n, xInOut.data());
	check(VecRestoreArrayRead(s.x, &solution), "VecRestoreArrayRead");
	report.iterations = int(iterations);
	report.converged = reason > 0;
	report.rebuilt = s.rebuildNext;
	// The kept preconditioner has aged once the iterations grew by a quarter: rebuilt at the next solve.
	if (s.rebuildNext)
		s.iterationsAfterBuild = report.iterations, s.rebuildNext = false;
	else if (preconditionerHasAged(report.iterations, s.iterationsAfterBuild))
		s.rebuildNext = true;
	return report;
}

} // namespace sfe
