// Per-cell fields of the simplified fluid model, stored on a block of the grid (C order over the
// block): FluidModel keeps only the block that holds particles and mesh. A cell outside the block
// is empty (lambda = 0, no mesh) and open, so its fluid velocity is that of its level's empty cells.
// The per-level vectors cover a range of the whole grid's levels: the block's own, or in a
// distributed run those of the union of all ranks' blocks, so that every rank indexes the level
// totals alike while it stores the cells of its own block only.
#pragma once

#include "grid/GridGeometry.hpp"
#include "grid/OccupiedCells.hpp"

#include <cstdint>
#include <vector>

namespace sfe {

// The smallest fluid fraction of a cell (of its volume V_c), and of a level's open area (of the
// level's area in the region), that counts as open. Below it the fraction is round-off: sigma_c
// sums the projected areas of many facet pieces, each exact to about 1e-16 of A, so a surface that
// covers a cell leaves 1 - sigma_c of that size, and a level flux divided by it would have no
// physical bound. 1e-9 is far above that round-off (a million pieces per cell) and far below any
// opening the grid resolves (a closed mesh's sampled fraction steps by 1/meshSamples^3); it is the
// tolerance the mesh measurement already uses for vertices and faces.
constexpr double openTolerance = 1e-9;

struct FluidField {
	CellBlock block; // where the per-cell vectors live; block.grid is the grid they are indexed on
	std::vector<double> particleVolume;            // sum of V_p of the centres in the cell [m^3]
	std::vector<double> effectiveVolume;           // V_c^eff [m^3]
	std::vector<double> volumeFraction;            // lambda_c, clipped to [0, volumeFractionMax]
	std::vector<Eigen::Vector3d> particleVelocity; // vbar_c, volume-weighted [m/s]
	std::vector<double> fluidVelocity;             // u_c along the flow direction [m/s], in both flow models
	// u_c, all three components [m/s], of a flow model whose fluid moves in three dimensions (the
	// pressure model); its d component is fluidVelocity. Empty in one whose fluid moves along d only.
	std::vector<Eigen::Vector3d> fluidVelocityVector;
	std::vector<std::uint8_t> closed;              // 1: lambda_c >= volumeFractionThreshold
	// voidFractionRefinement > 1: lambda on the block's cells split along each axis (FineVoidFraction),
	// what the drag law sees at the particle; empty: lambda_c.
	GridGeometry fineGrid;
	std::vector<double> fineVolumeFraction;
	double fineVolumeFractionMax {1}; // its clip (volumeFractionMax), which what a particle sees of it keeps too
	// Mesh source term (sigma_c, W_c); empty means no source mesh, and the solver skips it.
	std::vector<double> meshFraction, meshVelocity;
	// volumeCorrection: the part of each cell inside the region (empty: 1), and whether the closed
	// mesh's interior is taken out of the effective volume (then not subtracted again from eps).
	std::vector<double> regionFraction;
	bool meshInEffectiveVolume {false};
	std::int64_t clippedCells {0};
	// The cells that hold particles or lie partly off the region: the passes that skip empty cells read them.
	OccupiedCells occupied;
	// The range's first level, of the whole grid; level k of the per-level vectors is its level
	// firstLevel + k.
	int firstLevel {0};
	// Per level: the region cells (sum of inRegion) of the whole level (empty: the block is the
	// whole grid), set before the solve.
	std::vector<double> levelRegionCells;
	// Per level, written by the solve: the region cells of the level that no rank's block holds,
	// which count as empty open cells (empty: none), and the velocity G_k of an empty open cell.
	std::vector<double> outsideRegionCells, emptyCellVelocity;
	// Per level: its fluid volume, sum of V_c fluidFraction(c) with the cells off the blocks
	// included [m^3], written by the solve (the pressure gradient divides by it).
	std::vector<double> levelFluidVolume;
	double emptyLevelVelocity {0}; // u in a level with no particle and no mesh: the inflow velocity U
	// The pressure model: the region cells of the lower face that take the inflow (inflowMask times
	// the region fraction), so that every level carries U A inflowCells. Negative in the level model,
	// where each level carries U A times its own region cells.
	double inflowCells {-1};

	// A field over the whole grid (a single block).
	void resize(const GridGeometry& grid) { resize(CellBlock(grid)); }
	// A block with its own levels, or the levels [levelFirst, levelFirst + levels) of the whole grid.
	void resize(const CellBlock& newBlock) { resize(newBlock, newBlock.firstLevel(), newBlock.grid.levelCount()); }
	void resize(const CellBlock& newBlock, int levelFirst, int levels)
	{
		block = newBlock;
		const GridGeometry& grid = block.grid;
		firstLevel = levelFirst;
		levelRegionCells.clear();
		outsideRegionCells.clear();
		levelFluidVolume.clear();
		emptyCellVelocity.assign(levels, 0.0);
		const auto n = std::size_t(grid.cellCount());
		particleVolume.assign(n, 0.0);
		effectiveVolume.assign(n, grid.cellVolume());
		volumeFraction.assign(n, 0.0);
		particleVelocity.assign(n, Eigen::Vector3d::Zero());
		fluidVelocity.assign(n, 0.0);
		fluidVelocityVector.clear();
		closed.assign(n, 0);
		fineVolumeFraction.clear();
		clippedCells = 0;
		occupied.reset(n);
	}
	bool hasMesh() const { return !meshFraction.empty(); }
	bool hasFineVoidFraction() const { return !fineVolumeFraction.empty(); }
	// Whether fluidVelocityVector holds every stored cell, as a model of three components writes it.
	bool holdsVelocityVector() const { return fluidVelocityVector.size() == fluidVelocity.size(); }
	double sigma(std::int64_t c) const { return hasMesh() ? meshFraction[c] : 0.0; }
	double meshFlux(std::int64_t c) const { return hasMesh() ? meshFraction[c] * meshVelocity[c] : 0.0; }
	double inRegion(std::int64_t c) const { return regionFraction.empty() ? 1.0 : regionFraction[c]; }
	// f_c = V_c^eff / V_c. The flux terms below are all fractions of the whole cell volume, so a
	// level balance weighs every cell by its area A; without volumeCorrection f_c = 1 and they
	// reduce to eps = 1 - lambda - sigma and lambda vbar.
	double openFraction(std::int64_t c) const { return std::max(0.0, inRegion(c) - (meshInEffectiveVolume ? sigma(c) : 0.0)); }
	// A fraction below openTolerance is none: the cell carries no fluid and is filled by what is in it.
	double fluidFraction(std::int64_t c) const
	{
		const double eps = openFraction(c) * (1.0 - volumeFraction[c]) - (meshInEffectiveVolume ? 0.0 : sigma(c));
		return eps < openTolerance ? 0.0 : eps;
	}
	double particleFraction(std::int64_t c) const { return openFraction(c) * volumeFraction[c]; }
	// The volume-weighted mean velocity of what fills cell c, its particles (vbar) and its mesh (W
	// along d): the fluid velocity of a cell whose balance has no solution. 0 where it holds neither,
	// so that such a cell's velocity is always defined.
	Eigen::Vector3d contentVelocity(std::int64_t c, int axis) const
	{
		const double particles = particleFraction(c), mesh = sigma(c), filled = particles + mesh;
		if (!(filled > 0)) return Eigen::Vector3d::Zero();
		Eigen::Vector3d v = particles * particleVelocity[c];
		v[axis] += meshFlux(c);
		return v / filled;
	}
	double outsideCells(int level) const { return outsideRegionCells.empty() ? 0.0 : outsideRegionCells[level]; }
	int levelCount() const { return int(emptyCellVelocity.size()); }
	// f(stored cell) for every cell of the block in level k of the range (none where the block has no such level).
	template <class F> void forEachCellOfLevel(int k, F&& f) const
	{
		const int s = k + firstLevel - block.firstLevel();
		if (s >= 0 && s < block.grid.levelCount()) block.grid.forEachCellOfLevel(s, f);
	}
	// u of an empty open cell in the whole grid's level k, on the block or off it.
	double emptyCellVelocityOfLevel(int wholeLevel) const
	{
		const int k = wholeLevel - firstLevel;
		return k >= 0 && k < int(emptyCellVelocity.size()) ? emptyCellVelocity[k] : emptyLevelVelocity;
	}
	// lambda of the whole grid's cell ijk: 0 off the block, where every cell is empty.
	double volumeFractionAt(const std::array<int, 3>& ijk) const { return block.contains(ijk) ? volumeFraction[block.index(ijk)] : 0.0; }
};

} // namespace sfe
