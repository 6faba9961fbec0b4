#include "PetscSystemSolver.hpp"
#include "CellHierarchy.hpp"
#include "ReusedPreconditioner.hpp"

#include <petscksp.h>

#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

namespace sfe {

namespace {
	// PETSc's own words for the error being returned (its first report, where it arose), for check().
	thread_local std::string petscMessage;

	PetscErrorCode keepMessage(MPI_Comm, int, const char*, const char*, PetscErrorCode code, PetscErrorType type, const char* message, void*)
	{
		if (type == PETSC_ERROR_INITIAL) petscMessage = message ? message : "";
		return code;
	}

	void check(PetscErrorCode code, const char* what)
	{
		if (!code) return;
		std::string text = std::string("pressureSolver: PETSc's ") + what + " failed (PETSc error " + std::to_string(int(code));
		if (!petscMessage.empty()) text += ": " + petscMessage;
		petscMessage.clear();
		// The options are the user's: PETSC_OPTIONS, read with the prefix.
		if (std::string(what) == "KSPSetFromOptions") text += "; check PETSC_OPTIONS, whose options here take the prefix -sfe_pressure_";
		throw std::runtime_error(text + ")");
	}

	// The options in PETSC_OPTIONS meant for the pressure solve (its prefix, or a KSP, PC or Mat
	// option without it) that no part of it read once its KSP was set up and had solved: a misspelt
	// name or a missing prefix would otherwise be ignored in silence. Throws naming them.
	void refuseUnreadOptions()
	{
		PetscInt count = 0;
		char **names = nullptr, **values = nullptr;
		check(PetscOptionsLeftGet(nullptr, &count, &names, &values), "PetscOptionsLeftGet");
		std::string unread, unprefixed;
		for (PetscInt i = 0; i < count; ++i) {
			std::string name = names[i] ? names[i] : "";
			if (!name.empty() && name[0] == '-') name.erase(0, 1);
			const bool ours = name.rfind("sfe_pressure_", 0) == 0;
			const bool withoutPrefix = !ours && (name.rfind("ksp_", 0) == 0 || name.rfind("pc_", 0) == 0 || name.rfind("mg_", 0) == 0 || name.rfind("mat_", 0) == 0);
			if (!ours && !withoutPrefix) continue;
			if (withoutPrefix && unprefixed.empty()) unprefixed = name;
			unread += (unread.empty() ? "-" : ", -") + name;
		}
		check(PetscOptionsLeftRestore(nullptr, &count, &names, &values), "PetscOptionsLeftRestore");
		if (unread.empty()) return;
		throw std::invalid_argument("pressureSolver: PETSC_OPTIONS holds " + unread + ", which the pressure solve did not read: "
		                            + (!unprefixed.empty() ? "its options take the prefix -sfe_pressure_ (-sfe_pressure_" + unprefixed + ", not -" + unprefixed + ")"
		                                                   : "a name misspelt, or an option of another solver or preconditioner than this one")
		                            + "; -sfe_pressure_ksp_view in PETSC_OPTIONS prints what the solve used");
	}

	// The tolerance and the iteration limit are the engine's, set at every solve (KSPSetTolerances
	// after KSPSetFromOptions): PETSc reads these options and then holds the engine's.
	void refuseToleranceOptions()
	{
		for (const char* name : {"-ksp_rtol", "-ksp_atol", "-ksp_max_it"}) {
			PetscBool given = PETSC_FALSE;
			check(PetscOptionsHasName(nullptr, "sfe_pressure_", name, &given), "PetscOptionsHasName");
			if (given)
				throw std::invalid_argument(std::string("pressureSolver: PETSC_OPTIONS cannot set -sfe_pressure_") + (name + 1)
				                            + ": the engine sets the solve's relative tolerance (1e-10) and its "
				                              "iteration limit at every solve");
		}
	}

	void startPetsc()
	{
		PetscBool started = PETSC_FALSE;
		check(PetscInitialized(&started), "PetscInitialized");
		if (started) return;
		check(PetscOptionsSetValue(nullptr, "-no_signal_handler", nullptr), "PetscOptionsSetValue");
		check(PetscInitializeNoArguments(), "PetscInitialize");
		// Errors come back as codes, which check() turns into exceptions with PETSc's message, not as
		// PETSc's own reports on the terminal.
		check(PetscPushErrorHandler(keepMessage, nullptr), "PetscPushErrorHandler");
	}
}

struct PetscSystemSolver::State {
	Mat K {nullptr};
	Vec b {nullptr}, x {nullptr};
	KSP ksp {nullptr};
	std::vector<PetscInt> rowStart, columns; // K's pattern (the whole symmetric matrix, CSR)
	PetscPreconditioner preconditioner {PetscPreconditioner::gamg};
	std::vector<std::array<int, 3>> placesOfRows; // the geometric hierarchy's unknowns (empty: none built)
	PetscInt geometricLevels {0};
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
		placesOfRows.clear();
	}
	~State() { release(); }
};

PetscSystemSolver::PetscSystemSolver() : state(std::make_unique<State>()) { }
PetscSystemSolver::~PetscSystemSolver() = default;

namespace {
	// The largest grid of the geometric hierarchy solved directly: the LU factor of a Galerkin
	// operator (27 neighbours a cell) of a few hundred unknowns costs less than another level, while
	// one of 1 331 made a cold solve of 1e4 cells three times slower.
	constexpr std::int64_t coarsestGeometricUnknowns = 300;

	Mat petscMatrix(const Eigen::SparseMatrix<double, Eigen::RowMajor, int>& m)
	{
		std::vector<PetscInt> rowStart(m.outerIndexPtr(), m.outerIndexPtr() + m.rows() + 1), columns(m.innerIndexPtr(), m.innerIndexPtr() + m.nonZeros());
		Mat M = nullptr;
		check(MatCreate(PETSC_COMM_SELF, &M), "MatCreate");
		check(MatSetSizes(M, PetscInt(m.rows()), PetscInt(m.cols()), PetscInt(m.rows()), PetscInt(m.cols())), "MatSetSizes");
		check(MatSetType(M, MATSEQAIJ), "MatSetType");
		check(MatSeqAIJSetPreallocationCSR(M, rowStart.data(), columns.data(), m.valuePtr()), "MatSeqAIJSetPreallocationCSR");
		return M;
	}

	// PETSC_OPTIONS may change the smoothers and the cycle, not the levels: PCMG would then coarsen a
	// grid it does not have (PETSc's DMCoarsen on no DM stops the process).
	void checkLevelsKept(PC pc, PetscInt built)
	{
		PCType type = nullptr;
		check(PCGetType(pc, &type), "PCGetType");
		if (std::string(type) != PCMG) return; // another preconditioner chosen by -sfe_pressure_pc_type
		PetscInt levels = 0;
		check(PCMGGetLevels(pc, &levels), "PCMGGetLevels");
		if (levels != built)
			throw std::invalid_argument("pressureSolver='GMG': PETSC_OPTIONS cannot set its levels (-sfe_pressure_pc_mg_levels " + std::to_string(levels)
			                            + "): the grid gives " + std::to_string(built));
	}

	// PCMG on the hierarchy of `places`: Galerkin coarse operators, V-cycles with one symmetric
	// Gauss-Seidel sweep (Richardson on SOR's symmetric sweep) before and after each correction,
	// PETSc's direct solve (LU) on the coarsest grid. PETSC_OPTIONS can change the smoothers and the
	// cycle after (KSPSetFromOptions), not the levels (checkLevelsKept).
	PetscInt setGeometricMultigrid(PC pc, const UnknownCells& places)
	{
		const CellHierarchy h = buildCellHierarchy(places.shape, places.periodic, places.cells, coarsestGeometricUnknowns);
		const PetscInt levels = PetscInt(h.prolongation.size()) + 1;
		check(PCSetType(pc, PCMG), "PCSetType");
		check(PCMGSetLevels(pc, levels, nullptr), "PCMGSetLevels");
		check(PCMGSetType(pc, PC_MG_MULTIPLICATIVE), "PCMGSetType");
		check(PCMGSetCycleType(pc, PC_MG_CYCLE_V), "PCMGSetCycleType");
		check(PCMGSetGalerkin(pc, PC_MG_GALERKIN_BOTH), "PCMGSetGalerkin");
		// The coarsest grid (the only one when the system is that small) is solved directly.
		KSP coarse = nullptr;
		PC direct = nullptr;
		check(PCMGGetCoarseSolve(pc, &coarse), "PCMGGetCoarseSolve");
		check(KSPSetType(coarse, KSPPREONLY), "KSPSetType");
		check(KSPGetPC(coarse, &direct), "KSPGetPC");
		check(PCSetType(direct, PCLU), "PCSetType");
		// PETSc's level 0 is the coarsest; the hierarchy's level 0 is the finest.
		for (PetscInt l = 1; l < levels; ++l) {
			Mat P = petscMatrix(h.prolongation[std::size_t(levels - 1 - l)]);
			check(PCMGSetInterpolation(pc, l, P), "PCMGSetInterpolation");
			check(MatDestroy(&P), "MatDestroy"); // PCMG holds its own reference
			KSP smoother = nullptr;
			PC sweep = nullptr;
			check(PCMGGetSmoother(pc, l, &smoother), "PCMGGetSmoother");
			check(KSPSetType(smoother, KSPRICHARDSON), "KSPSetType");
			check(KSPSetTolerances(smoother, PETSC_DEFAULT, PETSC_DEFAULT, PETSC_DEFAULT, 1), "KSPSetTolerances");
			check(KSPSetNormType(smoother, KSP_NORM_NONE), "KSPSetNormType");
			check(KSPGetPC(smoother, &sweep), "KSPGetPC");
			check(PCSetType(sweep, PCSOR), "PCSetType");
			check(PCSORSetSymmetric(sweep, SOR_LOCAL_SYMMETRIC_SWEEP), "PCSORSetSymmetric");
		}
		return levels;
	}
}

PetscSolveReport PetscSystemSolver::solve(const Eigen::SparseMatrix<double>& lowerK, const Eigen::VectorXd& bIn, Eigen::VectorXd& xInOut,
                                          double tolerance, PetscPreconditioner preconditioner, const UnknownCells* places)
{
	if (preconditioner == PetscPreconditioner::geometric && (!places || places->cells.size() != std::size_t(lowerK.rows())))
		throw std::invalid_argument("PetscSystemSolver: the geometric preconditioner needs the cell of every unknown");
	startPetsc();
	State& s = *state;
	try {
		return solveWith(s, lowerK, bIn, xInOut, tolerance, preconditioner, places);
	} catch (...) {
		// A refused option or a failed call may leave the KSP half set up (a PCMG without its levels,
		// which PETSc would later coarsen on no grid): the next solve starts from nothing.
		s.release();
		throw;
	}
}

PetscSolveReport PetscSystemSolver::solveWith(State& s, const Eigen::SparseMatrix<double>& lowerK, const Eigen::VectorXd& bIn,
                                              Eigen::VectorXd& xInOut, double tolerance, PetscPreconditioner preconditioner,
                                              const UnknownCells* places)
{
	// Another preconditioner gets a KSP of its own: PETSc's PC keeps options of the type it had.
	if (s.ksp && preconditioner != s.preconditioner) s.release();
	Eigen::SparseMatrix<double, Eigen::RowMajor, PetscInt> full = lowerK.selfadjointView<Eigen::Lower>();
	full.makeCompressed();
	const PetscInt n = PetscInt(full.rows()), nonZeros = PetscInt(full.nonZeros());
	const PetscInt* outer = full.outerIndexPtr();
	const PetscInt* inner = full.innerIndexPtr();
	// The geometric hierarchy is that of the unknowns' cells: other cells make another pattern.
	const bool samePattern = s.K && PetscInt(s.rowStart.size()) == n + 1 && std::equal(outer, outer + n + 1, s.rowStart.begin())
	                         && PetscInt(s.columns.size()) == nonZeros && std::equal(inner, inner + nonZeros, s.columns.begin())
	                         && (preconditioner != PetscPreconditioner::geometric || s.placesOfRows == places->cells);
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
	const bool optionsJustRead = !samePattern; // KSPSetFromOptions below, and PCSetUp at the solve
	if (!samePattern) { // a new KSP (another preconditioner releases the last: samePattern is then false)
		PC pc = nullptr;
		check(KSPGetPC(s.ksp, &pc), "KSPGetPC");
		if (preconditioner == PetscPreconditioner::hypre) {
			check(PCSetType(pc, PCHYPRE), "PCSetType");
			check(PCHYPRESetType(pc, "boomeramg"), "PCHYPRESetType");
		} else if (preconditioner == PetscPreconditioner::geometric) {
			s.geometricLevels = setGeometricMultigrid(pc, *places);
			s.placesOfRows = places->cells;
		} else
			check(PCSetType(pc, PCGAMG), "PCSetType");
		check(KSPSetFromOptions(s.ksp), "KSPSetFromOptions");
		if (preconditioner == PetscPreconditioner::geometric) checkLevelsKept(pc, s.geometricLevels);
		refuseToleranceOptions();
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
	if (optionsJustRead) refuseUnreadOptions();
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
	PC pc = nullptr;
	PCType type = nullptr;
	check(KSPGetPC(s.ksp, &pc), "KSPGetPC");
	check(PCGetType(pc, &type), "PCGetType");
	report.preconditioner = type ? type : "";
	report.rebuilt = s.rebuildNext;
	// The kept preconditioner has aged once the iterations grew by a quarter: rebuilt at the next solve.
	if (s.rebuildNext)
		s.iterationsAfterBuild = report.iterations, s.rebuildNext = false;
	else if (preconditionerHasAged(report.iterations, s.iterationsAfterBuild))
		s.rebuildNext = true;
	return report;
}

} // namespace sfe
