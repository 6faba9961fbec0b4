#include "GridGeometry.hpp"

#include <cmath>
#include <algorithm>
#include <iomanip>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace sfe {

std::int64_t GridGeometry::cellOf(const Vector3& x) const
{
	std::array<int, 3> ijk;
	return indicesOf(x, ijk) ? index(ijk) : -1;
}

CellBlock::CellBlock(const GridGeometry& whole, const std::array<int, 3>& first, const std::array<int, 3>& last)
    : lo(first), hi(last), grid(whole)
{
	for (int a = 0; a < 3; ++a) {
		if (first[a] < 0 || last[a] >= whole.shape[a] || last[a] < first[a]) throw std::invalid_argument("CellBlock: the block must lie inside the grid and not be empty");
		grid.shape[a] = last[a] - first[a] + 1;
		grid.origin[a] = whole.origin[a] + first[a] * whole.cellSize[a];
		// A block that stops short of a periodic axis's ends has two ends of its own there.
		grid.periodic[a] = whole.periodic[a] && first[a] == 0 && last[a] == whole.shape[a] - 1;
	}
}

std::int64_t GridGeometry::levelCell(int level, int n) const
{
	const int a = (axis + 1) % 3, b = (axis + 2) % 3;
	std::array<int, 3> ijk;
	ijk[axis] = level;
	ijk[a] = n / shape[b];
	ijk[b] = n % shape[b];
	return index(ijk);
}

GridSizing sizeGrid(const GridRequest& request)
{
	const Vector3 length = request.upper - request.lower;
	if (!length.allFinite() || !(length.minCoeff() > 0.0)) {
		std::ostringstream msg;
		msg << "region: the box must have upper > lower on every axis; got lower=(" << request.lower.transpose()
		    << "), upper=(" << request.upper.transpose() << ")";
		throw std::invalid_argument(msg.str());
	}
	if (!(request.maxDiameter > 0.0) || !std::isfinite(request.maxDiameter))
		throw std::invalid_argument("grid: the largest particle diameter must be positive and finite");
	if (!(request.cellSizeRelative > 0.0) || !std::isfinite(request.cellSizeRelative))
		throw std::invalid_argument("cellSizeRelative: must be a positive number");
	if (request.axis < 0 || request.axis > 2) throw std::invalid_argument("direction: must be 0, 1 or 2 (x, y or z)");

	static const char* axisNames[] = {"x", "y", "z"};
	for (int a = 0; a < 3; ++a)
		if (length[a] < request.maxDiameter) {
			std::ostringstream msg;
			msg << "region: " << length[a] << " m along " << axisNames[a] << " is less than the largest particle diameter, "
			    << request.maxDiameter << " m, so it holds no cell (a cell is at least one diameter); enlarge the region along "
			    << axisNames[a];
			throw std::invalid_argument(msg.str());
		}
	GridSizing sizing;
	sizing.requestedSize = request.cellSizeRelative * request.maxDiameter;
	double h0 = sizing.requestedSize;
	if (h0 < request.maxDiameter) {
		h0 = request.maxDiameter;
		sizing.raisedToDiameter = true;
	}
	GridGeometry& g = sizing.geometry;
	g.axis = request.axis;
	g.origin = request.lower;
	// Counted in double first: a huge box must not overflow int before the limit check.
	double count[3], cells = 1.0;
	// A length that is a whole number of h0 in decimal (0.036 m of 0.003 m) may divide to just below
	// it (11.999999999999998): a quotient within 1e-9 of the integer above counts as that integer, so
	// the cells are then smaller than h0 by round-off only.
	for (int a = 0; a < 3; ++a) {
		const double quotient = length[a] / h0;
		count[a] = std::max(1.0, std::floor(quotient * (1 + 1e-9)));
		cells *= count[a];
	}
	const bool axisTooLong = *std::max_element(count, count + 3) > double(std::numeric_limits<int>::max());
	if (cells > double(request.maxCells) || axisTooLong) {
		std::ostringstream msg;
		msg << std::fixed << std::setprecision(0) << "grid: " << count[0] << " x " << count[1] << " x " << count[2] << " = "
		    << cells << " cells exceeds the limit of " << (axisTooLong ? std::numeric_limits<int>::max() : request.maxCells)
		    << (axisTooLong ? " cells per axis" : "") << "; raise cellSizeRelative (now "
		    << std::defaultfloat << std::setprecision(6) << request.cellSizeRelative << "), or the diameter the cells are sized by (D = "
		    << request.maxDiameter << " m: referenceDiameter, else the group's largest), or shrink the region";
		throw std::length_error(msg.str());
	}
	for (int a = 0; a < 3; ++a) g.shape[a] = int(count[a]);
	for (int a = 0; a < 3; ++a) g.cellSize[a] = length[a] / g.shape[a];
	return sizing;
}

} // namespace sfe
