// Discrete key actions (mode keys, F, P, C, F12) as events, not as the key's state at frame
// time: at 10 FPS a tap shorter than a frame would otherwise be lost. GLFW's key callback
// records every press; the frame loop takes what arrived since the last frame.
#pragma once

#include <array>

namespace cslf {

class KeyPresses {
public:
    static constexpr int kMaxKey = 512;  // above GLFW_KEY_LAST (348)

    // From the key callback; pressed is action == GLFW_PRESS (repeats and releases are not
    // new presses).
    void onKey(int key, bool pressed) {
        if (pressed && key >= 0 && key < kMaxKey) ++count_[key];
    }

    // Once per frame: the keys pressed since the last call, each counted once per press.
    std::array<int, kMaxKey> takeFrame() {
        std::array<int, kMaxKey> frame = count_;
        count_.fill(0);
        return frame;
    }

private:
    std::array<int, kMaxKey> count_{};
};

}  // namespace cslf
