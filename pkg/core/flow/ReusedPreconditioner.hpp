// A preconditioner for Eigen's iterative solvers that keeps its factor from one solve to the next
// until asked to rebuild it. Any symmetric positive-definite factor is a valid preconditioner of a
// later matrix of the same pattern: the solve still reaches its tolerance, at most in a few more
// iterations, and the factorisation is skipped. The owner decides when the factor is too old.
#pragma once

#include <Eigen/Core>

namespace sfe {

// The owners' rule: a kept preconditioner has aged once a solve takes a quarter more iterations
// (and 8 more) than the first solve after it was built.
inline bool preconditionerHasAged(int iterations, int iterationsAfterBuild) { return 4 * iterations > 5 * iterationsAfterBuild + 8; }

template <class Factor> class ReusedPreconditioner {
public:
	// The next compute() rebuilds the factor from its matrix.
	void rebuildNext() { rebuild = true; }
	bool rebuiltLast() const { return rebuilt; }

	// Eigen's preconditioner interface.
	template <class Matrix> ReusedPreconditioner& analyzePattern(const Matrix&) { return *this; }
	template <class Matrix> ReusedPreconditioner& factorize(const Matrix& A) { return compute(A); }
	template <class Matrix> ReusedPreconditioner& compute(const Matrix& A)
	{
		rebuilt = rebuild;
		if (rebuild) factor.compute(A), rebuild = false;
		return *this;
	}
	template <class Rhs> auto solve(const Eigen::MatrixBase<Rhs>& b) const { return factor.solve(b); } // an expression: no temporary
	Eigen::ComputationInfo info() const { return factor.info(); }

private:
	Factor factor;
	bool rebuild {true}, rebuilt {false};
};

} // namespace sfe
