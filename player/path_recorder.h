// The walk an artist takes in the player, kept as a camera path at a fixed rate so that its
// timing survives: a views file (docs/conventions.md) with "views_per_second", which
// cslf-render renders again at any size (--width/--height) and into a video at that rate
// (--video, --fps), and which the player plays back (P) at its own pace.
#pragma once

#include <filesystem>
#include <vector>

#include "cslf/camera.h"

namespace cslf {

inline constexpr double kRecordedViewsPerSecond = 30.0;

class PathRecorder {
public:
    // Once per frame: the frame's camera and how long the frame took. The first frame is
    // recorded at once, then one view per 1/30 s (a slow frame repeats its camera, so that a
    // video at 30 fps keeps the walk's timing).
    void add(const Camera& camera, double seconds);
    // Writes the path atomically (temporary name, then rename); throws Error naming the file.
    void save(const std::filesystem::path& file) const;
    std::size_t size() const { return views_.size(); }

private:
    std::vector<Camera> views_;
    double owed_ = 0.0;  // views due but not yet recorded, in units of one view
};

// A views file's "views_per_second" (a recorded walk), or 1 where it has none.
double pathViewsPerSecond(const std::filesystem::path& file);

}  // namespace cslf
