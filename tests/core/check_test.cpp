// Invariant checks (cslf/check.h): a failed check names where, the expression and both values.
#include "cslf/check.h"

#include <cstdint>

#include <gtest/gtest.h>

namespace cslf {
namespace {

int evaluations = 0;
int counted(int v) {
    ++evaluations;
    return v;
}

TEST(CheckDeathTest, ComparisonPrintsWhereTheExpressionAndBothValues) {
    const int tiles = 3, layers = 2;
    EXPECT_DEATH(CSLF_CHECK_EQ(tiles * tiles, layers + 5),
                 "check_test\\.cpp:[0-9]+: check failed: tiles \\* tiles == layers \\+ 5 with "
                 "tiles \\* tiles = 9, layers \\+ 5 = 7");
    const std::uint8_t small = 7;
    EXPECT_DEATH(CSLF_CHECK_GT(small, 8),
                 "small > 8 with small = 7, 8 = 8");  // a number, not a char
    EXPECT_DEATH(CSLF_CHECK(tiles < layers), "check failed: tiles < layers");
}

TEST(Check, PassingChecksEvaluateEachOperandOnce) {
    evaluations = 0;
    CSLF_CHECK_LT(counted(1), counted(2));
    CSLF_CHECK_NE(counted(1), counted(2));
    CSLF_CHECK_LE(counted(2), counted(2));
    CSLF_CHECK_GE(counted(2), counted(2));
    CSLF_CHECK(counted(1) == 1);
    EXPECT_EQ(evaluations, 9);
}

TEST(Check, DebugChecksAreCompiledOutWithNdebug) {
    evaluations = 0;
    CSLF_DCHECK_EQ(counted(1), counted(1));
    CSLF_DCHECK(counted(1) == 1);
#ifdef NDEBUG
    EXPECT_EQ(evaluations, 0);
#else
    EXPECT_EQ(evaluations, 3);
    EXPECT_DEATH(CSLF_DCHECK_EQ(1, 2), "1 == 2 with 1 = 1, 2 = 2");
#endif
}

}  // namespace
}  // namespace cslf
