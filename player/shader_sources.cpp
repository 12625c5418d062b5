#include "shader_sources.h"

#include <set>
#include <sstream>

#include "cslf/error.h"
#include "shader_files.h"

namespace cslf {

namespace {

constexpr std::string_view kVersion = "#version 450 core\n";

const ShaderFile& shaderFile(std::string_view name) {
    for (const ShaderFile& f : shaderFiles()) {
        if (f.name == name) return f;
    }
    std::string message = "no shader file shaders/";
    message.append(name).append(" (player/CMakeLists.txt embeds shaders/)");
    throw Error(message);
}

// `included` holds names from the table, which outlive it.
void appendResolved(const ShaderFile& file, std::set<std::string_view>& included,
                    std::string& out) {
    if (!included.insert(file.name).second) return;
    std::istringstream lines{std::string(file.text)};
    constexpr std::string_view kInclude = "#include \"";
    for (std::string line; std::getline(lines, line);) {
        if (line.starts_with(kInclude) && line.ends_with('"')) {
            const std::string_view target =
                std::string_view(line).substr(kInclude.size(), line.size() - kInclude.size() - 1);
            appendResolved(shaderFile(target), included, out);
        } else {
            out.append(line).push_back('\n');
        }
    }
}

std::string define(std::string_view name, int value) {
    std::string d = "#define ";
    d.append(name).append(" ").append(std::to_string(value)).push_back('\n');
    return d;
}

}  // namespace

std::string resolveShaderIncludes(std::string_view name) {
    std::set<std::string_view> included;
    std::string out;
    appendResolved(shaderFile(name), included, out);
    return out;
}

std::vector<LightFieldVariant> allLightFieldVariants() {
    std::vector<LightFieldVariant> out;
    for (Interp mode : kEveryInterp) {
        for (int flags = 0; flags < 128; ++flags) {
            out.push_back({mode, (flags & 1) != 0, (flags & 2) != 0, (flags & 4) != 0,
                           (flags & 8) != 0, (flags & 16) != 0, (flags & 32) != 0,
                           (flags & 64) != 0});
        }
    }
    return out;
}

std::string lightFieldVertexSource() {
    return std::string(kVersion) + resolveShaderIncludes("light_field.vert");
}

std::string lightFieldFragmentSource(const LightFieldVariant& v) {
    const std::string linear =
        std::string(kVersion) + define("CSLF_MODE", int(v.mode)) +
        define("CSLF_VOLUME", v.volumeLayout) + define("CSLF_SPARSE", v.sparse) +
        define("CSLF_ENVIRONMENT", v.environment) + define("CSLF_UNIFORM_GRID", v.uniformGrid) +
        define("CSLF_DEPTH_BC4", v.bc4Depth) + define("CSLF_LOG2_CODES", v.log2Codes) +
        resolveShaderIncludes("light_field.frag");
    return v.display ? throughDisplayLut(linear) : linear;
}

std::string backgroundVertexSource() {
    return std::string(kVersion) + resolveShaderIncludes("background.vert");
}

std::string backgroundFragmentSource(bool display) {
    const std::string linear = std::string(kVersion) + define("CSLF_ENVIRONMENT", 1) +
                               resolveShaderIncludes("background.frag");
    return display ? throughDisplayLut(linear) : linear;
}

std::string lensAverageFragmentSource() {
    return std::string(kVersion) + resolveShaderIncludes("lens_average.frag");
}

std::string displayFragmentSource() {
    return std::string(kVersion) + resolveShaderIncludes("display_lut.glsl") +
           resolveShaderIncludes("display_transform.frag");
}

std::string throughDisplayLut(const std::string& sceneLinearSource) {
    const std::size_t line = sceneLinearSource.find('\n');  // after "#version ..."
    if (sceneLinearSource.rfind("#version", 0) != 0 || line == std::string::npos) {
        throw Error("a shader to take through the view transform must start with #version");
    }
    return sceneLinearSource.substr(0, line + 1) + "#define main shadeSceneLinear\n" +
           sceneLinearSource.substr(line + 1) + "\n#undef main\n#define CSLF_DISPLAY_WRAP 1\n" +
           resolveShaderIncludes("display_lut.glsl");
}

std::string displayOcioFragmentSource(const std::string& ocioFunctions) {
    return std::string(kVersion) + ocioFunctions + resolveShaderIncludes("display_ocio.glsl") +
           resolveShaderIncludes("display_transform.frag");
}

}  // namespace cslf
