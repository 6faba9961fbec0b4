// The group's particles as contiguous arrays. Membership (ids, radii) is set when the group is
// refreshed; the state arrays are filled by a bridge at every step.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

namespace sfe {

struct ParticleSet {
	std::vector<int> ids;
	std::vector<double> radius;
	std::vector<double> mass; // [kg]; empty or 0: unknown (explicit drag, no response time)

	std::vector<Eigen::Vector3d> position, velocity;
	std::vector<Eigen::Quaterniond> orientation; // filled only when the law needs it
	std::vector<std::uint8_t> present;           // 0: the body is gone from the scene
	// The force YADE already holds for the body when the engine runs (contacts): implicit drag only;
	// empty otherwise.
	std::vector<Eigen::Vector3d> otherForce;
	// Cell holding the centre, as an index of the stored block; outsideRegion or outsideBlock.
	std::vector<std::int64_t> cell;
	std::vector<int> level; // level of the whole grid holding the centre, -1 outside the region
	static constexpr std::int64_t outsideRegion = -1;
	static constexpr std::int64_t outsideBlock = -2; // in the region, in an empty cell off the block

	std::size_t size() const { return ids.size(); }
	bool inRegion(std::size_t p) const { return cell[p] != outsideRegion; }

	// Counts the groups set: what a state source learned of the group's bodies holds for one count.
	std::uint64_t generation {0};

	void setMembers(std::vector<int> newIds, std::vector<double> newRadius, std::vector<double> newMass = {})
	{
		++generation;
		ids = std::move(newIds);
		radius = std::move(newRadius);
		mass = std::move(newMass);
		const std::size_t n = ids.size();
		position.assign(n, Eigen::Vector3d::Zero());
		velocity.assign(n, Eigen::Vector3d::Zero());
		orientation.assign(n, Eigen::Quaterniond::Identity());
		present.assign(n, 1);
		cell.assign(n, outsideRegion);
		level.assign(n, -1);
	}
	double maxDiameter() const
	{
		double d = 0;
		for (double r : radius) d = std::max(d, 2 * r);
		return d;
	}
	static double volumeOf(double r) { return 4.0 / 3.0 * M_PI * r * r * r; }
};

} // namespace sfe
