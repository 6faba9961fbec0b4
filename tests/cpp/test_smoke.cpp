#include "FluidModel.hpp"
#include <gtest/gtest.h>
TEST(Smoke, Builds) { sfe::FluidModel m; EXPECT_FALSE(m.hasGrid()); }
