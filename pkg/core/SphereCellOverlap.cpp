#include "SphereCellOverlap.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace sfe {

namespace {
	constexpr double nodes[8] = {-0.9602898564975363, -0.7966664774136267, -0.5255324099163290, -0.1834346424956498,
	                             0.1834346424956498,  0.5255324099163290,  0.7966664774136267,  0.9602898564975363};
	constexpr double weights[8] = {0.1012285362903763, 0.2223810344533745, 0.3137066458778873, 0.3626837833783620,
	                               0.3626837833783620, 0.3137066458778873, 0.2223810344533745, 0.1012285362903763};

	// Antiderivative of sqrt(R^2 - x^2).
	double halfChordIntegral(double R, double x)
	{
		x = std::clamp(x, -R, R);
		return 0.5 * (x * std::sqrt(std::max(0.0, R * R - x * x)) + R * R * std::asin(x / R));
	}
}

double diskRectangleArea(double R, double x0, double x1, double y0, double y1)
{
	x0 = std::max(x0, -R);
	x1 = std::min(x1, R);
	if (!(x1 > x0) || !(y1 > y0) || !(R > 0)) return 0.0;
	// Between consecutive breakpoints the chord [-h, h] meets [y0, y1] with fixed bounds.
	std::vector<double> cuts {x0, x1};
	for (double y : {y0, y1})
		if (std::abs(y) < R)
			for (double s : {-1.0, 1.0}) {
				const double x = s * std::sqrt(R * R - y * y);
				if (x > x0 && x < x1) cuts.push_back(x);
			}
	std::sort(cuts.begin(), cuts.end());
	double area = 0;
	for (std::size_t i = 0; i + 1 < cuts.size(); ++i) {
		const double a = cuts[i], b = cuts[i + 1];
		if (!(b > a)) continue;
		const double mid = 0.5 * (a + b), h = std::sqrt(std::max(0.0, R * R - mid * mid));
		if (std::min(y1, h) <= std::max(y0, -h)) continue;
		const double chord = halfChordIntegral(R, b) - halfChordIntegral(R, a);
		const double upper = y1 < h ? y1 * (b - a) : chord;
		const double lower = y0 > -h ? y0 * (b - a) : -chord;
		area += upper - lower;
	}
	return area;
}

double sphereBoxOverlap(const Eigen::Vector3d& c, double r, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi)
{
	const double x0 = lo[0] - c[0], x1 = hi[0] - c[0], y0 = lo[1] - c[1], y1 = hi[1] - c[1];
	const double t0 = std::asin(std::clamp((lo[2] - c[2]) / r, -1.0, 1.0)), t1 = std::asin(std::clamp((hi[2] - c[2]) / r, -1.0, 1.0));
	if (!(t1 > t0)) return 0.0;
	// Kinks of the section area: the disk radius r cos(theta) equals the distance to an edge line
	// or to a corner of the rectangle.
	std::vector<double> cuts {t0, t1};
	for (double x : {x0, x1})
		for (double y : {y0, y1})
			for (double distance : {std::abs(x), std::abs(y), std::hypot(x, y)})
				if (distance < r)
					for (double s : {-1.0, 1.0}) {
						const double t = s * std::acos(distance / r);
						if (t > t0 && t < t1) cuts.push_back(t);
					}
	std::sort(cuts.begin(), cuts.end());
	constexpr int subintervals = 4; // a piece can span up to pi: one 8-point rule leaves ~1e-7
	double volume = 0;
	for (std::size_t i = 0; i + 1 < cuts.size(); ++i) {
		if (!(cuts[i + 1] > cuts[i])) continue;
		const double width = (cuts[i + 1] - cuts[i]) / subintervals;
		for (int s = 0; s < subintervals; ++s) {
			const double half = 0.5 * width, mid = cuts[i] + (s + 0.5) * width;
			double sum = 0;
			for (int q = 0; q < 8; ++q) {
				const double t = mid + half * nodes[q], R = r * std::cos(t);
				sum += weights[q] * diskRectangleArea(R, x0, x1, y0, y1) * R; // dz = r cos(theta) dtheta
			}
			volume += half * sum;
		}
	}
	return volume;
}

} // namespace sfe
