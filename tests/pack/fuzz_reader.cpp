// libFuzzer target for the .cslf reader: any bytes must either parse into a consistent file
// (which then decodes without touching memory outside it) or throw cslf::Error; never crash,
// overrun, allocate beyond the input's size or hang. Built by run_fuzz.sh (clang only).
#include <cstddef>
#include <cstdint>
#include <span>

#include "cslf/error.h"
#include "cslf/light_field_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::span<const std::byte> bytes(reinterpret_cast<const std::byte*>(data), size);
    try {
        const cslf::LightFieldFile f = cslf::parseLightFieldFile(bytes, "fuzz.cslf");
        // A file that parses is small (it is all in `data`), so decoding it is cheap enough
        // when the light field is small; decode a few views to exercise the codecs.
        std::vector<glm::vec4> view(std::size_t(f.res.spatial) * std::size_t(f.res.spatial));
        for (int g : {0, f.views() - 1}) cslf::decodeView(f, g, view);
        (void)cslf::decodeDepth(f);
        (void)cslf::decodeEnvironment(f);
    } catch (const cslf::Error&) {
    }
    return 0;
}
