// The registry of flow models, built from the FlowModel variant as the drag laws' is from DragLaw:
// every alternative is registered and named, names parse back to their model, and an unknown name
// lists every valid one.
#include "step/FluidModel.hpp"
#include "ChangeSettings.hpp"
#include "flow/FlowModel.hpp"

#include <gtest/gtest.h>

#include <set>
#include <stdexcept>
#include <string>
#include <variant>

namespace {

using sfe::FlowModel;

template <std::size_t... I> std::set<std::size_t> parsedAlternatives(std::index_sequence<I...>)
{
	std::set<std::size_t> indices;
	(indices.insert(sfe::makeFlowModel(std::variant_alternative_t<I, FlowModel>::name).index()), ...);
	return indices;
}

TEST(FlowModelRegistry, EveryAlternativeIsRegisteredAndNamed)
{
	const auto names = sfe::flowModelNames();
	EXPECT_EQ(names.size(), std::variant_size_v<FlowModel>);
	EXPECT_EQ(std::set<std::string>(names.begin(), names.end()).size(), names.size()) << "a name is given twice";
	for (const auto& name : names) {
		EXPECT_FALSE(name.empty());
		EXPECT_EQ(sfe::flowModelName(sfe::makeFlowModel(name)), name);
	}
	// Each alternative's own name parses to that alternative.
	EXPECT_EQ(parsedAlternatives(std::make_index_sequence<std::variant_size_v<FlowModel>> {}).size(), std::variant_size_v<FlowModel>);
	for (std::size_t i = 0; i < names.size(); ++i) EXPECT_EQ(sfe::makeFlowModel(names[i]).index(), i) << names[i];
}

// The reference model is the variant's first alternative: the default of a FlowModel and of FluidModel.
TEST(FlowModelRegistry, TheLevelModelComesFirst)
{
	const auto names = sfe::flowModelNames();
	ASSERT_GE(names.size(), 2u);
	EXPECT_EQ(names[0], "level");
	EXPECT_EQ(names[1], "pressure");
	EXPECT_TRUE(std::holds_alternative<sfe::LevelFlow>(FlowModel {}));
}

// What each model declares of itself for the host, one entry a model in registry order: the level
// model balances each level in closed form and reads no setting of its own; the pressure model
// solves a system and alone reads inflowMask.
TEST(FlowModelRegistry, EachModelDeclaresWhatTheHostReadsOfIt)
{
	const auto traits = sfe::flowModelTraits();
	const auto names = sfe::flowModelNames();
	ASSERT_EQ(traits.size(), names.size());
	for (std::size_t i = 0; i < names.size(); ++i) {
		EXPECT_EQ(traits[i].name, names[i]);
		EXPECT_FALSE(traits[i].unbalancedLevels.empty()) << names[i];
		EXPECT_GT(traits[i].description.size(), 10u) << names[i];
	}
	EXPECT_FALSE(traits[0].solvesSystem);
	EXPECT_TRUE(traits[0].parameters.empty());
	EXPECT_TRUE(traits[0].unbalancedMeansBlocked);
	EXPECT_TRUE(traits[1].solvesSystem);
	EXPECT_EQ(traits[1].parameters, std::vector<std::string> {"inflowMask"});
	EXPECT_FALSE(traits[1].unbalancedMeansBlocked);
}

TEST(FlowModelRegistry, UnknownNameListsEveryValidName)
{
	std::string valid;
	for (const auto& name : sfe::flowModelNames()) valid += (valid.empty() ? "" : ", ") + name;
	EXPECT_EQ(valid.rfind("level, pressure", 0), 0u) << valid;
	try {
		sfe::makeFlowModel("x");
		FAIL() << "makeFlowModel(\"x\") did not throw";
	} catch (const std::invalid_argument& e) {
		EXPECT_EQ(std::string(e.what()), "flowModel: unknown 'x'; valid: " + valid);
	}
	EXPECT_THROW(sfe::makeFlowModel(""), std::invalid_argument);
	EXPECT_THROW(sfe::makeFlowModel("Level"), std::invalid_argument); // names are exact
}

TEST(FlowModelRegistry, TheModelNamedAgainKeepsItsSettings)
{
	sfe::FluidModel m;
	EXPECT_EQ(sfe::flowModelName(m.flowModel()), "level"); // the default
	auto name = [&](const char* flowModel) { changeSettings(m, [&](sfe::ModelSettings& s) { s.flowModel = flowModel; }); };
	name("pressure");
	m.setInflowMask({0.5});
	name("pressure");
	EXPECT_EQ(std::get<sfe::PressureFlow>(m.flowModel()).inflowMask, std::vector<double> {0.5});
	EXPECT_THROW(name("nope"), std::invalid_argument);
	EXPECT_TRUE(std::holds_alternative<sfe::PressureFlow>(m.flowModel())); // a refused name changes nothing
	EXPECT_EQ(m.settings().flowModel, "pressure");
	name("level");
	EXPECT_TRUE(std::holds_alternative<sfe::LevelFlow>(m.flowModel()));
	EXPECT_EQ(m.solveReport(), nullptr); // the level model solves no linear system
}

} // namespace
