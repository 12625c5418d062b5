// A video file from rendered frames: H.264 in MP4 through Debian's `ffmpeg` program (raw RGB
// frames on its standard input), written under a temporary name beside the file and renamed
// when complete, so a failed or interrupted encode leaves no half-written video.
#pragma once

#include <cstdio>
#include <filesystem>
#include <string>

#include "cslf/image.h"

namespace cslf {

class VideoWriter {
public:
    // Starts the encoder for frames of width x height at fps (odd sizes are padded by one
    // pixel: H.264's 4:2:0 needs even ones). Throws Error when ffmpeg cannot be started.
    VideoWriter(std::filesystem::path file, int width, int height, double fps);
    ~VideoWriter();  // without finish(): stops the encoder and removes the temporary
    VideoWriter(const VideoWriter&) = delete;
    VideoWriter& operator=(const VideoWriter&) = delete;

    // One frame, display-referred RGB (sRGB-encoded or a view transform's output) in [0, 1].
    void write(const Image& display);
    // Waits for the encoder and renames the file into place; throws Error with ffmpeg's
    // message when it failed.
    void finish();
    int frames() const { return frames_; }
    const std::filesystem::path& file() const { return file_; }

private:
    std::filesystem::path file_, temp_, log_;
    int width_, height_, frames_ = 0;
    FILE* pipe_ = nullptr;
    std::string failure() const;  // ffmpeg's error output
};

}  // namespace cslf
