// Where the ranks of a distributed run hold particles, and what they exchange.
// Each rank stores only its own block, the cells of its particles padded by ghostBins layers (a
// rank with nothing stores one cell), so memory and the field update grow with what
// a rank holds, not with the grid. Only the own block gets complete per-cell sums:
//   - halo: the cells where two ranks' blocks overlap are exchanged point to point (4 doubles a
//     cell: volume and momentum);
//   - levels: each cell of a block is owned by the lowest rank whose block covers it, and the
//     per-level totals of the solve are summed over the owned cells with one reduction of a few
//     doubles per level of the union of the blocks; the cells no block holds are empty, and each
//     rank counts them alike from the reduced totals.
//   - a closed source mesh with volumeCorrection: rank 0, which measures the mesh, sends its mesh
//     fraction on its overlaps (1 double a cell), so every rank has the effective volumes.
// So the communication per field update grows with the halo and the level count, not the grid.
#pragma once

#include "FieldReducer.hpp"
#include "grid/GridGeometry.hpp"

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <vector>

namespace sfe {

class HaloLayout {
public:
	// own: this rank's block (used when holdsParticles). Collective: gathers every rank's block, and
	// whether it measures a source mesh.
	HaloLayout(const GridGeometry& whole, bool holdsParticles, const CellBlock& own, bool holdsMesh, const FieldReducer& reducer);
	// The block this rank stores: its own, or a single cell when it holds nothing.
	const CellBlock& storedBlock() const { return stored; }
	// The levels of the union of the ranks' blocks, which every rank's level vectors cover.
	int firstLevel() const { return levelFirst; }
	int levelCount() const { return levels; }
	bool owns(std::int64_t storedCell) const { return owned[storedCell] != 0; }
	// Whether the whole grid's cell ijk is in some rank's block (else it is empty).
	bool inSomeBlock(const std::array<int, 3>& ijk) const;
	// Whether this rank adds the terms of the cells no block holds (rank 0 does).
	bool countsOutside() const { return rank == 0; }
	// Adds the other ranks' partial sums on the overlaps of the blocks: afterwards every cell of
	// this rank's own block holds the sum over all ranks. Collective.
	void completeCellSums(const FieldReducer& reducer, std::vector<double>& volume, std::vector<Eigen::Vector3d>& momentum) const;
	// The same for one value a cell (1 double a cell on the halo), and for a vector a cell (3). Collective.
	void completeCellSums(const FieldReducer& reducer, std::vector<double>& values) const;
	void completeCellSums(const FieldReducer& reducer, std::vector<Eigen::Vector3d>& vectors) const;
	// Whether some rank measures a source mesh (rank 0, the master, under yade.mpy).
	bool anyMesh() const { return meshOnSomeRank; }
	// The doubles this rank sent on the halo since the layout was made, at its field update (for the benchmark).
	std::size_t haloValues() const { return sentValues; }

private:
	int rank {0};
	bool meshOnSomeRank {false};
	mutable std::size_t sentValues {0};
	// Sends pack(c, width doubles) of each overlap cell c to the rank sharing it, and hands what it
	// receives for c to add(c, width doubles).
	template <class Pack, class Add> void exchangeOverlaps(const FieldReducer& reducer, int width, Pack pack, Add add) const;
	std::vector<std::optional<CellBlock>> blocks; // per rank; none: it holds nothing
	CellBlock stored;
	int levelFirst {0}, levels {1};
	std::vector<std::uint8_t> owned;                     // per stored cell
	std::vector<std::vector<std::int64_t>> overlapCells; // per rank: stored cells shared with it, in C order
};

// A layout with the reducer of the current call: what the binning, the level solve and the
// pressure gradient need of a distributed run (nullptr: serial, every cell owned, no collective).
struct HaloView {
	HaloView(const HaloLayout& l, const FieldReducer& r) : layout(l), reducer(r) { }
	const HaloLayout& layout;
	const FieldReducer& reducer;
	bool owns(std::int64_t storedCell) const { return layout.owns(storedCell); }
	bool countsOutside() const { return layout.countsOutside(); }
	void sum(std::vector<double>& values) const { reducer.sum(values.data(), values.size()); }
};

inline bool ownsCell(const HaloView* halo, std::int64_t storedCell) { return !halo || halo->owns(storedCell); }
inline bool countsOutside(const HaloView* halo) { return !halo || halo->countsOutside(); }

} // namespace sfe
