// Which cells of the grid a flow model stores and solves.
#pragma once

namespace sfe {

// occupiedBlock: the block of the cells that hold particles and mesh, padded (FluidModel), the
// empty cells off it taking their level's velocity; in a distributed run each rank stores its own
// block and the levels are summed over the ranks.
// wholeGrid: every cell, as the fluid goes around the particles through cells that hold none; in a
// distributed run every rank stores and solves the whole grid, its cell sums and the mesh terms
// completed with all the others.
enum class FlowStorage { occupiedBlock, wholeGrid };

} // namespace sfe
