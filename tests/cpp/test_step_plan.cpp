// The step plan: which steps run natively, and why each other one enters Python, in the order
// StepReason gives.
#include "step/StepPlan.hpp"

#include <gtest/gtest.h>

using namespace sfe;

TEST(StepPlan, EveryReasonHasItsNameAndNamesParseBack)
{
	ASSERT_EQ(int(stepReasonNames().size()), stepReasonCount);
	for (int k = 0; k < stepReasonCount; ++k) EXPECT_EQ(int(stepReasonFromName(stepReasonNames()[k])), k);
	try {
		stepReasonFromName("often");
		FAIL();
	} catch (const std::invalid_argument& e) {
		EXPECT_NE(std::string(e.what()).find("unknown 'often'; valid: native, first"), std::string::npos) << e.what();
	}
}

TEST(StepPlan, AnUnarmedPlanSaysWhyAndAnArmedOneRunsTheStepsThatFollow)
{
	StepPlan plan;
	EXPECT_EQ(plan.reasonAt(0, true, 10, 0), StepReason::first);
	plan.stay(StepReason::predicateRegion);
	EXPECT_EQ(plan.reasonAt(1, true, 10, 0), StepReason::predicateRegion);
	plan.arm(10, 100, 5, false, 200, StepReason::gravity, 3);
	EXPECT_EQ(plan.reasonAt(101, true, 10, 3), StepReason::native);
	EXPECT_EQ(plan.reasonAt(101, true, 10, 4), StepReason::settings);
	EXPECT_EQ(plan.reasonAt(101, false, 10, 3), StepReason::scene);
	EXPECT_EQ(plan.reasonAt(101, true, 11, 3), StepReason::bodyCount);
	EXPECT_EQ(plan.reasonAt(102, true, 10, 3), StepReason::gap);
	EXPECT_EQ(plan.reasonAt(100, true, 10, 3), StepReason::gap); // the same iteration again (a failed step)
	plan.lastIteration = 199;
	EXPECT_EQ(plan.reasonAt(200, true, 10, 3), StepReason::gravity);
	// The first reason that holds is the one given.
	EXPECT_EQ(plan.reasonAt(200, false, 11, 4), StepReason::settings);
}

TEST(StepPlan, AFieldUpdateThatNeedsPythonGoesThereOnItsScheduleOnly)
{
	StepPlan plan;
	plan.arm(10, 8, 5, true, LONG_MAX, StepReason::recorder, 0);
	EXPECT_EQ(plan.reasonAt(9, true, 10, 0), StepReason::native);
	plan.lastIteration = 9;
	EXPECT_EQ(plan.reasonAt(10, true, 10, 0), StepReason::fieldUpdate);
	EXPECT_TRUE(StepPlan::fieldDue(10, 5) && !StepPlan::fieldDue(11, 5) && StepPlan::fieldDue(0, 5));
	EXPECT_TRUE(StepPlan::follows(9, 10) && !StepPlan::follows(LONG_MIN, LONG_MIN + 1) && !StepPlan::follows(9, 9));
	EXPECT_THROW(plan.arm(10, 8, 0, false, LONG_MAX, StepReason::gravity, 0), std::invalid_argument);
}

TEST(StepCounts, CountEachReasonApart)
{
	StepCounts counts;
	counts.add(StepReason::native);
	counts.add(StepReason::native);
	counts.add(StepReason::gravity);
	EXPECT_EQ(counts[StepReason::native], 2);
	EXPECT_EQ(counts[StepReason::gravity], 1);
	EXPECT_EQ(counts[StepReason::first], 0);
}
