// The set of flow models. Adding a model means adding its header (and source) and one entry to
// FlowModel below; the registry of names (and the "valid: ..." list in errors) is built from this
// variant, and FluidModel and the drag reach a model only through what each one declares:
//   name                      its flowModel name;
//   description               what it is, in a few words (flowModel's help);
//   storage                   the cells it stores and solves (FlowStorage);
//   velocityComponents        1: it writes fluidVelocity, along d; 3: also fluidVelocityVector;
//   solvesSystem              whether an update solves a linear system over the cells;
//   parameters                the settings only it reads (refused under another model);
//   unbalancedLevels, unbalancedMeansBlocked   what a level its solve leaves unbalanced means;
//   checkGrid(grid)           throws where it cannot run on the grid;
//   solve(stored, flow, field, halo)   the fluid velocity of every stored cell, and its LevelReport;
//   solveReport()             its last linear solve, nullptr when it solves none;
//   addVelocityOfCell, addVelocityAt, addFluxAt   the fluid velocity the drag reads at a particle;
//   addPressureForce(in, force)        the force of buoyancy='pressureGradient', and dp/dd per level;
// and its own settings and state as members (the pressure model's inflowMask and solver).
#pragma once

#include "FlowStorage.hpp"
#include "LevelFlow.hpp"
#include "PressureFlow.hpp"

#include <array>
#include <string>
#include <variant>
#include <vector>

namespace sfe {

using FlowModel = std::variant<LevelFlow, PressureFlow>;

// Names of the models, in registry order.
std::vector<std::string> flowModelNames();
// Default-constructed model by name; throws std::invalid_argument "flowModel: unknown 'X'; valid: ...".
FlowModel makeFlowModel(const std::string& name);
std::string flowModelName(const FlowModel& model);
FlowStorage flowStorage(const FlowModel& model);
int fluidVelocityComponents(const FlowModel& model);

// What each model declares of itself for the host, in registry order.
struct FlowModelTraits {
	std::string name;
	std::string description;
	bool solvesSystem {false};
	std::vector<std::string> parameters;
	std::string unbalancedLevels;
	bool unbalancedMeansBlocked {false};
};
std::vector<FlowModelTraits> flowModelTraits();

} // namespace sfe
