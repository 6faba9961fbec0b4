// Fluid pressure gradient (doc/model.md section 7, buoyancy='pressureGradient'); in the level model
// per level along d:
//   eps_k dp/dd = eps_k rho_f g.e_d - (sum of the drag on the level's particles).e_d / V_k,
// with eps_k the level's mean fluid fraction and V_k its volume, applied to each particle as
// -V_p dp/dd e_d. It carries the hydrostatic buoyancy and the weight the drag hands to the fluid;
// hindered settling follows Richardson-Zaki only with it.
#pragma once

#include "grid/FieldInterpolation.hpp"
#include "FluidField.hpp"
#include "parallel/HaloLayout.hpp"
#include "step/ParticleSet.hpp"

#include <vector>

namespace sfe {

// With FieldInterpolation::cell a particle's drag counts in the level (cell) of its centre and it
// feels that level's (cell's) gradient; with trilinear both go through the same hat weights
// (FieldInterpolation.hpp), so the force is continuous across faces and the sum of the pressure
// forces is unchanged by the spreading. `smoothing` passes of FieldSmoothing go over the drag of the
// levels (cells) as over the binned particle volume, so that the two stay alike.

// dp/dd per level of the whole grid [Pa/m] from the drag in `force` (drag only, no buoyancy yet).
// A level with no fluid keeps the hydrostatic value rho_f g.e_d. levelRegionCells: the region
// cells of each level (empty: every cell of the level). The fluid volume of the block's levels is
// the solve's (FluidField::levelFluidVolume). In a distributed run (halo) the drag of each level is
// summed over the ranks.
std::vector<double> levelPressureGradient(const GridGeometry& grid, const FluidField& field, const ParticleSet& particles,
                                          const std::vector<Eigen::Vector3d>& force, const std::vector<double>& levelRegionCells,
                                          double fluidDensity, double gravityAlongAxis, FieldInterpolation interpolation, int smoothing,
                                          const HaloView* halo = nullptr);

// The pressure model's gradient, per cell of the field [Pa/m]:
//   eps_c grad p_c = eps_c rho_f g - (sum of the drag on the cell's particles) / V_c,
// from the drag in `force`; a cell with no fluid keeps the hydrostatic rho_f g. In a distributed
// run (halo) each cell's drag is summed over the ranks, which all store the whole grid.
std::vector<Eigen::Vector3d> cellPressureGradient(const GridGeometry& grid, const FluidField& field, const ParticleSet& particles,
                                                  const std::vector<Eigen::Vector3d>& force, double fluidDensity, const Eigen::Vector3d& gravity,
                                                  FieldInterpolation interpolation, int smoothing, const HaloView* halo = nullptr);

// The level values of cell gradients, for output: per level of the field's grid, the mean of the
// cells' component along d weighted by their fluid volume (which sums the same balance over the
// level), and rho_f g.e_d for a level with no fluid.
std::vector<double> levelMeanOfCellGradient(const FluidField& field, const std::vector<Eigen::Vector3d>& cellGradient, double hydrostatic);

// force[p] += -V_p grad p of the particle's cell, for every particle inside the region (each in a
// stored cell: the pressure model stores the whole grid).
void addPressureForce(const GridGeometry& grid, const FluidField& field, const ParticleSet& particles, const std::vector<Eigen::Vector3d>& cellGradient,
                      FieldInterpolation interpolation, std::vector<Eigen::Vector3d>& force);

// force[p] += -V_p dp/dd e_d for every particle inside the region.
void addPressureForce(const GridGeometry& grid, const ParticleSet& particles, const std::vector<double>& gradient,
                      FieldInterpolation interpolation, std::vector<Eigen::Vector3d>& force);

} // namespace sfe
