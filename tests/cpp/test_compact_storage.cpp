// The fields are stored only on the block of cells that holds particles and mesh (FluidModel,
// compactStorage). Against the whole-grid storage, on a tall region whose particles fill the
// bottom: same fields everywhere, same forces and pressure gradients, also for particles that
// leave the block between field updates, while the block holds a small part of the grid. And the
// passes that skip empty cells (OccupiedCells) against those that visit every cell, on the whole
// grid of that region, over updates that empty the cells the particles leave.
#include "step/FluidModel.hpp"
#include "ChangeSettings.hpp"

#include <gtest/gtest.h>

#include <random>

namespace {

using Eigen::Vector3d;
using sfe::FluidModel;

struct Options {
	const char* law {"SchillerNaumann"};
	sfe::BinningMethod binning {sfe::BinningMethod::centroid};
	bool pressureGradient {false};
	bool regionFraction {false};
	bool plate {false};
	int axis {2};
	double threshold {1};  // volumeFractionThreshold
	bool pressure {false}; // flowModel pressure
	int refinement {1};    // voidFractionRefinement (with fieldInterpolation trilinear where 2)
	bool periodic {false}; // a periodic cell across the flow, the region spanning it
};

// Region [0,1] x [0,1] x [0,20] (axis z), particles in a 0.3-wide corner of the bottom metre.
FluidModel tallModel(bool compact, const Options& o, unsigned seed)
{
	FluidModel m;
	m.compactStorage = compact;
	Vector3d upper(1, 1, 1);
	upper[o.axis] = 20;
	changeSettings(m, [&](sfe::ModelSettings& s) {
		s.grid.lower = Vector3d::Zero();
		s.grid.upper = upper;
		s.grid.axis = o.axis;
		s.grid.cellSizeRelative = 1.25; // h = 0.125: the cells of a 20 and a 40 high region are the same
		s.law = lawWithCd(o.law, 0.8);
		s.binning = o.binning;
		s.drag.fluid = {1000, 1e-6};
		s.flow.inflowVelocity = 0.03;
		s.flow.volumeFractionThreshold = o.threshold;
		s.voidFractionRefinement = o.refinement;
		if (o.refinement > 1) s.drag.interpolation = sfe::FieldInterpolation::trilinear;
	});
	if (o.pressure) changeSettings(m, [&](sfe::ModelSettings& s) { s.flowModel = "pressure"; });
	if (o.pressureGradient) m.pressureGradientGravity = Vector3d(0, 0, -9.81);
	std::mt19937 rng(seed);
	std::uniform_real_distribution<double> r(0.01, 0.04), x(0.05, 0.35), v(-0.2, 0.2);
	const int n = 400;
	std::vector<int> ids(n);
	std::vector<double> radii(n);
	for (int p = 0; p < n; ++p) {
		ids[p] = p;
		radii[p] = r(rng);
	}
	radii[0] = 0.05; // D = 0.1
	m.setMembers(ids, radii);
	for (int p = 0; p < n; ++p) {
		m.particles.position[p] = Vector3d(x(rng), x(rng), x(rng));
		m.particles.velocity[p] = Vector3d(v(rng), v(rng), v(rng));
	}
	if (o.periodic) {
		std::array<bool, 3> across {{true, true, true}};
		across[o.axis] = false;
		m.setPeriodicity(across, upper);
	}
	m.buildGrid();
	if (o.regionFraction) {
		std::vector<double> f(m.grid().cellCount());
		for (double& c : f) c = std::uniform_real_distribution<double>(0.3, 1.0)(rng);
		changeSettings(m, [&](sfe::ModelSettings& s) { s.volumeCorrection = true; });
		m.setRegionFraction(f);
	}
	if (o.plate) { // an open plate across d at 0.6, moving along d
		sfe::SourceMesh plate;
		const double z = 0.6;
		auto at = [&](double a, double b) {
			Vector3d p;
			p[o.axis] = z;
			p[(o.axis + 1) % 3] = a;
			p[(o.axis + 2) % 3] = b;
			return p;
		};
		plate.vertices = {at(0.1, 0.1), at(0.5, 0.1), at(0.5, 0.5), at(0.1, 0.1), at(0.5, 0.5), at(0.1, 0.5)};
		plate.velocity = {0.05, 0.05};
		m.sourceMesh = plate;
	}
	return m;
}

void step(FluidModel& m, bool update)
{
	m.locate();
	if (update) m.updateField();
	m.computeForces();
}

double relDiff(double a, double b) { return std::abs(a - b) / std::max({std::abs(a), std::abs(b), 1e-300}); }

// The level balances hold to round-off in the level model (the pressure model's, to its solve's tolerance).
void expectSameFields(const FluidModel& compact, const FluidModel& whole, const std::string& what, bool balancedLevels = true)
{
	const sfe::FluidField a = compact.expandedField(), b = whole.expandedField();
	ASSERT_EQ(a.volumeFraction.size(), b.volumeFraction.size());
	double worst = 0;
	for (std::size_t c = 0; c < a.volumeFraction.size(); ++c) {
		worst = std::max(worst, std::abs(a.volumeFraction[c] - b.volumeFraction[c]));
		worst = std::max(worst, relDiff(a.fluidVelocity[c], b.fluidVelocity[c]));
		worst = std::max(worst, relDiff(a.effectiveVolume[c], b.effectiveVolume[c]));
		worst = std::max(worst, (a.particleVelocity[c] - b.particleVelocity[c]).norm());
		if (b.hasMesh()) worst = std::max(worst, std::abs(a.meshFraction[c] - b.meshFraction[c]));
	}
	EXPECT_LT(worst, 1e-12) << what;
	const auto ra = compact.levelResiduals(), rb = whole.levelResiduals();
	ASSERT_EQ(ra.size(), rb.size());
	if (balancedLevels)
		for (std::size_t k = 0; k < ra.size(); ++k) EXPECT_LE(std::abs(ra[k]), 1e-12) << what << " level " << k;
}

void expectSameForces(const FluidModel& compact, const FluidModel& whole, const std::string& what)
{
	double worst = 0, scale = 0;
	for (std::size_t p = 0; p < compact.forces().size(); ++p) {
		worst = std::max(worst, (compact.forces()[p] - whole.forces()[p]).norm());
		scale = std::max(scale, whole.forces()[p].norm());
	}
	ASSERT_GT(scale, 0.0) << what;
	EXPECT_LT(worst, 1e-12 * scale) << what;
	ASSERT_EQ(compact.pressureGradient().size(), whole.pressureGradient().size()) << what;
	for (std::size_t k = 0; k < whole.pressureGradient().size(); ++k)
		EXPECT_LT(relDiff(compact.pressureGradient()[k], whole.pressureGradient()[k]), 1e-12) << what << " level " << k;
}

// Each law, overlap binning, the pressure gradient, partly covered cells, an open plate, the other flow directions.
std::vector<std::pair<std::string, Options>> variedCases()
{
	std::vector<std::pair<std::string, Options>> cases;
	for (const char* law : {"SchillerNaumann", "DiFelice", "Zastawny", "constCd"}) {
		Options o;
		o.law = law;
		cases.emplace_back(law, o);
	}
	Options overlap;
	overlap.binning = sfe::BinningMethod::overlap;
	cases.emplace_back("overlap binning", overlap);
	Options gradient;
	gradient.pressureGradient = true;
	gradient.law = "DiFelice";
	cases.emplace_back("pressure gradient", gradient);
	Options corrected = gradient;
	corrected.regionFraction = true;
	cases.emplace_back("volumeCorrection", corrected);
	Options plate;
	plate.plate = true;
	cases.emplace_back("open plate", plate);
	for (int axis : {0, 1}) {
		Options o = gradient;
		o.axis = axis;
		cases.emplace_back("axis " + std::to_string(axis), o);
	}
	return cases;
}

TEST(CompactStorage, MatchesWholeGridStorage)
{
	const auto cases = variedCases();
	for (const auto& [name, o] : cases)
		for (unsigned seed : {1u, 2u}) {
			FluidModel compact = tallModel(true, o, seed), whole = tallModel(false, o, seed);
			step(compact, true);
			step(whole, true);
			const std::string what = name + " seed " + std::to_string(seed);
			expectSameFields(compact, whole, what);
			expectSameForces(compact, whole, what);
			// The block is the particles' corner (0.4 of a 20-high, 1-wide region), padded.
			EXPECT_LT(compact.field.block.grid.cellCount() * 25, compact.grid().cellCount()) << what;
			EXPECT_EQ(whole.field.block.grid.cellCount(), whole.grid().cellCount()) << what;

			// Between field updates particles leave the block: up the column, and sideways.
			for (FluidModel* m : {&compact, &whole}) {
				m->particles.position[3][o.axis] = 7.3;
				m->particles.position[4][(o.axis + 1) % 3] = 0.93;
				m->particles.position[5][(o.axis + 2) % 3] = 0.81;
				step(*m, false);
			}
			EXPECT_EQ(compact.particles.cell[3], sfe::ParticleSet::outsideBlock) << what;
			EXPECT_EQ(compact.particles.cell[4], sfe::ParticleSet::outsideBlock) << what;
			expectSameForces(compact, whole, what + ", off the block");
			// The next update grows the block to hold them.
			step(compact, true);
			step(whole, true);
			EXPECT_GE(compact.particles.cell[3], 0) << what;
			expectSameFields(compact, whole, what + ", grown block");
			expectSameForces(compact, whole, what + ", grown block");
		}
}

// Only the block's cells are visited by a field update: doubling the height of an empty region
// leaves the block and the field unchanged.
TEST(CompactStorage, BlockDoesNotGrowWithEmptyRegion)
{
	Options o;
	FluidModel low = tallModel(true, o, 3);
	FluidModel high = tallModel(true, o, 3);
	changeSettings(high, [&](sfe::ModelSettings& s) { s.grid.upper[2] = 40; });
	high.buildGrid();
	step(low, true);
	step(high, true);
	EXPECT_EQ(high.grid().cellCount(), 2 * low.grid().cellCount());
	EXPECT_TRUE(low.field.block == high.field.block);
	EXPECT_EQ(low.field.volumeFraction, high.field.volumeFraction);
	EXPECT_EQ(low.forces(), high.forces());
}

// No particle in the region and no mesh: one cell is stored, and u = U everywhere.
TEST(CompactStorage, EmptyRegionStoresOneCell)
{
	Options o;
	FluidModel m = tallModel(true, o, 4);
	for (auto& x : m.particles.position) x = Vector3d(5, 5, 5);
	step(m, true);
	EXPECT_EQ(m.field.block.grid.cellCount(), 1);
	for (double u : m.expandedField().fluidVelocity) EXPECT_EQ(u, m.settings().flow.inflowVelocity);
}

} // namespace

// Skipping the empty cells gives the fields and forces of visiting every cell, to round-off: with
// each law and binning, partly covered cells, closed cells, a mesh, other flow directions and the
// pressure model, over updates where particles move on and leave cells empty.
TEST(EmptyCells, SkippingThemMatchesVisitingEveryCell)
{
	auto cases = variedCases();
	Options hat, closing, pressure;
	hat.binning = sfe::BinningMethod::hat;
	closing.threshold = 0.02;
	pressure.pressure = true;
	cases.emplace_back("hat binning", hat);
	cases.emplace_back("closed cells", closing);
	cases.emplace_back("pressure model", pressure);
	Options finer;
	finer.law = "DiFelice";
	finer.pressureGradient = true;
	finer.refinement = 2;
	cases.emplace_back("finer void fraction", finer);
	finer.binning = sfe::BinningMethod::overlap;
	finer.axis = 0;
	cases.emplace_back("finer void fraction, overlap binning, axis 0", finer);
	finer.periodic = true;
	cases.emplace_back("finer void fraction, overlap binning, axis 0, periodic across", finer);
	for (const auto& [name, o] : cases) {
		FluidModel skipping = tallModel(false, o, 3), visiting = tallModel(false, o, 3);
		visiting.skipEmptyCells = false;
		for (int update = 0; update < 3; ++update) {
			const std::string what = name + ", update " + std::to_string(update);
			step(skipping, true);
			step(visiting, true);
			expectSameFields(skipping, visiting, what, !o.pressure);
			expectSameForces(skipping, visiting, what);
			// the finer void fraction to the bit
			EXPECT_EQ(skipping.field.fineVolumeFraction, visiting.field.fineVolumeFraction) << what;
			if (o.refinement > 1) EXPECT_TRUE(skipping.field.hasFineVoidFraction()) << what;
			EXPECT_EQ(skipping.fieldReport().closedCells, visiting.fieldReport().closedCells) << what;
			if (o.threshold < 1 && update == 0) EXPECT_GT(visiting.fieldReport().closedCells, 0) << what;
			// the solve visited the particles' cells (and here every cell is partly covered), not the grid
			const auto& occupied = skipping.field.occupied;
			if (!o.plate && !o.pressure && !o.regionFraction) {
				EXPECT_TRUE(occupied.listed) << what;
				EXPECT_LT(occupied.levelCells.size() * 4, std::size_t(skipping.grid().cellCount())) << what;
			}
			for (FluidModel* m : {&skipping, &visiting}) // on up the column: the cells they leave are empty
				for (std::size_t p = 0; p < m->particles.size(); p += 2) m->particles.position[p][o.axis] += 0.37;
		}
	}
}
