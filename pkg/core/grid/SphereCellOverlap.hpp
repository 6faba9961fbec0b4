// Volume of a sphere inside axis-aligned boxes, for overlap binning (doc/model.md section 2).
// Method, exact in closed form: the volume of the unit ball beyond three perpendicular planes,
// W(a, b, c) = |ball ∩ {x > a, y > b, z > c}|, is an elementary function of a, b and c
// (unitBallOrthantVolume). A box is the signed sum of the eight orthants at its corners, and the
// cells that planes cut a sphere into are differences of orthants along each axis, so a sphere cut
// by one face per axis costs at most seven evaluations of W, most of them with an argument zero
// (a spherical cap or a two-plane wedge, cheaper still). The pieces sum to the sphere's volume to
// round-off by construction: along each axis their coefficients telescope to the whole ball.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace sfe {

// Volume of the unit ball centred at the origin in the orthant x > a, y > b, z > c (any reals).
double unitBallOrthantVolume(double a, double b, double c);

double sphereBoxOverlap(const Eigen::Vector3d& centre, double radius, const Eigen::Vector3d& boxLower, const Eigen::Vector3d& boxUpper);

// The planes cuts[axis] (ascending, each strictly between the sphere's extremes along that axis)
// divide the sphere into (cuts[0].size() + 1) x (cuts[1].size() + 1) x (cuts[2].size() + 1)
// pieces; their volumes are written to volumes in C order (the z piece fastest).
void sphereCutVolumes(const Eigen::Vector3d& centre, double radius, const std::vector<double> (&cuts)[3], std::vector<double>& volumes);

// sphereCutVolumes where no axis has more than one cut (every sphere in cells at least as wide as
// itself), on fixed arrays: axis a is cut at at[a] where cut[a]; the 2^(cuts) volumes in C order.
void sphereOneCutVolumes(const Eigen::Vector3d& centre, double radius, const bool (&cut)[3], const double (&at)[3], double* volumes);

} // namespace sfe
