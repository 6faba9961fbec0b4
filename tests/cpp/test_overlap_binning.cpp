// Overlap binning: the whole particle volume is binned (to round-off) for random packings and for
// spheres larger than a cell, and a single cell's share matches the exact lens/cap geometry.
#include "grid/CellStatistics.hpp"
#include "grid/SphereCellOverlap.hpp"
#include "step/FluidModel.hpp"
#include "ChangeSettings.hpp"

#include <gtest/gtest.h>
#include <omp.h>
#include <algorithm>
#include <cmath>
#include <random>

namespace {

sfe::GridGeometry smallCells(double h, int n)
{
	sfe::GridGeometry g;
	g.origin = Eigen::Vector3d::Zero();
	g.cellSize = Eigen::Vector3d::Constant(h);
	g.shape = {{n, n, n}};
	return g;
}

double totalBinned(const sfe::GridGeometry& grid, const sfe::ParticleSet& ps)
{
	sfe::FluidField field;
	field.resize(grid);
	sfe::binParticles(grid, ps, 0.999999, field, sfe::BinningMethod::overlap);
	double sum = 0;
	for (double v : field.particleVolume) sum += v;
	return sum;
}

sfe::ParticleSet randomParticles(int n, double rMin, double rMax, double box, unsigned seed)
{
	std::mt19937 rng(seed);
	std::uniform_real_distribution<double> r(rMin, rMax), x(0, box);
	sfe::ParticleSet ps;
	std::vector<int> ids(n);
	std::vector<double> radius(n);
	for (int i = 0; i < n; ++i) {
		ids[i] = i;
		radius[i] = r(rng);
	}
	ps.setMembers(ids, radius);
	for (int i = 0; i < n; ++i) {
		ps.position[i] = Eigen::Vector3d(x(rng), x(rng), x(rng));
		ps.cell[i] = 0; // any cell >= 0 marks "inside"; overlap binning uses the position
	}
	return ps;
}

double sumVolumes(const sfe::ParticleSet& ps)
{
	double v = 0;
	for (double r : ps.radius) v += sfe::ParticleSet::volumeOf(r);
	return v;
}

} // namespace

TEST(OverlapBinning, ConservesVolumeOfRandomPackings)
{
	for (unsigned seed = 1; seed <= 5; ++seed) {
		const auto grid = smallCells(0.1, 10);
		const auto ps = randomParticles(400, 0.005, 0.04, 1.0, seed);
		EXPECT_NEAR(totalBinned(grid, ps) / sumVolumes(ps), 1.0, 1e-12) << "seed " << seed;
	}
}

TEST(OverlapBinning, SameSumsOnAnyThreadCount)
{
	// enough spheres for the shares to be measured on the threads
	const auto grid = smallCells(0.05, 20);
	const auto ps = randomParticles(20000, 0.005, 0.03, 1.0, 11);
	const int threads = omp_get_max_threads();
	auto moving = ps;
	std::mt19937 rng(12);
	std::uniform_real_distribution<double> v(-1, 1);
	for (auto& u : moving.velocity) u = Eigen::Vector3d(v(rng), v(rng), v(rng));
	std::vector<double> volumes[2];
	std::vector<Eigen::Vector3d> velocities[2];
	for (int run = 0; run < 2; ++run) {
		omp_set_num_threads(run ? 1 : std::max(2, threads));
		sfe::FluidField field;
		field.resize(grid);
		sfe::binParticles(grid, moving, 0.999999, field, sfe::BinningMethod::overlap);
		volumes[run] = field.particleVolume;
		velocities[run] = field.particleVelocity;
	}
	omp_set_num_threads(threads);
	EXPECT_EQ(volumes[0], volumes[1]);
	EXPECT_EQ(velocities[0], velocities[1]);
	double sum = 0;
	for (double v : volumes[0]) sum += v;
	EXPECT_NEAR(sum / sumVolumes(ps), 1.0, 1e-12);
}

TEST(OverlapBinning, ConservesVolumeOfSpheresLargerThanACell)
{
	for (unsigned seed = 1; seed <= 5; ++seed) {
		const auto grid = smallCells(0.02, 30);                         // cells of 0.02
		const auto ps = randomParticles(50, 0.03, 0.08, 0.6, seed); // radii up to 4 cells
		EXPECT_NEAR(totalBinned(grid, ps) / sumVolumes(ps), 1.0, 1e-12) << "seed " << seed;
	}
}

TEST(SphereCellOverlap, HalfSpaceAndCapVolumes)
{
	const Eigen::Vector3d c(0, 0, 0);
	const double r = 1, V = 4.0 / 3.0 * M_PI;
	const Eigen::Vector3d big(10, 10, 10);
	EXPECT_NEAR(sfe::sphereBoxOverlap(c, r, -big, big) / V, 1.0, 1e-15);
	EXPECT_NEAR(sfe::sphereBoxOverlap(c, r, Eigen::Vector3d(-10, -10, 0), big) / V, 0.5, 1e-15);
	EXPECT_NEAR(sfe::sphereBoxOverlap(c, r, Eigen::Vector3d(0, 0, 0), big) / V, 0.125, 1e-15);
	// a spherical cap of height t = 0.4, cut across each axis: pi t^2 (3 r - t) / 3
	const double t = 0.4, cap = M_PI * t * t * (3 - t) / 3;
	for (int axis = 0; axis < 3; ++axis) {
		Eigen::Vector3d lo = -big;
		lo[axis] = 1 - t;
		EXPECT_NEAR(sfe::sphereBoxOverlap(c, r, lo, big), cap, 1e-14) << "axis " << axis;
	}
	// an octant of the cap: symmetric about the axis, so a quarter of it
	EXPECT_NEAR(sfe::sphereBoxOverlap(c, r, Eigen::Vector3d(0, 0, 1 - t), big), cap / 4, 1e-14);
	EXPECT_EQ(sfe::sphereBoxOverlap(c, r, Eigen::Vector3d(2, 2, 2), big), 0.0);
	// a sphere of radius 2 at (1, 2, 3): the box scales with it
	EXPECT_NEAR(sfe::sphereBoxOverlap(Eigen::Vector3d(1, 2, 3), 2, Eigen::Vector3d(1, 2, 3 + 2 * (1 - t)), Eigen::Vector3d(9, 9, 9)),
	            8 * cap / 4, 1e-13);
}

namespace {

// An independent reference: the exact area of the disk's section in the rectangle, integrated
// over z by composite Gauss-Legendre in theta (z = r sin theta), graded towards the ends of each
// piece between the kinks of the section area, where the disk's radius reaches an edge or a corner.
double diskRectangleArea(double R, double x0, double x1, double y0, double y1)
{
	const auto chordIntegral = [R](double x) {
		x = std::clamp(x, -R, R);
		return 0.5 * (x * std::sqrt(std::max(0.0, R * R - x * x)) + R * R * std::asin(x / R));
	};
	x0 = std::max(x0, -R);
	x1 = std::min(x1, R);
	if (!(x1 > x0) || !(y1 > y0) || !(R > 0)) return 0.0;
	std::vector<double> cuts {x0, x1};
	for (double y : {y0, y1})
		if (std::abs(y) < R)
			for (double s : {-1.0, 1.0})
				if (const double x = s * std::sqrt(R * R - y * y); x > x0 && x < x1) cuts.push_back(x);
	std::sort(cuts.begin(), cuts.end());
	double area = 0;
	for (std::size_t i = 0; i + 1 < cuts.size(); ++i) {
		const double a = cuts[i], b = cuts[i + 1], mid = 0.5 * (a + b), h = std::sqrt(std::max(0.0, R * R - mid * mid));
		if (!(b > a) || std::min(y1, h) <= std::max(y0, -h)) continue;
		const double chord = chordIntegral(b) - chordIntegral(a);
		area += (y1 < h ? y1 * (b - a) : chord) - (y0 > -h ? y0 * (b - a) : -chord);
	}
	return area;
}

double referenceUnitSphereBox(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi)
{
	static const double nodes[4] = {-0.8611363115940526, -0.3399810435848563, 0.3399810435848563, 0.8611363115940526};
	static const double weights[4] = {0.3478548451374538, 0.6521451548625461, 0.6521451548625461, 0.3478548451374538};
	const double t0 = std::asin(std::clamp(lo[2], -1.0, 1.0)), t1 = std::asin(std::clamp(hi[2], -1.0, 1.0));
	std::vector<double> cuts {t0, t1};
	for (double x : {lo[0], hi[0]})
		for (double y : {lo[1], hi[1]})
			for (double d : {std::abs(x), std::abs(y), std::hypot(x, y)})
				if (d < 1)
					for (double s : {-1.0, 1.0})
						if (const double t = s * std::acos(d); t > t0 && t < t1) cuts.push_back(t);
	std::sort(cuts.begin(), cuts.end());
	double volume = 0;
	for (std::size_t i = 0; i + 1 < cuts.size(); ++i) {
		// t = t_i + (t_i+1 - t_i) g(s), g(s) = s^2 (3 - 2 s): the (R - d)^1.5 kinks at the ends become smooth in s
		const int n = 200;
		const double span = cuts[i + 1] - cuts[i];
		for (int k = 0; k < n && span > 0; ++k)
			for (int q = 0; q < 4; ++q) {
				const double s = (k + 0.5 + 0.5 * nodes[q]) / n, t = cuts[i] + span * s * s * (3 - 2 * s), R = std::cos(t);
				volume += 0.5 / n * weights[q] * span * 6 * s * (1 - s) * diskRectangleArea(R, lo[0], hi[0], lo[1], hi[1]) * R;
			}
	}
	return volume;
}

} // namespace

TEST(SphereCellOverlap, ClosedFormMatchesAnIndependentQuadrature)
{
	std::mt19937 rng(7);
	std::uniform_real_distribution<double> u(-1.3, 1.3);
	double worst = 0;
	for (int n = 0; n < 300; ++n) {
		Eigen::Vector3d lo(u(rng), u(rng), u(rng)), hi(u(rng), u(rng), u(rng));
		for (int a = 0; a < 3; ++a)
			if (lo[a] > hi[a]) std::swap(lo[a], hi[a]);
		worst = std::max(worst, std::abs(sfe::sphereBoxOverlap(Eigen::Vector3d::Zero(), 1, lo, hi) - referenceUnitSphereBox(lo, hi)));
	}
	EXPECT_LT(worst, 1e-12 * 4 * M_PI / 3);
}

TEST(SphereCellOverlap, OrthantVolumeIsSymmetricAndComplementary)
{
	const double a = 0.31, b = -0.47, c = 0.22;
	const double W = sfe::unitBallOrthantVolume(a, b, c);
	for (const Eigen::Vector3d& p : {Eigen::Vector3d(b, c, a), Eigen::Vector3d(c, a, b), Eigen::Vector3d(a, c, b)})
		EXPECT_NEAR(sfe::unitBallOrthantVolume(p[0], p[1], p[2]), W, 1e-15);
	// the orthant beyond x = a and its mirror beyond x = -a fill the wedge beyond y = b, z = c
	EXPECT_NEAR(W + sfe::unitBallOrthantVolume(-a, b, c), 2 * sfe::unitBallOrthantVolume(0, b, c), 1e-15);
	EXPECT_NEAR(sfe::unitBallOrthantVolume(0, 0, 0), M_PI / 6, 1e-15);
	EXPECT_EQ(sfe::unitBallOrthantVolume(0.6, 0.6, 0.6), 0.0); // the corner outside the ball
}

TEST(SphereCellOverlap, CutPiecesAreTheBoxesBetweenTheCuts)
{
	const Eigen::Vector3d centre(0.013, -0.021, 0.034);
	const double r = 0.25;
	// several cuts along an axis, and at most one along each (the fixed-size sums)
	const std::vector<double> severalCuts[3] = {{-0.1, 0.05, 0.2}, {0.0}, {}}, oneCut[3] = {{0.1}, {-0.05}, {0.02}};
	for (const auto* cuts : {&severalCuts, &oneCut}) {
		std::vector<double> volumes;
		sfe::sphereCutVolumes(centre, r, *cuts, volumes);
		std::vector<double> edges[3];
		std::size_t pieces = 1;
		for (int a = 0; a < 3; ++a) {
			edges[a] = {-1};
			edges[a].insert(edges[a].end(), (*cuts)[a].begin(), (*cuts)[a].end());
			edges[a].push_back(1);
			pieces *= edges[a].size() - 1;
		}
		ASSERT_EQ(volumes.size(), pieces);
		double sum = 0;
		std::size_t n = 0;
		for (std::size_t i = 0; i + 1 < edges[0].size(); ++i)
			for (std::size_t j = 0; j + 1 < edges[1].size(); ++j)
				for (std::size_t k = 0; k + 1 < edges[2].size(); ++k, ++n) {
					const Eigen::Vector3d lo(edges[0][i], edges[1][j], edges[2][k]), hi(edges[0][i + 1], edges[1][j + 1], edges[2][k + 1]);
					EXPECT_NEAR(volumes[n], sfe::sphereBoxOverlap(centre, r, lo, hi), 1e-16) << i << ", " << j << ", " << k;
					sum += volumes[n];
				}
		EXPECT_NEAR(sum / (4.0 / 3.0 * M_PI * r * r * r), 1.0, 1e-14);
	}
}

TEST(SphereCellOverlap, CellSharesOfAGridSumToTheSphere)
{
	// without any normalisation: the method itself, not the binning, conserves the volume
	const Eigen::Vector3d c(0.0123, -0.0456, 0.0789);
	const double r = 0.3, h = 0.1;
	double sum = 0;
	for (int i = -4; i < 4; ++i)
		for (int j = -4; j < 4; ++j)
			for (int k = -4; k < 4; ++k) {
				const Eigen::Vector3d lo(i * h, j * h, k * h);
				sum += sfe::sphereBoxOverlap(c, r, lo, lo + Eigen::Vector3d::Constant(h));
			}
	EXPECT_NEAR(sum / (4.0 / 3.0 * M_PI * r * r * r), 1.0, 1e-13);
}

// In the engine's step the stored block is the cells of the particles padded: with cells smaller
// than the spheres (referenceDiameter below their diameter) the padding reaches as far as the
// largest radius, so that a sphere alone, or at the edge of a cloud, keeps its whole volume.
TEST(OverlapBinning, TheStoredBlockHoldsTheWholeOfSpheresLargerThanACell)
{
	for (const double ratio : {2.5, 5.0}) { // diameter / cell
		sfe::FluidModel m;
		changeSettings(m, [&](sfe::ModelSettings& s) {
			s.grid.lower = Eigen::Vector3d::Zero();
			s.grid.upper = Eigen::Vector3d(0.2, 0.2, 0.2);
			s.grid.cellSizeRelative = 1;
			s.referenceDiameter = 0.02 / ratio; // cells of d / ratio
			s.binning = sfe::BinningMethod::overlap;
		});
		m.setMembers({0, 1}, {0.01, 0.002});
		m.buildGrid();
		m.particles.position[0] = Eigen::Vector3d(0.0913, 0.1041, 0.0987);
		m.particles.position[1] = Eigen::Vector3d(0.1302, 0.1017, 0.1094); // a small one beside it
		m.locate();
		m.updateField();
		// Every stored cell holds the exact overlap of the spheres with it, and the block holds them whole.
		const sfe::GridGeometry& g = m.grid();
		const double V = sfe::ParticleSet::volumeOf(0.01) + sfe::ParticleSet::volumeOf(0.002);
		double binned = 0, worst = 0;
		m.field.block.forEachCell([&](const std::array<int, 3>& ijk, std::int64_t c) {
			const Eigen::Vector3d lo = g.origin + Eigen::Vector3d(ijk[0], ijk[1], ijk[2]).cwiseProduct(g.cellSize), hi = lo + g.cellSize;
			double exact = 0;
			for (int p = 0; p < 2; ++p) exact += sfe::sphereBoxOverlap(m.particles.position[p], m.particles.radius[p], lo, hi);
			worst = std::max(worst, std::abs(m.field.particleVolume[c] - exact));
			binned += m.field.particleVolume[c];
		});
		EXPECT_NEAR(binned / V, 1.0, 1e-12) << "d/h " << ratio;
		EXPECT_LT(worst / V, 1e-12) << "d/h " << ratio;
	}
}
