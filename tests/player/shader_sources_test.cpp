// Programs assembled from the embedded shader files: includes resolved once each, the
// variant's defines, and a clear error for a file that is not embedded.
#include "shader_sources.h"

#include <gtest/gtest.h>

#include "cslf/error.h"

namespace cslf {
namespace {

std::size_t occurrences(const std::string& text, const std::string& what) {
    std::size_t count = 0;
    for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++count;
    return count;
}

TEST(ShaderSources, IncludesAreResolvedOnceEach) {
    const std::string fragment = lightFieldFragmentSource({.mode = Interp::EBLI});
    EXPECT_EQ(fragment.find("#include"), std::string::npos);
    // box.glsl is included by light_field.frag only; the depth files need it but do not
    // include it again
    EXPECT_EQ(occurrences(fragment, "BoxHit intersectBox("), 1u);
    EXPECT_EQ(occurrences(fragment, "vec4 depthCorrectedSample("), 1u);
    EXPECT_EQ(occurrences(fragment, "vec4 edgeAwareSample("), 1u);
    EXPECT_EQ(fragment.rfind("#version 450 core\n", 0), 0u);
}

TEST(ShaderSources, EachVariantDefinesItsChoices) {
    const std::string s = lightFieldFragmentSource(
        {.mode = Interp::DBCI, .volumeLayout = true, .bc4Depth = true, .log2Codes = false});
    EXPECT_NE(s.find("#define CSLF_MODE 8\n"), std::string::npos);
    EXPECT_NE(s.find("#define CSLF_VOLUME 1\n"), std::string::npos);
    EXPECT_NE(s.find("#define CSLF_SPARSE 0\n"), std::string::npos);
    EXPECT_NE(s.find("#define CSLF_DEPTH_BC4 1\n"), std::string::npos);
    EXPECT_NE(s.find("#define CSLF_LOG2_CODES 0\n"), std::string::npos);
    EXPECT_EQ(allLightFieldVariants().size(), std::size_t(kInterpCount) * 128);
}

TEST(ShaderSources, AFileThatIsNotEmbeddedIsNamed) {
    try {
        resolveShaderIncludes("shared/no_such_file.glsl");
        FAIL() << "no error";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("no shader file shaders/shared/no_such_file.glsl"),
                  std::string::npos)
            << e.what();
    }
}

}  // namespace
}  // namespace cslf
