#include "video_writer.h"

#include <algorithm>
#include <cmath>
#include <csignal>
#include <fstream>
#include <sstream>
#include <vector>

#include <unistd.h>

#include "cslf/error.h"

namespace cslf {

namespace {

std::string shellQuoted(const std::string& s) {
    std::string q = "'";
    for (char c : s) {
        if (c == '\'') q += "'\\''";
        else q += c;
    }
    return q + "'";
}

}  // namespace

VideoWriter::VideoWriter(std::filesystem::path file, int width, int height, double fps)
    : file_(std::move(file)), width_(width), height_(height) {
    if (width < 1 || height < 1 || !(fps > 0.0))
        throw Error(file_.string() + ": bad video size or frame rate");
    const std::string stem = file_.filename().string() + ".partial-" + std::to_string(::getpid());
    temp_ = file_.parent_path() / (stem + ".mp4");
    log_ = file_.parent_path() / (stem + ".log");
    // A broken pipe (ffmpeg gone) must surface as an error from write(), not kill us.
    std::signal(SIGPIPE, SIG_IGN);
    const std::string cmd =
        "ffmpeg -hide_banner -loglevel error -nostdin -y -f rawvideo -pix_fmt rgb24 -s " +
        std::to_string(width) + "x" + std::to_string(height) + " -r " + std::to_string(fps) +
        " -i - -vf 'pad=ceil(iw/2)*2:ceil(ih/2)*2' -c:v libx264 -preset medium -crf 18 "
        "-pix_fmt yuv420p -movflags +faststart -f mp4 " +
        shellQuoted(temp_.string()) + " 2> " + shellQuoted(log_.string());
    pipe_ = ::popen(cmd.c_str(), "w");
    if (!pipe_) throw Error(file_.string() + ": cannot start ffmpeg");
}

VideoWriter::~VideoWriter() {
    if (pipe_) ::pclose(pipe_);
    std::error_code ignored;
    std::filesystem::remove(temp_, ignored);
    std::filesystem::remove(log_, ignored);
}

std::string VideoWriter::failure() const {
    std::ifstream in(log_);
    std::stringstream ss;
    ss << in.rdbuf();
    std::string s = ss.str();
    while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
    return s.empty() ? std::string("no message") : s;
}

void VideoWriter::write(const Image& display) {
    if (display.width != width_ || display.height != height_) {
        throw Error(file_.string() + ": frame " + std::to_string(frames_) + " is " +
                    std::to_string(display.width) + "x" + std::to_string(display.height) +
                    ", the video " + std::to_string(width_) + "x" + std::to_string(height_));
    }
    std::vector<unsigned char> rgb(display.pixels.size() * 3);
    for (std::size_t p = 0; p < display.pixels.size(); ++p) {
        for (int c = 0; c < 3; ++c) {
            const float v = std::clamp(display.pixels[p][c], 0.0f, 1.0f);  // NaN: 0
            rgb[3 * p + std::size_t(c)] =
                static_cast<unsigned char>(std::lround((v == v ? v : 0.0f) * 255.0f));
        }
    }
    if (std::fwrite(rgb.data(), 1, rgb.size(), pipe_) != rgb.size()) {
        throw Error(file_.string() + ": ffmpeg stopped taking frames: " + failure());
    }
    ++frames_;
}

void VideoWriter::finish() {
    const int status = ::pclose(pipe_);
    pipe_ = nullptr;
    if (status != 0) {
        throw Error(
            file_.string() + ": ffmpeg failed" +
            (status == 127 << 8
                 ? std::string(" (not installed? apt-get install ffmpeg; ./cslf setup installs it)")
                 : ": " + failure()));
    }
    std::error_code ec;
    std::filesystem::rename(temp_, file_, ec);
    if (ec)
        throw Error(file_.string() +
                    ": cannot rename the finished video into place: " + ec.message());
}

}  // namespace cslf
