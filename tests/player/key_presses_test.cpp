// KeyPresses: every press between two frames counts, whatever the frame rate; releases and
// key repeats are not presses; a frame takes its presses once.
#include "key_presses.h"

#include <gtest/gtest.h>

namespace cslf {
namespace {

constexpr int kKey5 = 53, kKeyC = 67;  // GLFW_KEY_5, GLFW_KEY_C

TEST(KeyPresses, APressAndReleaseWithinOneFrameStillCounts) {
    KeyPresses keys;
    keys.onKey(kKey5, true);   // pressed ...
    keys.onKey(kKey5, false);  // ... and released before the frame looks
    const auto frame = keys.takeFrame();
    EXPECT_EQ(frame[kKey5], 1);
    EXPECT_EQ(keys.takeFrame()[kKey5], 0);  // taken once
}

TEST(KeyPresses, EveryTapBetweenTwoFramesIsCountedAndOthersAreNot) {
    KeyPresses keys;
    for (int k = 0; k < 3; ++k) {
        keys.onKey(kKeyC, true);
        keys.onKey(kKeyC, false);
    }
    keys.onKey(kKey5, true);
    const auto frame = keys.takeFrame();
    EXPECT_EQ(frame[kKeyC], 3);
    EXPECT_EQ(frame[kKey5], 1);
    EXPECT_EQ(frame[kKey5 + 1], 0);
}

TEST(KeyPresses, HeldKeysAndUnknownKeysAreNotPresses) {
    KeyPresses keys;
    keys.onKey(kKeyC, true);
    EXPECT_EQ(keys.takeFrame()[kKeyC], 1);
    keys.onKey(kKeyC, false);  // a repeat (GLFW_REPEAT) or release is passed as not pressed
    EXPECT_EQ(keys.takeFrame()[kKeyC], 0);
    keys.onKey(-1, true);  // GLFW_KEY_UNKNOWN
    keys.onKey(KeyPresses::kMaxKey, true);
    const auto frame = keys.takeFrame();
    for (int k = 0; k < KeyPresses::kMaxKey; ++k) ASSERT_EQ(frame[k], 0) << k;
}

}  // namespace
}  // namespace cslf
