#include "progress_line.h"

#include <cstdio>

#include <unistd.h>

namespace cslf {

namespace {
// How often the terminal line is redrawn: often enough to look alive, rarely enough that
// drawing costs nothing against encoding.
constexpr auto kRedraw = std::chrono::milliseconds(100);
}  // namespace

ProgressLine::ProgressLine(std::string what, std::string unit, int total, bool verbose)
    : what_(std::move(what)), unit_(std::move(unit)), total_(total), verbose_(verbose),
      terminal_(::isatty(STDOUT_FILENO) == 1) {}

ProgressLine::~ProgressLine() {
    if (drawn_) {
        std::printf("\r\033[K");
        std::fflush(stdout);
    }
}

void ProgressLine::step(const std::string& item) {
    const std::lock_guard lock(mutex_);
    ++done_;
    const double elapsed = std::chrono::duration<double>(Clock::now() - start_).count();
    if (verbose_) {
        std::printf("%s %s (%d of %d %s, %.1f s)\n", what_.c_str(), item.c_str(), done_, total_,
                    unit_.c_str(), elapsed);
        std::fflush(stdout);
        return;
    }
    const auto now = Clock::now();
    if (!terminal_ || (now - lastDraw_ < kRedraw && done_ < total_)) return;
    lastDraw_ = now;
    const double left = done_ > 0 ? elapsed * double(total_ - done_) / double(done_) : 0.0;
    std::printf("\r\033[K%s: %d of %d %s (%.0f %%), %.0f s left", what_.c_str(), done_, total_,
                unit_.c_str(), total_ > 0 ? 100.0 * done_ / total_ : 100.0, left);
    std::fflush(stdout);
    drawn_ = true;
}

}  // namespace cslf
