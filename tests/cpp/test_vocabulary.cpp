// The words of the settings the core names by words: each word parses to its value and back, the
// error lists every word in order, and each vocabulary names every value of its enum once.
#include "grid/CellStatistics.hpp"
#include "drag/DragAssembly.hpp"
#include "grid/FieldInterpolation.hpp"
#include "mesh/MeshSource.hpp"
#include "flow/PressureFlowSolver.hpp"

#include <gtest/gtest.h>

#include <set>

using namespace sfe;

namespace {
template <class V> void expectRoundTrip(const V& vocabulary, std::size_t values)
{
	std::set<int> seen;
	for (const auto& [word, value] : vocabulary.words) {
		EXPECT_EQ(vocabulary.parse(word), value) << word;
		EXPECT_STREQ(vocabulary.nameOf(value), word);
		seen.insert(int(value));
	}
	EXPECT_EQ(seen.size(), values) << vocabulary.setting; // every value named, none twice
}
}

TEST(Vocabulary, EachWordParsesToItsValueAndBack)
{
	expectRoundTrip(binningMethods, 3);
	expectRoundTrip(fieldInterpolations, 3);
	expectRoundTrip(pressureSolvers, 5);
	expectRoundTrip(meshRoles, 3);
	expectRoundTrip(dragIntegrations, 2);
	EXPECT_EQ(zastawnyShapes.parse("ellipsoid5:2"), Zastawny::ellipsoid5to2);
	EXPECT_STREQ(zastawnyShapes.nameOf(Zastawny::ellipsoid5to4), "ellipsoid5:4");
}

TEST(Vocabulary, AnUnknownWordIsRefusedWithEveryWordInOrder)
{
	try {
		pressureSolvers.parse("ILU");
		FAIL();
	} catch (const std::invalid_argument& e) {
		EXPECT_STREQ(e.what(), "pressureSolver: unknown 'ILU'; valid: auto, IC, GAMG, BoomerAMG, GMG");
	}
	EXPECT_EQ(fieldInterpolations.names(), (std::vector<std::string> {"auto", "trilinear", "cell"}));
	EXPECT_THROW(binningMethods.parse("Centroid"), std::invalid_argument); // words are exact
}
