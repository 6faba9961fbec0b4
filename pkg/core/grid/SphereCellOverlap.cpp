#include "SphereCellOverlap.hpp"

#include <algorithm>
#include <cmath>

namespace sfe {

namespace {
	constexpr double pi = 3.14159265358979323846;

	// W(a, b, c) for a, b, c >= 0. With a <= b <= c and c > 0 it is the integral over x in [a, X],
	// X = sqrt(1 - b^2 - c^2), of the section {y > b, z > c} of the ball at x; its antiderivative
	// (below, with s_k = sqrt(k^2 - x^2) for rho^2 = 1 - c^2 and beta^2 = 1 - b^2) is
	//   F(x) = c b x - c/3 [x s_rho + asin(x/rho) (rho^2 + 2)/2] - b/3 [x s_beta + asin(x/beta) (beta^2 + 2)/2]
	//          + (x - x^3/3) phi(x) / 2 + [atan(x c / s_rho) + atan(x b / s_beta)] / 3,
	//   phi(x) = pi/2 - asin(c / sqrt(1 - x^2)) - asin(b / sqrt(1 - x^2)),
	// which vanishes at x = 0, and phi(X) = 0.
	double orthantOfNonNegative(double a, double b, double c)
	{
		if (a > b) std::swap(a, b);
		if (b > c) std::swap(b, c);
		if (a > b) std::swap(a, b);
		const double outside = 1 - a * a - b * b - c * c;
		if (!(outside > 0)) return 0.0;
		if (c == 0) return pi / 6;
		if (b == 0) return pi * (2 - 3 * c + c * c * c) / 12; // a quarter of the cap beyond z = c
		const double rho2 = 1 - c * c, beta2 = 1 - b * b;
		const double X = std::sqrt(std::max(0.0, beta2 - c * c));
		// At X, s_rho = b and s_beta = c, and atan(X c / b) + atan(X b / c) = atan(X / (b c)) (1 - X^2 = b^2 + c^2).
		double W = c * b * X - c / 3 * (X * b + std::atan2(X, b) * (rho2 + 2) / 2) - b / 3 * (X * c + std::atan2(X, c) * (beta2 + 2) / 2)
		           + std::atan2(X, b * c) / 3;
		if (a > 0) {
			// Each pair of arctangents of positive arguments in one: atan(p) + atan(q) = atan2(p + q, 1 - p q), in [0, pi).
			const double sRho = std::sqrt(std::max(0.0, rho2 - a * a)), sBeta = std::sqrt(std::max(0.0, beta2 - a * a));
			const double phi = pi / 2 - std::atan2(c * sBeta + b * sRho, sRho * sBeta - b * c);
			const double arctangents = std::atan2(a * (c * sBeta + b * sRho), sRho * sBeta - a * a * b * c);
			W -= c * b * a - c / 3 * (a * sRho + std::atan2(a, sRho) * (rho2 + 2) / 2) - b / 3 * (a * sBeta + std::atan2(a, sBeta) * (beta2 + 2) / 2)
			     + (a - a * a * a / 3) * phi / 2 + arctangents / 3;
		}
		return std::max(0.0, W);
	}

	// The orthant beyond t (-1 < t < 1, in radii from the centre) over the orthants at the non-negative
	// arguments (0, |t|): the one at |t| for t >= 0; twice the half ball less the one at |t| for t < 0.
	struct Pair {
		double atZero, atT;
	};
	Pair beyond(double t) { return t >= 0 ? Pair {0, 1} : Pair {2, -1}; }

	// Along one axis, with the cuts t_1 < ... < t_n in units of the radius from the centre, each
	// orthant is a combination of orthants at the non-negative arguments 0, |t_1|, ..., |t_n|
	// (beyond). Piece k lies between cut k and cut k + 1 (the first beyond -infinity, twice the one
	// at 0; the last below +infinity, nothing), so its coefficients are a difference.
	struct AxisPieces {
		std::vector<double> arguments;    // m = n + 1 non-negative arguments, the first 0
		std::vector<double> coefficients; // (n + 1) pieces x m

		void build(double centre, double radius, const std::vector<double>& cuts)
		{
			const std::size_t n = cuts.size(), m = n + 1;
			arguments.assign(m, 0.0);
			coefficients.assign((n + 1) * m, 0.0);
			const auto orthant = [&](std::size_t k, double sign) { // the orthant beyond cut k (1-based) ends piece k - 1 and starts piece k
				const double t = (cuts[k - 1] - centre) / radius;
				arguments[k] = std::abs(t);
				double* before = &coefficients[(k - 1) * m];
				double* after = &coefficients[k * m];
				const Pair o = beyond(t);
				before[0] -= sign * o.atZero, before[k] -= sign * o.atT;
				after[0] += sign * o.atZero, after[k] += sign * o.atT;
			};
			coefficients[0] = 2; // the first piece starts at -infinity
			for (std::size_t k = 1; k <= n; ++k) orthant(k, 1.0);
		}
	};
}

double unitBallOrthantVolume(double a, double b, double c)
{
	const double t[3] = {a, b, c};
	double coefficient[3][2], argument[3][2];
	for (int axis = 0; axis < 3; ++axis) {
		argument[axis][0] = 0, argument[axis][1] = std::abs(t[axis]);
		if (t[axis] >= 1) return 0.0;
		const Pair o = t[axis] <= -1 ? Pair {2, 0} : beyond(t[axis]); // beyond -1: the whole axis
		coefficient[axis][0] = o.atZero, coefficient[axis][1] = o.atT;
	}
	double W = 0;
	for (int u = 0; u < 2; ++u)
		for (int v = 0; v < 2; ++v)
			for (int w = 0; w < 2; ++w) {
				const double k = coefficient[0][u] * coefficient[1][v] * coefficient[2][w];
				if (k != 0) W += k * orthantOfNonNegative(argument[0][u], argument[1][v], argument[2][w]);
			}
	return W;
}

double sphereBoxOverlap(const Eigen::Vector3d& c, double r, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi)
{
	if (!(r > 0) || (hi - lo).minCoeff() <= 0) return 0.0;
	double volume = 0;
	for (int corner = 0; corner < 8; ++corner) {
		Eigen::Vector3d t;
		double sign = 1;
		for (int axis = 0; axis < 3; ++axis) {
			const bool upper = corner >> axis & 1;
			t[axis] = ((upper ? hi : lo)[axis] - c[axis]) / r;
			if (upper) sign = -sign;
		}
		volume += sign * unitBallOrthantVolume(t[0], t[1], t[2]);
	}
	return std::max(0.0, volume * r * r * r);
}

// Along an axis cut at t the piece above is beyond(t), the piece below the rest of the ball,
// (2, 0) less it; an uncut axis has (2).
void sphereOneCutVolumes(const Eigen::Vector3d& centre, double radius, const bool (&cut)[3], const double (&at)[3], double* volumes)
{
	int m[3];
	double argument[3][2] = {{0, 0}, {0, 0}, {0, 0}}, coefficient[3][2][2] = {};
	for (int a = 0; a < 3; ++a) {
		m[a] = int(cut[a]) + 1;
		if (m[a] == 1) {
			coefficient[a][0][0] = 2;
			continue;
		}
		const double t = (at[a] - centre[a]) / radius;
		argument[a][1] = std::abs(t);
		const Pair upper = beyond(t);
		coefficient[a][0][0] = 2 - upper.atZero, coefficient[a][0][1] = -upper.atT;
		coefficient[a][1][0] = upper.atZero, coefficient[a][1][1] = upper.atT;
	}
	double orthant[2][2][2];
	for (int u = 0; u < m[0]; ++u)
		for (int v = 0; v < m[1]; ++v)
			for (int w = 0; w < m[2]; ++w)
				orthant[u][v][w] = u + v + w == 0 ? pi / 6 : orthantOfNonNegative(argument[0][u], argument[1][v], argument[2][w]);
	// The coefficients contracted one axis at a time: z, then y, then x.
	double alongZ[2][2][2], alongY[2][2][2];
	for (int u = 0; u < m[0]; ++u)
		for (int v = 0; v < m[1]; ++v)
			for (int k = 0; k < m[2]; ++k) {
				alongZ[u][v][k] = 0;
				for (int w = 0; w < m[2]; ++w) alongZ[u][v][k] += coefficient[2][k][w] * orthant[u][v][w];
			}
	for (int u = 0; u < m[0]; ++u)
		for (int j = 0; j < m[1]; ++j)
			for (int k = 0; k < m[2]; ++k) {
				alongY[u][j][k] = 0;
				for (int v = 0; v < m[1]; ++v) alongY[u][j][k] += coefficient[1][j][v] * alongZ[u][v][k];
			}
	const double scale = radius * radius * radius;
	std::size_t n = 0;
	for (int i = 0; i < m[0]; ++i)
		for (int j = 0; j < m[1]; ++j)
			for (int k = 0; k < m[2]; ++k) {
				double V = 0;
				for (int u = 0; u < m[0]; ++u) V += coefficient[0][i][u] * alongY[u][j][k];
				volumes[n++] = std::max(0.0, V * scale);
			}
}

namespace {
	// sphereOneCutVolumes for the cuts as sphereCutVolumes takes them.
	void oneCutVolumesOf(const Eigen::Vector3d& centre, double radius, const std::vector<double> (&cuts)[3], std::vector<double>& volumes)
	{
		const bool cut[3] = {!cuts[0].empty(), !cuts[1].empty(), !cuts[2].empty()};
		const double at[3] = {cut[0] ? cuts[0][0] : 0.0, cut[1] ? cuts[1][0] : 0.0, cut[2] ? cuts[2][0] : 0.0};
		volumes.resize(std::size_t(1) << (int(cut[0]) + int(cut[1]) + int(cut[2])));
		sphereOneCutVolumes(centre, radius, cut, at, volumes.data());
	}
}

void sphereCutVolumes(const Eigen::Vector3d& centre, double radius, const std::vector<double> (&cuts)[3], std::vector<double>& volumes)
{
	if (cuts[0].size() <= 1 && cuts[1].size() <= 1 && cuts[2].size() <= 1) return oneCutVolumesOf(centre, radius, cuts, volumes);
	thread_local AxisPieces axis[3];
	thread_local std::vector<double> orthants, partial, partial2;
	for (int a = 0; a < 3; ++a) axis[a].build(centre[a], radius, cuts[a]);
	const std::size_t m0 = axis[0].arguments.size(), m1 = axis[1].arguments.size(), m2 = axis[2].arguments.size();
	const std::size_t n0 = m0, n1 = m1, n2 = m2; // pieces per axis: one more than the cuts, like the arguments
	orthants.resize(m0 * m1 * m2);
	for (std::size_t u = 0; u < m0; ++u)
		for (std::size_t v = 0; v < m1; ++v)
			for (std::size_t w = 0; w < m2; ++w)
				orthants[(u * m1 + v) * m2 + w] = orthantOfNonNegative(axis[0].arguments[u], axis[1].arguments[v], axis[2].arguments[w]);
	// Contract the coefficients one axis at a time: z, then y, then x.
	partial.assign(m0 * m1 * n2, 0.0);
	for (std::size_t uv = 0; uv < m0 * m1; ++uv)
		for (std::size_t k = 0; k < n2; ++k)
			for (std::size_t w = 0; w < m2; ++w) partial[uv * n2 + k] += axis[2].coefficients[k * m2 + w] * orthants[uv * m2 + w];
	partial2.assign(m0 * n1 * n2, 0.0);
	for (std::size_t u = 0; u < m0; ++u)
		for (std::size_t j = 0; j < n1; ++j)
			for (std::size_t v = 0; v < m1; ++v) {
				const double cv = axis[1].coefficients[j * m1 + v];
				if (cv == 0) continue;
				for (std::size_t k = 0; k < n2; ++k) partial2[(u * n1 + j) * n2 + k] += cv * partial[(u * m1 + v) * n2 + k];
			}
	const double scale = radius * radius * radius;
	volumes.assign(n0 * n1 * n2, 0.0);
	for (std::size_t i = 0; i < n0; ++i)
		for (std::size_t u = 0; u < m0; ++u) {
			const double cu = axis[0].coefficients[i * m0 + u];
			if (cu == 0) continue;
			for (std::size_t jk = 0; jk < n1 * n2; ++jk) volumes[i * n1 * n2 + jk] += cu * partial2[u * n1 * n2 + jk];
		}
	for (double& v : volumes) v = std::max(0.0, v * scale);
}

} // namespace sfe
