// What a particle sees of the fields (doc/model.md sections 2 and 5): hat binning and smoothing
// conserve what they spread, the interpolated fluid velocity is continuous across faces and equals
// the cells' at their centres, and the finer void fraction gives a lone particle the cells' value.
#include "grid/CellStatistics.hpp"
#include "grid/FieldInterpolation.hpp"
#include "grid/FieldSmoothing.hpp"
#include "grid/FineVoidFraction.hpp"
#include "step/FluidModel.hpp"
#include "ChangeSettings.hpp"

#include <gtest/gtest.h>
#include <random>

namespace {

sfe::GridGeometry grid(const std::array<int, 3>& shape, double h, bool periodicX = false)
{
	sfe::GridGeometry g;
	g.origin = Eigen::Vector3d(0.1, -0.2, 0.3);
	g.cellSize = Eigen::Vector3d::Constant(h);
	g.shape = shape;
	g.periodic = {{periodicX, false, false}};
	return g;
}

sfe::ParticleSet cloud(const sfe::GridGeometry& g, int n, unsigned seed)
{
	std::mt19937 rng(seed);
	std::uniform_real_distribution<double> u(0, 1), r(0.1, 0.3);
	sfe::ParticleSet ps;
	std::vector<int> ids(n);
	std::vector<double> radius(n);
	for (int i = 0; i < n; ++i) ids[i] = i, radius[i] = r(rng) * g.cellSize[0];
	ps.setMembers(ids, radius);
	for (int i = 0; i < n; ++i) {
		for (int a = 0; a < 3; ++a) ps.position[i][a] = g.origin[a] + u(rng) * g.shape[a] * g.cellSize[a];
		ps.velocity[i] = Eigen::Vector3d(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5);
		ps.cell[i] = 0; // inside; hat binning uses the position
	}
	return ps;
}

} // namespace

TEST(HatBinning, ConservesVolumeAndMomentumOnWallsAndAcrossAPeriodicAxis)
{
	for (bool periodic : {false, true}) {
		const auto g = grid({{5, 4, 6}}, 0.1, periodic);
		const auto ps = cloud(g, 300, 3);
		sfe::FluidField field;
		field.resize(g);
		sfe::binParticles(g, ps, 1.0, field, sfe::BinningMethod::hat);
		double volume = 0, binned = 0;
		Eigen::Vector3d momentum = Eigen::Vector3d::Zero(), binnedMomentum = Eigen::Vector3d::Zero();
		for (std::size_t p = 0; p < ps.size(); ++p) {
			const double V = sfe::ParticleSet::volumeOf(ps.radius[p]);
			volume += V;
			momentum += V * ps.velocity[p];
		}
		for (std::size_t c = 0; c < field.particleVolume.size(); ++c) {
			binned += field.particleVolume[c];
			binnedMomentum += field.particleVolume[c] * field.particleVelocity[c];
		}
		EXPECT_NEAR(binned / volume, 1.0, 1e-13) << periodic;
		EXPECT_LT((binnedMomentum - momentum).norm(), 1e-13 * volume) << periodic;
	}
}

TEST(HatBinning, AParticleAtACellCentreStaysInItsCellAndOneOnAFaceIsShared)
{
	const auto g = grid({{4, 4, 4}}, 0.1);
	sfe::ParticleSet ps;
	ps.setMembers({0}, {0.01});
	ps.cell[0] = 0;
	const double V = sfe::ParticleSet::volumeOf(0.01);
	sfe::FluidField field;
	field.resize(g);
	ps.position[0] = g.origin + Eigen::Vector3d(0.15, 0.25, 0.15); // centre of cell (1, 2, 1)
	sfe::binParticles(g, ps, 1.0, field, sfe::BinningMethod::hat);
	EXPECT_NEAR(field.particleVolume[g.index(1, 2, 1)], V, 1e-18);
	ps.position[0] = g.origin + Eigen::Vector3d(0.15, 0.25, 0.2); // on the face between (1, 2, 1) and (1, 2, 2)
	sfe::binParticles(g, ps, 1.0, field, sfe::BinningMethod::hat);
	EXPECT_NEAR(field.particleVolume[g.index(1, 2, 1)], V / 2, 1e-18);
	EXPECT_NEAR(field.particleVolume[g.index(1, 2, 2)], V / 2, 1e-18);
	ps.position[0] = g.origin + Eigen::Vector3d(0.15, 0.25, 0.01); // below the lowest centre: held whole there
	sfe::binParticles(g, ps, 1.0, field, sfe::BinningMethod::hat);
	EXPECT_NEAR(field.particleVolume[g.index(1, 2, 0)], V, 1e-18);
}

TEST(FieldSmoothing, ConservesTheSumAndRemovesTheAlternatingPattern)
{
	for (bool periodic : {false, true}) {
		const auto g = grid({{6, 1, 8}}, 0.1, periodic);
		std::vector<double> v(g.cellCount());
		std::mt19937 rng(4);
		std::uniform_real_distribution<double> u(0, 1);
		double sum = 0;
		for (double& x : v) sum += x = u(rng);
		sfe::smoothCells(g, 2, v);
		double after = 0;
		for (double x : v) after += x;
		EXPECT_NEAR(after, sum, 1e-13 * sum) << periodic;
		// 1, -1, 1, ... along z (8 cells, so it wraps evenly): one pass leaves the mean, 0
		std::vector<double> alternating(g.cellCount());
		for (int i = 0; i < 6; ++i)
			for (int k = 0; k < 8; ++k) alternating[g.index(i, 0, k)] = 2 + (k % 2 ? -1.0 : 1.0);
		auto periodicZ = g;
		periodicZ.periodic[2] = true;
		sfe::smoothCells(periodicZ, 1, alternating);
		for (double x : alternating) EXPECT_NEAR(x, 2.0, 1e-15);
	}
	std::vector<double> levels {1, 0, 0, 4};
	const auto g = grid({{1, 1, 4}}, 0.1);
	sfe::smoothLevels(g, 1, levels);
	EXPECT_NEAR(levels[0], 0.75, 1e-15); // the quarter that would leave the grid stays
	EXPECT_NEAR(levels[1], 0.25, 1e-15);
	EXPECT_NEAR(levels[2], 1.0, 1e-15);
	EXPECT_NEAR(levels[3], 3.0, 1e-15);
}

TEST(FieldInterpolation, TheFluidVelocityIsTheCellsAtTheCentresAndContinuousAcrossFaces)
{
	const auto g = grid({{3, 3, 5}}, 0.1);
	sfe::FluidField field;
	field.resize(g);
	for (int i = 0; i < 3; ++i)
		for (int j = 0; j < 3; ++j)
			for (int k = 0; k < 5; ++k) field.fluidVelocity[g.index(i, j, k)] = 0.01 * (i + 3 * j) + 0.1 * k * k;
	const auto centre = [&](double i, double j, double k) -> Eigen::Vector3d { return g.origin + g.cellSize.cwiseProduct(Eigen::Vector3d(i + 0.5, j + 0.5, k + 0.5)); };
	for (int k = 0; k < 5; ++k) EXPECT_NEAR(sfe::interpolateFluidVelocity(g, field, centre(1, 1, k)), field.fluidVelocity[g.index(1, 1, k)], 1e-15);
	const Eigen::Vector3d face = centre(1, 1, 1.5), dz(0, 0, 1e-9);
	const double below = sfe::interpolateFluidVelocity(g, field, face - dz), above = sfe::interpolateFluidVelocity(g, field, face + dz);
	EXPECT_NEAR(below, above, 1e-7);
	EXPECT_NEAR(sfe::interpolateFluidVelocity(g, field, face), 0.5 * (field.fluidVelocity[g.index(1, 1, 1)] + field.fluidVelocity[g.index(1, 1, 2)]), 1e-15);
	// on a block: a cell off it is an empty cell of its level
	sfe::FluidField block;
	block.resize(sfe::CellBlock(g, {{0, 0, 0}}, {{2, 2, 1}}), 0, 5);
	for (int k = 0; k < 5; ++k) block.emptyCellVelocity[k] = 0.3 + k;
	for (int i = 0; i < 3; ++i)
		for (int j = 0; j < 3; ++j)
			for (int k = 0; k < 2; ++k) block.fluidVelocity[block.block.index({{i, j, k}})] = 0.2;
	EXPECT_NEAR(sfe::interpolateFluidVelocity(g, block, centre(1, 1, 1.5)), 0.5 * (0.2 + 2.3), 1e-15);
}

TEST(FineVoidFraction, ALoneParticleSeesTheCellsValueAndALatticeSevenEighthsOfItsPacking)
{
	sfe::FluidModel m;
	const double d = 0.01;
	changeSettings(m, [&](sfe::ModelSettings& s) {
		s.grid.lower = Eigen::Vector3d::Zero();
		s.grid.upper = Eigen::Vector3d(0.08, 0.08, 0.16);
		s.grid.cellSizeRelative = 2;
		s.law = sfe::DiFelice {};
		s.voidFractionRefinement = 2; // cells of 2 d, finer cells of d
	});
	m.setMembers({0}, {d / 2});
	m.buildGrid();
	const auto& g = m.grid();
	const double V = sfe::ParticleSet::volumeOf(d / 2), cell = g.cellVolume();
	for (const Eigen::Vector3d& x : {Eigen::Vector3d(0.035, 0.035, 0.075), Eigen::Vector3d(0.04, 0.04, 0.08), Eigen::Vector3d(0.0371, 0.0412, 0.0777)}) {
		m.particles.position[0] = x;
		m.locate();
		m.updateField();
		ASSERT_TRUE(m.field.hasFineVoidFraction());
		EXPECT_NEAR(sfe::fineVoidFractionAt(m.field, x, V, cell), 1 - V / cell, 1e-14) << x.transpose();
	}
	// a simple cubic lattice of spacing d fills every finer cell alike: each bead reads pi / 6, less
	// its own part (2 V / V_c at a finer cell's centre: the filter runs across the flow only) plus
	// its part at the cells' scale (V / V_c), so 7/8 of the packing
	std::vector<int> ids;
	std::vector<double> radius;
	for (int i = 0; i < 8 * 8 * 16; ++i) ids.push_back(i), radius.push_back(d / 2);
	m.setMembers(ids, radius);
	int p = 0;
	for (int i = 0; i < 8; ++i)
		for (int j = 0; j < 8; ++j)
			for (int k = 0; k < 16; ++k) m.particles.position[p++] = Eigen::Vector3d((i + 0.5) * d, (j + 0.5) * d, (k + 0.5) * d);
	m.locate();
	m.updateField();
	const double packing = M_PI / 6;
	// away from the walls, where the filter keeps what would leave
	for (int q : {8 * 16 * 3 + 16 * 4 + 7, 8 * 16 * 4 + 16 * 3 + 9})
		EXPECT_NEAR(sfe::fineVoidFractionAt(m.field, m.particles.position[q], V, cell), 1 - packing * 7 / 8, 1e-12);
}

// Spheres larger than the finer cells, piled up: what a particle sees is clipped at
// volumeFractionMax as lambda is, never an eps of 0 or below (the interstitial velocity divides by it).
TEST(FineVoidFraction, WhatAParticleSeesIsClippedAsLambdaIs)
{
	sfe::FluidModel m;
	changeSettings(m, [&](sfe::ModelSettings& s) {
		s.grid.lower = Eigen::Vector3d::Zero();
		s.grid.upper = Eigen::Vector3d(0.04, 0.04, 0.04);
		s.grid.cellSizeRelative = 1;
		s.referenceDiameter = 0.004; // cells of 4 mm, finer cells of 2 mm, spheres of 16 mm
		s.law = sfe::DiFelice {};
		s.voidFractionRefinement = 2;
	});
	m.setMembers({0, 1, 2}, {0.008, 0.008, 0.008});
	m.buildGrid();
	for (int p = 0; p < 3; ++p) m.particles.position[p] = Eigen::Vector3d(0.019 + 0.001 * p, 0.021, 0.02);
	m.locate();
	m.updateField();
	const double V = sfe::ParticleSet::volumeOf(0.008);
	for (int p = 0; p < 3; ++p) {
		const double eps = sfe::fineVoidFractionAt(m.field, m.particles.position[p], V, m.grid().cellVolume());
		EXPECT_NEAR(eps, 1 - 0.9, 1e-12) << p; // volumeFractionMax 0.9
	}
}

// 'auto' fields: continuous (trilinear, 2) for a law that reads the void fraction at the particle,
// the finer void fraction with the interpolated velocity alone and where its cells hold the largest
// sphere; the cells' own (cell, 1) for the other laws and without voidfractionCorrection; a value
// given is kept.
TEST(AutomaticFields, ContinuousForTheLawsOfBedsAndTheCellsOtherwise)
{
	using sfe::FieldInterpolation;
	const auto resolvedWith = [](sfe::DragLaw law, bool correction, FieldInterpolation interpolation, int refinement,
	                             double cellSizeRelative = 2, double referenceDiameter = 0) {
		sfe::ModelSettings s;
		s.grid.cellSizeRelative = cellSizeRelative;
		s.referenceDiameter = referenceDiameter;
		s.law = law;
		s.drag.voidfractionCorrection = correction;
		s.drag.interpolation = interpolation;
		s.voidFractionRefinement = refinement;
		s.check();
		const sfe::ModelSettings r = s.resolved();
		return std::make_pair(r.drag.interpolation, r.voidFractionRefinement);
	};
	const int automatic = sfe::ModelSettings::automaticRefinement;
	for (const sfe::DragLaw& law : {sfe::DragLaw {sfe::DiFelice {}}, sfe::DragLaw {sfe::BVK {}}, sfe::DragLaw {sfe::Gidaspow {}}})
		EXPECT_EQ(resolvedWith(law, true, FieldInterpolation::automatic, automatic), std::make_pair(FieldInterpolation::trilinear, 2));
	EXPECT_EQ(resolvedWith(sfe::DiFelice {}, false, FieldInterpolation::automatic, automatic), std::make_pair(FieldInterpolation::cell, 1));
	EXPECT_EQ(resolvedWith(sfe::SchillerNaumann {}, true, FieldInterpolation::automatic, automatic), std::make_pair(FieldInterpolation::cell, 1));
	EXPECT_EQ(resolvedWith(sfe::DiFelice {}, true, FieldInterpolation::cell, automatic), std::make_pair(FieldInterpolation::cell, 1));
	EXPECT_EQ(resolvedWith(sfe::DiFelice {}, true, FieldInterpolation::cell, 2), std::make_pair(FieldInterpolation::cell, 2));
	// finer cells narrower than the largest sphere, or sized by a referenceDiameter that may lie below it
	EXPECT_EQ(resolvedWith(sfe::DiFelice {}, true, FieldInterpolation::automatic, automatic, 1.9), std::make_pair(FieldInterpolation::trilinear, 1));
	EXPECT_EQ(resolvedWith(sfe::DiFelice {}, true, FieldInterpolation::automatic, automatic, 5, 1e-3), std::make_pair(FieldInterpolation::trilinear, 1));
	EXPECT_EQ(resolvedWith(sfe::DiFelice {}, true, FieldInterpolation::automatic, 2, 1), std::make_pair(FieldInterpolation::trilinear, 2));
	EXPECT_EQ(resolvedWith(sfe::DiFelice {}, true, FieldInterpolation::automatic, 1), std::make_pair(FieldInterpolation::trilinear, 1));
	EXPECT_EQ(resolvedWith(sfe::SchillerNaumann {}, true, FieldInterpolation::trilinear, automatic), std::make_pair(FieldInterpolation::trilinear, 1));
	// what a model applies is resolved: the drag never reads automatic
	sfe::FluidModel m;
	changeSettings(m, [&](sfe::ModelSettings& s) {
		s.law = sfe::DiFelice {};
		s.drag.interpolation = FieldInterpolation::automatic;
		s.voidFractionRefinement = automatic;
	});
	EXPECT_EQ(m.settings().drag.interpolation, FieldInterpolation::trilinear);
	EXPECT_EQ(m.refinementInUse(), 2);
}
