#include "PressureFlowSolver.hpp"
#include "PetscSystemSolver.hpp"
#include "ReusedPreconditioner.hpp"

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/QR>
#include <Eigen/Sparse>

#include <stdexcept>

namespace sfe {

namespace {
	constexpr int faceCount = 6; // -x, +x, -y, +y, -z, +z

	void checkCells(const GridGeometry& grid, const PressureCells& cells)
	{
		if (grid.periodic[grid.axis])
			throw std::invalid_argument("PressureFlowSolver: the flow direction is periodic, where the solve has no inlet and no outlet");
		const auto n = std::size_t(grid.cellCount());
		if (cells.fluidFraction.size() != n || cells.resistance.size() != n || cells.closed.size() != n || cells.particleVelocity.size() != n
		    || cells.sourceFlux.size() != n)
			throw std::invalid_argument("PressureFlowSolver: every per-cell input needs one value per cell of the grid");
		if (!cells.inflowMask.empty() && cells.inflowMask.size() != std::size_t(grid.cellsPerLevel()))
			throw std::invalid_argument("PressureFlowSolver: inflowMask needs one value per cell of a level");
	}

	std::array<int, 3> indicesOfCell(const GridGeometry& grid, std::int64_t c)
	{
		const std::int64_t k = c % grid.shape[2], ij = c / grid.shape[2];
		return {{int(ij / grid.shape[1]), int(ij % grid.shape[1]), int(k)}};
	}

	// The neighbour across face (axis, side) of the cell at ijk, or -1 on the region's boundary. Along
	// a periodic axis the boundary is no wall: the neighbour is the cell at the other end (the cell
	// itself when the axis has one cell).
	std::int64_t neighbourOf(const GridGeometry& grid, std::array<int, 3> ijk, int axis, int side)
	{
		ijk[axis] = grid.wrapIndex(axis, ijk[axis] + (side ? 1 : -1));
		if (ijk[axis] < 0 || ijk[axis] >= grid.shape[axis]) return -1;
		return grid.index(ijk);
	}

	// The position of a lowest-level cell in levelCell order (the inflow mask's order).
	int positionInLevel(const GridGeometry& grid, const std::array<int, 3>& ijk)
	{
		const int a = (grid.axis + 1) % 3, b = (grid.axis + 2) % 3;
		return ijk[a] * grid.shape[b] + ijk[b];
	}

	bool canConduct(const PressureCells& cells, std::int64_t c) { return !cells.closed[c] && cells.fluidFraction[c] > 0.0; }
	double conductance(const PressureCells& cells, std::int64_t c) { return cells.fluidFraction[c] / cells.resistance[c]; }
	double harmonicMean(double a, double b) { return a + b > 0.0 ? 2.0 * a * b / (a + b) : 0.0; }

	// What the faces of a cell carry besides the conducted fluid: s, and where the fluid moves with
	// the particles (not solved) also eps vbar.
	Eigen::Vector3d carried(const PressureCells& cells, const std::vector<std::uint8_t>& solved, std::int64_t c)
	{
		return solved[c] ? cells.sourceFlux[c] : Eigen::Vector3d(cells.sourceFlux[c] + cells.fluidFraction[c] * cells.particleVelocity[c]);
	}

	// The cells that can conduct and reach the upper face of d through cells that can: a search from
	// the upper level.
	std::vector<std::uint8_t> connectedToOutlet(const GridGeometry& grid, const PressureCells& cells)
	{
		std::vector<std::uint8_t> reached(std::size_t(grid.cellCount()), 0);
		std::vector<std::int64_t> front;
		grid.forEachCellOfLevel(grid.levelCount() - 1, [&](std::int64_t c) {
			if (canConduct(cells, c)) reached[c] = 1, front.push_back(c);
		});
		while (!front.empty()) {
			const std::int64_t c = front.back();
			front.pop_back();
			const auto ijk = indicesOfCell(grid, c);
			for (int a = 0; a < 3; ++a)
				for (int side = 0; side < 2; ++side) {
					const std::int64_t n = neighbourOf(grid, ijk, a, side);
					if (n >= 0 && !reached[n] && canConduct(cells, n)) reached[n] = 1, front.push_back(n);
				}
		}
		return reached;
	}

	// One face of a cell, as both the system and the fluxes read it: the outward flux of the mixture
	// per unit area is conductance * (phi_c - phi_beyond) + fixed, where phi_beyond is the
	// neighbour's potential (beyond >= 0), or 0 at the outlet (beyond < 0).
	struct Face {
		std::int64_t beyond {-1};
		double conductance {0}; // the fluid's, over the distance between the two potentials
		double fixed {0};       // the part that does not depend on phi: carried fluxes, the inflow
	};

	Face faceOf(const GridGeometry& grid, double U, const PressureCells& cells, const std::vector<std::uint8_t>& solved, std::int64_t c,
	            const std::array<int, 3>& ijk, int a, int side)
	{
		const double h = grid.cellSize[a], outward = side ? 1.0 : -1.0;
		const std::int64_t nb = neighbourOf(grid, ijk, a, side);
		Face f;
		if (nb < 0) {
			if (a != grid.axis) return f; // a wall
			if (!side) {
				f.fixed = -U * (cells.inflowMask.empty() ? 1.0 : cells.inflowMask[positionInLevel(grid, ijk)]);
			} else { // the open outlet, phi = 0 on the face, half a cell away
				f.conductance = solved[c] ? conductance(cells, c) / (0.5 * h) : 0.0;
				f.fixed = carried(cells, solved, c)[a];
			}
			return f;
		}
		f.beyond = nb;
		// A face to the cell itself (a periodic axis of one cell) has the same potential on both
		// sides: it conducts nothing, and carries the cell's own flux out on one side, in on the other.
		f.conductance = solved[c] && solved[nb] && nb != c ? harmonicMean(conductance(cells, c), conductance(cells, nb)) / h : 0.0;
		// Between two solved cells, or two unsolved ones, the mean of what they carry. A cell whose
		// fluid moves with its particles (or a mesh that fills it) is rigid to its solved neighbour:
		// the face moves with it and carries its flux, so a plate pushes the whole of its flux on.
		const double mine = carried(cells, solved, c)[a], theirs = carried(cells, solved, nb)[a];
		f.fixed = (solved[c] == solved[nb] ? 0.5 * (mine + theirs) : solved[c] ? theirs : mine) * outward;
		return f;
	}
}

std::vector<double> faceFluxes(const GridGeometry& grid, double U, const PressureCells& cells, const std::vector<double>& phi,
                               const std::vector<std::uint8_t>& solved)
{
	checkCells(grid, cells);
	const std::int64_t n = grid.cellCount();
	std::vector<double> flux(std::size_t(faceCount * n), 0.0);
	for (std::int64_t c = 0; c < n; ++c) {
		const auto ijk = indicesOfCell(grid, c);
		for (int a = 0; a < 3; ++a)
			for (int side = 0; side < 2; ++side) {
				const Face f = faceOf(grid, U, cells, solved, c, ijk, a, side);
				const double across = f.conductance > 0.0 ? f.conductance * (phi[c] - (f.beyond >= 0 ? phi[f.beyond] : 0.0)) : 0.0;
				flux[std::size_t(faceCount * c + 2 * a + side)] = across + f.fixed;
			}
	}
	return flux;
}

struct PressureFlowSolver::KeptSolve {
	using Factor = Eigen::IncompleteCholesky<double, Eigen::Lower, Eigen::NaturalOrdering<int>>;
	Eigen::ConjugateGradient<Eigen::SparseMatrix<double>, Eigen::Lower, ReusedPreconditioner<Factor>> cg;
	std::vector<std::uint8_t> factoredCells; // the solved cells when the factor was built
	int iterationsAfterRebuild {0};
	std::vector<Eigen::Triplet<double>> entries;
	Eigen::SparseMatrix<double> K; // the solver refers to it between compute() and solve
	PetscSystemSolver petsc;
	UnknownCells places;
};

PressureFlowSolver::PressureFlowSolver() : kept(std::make_unique<KeptSolve>()) { }
PressureFlowSolver::~PressureFlowSolver() = default;
PressureFlowSolver::PressureFlowSolver(const PressureFlowSolver& other)
        : method(other.method), phi(other.phi), phiBefore(other.phiBefore), solved(other.solved), shapeOfPhi(other.shapeOfPhi),
          kept(std::make_unique<KeptSolve>())
{
}
PressureFlowSolver& PressureFlowSolver::operator=(const PressureFlowSolver& other)
{
	if (this != &other) *this = PressureFlowSolver(other);
	return *this;
}

PressureSolveReport PressureFlowSolver::solve(const GridGeometry& grid, double U, const PressureCells& cells, std::vector<Eigen::Vector3d>& velocity,
                                              double tolerance)
{
	checkCells(grid, cells);
	const std::int64_t n = grid.cellCount();
	solved = connectedToOutlet(grid, cells);
	std::vector<std::int64_t> unknown(std::size_t(n), -1);
	std::int64_t unknowns = 0, isolated = 0;
	for (std::int64_t c = 0; c < n; ++c) {
		if (solved[c]) unknown[c] = unknowns++;
		else isolated += canConduct(cells, c);
	}
	const bool warm = shapeOfPhi == grid.shape && phi.size() == std::size_t(n);
	if (!warm) phi.assign(std::size_t(n), 0.0), phiBefore.clear();
	shapeOfPhi = grid.shape;

	// K phi = b over the unknowns: K from the conducting faces, b from the carried fluxes and the inflow.
	// K is symmetric, and only its lower triangle is stored: the solve reads it as a self-adjoint
	// view, whose products run on one thread (both triangles would let Eigen fork OpenMP threads for
	// every product, which costs more than it gains at these sizes).
	// The entries and the matrix live with the factor: their memory serves the next solve again.
	std::vector<Eigen::Triplet<double>>& entries = kept->entries;
	entries.clear();
	entries.reserve(std::size_t(4 * unknowns));
	Eigen::VectorXd b = Eigen::VectorXd::Zero(unknowns);
	// The last two solutions on this solve's unknowns (columns), for the warm start.
	Eigen::MatrixXd last(unknowns, phiBefore.empty() ? 1 : 2);
	const PressureLinearSolver chosen = method != PressureLinearSolver::automatic ? method
	                                    : unknowns < multigridFromUnknowns        ? PressureLinearSolver::incompleteCholesky
	                                                                              : PressureLinearSolver::geometric;
	// The geometric multigrid's hierarchy is built from where the unknowns sit.
	const bool geometric = chosen == PressureLinearSolver::geometric;
	UnknownCells& places = kept->places;
	places.shape = grid.shape;
	places.periodic = grid.periodic;
	places.cells.resize(geometric ? std::size_t(unknowns) : 0);
	for (std::int64_t c = 0; c < n; ++c) {
		if (!solved[c]) continue;
		const std::int64_t row = unknown[c];
		last(row, 0) = phi[c];
		if (last.cols() > 1) last(row, 1) = phiBefore[c];
		const auto ijk = indicesOfCell(grid, c);
		if (geometric) places.cells[std::size_t(row)] = ijk;
		double diagonal = 0.0;
		for (int a = 0; a < 3; ++a) {
			const double area = grid.cellVolume() / grid.cellSize[a];
			for (int side = 0; side < 2; ++side) {
				const Face f = faceOf(grid, U, cells, solved, c, ijk, a, side);
				b[row] -= area * f.fixed;
				if (f.conductance <= 0.0) continue;
				diagonal += area * f.conductance;
				if (f.beyond >= 0 && unknown[f.beyond] < row) entries.emplace_back(row, unknown[f.beyond], -area * f.conductance);
			}
		}
		entries.emplace_back(row, row, diagonal);
	}
	PressureSolveReport report;
	report.method = chosen; // also when there is nothing to solve
	report.unknowns = unknowns;
	report.isolatedCells = isolated;
	if (unknowns > 0) {
		Eigen::SparseMatrix<double>& K = kept->K;
		K.resize(unknowns, unknowns);
		K.setFromTriplets(entries.begin(), entries.end());
		// The warm start: of the combinations of the last two solutions, the one nearest this
		// solution in K's energy norm (a Galerkin projection, never farther than the last solution
		// alone). A field that changes steadily between updates, as when the particles accelerate
		// together, is then nearly solved before the first iteration.
		const Eigen::MatrixXd Klast = K.selfadjointView<Eigen::Lower>() * last;
		const Eigen::VectorXd weights = (last.transpose() * Klast).completeOrthogonalDecomposition().solve(last.transpose() * b);
		Eigen::VectorXd x = last * weights;
		if (!(b.norm() > 0.0))
			x.setZero();
		else if (report.method == PressureLinearSolver::incompleteCholesky) {
			auto& cg = kept->cg;
			if (solved != kept->factoredCells) cg.preconditioner().rebuildNext(); // a factor of other unknowns
			cg.setTolerance(tolerance);
			cg.setMaxIterations(int(std::max<std::int64_t>(1000, 10 * unknowns)));
			cg.compute(K);
			if (cg.preconditioner().rebuiltLast()) kept->factoredCells = solved;
			if (cg.info() != Eigen::Success) throw std::runtime_error("PressureFlowSolver: the preconditioner could not be built");
			x = cg.solveWithGuess(b, x);
			report.iterations = int(cg.iterations());
			report.preconditioner = "IC";
			if (cg.preconditioner().rebuiltLast())
				kept->iterationsAfterRebuild = report.iterations;
			else if (preconditionerHasAged(report.iterations, kept->iterationsAfterRebuild))
				cg.preconditioner().rebuildNext(); // the factor has aged: rebuilt at the next solve
		} else {
			const auto preconditioner = report.method == PressureLinearSolver::boomerAMG ? PetscPreconditioner::hypre
			                            : geometric                                      ? PetscPreconditioner::geometric
			                                                                             : PetscPreconditioner::gamg;
			const PetscSolveReport petsc = kept->petsc.solve(K, b, x, tolerance, preconditioner, &places);
			report.iterations = petsc.iterations;
			report.preconditioner = petsc.preconditioner;
		}
		report.relativeResidual = b.norm() > 0.0 ? (b - K.selfadjointView<Eigen::Lower>() * x).norm() / b.norm() : 0.0;
		report.converged = report.relativeResidual <= 10 * tolerance;
		phiBefore = phi;
		for (std::int64_t c = 0; c < n; ++c)
			if (solved[c]) phi[c] = x[unknown[c]];
	}

	// The cell velocity from the face fluxes: along each axis the mean mixture flux through the two
	// faces, less the cell's own s, over eps.
	const std::vector<double> flux = faceFluxes(grid, U, cells, phi, solved);
	velocity.resize(std::size_t(n));
	for (std::int64_t c = 0; c < n; ++c) {
		if (!solved[c]) {
			velocity[c] = cells.particleVelocity[c];
			continue;
		}
		for (int a = 0; a < 3; ++a) {
			const double through = 0.5 * (flux[std::size_t(faceCount * c + 2 * a + 1)] - flux[std::size_t(faceCount * c + 2 * a)]);
			velocity[c][a] = (through - cells.sourceFlux[c][a]) / cells.fluidFraction[c];
		}
	}
	return report;
}

} // namespace sfe
