// Progress for a person: on a terminal one line that updates in place ("packing: 812 of 1920
// views (42 %), 3 s left"); with --verbose one line per item instead, as logs and farms want
// them; on a pipe without --verbose nothing (the summary follows at the end).
#pragma once

#include <chrono>
#include <mutex>
#include <string>

namespace cslf {

class ProgressLine {
public:
    // `what`: "packing"; `unit`: "views"; `total`: how many step() calls make 100 %.
    ProgressLine(std::string what, std::string unit, int total, bool verbose);
    ~ProgressLine();  // clears the line
    ProgressLine(const ProgressLine&) = delete;
    ProgressLine& operator=(const ProgressLine&) = delete;

    void step(const std::string& item);  // from any thread

private:
    using Clock = std::chrono::steady_clock;
    std::string what_, unit_;
    int total_ = 0, done_ = 0;
    bool verbose_ = false, terminal_ = false, drawn_ = false;
    Clock::time_point start_ = Clock::now(), lastDraw_{};
    std::mutex mutex_;
};

}  // namespace cslf
