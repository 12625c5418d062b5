// The limits of the .cslf format, one function each. A limit returns the problem in words, or
// an empty string when there is none, so that every place that checks it says the same thing:
// the reader prefixed with the file's name (failIfProblem), the encoder and the writer as they
// are (throwIfProblem).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "cslf/colour_encoding.h"
#include "cslf/light_field_file.h"
#include "file_header.h"

namespace cslf {

[[noreturn]] void fail(const std::string& name, const std::string& problem);
void failIfProblem(const std::string& name, const std::string& problem);
void throwIfProblem(const std::string& problem);
std::string str(std::uint64_t v);

std::string angularProblem(std::int64_t n);  // N in 1..kMaxAngular
std::string spatialProblem(std::int64_t w);  // W in 1..kMaxLayerSize: a view fits one layer
std::string blockCodecSpatialProblem(Codec codec, std::int64_t w);  // 4x4 blocks
std::string bc4DepthProblem(std::int64_t depthResolution);          // 4x4 blocks
std::string depthRangeProblem(float lo, float hi);                  // 0 <= lo <= hi <= 1
std::string environmentSizeProblem(std::int64_t width, std::int64_t height);
std::string log2CodecProblem(ColourEncoding encoding, Codec codec);
// Every entry is a slot, kEmptyView or kMissingView; slots 0 .. stored-1 each once, in
// increasing g, so that the depth section and the atlas are in view order too.
std::string viewTableProblem(const std::vector<std::uint32_t>& slots, std::uint64_t stored);

// The resolution a header gives, its per-face grids checked: all zero (N x N), or each count
// in 1..N with N the largest.
Resolution headerResolution(const FileHeader& h, const std::string& name);
// Every field of a decoded header against the others and the file's real size. Version 1
// stores every view: its stored view count is set here.
void validateHeader(FileHeader& h, std::uint64_t actualSize, const std::string& name);
// What the writer checks of a LightFieldFile before it lays it out.
void checkConsistent(const LightFieldFile& lf);

}  // namespace cslf
