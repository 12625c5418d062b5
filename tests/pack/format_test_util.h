// What the .cslf format tests share: the helpers they use and the header's field offsets,
// written out here from docs/format.md rather than taken from the library, so that a change
// of the bytes fails a test.
#pragma once

#include <cstddef>

#include "test_util.h"

namespace cslf::format_test {

using test::analyticLightField;
using test::asImage;
using test::fixHeaderCrc;
using test::get64;
using test::parseError;
using test::put32;
using test::put64;
using test::readBytes;
using test::scratchDir;
using test::writeBytes;

// Header field offsets (docs/format.md).
constexpr std::size_t kVersion = 8, kAngular = 64, kSpatial = 68, kCodec = 72, kTiles = 80,
                      kLayers = 84, kLayerBytes = 88, kPayloadOffset = 96, kPayloadSize = 104,
                      kDepthOffset = 112, kDepthSize = 120, kDepthRes = 128, kFileSize = 144;

}  // namespace cslf::format_test
