// The field as the whole grid shows it, for output and checks, not for the step (O(grid)): the
// stored block expanded, the cells off it filled in as empty ones; the cells a rank's values are
// the ones to read; the flux residual of every level.
#pragma once

#include "flow/FlowModel.hpp"
#include "grid/RegionFractions.hpp"
#include "parallel/HaloLayout.hpp"

#include <optional>
#include <vector>

namespace sfe {

// A model of three components has the vector of every cell; where the field holds none (not yet
// solved by this model), the fluid moves along d. regionFraction: volumeCorrection's, else empty.
FluidField expandField(const FluidField& field, const GridGeometry& whole, const FlowModel& flowModel, const std::vector<double>& regionFraction);
// Per cell of the whole grid, 1 where this rank's fields are the ones to read: every cell when
// serial (no halo); in a distributed run the cells it owns, and on rank 0 the cells no rank's block
// holds too.
std::vector<std::uint8_t> ownedCells(const FluidField& field, const GridGeometry& whole, const std::optional<HaloLayout>& halo);
// levelFluxResidual over the whole grid's levels (0 for levels off the block). Collective with a halo.
std::vector<double> wholeLevelResiduals(const FluidField& field, const GridGeometry& whole, const FlowParameters& flow, const HaloView* halo);

} // namespace sfe
