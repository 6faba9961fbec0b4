// The parameters each drag law declares: the registry's table names them in order, each default is
// one its range accepts (or none, for a parameter that must be given), a value set by keyword is the
// one read back, and a value out of range or a keyword the law does not read is refused by name.
#include "drag/DragLaw.hpp"

#include <gtest/gtest.h>

#include <map>

using namespace sfe;

namespace {
std::map<std::string, std::vector<std::string>> declaredNames()
{
	std::map<std::string, std::vector<std::string>> names;
	for (const auto& [law, parameters] : lawParameters())
		for (const ParameterDeclaration& p : parameters) names[law].push_back(p.name);
	return names;
}

// A value of `range` other than its default: its first word, or numbers just inside it.
ParameterValue acceptedValue(const ParameterRange& range)
{
	if (!range.words.empty()) return {range.words.back(), {}};
	return {{}, std::vector<double>(range.count, std::isfinite(range.lower) ? range.lower + 0.25 : 0.5)};
}
}

TEST(LawParameters, TheTableListsEveryLawAndItsParametersInOrder)
{
	const LawParameterTable table = lawParameters();
	std::vector<std::string> laws;
	for (const auto& entry : table) laws.push_back(entry.first);
	EXPECT_EQ(laws, dragLawNames());
	const std::map<std::string, std::vector<std::string>> names = declaredNames();
	EXPECT_EQ(names.at("constCd"), (std::vector<std::string> {"Cd"}));
	EXPECT_EQ(names.at("Zastawny"), (std::vector<std::string> {"zastawnyCoefficients", "symmetryAxis"}));
	EXPECT_EQ(names.count("SchillerNaumann"), 0u);
	EXPECT_EQ(names.count("DiFelice"), 0u);
}

// A parameter is an engine attribute of its own name: no two laws may declare the same one, and each
// says what it is (its help text).
TEST(LawParameters, EachNameIsDeclaredOnceWithItsHelp)
{
	std::map<std::string, std::string> owner;
	for (const auto& [law, parameters] : lawParameters())
		for (const ParameterDeclaration& p : parameters) {
			EXPECT_TRUE(owner.emplace(p.name, law).second) << p.name << " declared by " << owner[p.name] << " and " << law;
			EXPECT_GT(std::string(p.help).size(), 10u) << law << " " << p.name;
		}
	const auto descriptions = dragLawDescriptions();
	ASSERT_EQ(descriptions.size(), dragLawNames().size());
	for (std::size_t i = 0; i < descriptions.size(); ++i) {
		EXPECT_EQ(descriptions[i].first, dragLawNames()[i]);
		EXPECT_GT(descriptions[i].second.size(), 10u) << descriptions[i].first;
	}
}

TEST(LawParameters, EachDefaultIsAcceptedOrMustBeGiven)
{
	for (const auto& [law, parameters] : lawParameters())
		for (const ParameterDeclaration& p : parameters) {
			if (p.defaultValue.unset() && !p.range.optional)
				EXPECT_THROW(p.range.check(p.name, p.defaultValue), std::invalid_argument) << law << " " << p.name;
			else
				EXPECT_NO_THROW(p.range.check(p.name, p.defaultValue)) << law << " " << p.name;
		}
	EXPECT_THROW(checkLawParameters(makeDragLaw("constCd")), std::invalid_argument); // Cd has no default
	EXPECT_NO_THROW(checkLawParameters(makeDragLaw("Zastawny")));
}

TEST(LawParameters, AValueSetByKeywordIsTheOneReadBack)
{
	for (const auto& [name, parameters] : lawParameters())
		for (const ParameterDeclaration& p : parameters) {
			DragLaw law = makeDragLaw(name);
			const ParameterValue v = acceptedValue(p.range);
			setLawParameter(law, p.name, v);
			const ParameterValue back = lawParameter(law, p.name);
			if (v.word.empty())
				EXPECT_EQ(back.numbers, v.numbers) << name << " " << p.name;
			else
				EXPECT_FALSE(back.unset()) << name << " " << p.name;
		}
	DragLaw zastawny = makeDragLaw("Zastawny");
	setLawParameter(zastawny, "zastawnyCoefficients", {"ellipsoid5:2", {}});
	EXPECT_EQ(std::get<Zastawny>(zastawny).a, Zastawny::ellipsoid5to2);
	setLawParameter(zastawny, "symmetryAxis", {{}, {0, 0, 2}});
	EXPECT_EQ(*std::get<Zastawny>(zastawny).symmetryAxis, Eigen::Vector3d(0, 0, 2));
	setLawParameter(zastawny, "symmetryAxis", {});
	EXPECT_FALSE(std::get<Zastawny>(zastawny).symmetryAxis.has_value());
	DragLaw constant = makeDragLaw("constCd");
	setLawParameter(constant, "Cd", {{}, {0.44}});
	EXPECT_EQ(std::get<ConstantCd>(constant).Cd, 0.44);
}

TEST(LawParameters, AValueOutOfRangeOrAnUnknownKeywordIsRefusedByName)
{
	auto message = [](DragLaw law, const std::string& name, const ParameterValue& v) {
		try {
			setLawParameter(law, name, v);
		} catch (const std::invalid_argument& e) {
			return std::string(e.what());
		}
		return std::string("accepted");
	};
	EXPECT_EQ(message(makeDragLaw("constCd"), "Cd", {{}, {0.0}}), "Cd: out of range; accepted: a number > 0");
	EXPECT_EQ(message(makeDragLaw("constCd"), "Cd", {}), "Cd: required; accepted: a number > 0");
	EXPECT_EQ(message(makeDragLaw("Zastawny"), "zastawnyCoefficients", {"sphere", {}}),
	          "zastawnyCoefficients: unknown 'sphere'; accepted: 'ellipsoid5:4', 'ellipsoid5:2', 9 numbers a0..a8");
	EXPECT_EQ(message(makeDragLaw("Zastawny"), "zastawnyCoefficients", {{}, {1, 2, 3}}),
	          "zastawnyCoefficients: expected 9 numbers; accepted: 'ellipsoid5:4', 'ellipsoid5:2', 9 numbers a0..a8");
	EXPECT_EQ(message(makeDragLaw("Zastawny"), "symmetryAxis", {{}, {0, 0, 0}}),
	          "symmetryAxis: must not be all zero; accepted: 3 numbers (x, y, z), not all zero, or None");
	EXPECT_EQ(message(makeDragLaw("Zastawny"), "symmetryAxis", {{}, {0, NAN, 1}}),
	          "symmetryAxis: out of range; accepted: 3 numbers (x, y, z), not all zero, or None");
	EXPECT_EQ(message(makeDragLaw("SchillerNaumann"), "Cd", {{}, {0.4}}), "Cd: dragLaw='SchillerNaumann' does not read it (its parameters: none)");
	EXPECT_EQ(message(makeDragLaw("Zastawny"), "Cd", {{}, {0.4}}),
	          "Cd: dragLaw='Zastawny' does not read it (its parameters: zastawnyCoefficients, symmetryAxis)");
}
