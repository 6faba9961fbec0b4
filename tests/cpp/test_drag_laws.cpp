// Drag laws (doc/model.md section 6), table-driven as LAMMPS unittest/force-styles: one driver runs
// every law over a table of setups, and the reference forces are written here from the textbook
// formulas, never taken from the library. Every law returns beta with F = beta w, so the force
// magnitude is beta |w| and C_d = 8 beta / (pi rho d^2 |w|).
#include "drag/DragLaw.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <initializer_list>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

using sfe::DragLaw;
using sfe::FluidProperties;
using sfe::LawDiagnostics;
using sfe::SlipInput;

// ---- independent reference formulas -------------------------------------------------------------

// F = 1/2 rho C_d (pi r^2) w^2, the definition of C_d.
double dragFromCd(double rho, double d, double w, double Cd) { return 0.5 * rho * Cd * M_PI * (d / 2) * (d / 2) * w * w; }

double schillerNaumannCd(double Re) { return std::max(0.44, 24.0 / Re * (1.0 + 0.15 * std::pow(Re, 0.687))); }
double dallavalleCd(double Re) { return std::pow(0.63 + 4.8 / std::sqrt(Re), 2); }
double diFeliceChi(double Re) { return 3.7 - 0.65 * std::exp(-std::pow(1.5 - std::log10(Re), 2) / 2); }

// BVK's dimensionless drag F_d = F / (3 pi mu d U_s), written as published (Re^-0.343 and all).
double bvkFd(double eps, double ReEps)
{
	const double phi = 1 - eps;
	double F = 10 * phi / (eps * eps) + eps * eps * (1 + 1.5 * std::sqrt(phi));
	if (ReEps > 0)
		F += 0.413 * ReEps / (24 * eps * eps) * (1 / eps + 3 * phi * eps + 8.4 * std::pow(ReEps, -0.343))
		     / (1 + std::pow(10.0, 3 * phi) * std::pow(ReEps, -(1 + 4 * phi) / 2));
	return F;
}
// Gidaspow's interphase coefficient per unit volume (Ergun up to eps = 0.8, Wen-Yu above) over phi,
// turned into a force on one particle: F = (beta / phi) V_p w, which holds at phi = 0 too.
double gidaspowForce(double rho, double nu, double d, double w, double eps)
{
	const double mu = rho * nu, phi = 1 - eps, ReEps = eps * d * w / nu;
	const double perSolid = eps <= 0.8 ? 150 * phi * mu / (eps * d * d) + 1.75 * rho * w / d
	                                   : 0.75 * schillerNaumannCd(ReEps) * eps * rho * w / d * std::pow(eps, -2.65);
	return perSolid * (M_PI * d * d * d / 6) * w;
}

struct ZastawnySet {
	double a[9];
};
const ZastawnySet zastawny54 {{1.95, 18.12, 1.023, 4.26, 0.384, 21.52, 0.990, 2.86, 0.260}};
const ZastawnySet zastawny52 {{2.0, 5.1, 0.48, 15.52, 1.05, 24.68, 0.98, 3.19, 0.21}};
double zastawnyCd(const ZastawnySet& s, double Re, double sinPhi)
{
	const double* a = s.a;
	const double cd0 = a[1] / std::pow(Re, a[2]) + a[3] / std::pow(Re, a[4]);
	const double cd90 = a[5] / std::pow(Re, a[6]) + a[7] / std::pow(Re, a[8]);
	return cd0 + (cd90 - cd0) * std::pow(sinPhi, a[0]);
}
// The documented extension outside 0.1 <= Re <= 300: C_d Re frozen below, C_d frozen above.
double zastawnyExtendedCd(const ZastawnySet& s, double Re, double sinPhi)
{
	if (Re < 0.1) return zastawnyCd(s, 0.1, sinPhi) * 0.1 / Re;
	if (Re > 300) return zastawnyCd(s, 300, sinPhi);
	return zastawnyCd(s, Re, sinPhi);
}

// ---- access to the law under test ---------------------------------------------------------------

double betaOf(const DragLaw& law, const SlipInput& in, const FluidProperties& fluid, LawDiagnostics& diag)
{
	return std::visit([&](const auto& l) { return l.coefficient(in, fluid, diag); }, law);
}
double betaOf(const DragLaw& law, const SlipInput& in, const FluidProperties& fluid)
{
	LawDiagnostics diag;
	return betaOf(law, in, fluid, diag);
}
SlipInput slip(double d, double w, double eps = 1.0, double sinPhi = 0.0)
{
	SlipInput in;
	in.diameter = d;
	in.slipSpeed = w;
	in.voidFraction = eps;
	in.sinAngle = sinPhi;
	return in;
}
// C_d seen through the law's beta.
double cdOf(const DragLaw& law, const FluidProperties& fluid, double d, double w, double eps = 1, double sinPhi = 0)
{
	return 8 * betaOf(law, slip(d, w, eps, sinPhi), fluid) / (M_PI * fluid.density * d * d * w);
}
// Slip speed that gives the Reynolds number Re (Re = d |w| / nu).
double slipFor(double Re, const FluidProperties& fluid, double d) { return Re * fluid.kinematicViscosity / d; }

DragLaw zastawnyWith(const sfe::Zastawny::Coefficients& a)
{
	sfe::Zastawny z;
	z.a = a;
	return z;
}
DragLaw constCd(double Cd)
{
	DragLaw law = sfe::makeDragLaw("constCd");
	std::get<sfe::ConstantCd>(law).Cd = Cd;
	return law;
}

// ---- the table ----------------------------------------------------------------------------------

struct LawCase {
	double voidFraction {1};
	double sinAngle {0};
};
struct LawSetup {
	std::string label;
	std::function<DragLaw()> make;
	// |F| from the textbook formula; Re = d w / nu is computed by the caller.
	std::function<double(double rho, double d, double w, double Re, const LawCase&)> force;
	std::vector<LawCase> cases;
	std::function<bool(double Re)> outOfRange; // empty: the law never counts
};

const double sin45 = std::sqrt(0.5);

std::map<std::string, std::vector<LawSetup>> lawTables()
{
	std::map<std::string, std::vector<LawSetup>> t;
	t["SchillerNaumann"] = {{"default", [] { return sfe::makeDragLaw("SchillerNaumann"); },
	                         [](double rho, double d, double w, double Re, const LawCase&) { return dragFromCd(rho, d, w, schillerNaumannCd(Re)); },
	                         {LawCase {}},
	                         {}}};
	t["DiFelice"] = {{"default", [] { return sfe::makeDragLaw("DiFelice"); },
	                  [](double rho, double d, double w, double Re, const LawCase& c) {
		                  const double eps = c.voidFraction, ReEps = eps * Re;
		                  return dragFromCd(rho, d, w, dallavalleCd(ReEps)) * std::pow(eps, 2 - diFeliceChi(ReEps));
	                  },
	                  {{1.0}, {0.9}, {0.7}, {0.5}, {0.35}, {0.1}},
	                  {}}};
	t["BVK"] = {{"default", [] { return sfe::makeDragLaw("BVK"); },
	             [](double rho, double d, double w, double Re, const LawCase& c) {
		             const double eps = c.voidFraction, mu = rho * d * w / Re;
		             return 3 * M_PI * mu * d * eps * w * bvkFd(eps, eps * Re);
	             },
	             {{1.0}, {0.9}, {0.7}, {0.5}, {0.35}, {0.1}},
	             {}}};
	t["Gidaspow"] = {{"default", [] { return sfe::makeDragLaw("Gidaspow"); },
	                  [](double rho, double d, double w, double Re, const LawCase& c) { return gidaspowForce(rho, d * w / Re, d, w, c.voidFraction); },
	                  {{1.0}, {0.95}, {0.81}, {0.8}, {0.6}, {0.4}, {0.1}},
	                  {}}};
	auto zastawny = [](const char* label, const sfe::Zastawny::Coefficients& lib, const ZastawnySet& ref) {
		return LawSetup {label, [lib] { return zastawnyWith(lib); },
		                 [ref](double rho, double d, double w, double Re, const LawCase& c) {
			                 return dragFromCd(rho, d, w, zastawnyExtendedCd(ref, Re, c.sinAngle));
		                 },
		                 {{1, 0.0}, {1, sin45}, {1, 0.3}, {1, 1.0}},
		                 [](double Re) { return Re < 0.1 || Re > 300; }};
	};
	t["Zastawny"] = {zastawny("ellipsoid 5:4", sfe::Zastawny::ellipsoid5to4, zastawny54),
	                 zastawny("ellipsoid 5:2", sfe::Zastawny::ellipsoid5to2, zastawny52)};
	auto constant = [](double Cd) {
		return LawSetup {"Cd=" + std::to_string(Cd), [Cd] { return constCd(Cd); },
		                 [Cd](double rho, double d, double w, double, const LawCase&) { return dragFromCd(rho, d, w, Cd); },
		                 {LawCase {}},
		                 {}};
	};
	t["constCd"] = {constant(0.47), constant(2.5)};
	return t;
}

struct Fluid {
	const char* label;
	FluidProperties props;
};
const std::vector<Fluid> fluids {{"water", {1000, 1e-6}}, {"air", {1.2, 1.5e-5}}, {"glycerol", {1260, 1.12e-3}}};
const std::vector<double> diameters {1e-4, 3e-3, 0.05};

// Re = 1e-6 .. 1e5, five points per decade.
std::vector<double> reynoldsSweep()
{
	std::vector<double> Re;
	for (int i = 0; i <= 55; ++i) Re.push_back(std::pow(10.0, -6.0 + i / 5.0));
	return Re;
}

double relErr(double a, double b) { return std::abs(a - b) / std::max(std::abs(b), std::numeric_limits<double>::min()); }

// ---- the driver ---------------------------------------------------------------------------------

TEST(DragLawTables, EveryRegisteredLawHasATableAndNoOther)
{
	const auto tables = lawTables();
	for (const auto& name : sfe::dragLawNames()) {
		EXPECT_EQ(tables.count(name), 1u) << "no reference table for registered law '" << name << "'";
		if (tables.count(name)) { EXPECT_FALSE(tables.at(name).empty()); }
	}
	for (const auto& entry : tables) {
		bool registered = false;
		for (const auto& name : sfe::dragLawNames()) registered |= name == entry.first;
		EXPECT_TRUE(registered) << "table for unregistered law '" << entry.first << "'";
	}
}

TEST(DragLawTables, ForceMatchesTextbookFormulaOverReynoldsSweep)
{
	int checked = 0, failures = 0;
	for (const auto& [name, setups] : lawTables()) {
		for (const auto& setup : setups) {
			const DragLaw law = setup.make();
			ASSERT_EQ(sfe::dragLawName(law), name);
			for (const auto& c : setup.cases)
				for (const auto& fluid : fluids)
					for (double d : diameters)
						for (double ReTarget : reynoldsSweep()) {
							const double w = slipFor(ReTarget, fluid.props, d);
							const double Re = d * w / fluid.props.kinematicViscosity;
							LawDiagnostics diag;
							const double beta = betaOf(law, slip(d, w, c.voidFraction, c.sinAngle), fluid.props, diag);
							const double expected = setup.force(fluid.props.density, d, w, Re, c);
							const bool expectCount = setup.outOfRange && setup.outOfRange(Re);
							const bool ok = std::isfinite(beta) && beta >= 0 && relErr(beta * w, expected) <= 1e-12
							                && diag.outOfRange == (expectCount ? 1 : 0);
							++checked;
							if (!ok && ++failures <= 10)
								ADD_FAILURE() << name << " [" << setup.label << "] " << fluid.label << " d=" << d << " Re=" << Re
								              << " eps=" << c.voidFraction << " sin=" << c.sinAngle << ": beta=" << beta
								              << " F=" << beta * w << " expected " << expected << " (rel " << relErr(beta * w, expected)
								              << "), outOfRange=" << diag.outOfRange << " expected " << expectCount;
						}
		}
	}
	EXPECT_EQ(failures, 0) << "of " << checked << " points";
	EXPECT_GT(checked, 4000); // the sweep really ran
}

// C_d Re is finite at Re = 0: no slip gives a finite beta and zero force for every law.
TEST(DragLawTables, NoSlipGivesFiniteBetaAndZeroForce)
{
	for (const auto& [name, setups] : lawTables())
		for (const auto& setup : setups)
			for (const auto& c : setup.cases)
				for (const auto& fluid : fluids) {
					LawDiagnostics diag;
					const double beta = betaOf(setup.make(), slip(1e-3, 0.0, c.voidFraction, c.sinAngle), fluid.props, diag);
					EXPECT_TRUE(std::isfinite(beta)) << name << " " << setup.label;
					EXPECT_GE(beta, 0.0) << name;
					EXPECT_EQ(beta * 0.0, 0.0) << name;
					EXPECT_EQ(diag.outOfRange, 0) << name << ": w = 0 must not be counted out of range";
				}
}

// An inviscid fluid (nu = 0, Re infinite) must not give NaN for any law.
TEST(DragLawTables, InviscidFluidGivesFiniteBeta)
{
	const FluidProperties inviscid {1000, 0};
	for (const auto& [name, setups] : lawTables())
		for (const auto& setup : setups)
			for (const auto& c : setup.cases) {
				const double beta = betaOf(setup.make(), slip(1e-3, 0.2, c.voidFraction, c.sinAngle), inviscid);
				EXPECT_TRUE(std::isfinite(beta)) << name << " " << setup.label;
				EXPECT_GT(beta, 0.0) << name << " " << setup.label;
			}
}

// ---- SchillerNaumann ----------------------------------------------------------------------------

const FluidProperties water {1000, 1e-6};

// Stokes: F = 6 pi mu r w. SN itself sits 0.15 Re^0.687 above Stokes, i.e. 1.13e-5 at Re = 1e-6,
// so the Stokes check is done at Re = 1e-8 (4.8e-7 above) and the Re = 1e-6 gap is pinned exactly.
TEST(SchillerNaumann, StokesLimit)
{
	const DragLaw law = sfe::makeDragLaw("SchillerNaumann");
	const double d = 2e-3, r = d / 2, mu = water.density * water.kinematicViscosity;
	for (double Re : {1e-8, 1e-6}) {
		const double w = slipFor(Re, water, d);
		const double F = betaOf(law, slip(d, w), water) * w;
		const double stokes = 6 * M_PI * mu * r * w;
		EXPECT_NEAR(F / stokes - 1, 0.15 * std::pow(Re, 0.687), 1e-12) << "Re=" << Re;
		if (Re <= 1e-8) { EXPECT_LT(relErr(F, stokes), 1e-6); }
		EXPECT_LT(relErr(F, stokes), 1.2e-5) << "Re=" << Re;
	}
}

// The batch form (the drag loop's, vectorised exp/log where the CPU has AVX) gives the one-particle
// coefficient to round-off, from Re = 0 through the Newton regime, and for an inviscid fluid.
TEST(SchillerNaumann, BatchMatchesOneParticle)
{
	const sfe::SchillerNaumann law;
	std::vector<sfe::SlipInput> in;
	for (double Re : {0.0, 1e-12, 1e-6, 1e-3, 0.1, 1.0, 7.3, 50.0, 300.0, 988.0, 990.0, 1e4, 1e6}) in.push_back(slip(1e-3, slipFor(Re, water, 1e-3)));
	for (const FluidProperties& fluid : {water, FluidProperties {1000, 0.0}}) {
		std::vector<double> batch(in.size());
		sfe::LawDiagnostics diag;
		law.coefficients(in.data(), int(in.size()), fluid, batch.data(), diag);
		for (std::size_t k = 0; k < in.size(); ++k) {
			const double one = law.coefficient(in[k], fluid, diag);
			EXPECT_TRUE(std::isfinite(batch[k])) << k;
			EXPECT_LE(std::abs(batch[k] - one), 1e-14 * std::abs(one)) << "slip " << in[k].slipSpeed << " nu " << fluid.kinematicViscosity;
		}
	}
}

// The max() form switches to 0.44 at the root of 24/Re (1 + 0.15 Re^0.687) = 0.44 (about 988.95),
// continuously; a switch at Re = 1000 (OpenFOAM's form) would give C_d = 0.43829 at Re = 995.
TEST(SchillerNaumann, ContinuousSwitchToNewtonRegime)
{
	double lo = 900, hi = 1100; // bisection on the textbook expression
	for (int i = 0; i < 200; ++i) {
		const double mid = 0.5 * (lo + hi);
		(24 / mid * (1 + 0.15 * std::pow(mid, 0.687)) > 0.44 ? lo : hi) = mid;
	}
	const double ReStar = 0.5 * (lo + hi);
	EXPECT_NEAR(ReStar, 988.95, 0.005);

	const DragLaw law = sfe::makeDragLaw("SchillerNaumann");
	const double d = 1e-3;
	auto beta = [&](double Re) { return betaOf(law, slip(d, slipFor(Re, water, d)), water); };
	// Continuity: beta ~ w near the switch, so a relative step of 1e-9 moves beta by ~1e-9.
	EXPECT_LT(relErr(beta(ReStar * (1 + 1e-9)), beta(ReStar * (1 - 1e-9))), 1e-8);
	EXPECT_LT(relErr(cdOf(law, water, d, slipFor(ReStar, water, d)), 0.44), 1e-9);
	for (double Re : {990.0, 995.0, 1000.0, 1001.0, 5e3, 1e5})
		EXPECT_LT(relErr(cdOf(law, water, d, slipFor(Re, water, d)), 0.44), 1e-12) << "Re=" << Re;
	// Below the switch the viscous branch is above 0.44.
	EXPECT_GT(cdOf(law, water, d, slipFor(980, water, d)), 0.44);
}

TEST(SchillerNaumann, InviscidGivesNewtonBranch)
{
	const DragLaw law = sfe::makeDragLaw("SchillerNaumann");
	const FluidProperties inviscid {1000, 0};
	const double d = 4e-3, w = 0.7;
	const double F = betaOf(law, slip(d, w), inviscid) * w;
	EXPECT_TRUE(std::isfinite(F));
	EXPECT_LT(relErr(F, dragFromCd(1000, d, w, 0.44)), 1e-12);
}

// The "sphere SN" column of the Zastawny sanity table in the reference note.
TEST(SchillerNaumann, ReferenceNoteValues)
{
	const DragLaw law = sfe::makeDragLaw("SchillerNaumann");
	const double d = 1e-3;
	EXPECT_NEAR(cdOf(law, water, d, slipFor(1, water, d)), 27.60, 0.005);
	EXPECT_NEAR(cdOf(law, water, d, slipFor(100, water, d)), 1.092, 0.0005);
	EXPECT_NEAR(cdOf(law, water, d, slipFor(300, water, d)), 0.6839, 0.00005);
}

// ---- DiFelice -----------------------------------------------------------------------------------

// At eps = 1 DiFelice is the Dallavalle single-sphere law; the note prints C_d0(1)=29.48,
// C_d0(10)=4.613, C_d0(100)=1.232, C_d0(1000)=0.6112.
TEST(DiFelice, SingleSphereIsDallavalle)
{
	const DragLaw law = sfe::makeDragLaw("DiFelice");
	const double d = 1e-3, rho = water.density;
	struct Row {
		double Re, Cd0, halfUnit;
	};
	for (const Row& row : {Row {1, 29.48, 0.005}, Row {10, 4.613, 0.0005}, Row {100, 1.232, 0.0005}, Row {1000, 0.6112, 0.00005}}) {
		const double w = slipFor(row.Re, water, d);
		EXPECT_NEAR(cdOf(law, water, d, w, 1.0), row.Cd0, row.halfUnit) << "Re=" << row.Re;
		const double dallavalle = 0.5 * rho * std::pow(0.63 + 4.8 / std::sqrt(row.Re), 2) * M_PI * (d / 2) * (d / 2) * w * w;
		EXPECT_LT(relErr(betaOf(law, slip(d, w, 1.0), water) * w, dallavalle), 1e-12) << "Re=" << row.Re;
	}
}

// chi(1)=3.489, chi(10)=3.126, chi(31.6)=3.050, chi(100)=3.126 from the note, both from the law's
// helper and recovered from the force: C_d / C_d0 = eps^(2 - chi) at fixed Re_eps.
TEST(DiFelice, VoidageExponentMatchesNote)
{
	const DragLaw law = sfe::makeDragLaw("DiFelice");
	const double d = 1e-3, eps = 0.5;
	struct Row {
		double Re, chi;
	};
	for (const Row& row : {Row {1, 3.489}, Row {10, 3.126}, Row {31.6, 3.050}, Row {100, 3.126}}) {
		EXPECT_NEAR(sfe::DiFelice::chi(row.Re), row.chi, 0.0005) << "Re=" << row.Re;
		const double w = row.Re * water.kinematicViscosity / (eps * d); // Re_eps = row.Re
		const double chi = 2 - std::log(cdOf(law, water, d, w, eps) / dallavalleCd(row.Re)) / std::log(eps);
		EXPECT_NEAR(chi, row.chi, 0.0005) << "Re_eps=" << row.Re;
	}
	// chi -> 3.7 far from Re = 10^1.5 on both sides.
	EXPECT_NEAR(sfe::DiFelice::chi(1e-8), 3.7, 1e-6);
	EXPECT_NEAR(sfe::DiFelice::chi(1e12), 3.7, 1e-6);
}

// A denser suspension drags more at the same interstitial slip (eps^(2-chi) with chi > 2).
TEST(DiFelice, DragGrowsAsVoidageFalls)
{
	const DragLaw law = sfe::makeDragLaw("DiFelice");
	double previous = 0;
	for (double eps : {1.0, 0.9, 0.7, 0.5, 0.3, 0.1}) {
		const double beta = betaOf(law, slip(1e-3, 0.05, eps), water);
		EXPECT_GT(beta, previous) << "eps=" << eps;
		previous = beta;
	}
}

// ---- BVK ----------------------------------------------------------------------------------------

// beta / (3 pi mu d eps^epsPower) of the law at points (eps, Re_eps), for water and d = 1 mm.
struct ScaledPoint {
	double eps, ReEps, expected;
};
void expectScaledCoefficients(const char* name, double epsPower, std::initializer_list<ScaledPoint> points)
{
	const DragLaw law = sfe::makeDragLaw(name);
	const double d = 1e-3, mu = water.density * water.kinematicViscosity;
	for (const ScaledPoint& p : points) {
		const double w = p.ReEps * water.kinematicViscosity / (p.eps * d);
		const double scaled = betaOf(law, slip(d, w, p.eps), water) / (3 * M_PI * mu * d * std::pow(p.eps, epsPower));
		EXPECT_LT(relErr(scaled, p.expected), 1e-10) << name << " eps=" << p.eps << " Re_eps=" << p.ReEps;
	}
}

// F_d at points away from every limit, from the published formula evaluated in Python (double).
TEST(BVK, DimensionlessDragAtTablePoints)
{
	expectScaledCoefficients("BVK", 1, {{0.9, 0.5, 2.45892796199}, {0.7, 1.0, 7.05609444013}, {0.5, 10.0, 22.77396859},
	                                    {0.4, 100.0, 89.7894153724}, {0.6, 500.0, 92.2795909381}, {0.36, 1000.0, 614.39614889}});
}

// In a uniform bed with the pressure-gradient force the drag per volume is eps (-dp/dx), so the
// law's pressure drop per superficial velocity at w -> 0 is (phi / V_p) beta / eps^2: Carman-Kozeny
// (180) times 1 + eps^4 (1 + 1.5 sqrt(phi)) / (10 phi), i.e. 1.20 to 1.25 times Ergun's viscous
// term. The other eps convention (3 pi mu d eps^2 F_d w) would give eps times that.
TEST(BVK, PackedBedStokesLimitIsCarmanKozeny)
{
	const DragLaw law = sfe::makeDragLaw("BVK");
	const double d = 1e-3, mu = water.density * water.kinematicViscosity, Vp = M_PI * d * d * d / 6;
	for (double eps : {0.36, 0.4, 0.444, 0.5}) {
		const double phi = 1 - eps;
		const double perU = phi / Vp * betaOf(law, slip(d, 0.0, eps), water) / (eps * eps);
		const double carman = 180 * mu * phi * phi / (eps * eps * eps * d * d) * (1 + std::pow(eps, 4) * (1 + 1.5 * std::sqrt(phi)) / (10 * phi));
		EXPECT_LT(relErr(perU, carman), 1e-12) << "eps=" << eps;
		const double ergun = 150 * mu * phi * phi / (eps * eps * eps * d * d);
		EXPECT_GT(perU / ergun, 1.20) << "eps=" << eps;
		EXPECT_LT(perU / ergun, 1.25) << "eps=" << eps;
	}
}

// At eps = 1 the law is its own single-sphere fit 1 + 0.413 Re/24 (1 + 8.4 Re^-0.343) / (1 + Re^-1/2)
// (C_d Re / 24), and that fit's distance from SchillerNaumann, computed in Python.
TEST(BVK, DiluteLimitIsItsOwnSingleSphereFit)
{
	const DragLaw law = sfe::makeDragLaw("BVK");
	const DragLaw sn = sfe::makeDragLaw("SchillerNaumann");
	const double d = 1e-3;
	struct Row {
		double Re, CdRe24, toSN;
	};
	for (const Row& row : {Row {0.1, 1.00806388667, 0.9779}, Row {1, 1.08087916667, 0.9399}, Row {10, 1.62926490505, 0.9420},
	                       Row {100, 5.27224897542, 1.1590}, Row {1000, 30.7876540244, 1.6793}}) {
		const double w = slipFor(row.Re, water, d);
		const double fit = 1 + 0.413 * row.Re / 24 * (1 + 8.4 * std::pow(row.Re, -0.343)) / (1 + std::pow(row.Re, -0.5));
		EXPECT_LT(relErr(fit, row.CdRe24), 1e-10) << "Re=" << row.Re;
		EXPECT_LT(relErr(cdOf(law, water, d, w, 1.0) * row.Re / 24, fit), 1e-12) << "Re=" << row.Re;
		EXPECT_NEAR(cdOf(law, water, d, w, 1.0) / cdOf(sn, water, d, w), row.toSN, 5e-5) << "Re=" << row.Re;
	}
	// A suspension thinning towards eps = 1 approaches the single-sphere fit continuously.
	const double w = slipFor(10, water, d);
	EXPECT_LT(relErr(betaOf(law, slip(d, w, 1 - 1e-10), water), betaOf(law, slip(d, w, 1.0), water)), 1e-4);
}

// Re -> infinity (nu -> 0) tends to the inviscid value, in which only the Re-linear term is left.
TEST(BVK, InviscidIsTheLimitOfVanishingViscosity)
{
	const DragLaw law = sfe::makeDragLaw("BVK");
	const double d = 1e-3, w = 0.3;
	for (double eps : {1.0, 0.7, 0.4}) {
		const double inviscid = betaOf(law, slip(d, w, eps), FluidProperties {1000, 0});
		const double phi = 1 - eps;
		EXPECT_LT(relErr(inviscid, 3 * M_PI * 1000 * d * eps * eps * d * w * 0.413 / (24 * eps * eps) * (1 / eps + 3 * phi * eps)), 1e-12);
		EXPECT_LT(relErr(betaOf(law, slip(d, w, eps), FluidProperties {1000, 1e-20}), inviscid), 1e-4) << "eps=" << eps;
	}
}

// ---- Gidaspow -----------------------------------------------------------------------------------

// beta_p / (3 pi mu d) at points on both sides of the switch, from the published formulas in Python.
TEST(Gidaspow, CoefficientAtTablePoints)
{
	expectScaledCoefficients("Gidaspow", 0, {{0.4, 1.0, 12.7430555556}, {0.6, 50.0, 13.6574074074}, {0.8, 10.0, 3.29861111111},
	                                         {0.85, 10.0, 2.66065299686}, {0.95, 200.0, 7.69092497663}, {0.9, 2000.0, 48.4762236451}});
}

// With the pressure-gradient force a packed bed (eps <= 0.8) has exactly Ergun's pressure drop:
// (phi / V_p) F / eps = 150 mu phi^2 U / (eps^3 d^2) + 1.75 rho phi U^2 / (eps^3 d), U = eps w.
TEST(Gidaspow, PackedBedIsErgun)
{
	const DragLaw law = sfe::makeDragLaw("Gidaspow");
	const double d = 1e-3, rho = water.density, mu = rho * water.kinematicViscosity, Vp = M_PI * d * d * d / 6;
	for (double eps : {0.36, 0.444, 0.6, 0.8})
		for (double U : {1e-5, 1e-3, 0.05, 1.0}) {
			const double phi = 1 - eps, w = U / eps;
			const double drop = phi / Vp * betaOf(law, slip(d, w, eps), water) * w / eps;
			const double ergun = 150 * mu * phi * phi * U / std::pow(eps, 3) / (d * d) + 1.75 * rho * phi * U * U / std::pow(eps, 3) / d;
			EXPECT_LT(relErr(drop, ergun), 1e-12) << "eps=" << eps << " U=" << U;
		}
}

// The switch at eps = 0.8 is discontinuous as published: Ergun at 0.8, Wen-Yu just above. In Stokes
// flow Wen-Yu / Ergun = 3 * 0.8^-1.65 / (25 * 0.2) = 0.86707; in the Newton regime it tends to
// (0.44/8) 0.8^-1.65 / (1.75/6) = 0.2726. At eps = 1 Wen-Yu is SchillerNaumann.
TEST(Gidaspow, SwitchAtPointEightAndSingleSphere)
{
	const DragLaw law = sfe::makeDragLaw("Gidaspow");
	const double d = 1e-3, above = std::nextafter(0.8, 1.0);
	auto ratio = [&](double w) { return betaOf(law, slip(d, w, above), water) / betaOf(law, slip(d, w, 0.8), water); };
	EXPECT_LT(relErr(ratio(0.0), 3 * std::pow(0.8, -1.65) / (25 * 0.2)), 1e-12);
	EXPECT_NEAR(ratio(0.0), 0.86707, 5e-6);
	EXPECT_NEAR(ratio(slipFor(1e7, water, d)), 0.44 / 8 * std::pow(0.8, -1.65) / (1.75 / 6), 1e-4);
	// Each branch is continuous on its own side of the switch.
	const double w = slipFor(30, water, d);
	EXPECT_LT(relErr(betaOf(law, slip(d, w, 0.8), water), betaOf(law, slip(d, w, 0.8 - 1e-12), water)), 1e-10);
	EXPECT_LT(relErr(betaOf(law, slip(d, w, above), water), betaOf(law, slip(d, w, 0.8 + 1e-12), water)), 1e-10);
	const DragLaw sn = sfe::makeDragLaw("SchillerNaumann");
	for (double Re : {1e-3, 1.0, 100.0, 988.0, 2000.0}) {
		const double slipSpeed = slipFor(Re, water, d);
		EXPECT_LT(relErr(betaOf(law, slip(d, slipSpeed, 1.0), water), betaOf(sn, slip(d, slipSpeed), water)), 1e-12) << "Re=" << Re;
	}
}

// ---- Zastawny -----------------------------------------------------------------------------------

// The note's sanity table ([derived]) to its printed 4 digits, both coefficient sets.
TEST(Zastawny, ReferenceNoteSanityTable)
{
	struct Row {
		const sfe::Zastawny::Coefficients* set;
		const char* label;
		double Re, cd0, cd45, cd90;
	};
	const Row rows[] = {
	    {&sfe::Zastawny::ellipsoid5to4, "5:4", 1, 22.38, 23.40, 24.38},
	    {&sfe::Zastawny::ellipsoid5to4, "5:4", 100, 0.8898, 0.9912, 1.089},
	    {&sfe::Zastawny::ellipsoid5to2, "5:2", 1, 20.62, 24.25, 27.87},
	    {&sfe::Zastawny::ellipsoid5to2, "5:2", 100, 0.6825, 1.083, 1.483},
	    {&sfe::Zastawny::ellipsoid5to2, "5:2", 300, 0.3689, 0.7120, 1.055},
	};
	// Half a unit of the 4th significant digit (the 5:2 C_D,45 at Re 1 is exactly 24.245).
	auto halfUnit = [](double v) { return 0.5 * std::pow(10.0, std::floor(std::log10(std::abs(v))) - 3) * (1 + 1e-9); };
	const double d = 1e-3;
	for (const Row& row : rows) {
		const DragLaw law = zastawnyWith(*row.set);
		const double w = slipFor(row.Re, water, d);
		EXPECT_NEAR(cdOf(law, water, d, w, 1, 0.0), row.cd0, halfUnit(row.cd0)) << row.label << " Re=" << row.Re;
		EXPECT_NEAR(cdOf(law, water, d, w, 1, sin45), row.cd45, halfUnit(row.cd45)) << row.label << " Re=" << row.Re;
		EXPECT_NEAR(cdOf(law, water, d, w, 1, 1.0), row.cd90, halfUnit(row.cd90)) << row.label << " Re=" << row.Re;
	}
}

TEST(Zastawny, DefaultSetIsEllipsoid5to4)
{
	const DragLaw law = sfe::makeDragLaw("Zastawny");
	const double d = 1e-3, w = slipFor(100, water, d);
	EXPECT_NEAR(cdOf(law, water, d, w, 1, 0.0), 0.8898, 0.00005);
}

// Outside 0.1 <= Re <= 300 the law is extended (C_d Re frozen below, C_d frozen above), stays
// continuous at both ends, and counts the particle; w = 0 is not counted.
TEST(Zastawny, OutOfRangeExtensionAndCounting)
{
	const DragLaw law = sfe::makeDragLaw("Zastawny");
	const double d = 1e-3;
	auto count = [&](double Re) {
		LawDiagnostics diag;
		betaOf(law, slip(d, slipFor(Re, water, d), 1, 0.5), water, diag);
		return diag.outOfRange;
	};
	EXPECT_EQ(count(1e-3), 1);
	EXPECT_EQ(count(0.0999), 1);
	EXPECT_EQ(count(0.1001), 0);
	EXPECT_EQ(count(1), 0);
	EXPECT_EQ(count(299.9), 0);
	EXPECT_EQ(count(300.1), 1);
	EXPECT_EQ(count(1e5), 1);
	LawDiagnostics still;
	EXPECT_EQ(betaOf(law, slip(d, 0.0, 1, 0.5), water, still), 0.0);
	EXPECT_EQ(still.outOfRange, 0);

	// Counts accumulate in the caller's diagnostics.
	LawDiagnostics many;
	for (double Re : {0.01, 0.05, 1.0, 500.0}) betaOf(law, slip(d, slipFor(Re, water, d)), water, many);
	EXPECT_EQ(many.outOfRange, 3);

	// Below 0.1: linear drag, beta constant; above 300: C_d constant.
	auto beta = [&](double Re) { return betaOf(law, slip(d, slipFor(Re, water, d), 1, 0.5), water); };
	EXPECT_LT(relErr(beta(1e-4), beta(0.05)), 1e-12);
	EXPECT_LT(relErr(cdOf(law, water, d, slipFor(1e4, water, d), 1, 0.5), cdOf(law, water, d, slipFor(400, water, d), 1, 0.5)), 1e-12);
	// Continuous at the ends of the validity range.
	EXPECT_LT(relErr(beta(0.1 * (1 - 1e-9)), beta(0.1 * (1 + 1e-9))), 1e-8);
	EXPECT_LT(relErr(beta(300 * (1 - 1e-9)), beta(300 * (1 + 1e-9))), 1e-8);
}

// ---- constCd ------------------------------------------------------------------------------------

TEST(ConstantCd, QuadraticDrag)
{
	const DragLaw law = constCd(1.2);
	const double d = 0.01, w = 3.0;
	EXPECT_LT(relErr(betaOf(law, slip(d, w), water) * w, 0.5 * 1000 * 1.2 * M_PI * 0.005 * 0.005 * 9.0), 1e-12);
	// No Reynolds number: the viscosity does not matter.
	EXPECT_EQ(betaOf(law, slip(d, w), FluidProperties {1000, 0}), betaOf(law, slip(d, w), FluidProperties {1000, 1}));
	// The default-constructed law has C_d = 0, hence no drag.
	EXPECT_EQ(betaOf(sfe::makeDragLaw("constCd"), slip(d, w), water), 0.0);
}

// ---- registry -----------------------------------------------------------------------------------

TEST(DragLawRegistry, NamesRoundTrip)
{
	const auto names = sfe::dragLawNames();
	EXPECT_EQ(names.size(), std::variant_size_v<DragLaw>);
	for (const auto& name : names) EXPECT_EQ(sfe::dragLawName(sfe::makeDragLaw(name)), name);
}

TEST(DragLawRegistry, UnknownNameListsEveryValidName)
{
	try {
		sfe::makeDragLaw("nope");
		FAIL() << "makeDragLaw(\"nope\") did not throw";
	} catch (const std::invalid_argument& e) {
		const std::string msg = e.what();
		EXPECT_NE(msg.find("nope"), std::string::npos) << msg;
		for (const auto& name : sfe::dragLawNames()) EXPECT_NE(msg.find(name), std::string::npos) << name << " missing in: " << msg;
	}
	EXPECT_THROW(sfe::makeDragLaw(""), std::invalid_argument);
	EXPECT_THROW(sfe::makeDragLaw("schillernaumann"), std::invalid_argument); // names are exact
}

} // namespace
