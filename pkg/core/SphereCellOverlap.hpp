// Volume of a sphere inside an axis-aligned box, for overlap binning (doc/model.md section 2).
// Method: the section of the sphere at height z is a disk, whose area inside the box's x-y
// rectangle is exact (closed form, diskRectangleArea). The z integral uses z = c_z + r sin(theta),
// which removes the square-root behaviour at the poles, split at every theta where the disk radius
// reaches an edge line or a corner of the rectangle. Four 8-point Gauss-Legendre rules per piece
// give a cell's share to 1e-10 of the sphere volume where the pieces are smooth (cuts across z,
// whole spheres) and to 1e-6 where the section meets an x or y edge, whose cut-off area grows
// like (R - d)^1.5. The binning normalises the shares, so the total volume is exact.
#pragma once

#include <Eigen/Core>

namespace sfe {

// Area of the disk of radius R centred at the origin inside [x0, x1] x [y0, y1].
double diskRectangleArea(double R, double x0, double x1, double y0, double y1);

double sphereBoxOverlap(const Eigen::Vector3d& centre, double radius, const Eigen::Vector3d& boxLower, const Eigen::Vector3d& boxUpper);

} // namespace sfe
