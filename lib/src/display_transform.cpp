#include "cslf/display_transform.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include <OpenColorIO/OpenColorIO.h>

#include "cslf/baked_view.h"
#include "cslf/display_lut.h"
#include "cslf/error.h"
#include "ocio_newer_config.h"

namespace OCIO = OCIO_NAMESPACE;

namespace cslf {

struct DisplayTransform::State {
    ColourSettings settings;
    std::filesystem::path path;
    std::vector<std::string> notes;
    OCIO::ConstConfigRcPtr config;
    OCIO::ConstProcessorRcPtr processor;
    OCIO::ConstCPUProcessorRcPtr cpu;
    std::optional<BakedView> baked;  // then no processor: the table is the transform
};

namespace {

bool hasLook(const std::string& look) { return !look.empty() && look != "None"; }

std::vector<std::string> viewsOf(const OCIO::Config& config, const std::string& display) {
    std::vector<std::string> views;
    for (int i = 0; i < config.getNumViews(display.c_str()); ++i) {
        views.emplace_back(config.getView(display.c_str(), i));
    }
    return views;
}

// Why `config` cannot show `s`, or "" when it can.
std::string missingName(const OCIO::Config& config, const ColourSettings& s) {
    bool display = false;
    for (int i = 0; i < config.getNumDisplays(); ++i) display |= s.display == config.getDisplay(i);
    if (!display) return "no display '" + s.display + "'";
    const std::vector<std::string> views = viewsOf(config, s.display);
    if (std::find(views.begin(), views.end(), s.view) == views.end()) {
        std::string list;
        for (const std::string& v : views) list += (list.empty() ? "" : ", ") + v;
        return "no view transform '" + s.view + "' (it has " + list + ")";
    }
    if (hasLook(s.look) && !config.getLook(s.look.c_str())) return "no look '" + s.look + "'";
    return "";
}

// Blender's display pipeline (its ocio_impl createDisplayProcessor), less the exposure: the
// look in its own process space, the view and display, then the display-referred gamma.
OCIO::ConstProcessorRcPtr blenderProcessor(const OCIO::ConstConfigRcPtr& config,
                                           const ColourSettings& s) {
    auto view = OCIO::DisplayViewTransform::Create();
    view->setSrc(OCIO::ROLE_SCENE_LINEAR);
    view->setDisplay(s.display.c_str());
    view->setView(s.view.c_str());
    auto pipeline = OCIO::LegacyViewingPipeline::Create();
    pipeline->setDisplayViewTransform(view);
    if (hasLook(s.look)) {
        pipeline->setLooksOverrideEnabled(true);
        pipeline->setLooksOverride(s.look.c_str());
    }
    if (s.gamma != 1.0f) {
        auto power = OCIO::ExponentTransform::Create();
        const double e = 1.0 / std::max(double(s.gamma), 1e-5);
        const double value[4] = {e, e, e, 1.0};
        power->setValue(value);
        pipeline->setDisplayCC(power);
    }
    return pipeline->getProcessor(config, config->getCurrentContext());
}

// Standard without a config: clamp to [0, 1], then the sRGB curve (OCIO's moncurve, gamma 2.4,
// offset 0.055, linear to encoded), then the gamma.
OCIO::ConstProcessorRcPtr standardProcessor(const OCIO::ConstConfigRcPtr& raw, float gamma) {
    auto group = OCIO::GroupTransform::Create();
    auto clamp = OCIO::RangeTransform::Create();
    clamp->setMinInValue(0.0);
    clamp->setMinOutValue(0.0);
    clamp->setMaxInValue(1.0);
    clamp->setMaxOutValue(1.0);
    group->appendTransform(clamp);
    auto srgb = OCIO::ExponentWithLinearTransform::Create();
    const double g[4] = {2.4, 2.4, 2.4, 1.0}, o[4] = {0.055, 0.055, 0.055, 0.0};
    srgb->setGamma(g);
    srgb->setOffset(o);
    srgb->setDirection(OCIO::TRANSFORM_DIR_INVERSE);
    group->appendTransform(srgb);
    if (gamma != 1.0f) {
        auto power = OCIO::ExponentTransform::Create();
        const double e = 1.0 / std::max(double(gamma), 1e-5);
        const double value[4] = {e, e, e, 1.0};
        power->setValue(value);
        group->appendTransform(power);
    }
    return raw->getProcessor(group);
}

}  // namespace

DisplayTransform::DisplayTransform(std::shared_ptr<const State> state) : state_(std::move(state)) {}

DisplayTransform DisplayTransform::load(const ColourSettings& wanted,
                                        const std::vector<std::filesystem::path>& configs,
                                        bool required) {
    auto state = std::make_shared<State>();
    state->settings = wanted;
    for (const auto& path : configs) {
        try {
            OCIO::ConstConfigRcPtr config = loadOcioConfig(path, state->notes);
            if (const std::string why = missingName(*config, wanted); !why.empty()) {
                state->notes.push_back(path.string() + ": " + why);
                continue;
            }
            state->processor = blenderProcessor(config, wanted);
            state->config = config;
            state->path = path;
            break;
        } catch (const OCIO::Exception& e) {
            state->notes.push_back(path.string() + ": " + e.what());
        }
    }
    if (!state->processor) {
        std::string tried;
        for (const std::string& n : state->notes) tried += "\n  " + n;
        if (configs.empty()) tried = " (no Blender config.ocio found on this machine)";
        if (required) {
            throw Error("view transform '" + wanted.view + "' on display '" + wanted.display +
                        "': no OpenColorIO config can show it" + tried);
        }
        if (wanted.view != "Standard" || hasLook(wanted.look) || wanted.display != "sRGB") {
            state->notes.push_back("no config shows view transform '" + wanted.view + "', look '" +
                                   wanted.look + "': showing Standard (sRGB)");
        }
        state->settings.display = "sRGB";
        state->settings.view = "Standard";
        state->settings.look = "None";
        state->config = OCIO::Config::CreateRaw();
        state->processor = standardProcessor(state->config, wanted.gamma);
    }
    state->cpu = state->processor->getDefaultCPUProcessor();
    return DisplayTransform(std::move(state));
}

DisplayTransform DisplayTransform::fromBaked(const BakedView& baked, float exposure,
                                             const std::vector<std::filesystem::path>& configs) {
    auto state = std::make_shared<State>();
    state->baked = baked;
    state->settings = baked.settings;
    state->settings.exposure = exposure;
    for (const auto& path : configs) {
        try {
            state->config = loadOcioConfig(path, state->notes);
            state->path = path;
            break;
        } catch (const OCIO::Exception& e) {
            state->notes.push_back(path.string() + ": " + e.what());
        }
    }
    return DisplayTransform(std::move(state));
}

const BakedView* DisplayTransform::baked() const {
    return state_->baked ? &*state_->baked : nullptr;
}

DisplayTransform DisplayTransform::with(const ColourSettings& settings) const {
    if (state_->baked && state_->baked->shows(settings)) {
        auto state = std::make_shared<State>(*state_);
        state->settings.exposure = settings.exposure;
        return DisplayTransform(std::move(state));
    }
    DisplayTransform t = load(
        settings,
        state_->path.empty() ? std::vector<std::filesystem::path>{} : std::vector{state_->path},
        !state_->path.empty());
    return t;
}

const ColourSettings& DisplayTransform::settings() const { return state_->settings; }
const std::filesystem::path& DisplayTransform::config() const { return state_->path; }
const std::vector<std::string>& DisplayTransform::notes() const { return state_->notes; }

std::vector<std::string> DisplayTransform::views() const {
    if (state_->path.empty() && !state_->baked) return {"Standard"};
    std::vector<std::string> views;
    if (state_->config) {
        for (const std::string& v : viewsOf(*state_->config, state_->settings.display)) {
            try {  // a view that needs a newer OpenColorIO fails here (ocio_newer_config.h)
                blenderProcessor(state_->config, {state_->settings.display, v, "None", 0, 1});
                views.push_back(v);
            } catch (const OCIO::Exception&) {
                if (state_->baked && v == state_->baked->settings.view) views.push_back(v);
            }
        }
    }
    if (state_->baked &&
        std::find(views.begin(), views.end(), state_->baked->settings.view) == views.end()) {
        views.push_back(state_->baked->settings.view);
    }
    return views;
}

float DisplayTransform::exposureScale() const { return std::exp2(state_->settings.exposure); }

float DisplayTransform::sceneWhite() const {
    const auto white = [&](double stops) {
        const glm::vec3 c = apply(glm::vec3(float(std::exp2(stops))));
        return std::min(c.r, std::min(c.g, c.b)) >= 0.999f;
    };
    double lo = -8.0, hi = 12.0;
    if (white(lo)) return float(std::exp2(lo));
    if (!white(hi)) return float(std::exp2(hi));
    for (int k = 0; k < 40; ++k) {  // 20 stops / 2^40: far below a float's step
        const double mid = 0.5 * (lo + hi);
        (white(mid) ? hi : lo) = mid;
    }
    return float(std::exp2(hi));
}

glm::vec3 DisplayTransform::apply(glm::vec3 linear) const {
    glm::vec3 c = linear * exposureScale();
    if (state_->baked) return state_->baked->table.lookup(c);
    state_->cpu->applyRGB(&c[0]);
    return c;
}

Image DisplayTransform::apply(const Image& linear) const {
    const float scale = exposureScale();
    std::vector<float> rgb(linear.pixels.size() * 3);
    for (std::size_t k = 0; k < linear.pixels.size(); ++k) {
        for (int c = 0; c < 3; ++c) rgb[3 * k + std::size_t(c)] = linear.pixels[k][c] * scale;
    }
    if (state_->baked) {
        for (std::size_t k = 0; k < linear.pixels.size(); ++k) {
            const glm::vec3 c = state_->baked->table.lookup(glm::vec3(linear.pixels[k]) * scale);
            for (int ch = 0; ch < 3; ++ch) rgb[3 * k + std::size_t(ch)] = c[ch];
        }
    } else if (!rgb.empty()) {
        OCIO::PackedImageDesc desc(rgb.data(), linear.width, linear.height, 3);
        state_->cpu->apply(desc);
    }
    Image out = linear;
    for (std::size_t k = 0; k < out.pixels.size(); ++k) {
        out.pixels[k] = glm::vec4(rgb[3 * k], rgb[3 * k + 1], rgb[3 * k + 2], linear.pixels[k].a);
    }
    return out;
}

OcioShader DisplayTransform::ocioShader(const std::string& functionName) const {
    if (state_->baked) {
        throw Error("view transform '" + state_->settings.view +
                    "' is a table baked at capture: OpenColorIO has no shader for it here");
    }
    auto desc = OCIO::GpuShaderDesc::CreateShaderDesc();
    desc->setLanguage(OCIO::GPU_LANGUAGE_GLSL_4_0);
    desc->setFunctionName(functionName.c_str());
    desc->setResourcePrefix("ocio_");
    state_->processor->getDefaultGPUProcessor()->extractGpuShaderInfo(desc);
    if (desc->getNumUniforms() > 0) {
        throw Error("view transform '" + state_->settings.view + "' of " + state_->path.string() +
                    " has dynamic properties, which cslf's shader does not set");
    }
    OcioShader shader{desc->getShaderText(), {}};
    for (unsigned i = 0; i < desc->getNumTextures(); ++i) {
        const char *texture = nullptr, *sampler = nullptr;
        unsigned width = 0, height = 0;
        OCIO::GpuShaderDesc::TextureType channel{};
        OCIO::Interpolation interpolation{};
        desc->getTexture(i, texture, sampler, width, height, channel, interpolation);
        OcioLut lut;
        lut.sampler = sampler;
        lut.dimensions = height > 1 ? 2 : 1;
        lut.width = int(width);
        lut.height = int(height);
        lut.channels = channel == OCIO::GpuShaderDesc::TEXTURE_RED_CHANNEL ? 1 : 3;
        lut.linear = interpolation != OCIO::INTERP_NEAREST;
        const float* values = nullptr;
        desc->getTextureValues(i, values);
        lut.values.assign(values, values + std::size_t(width) * height * std::size_t(lut.channels));
        shader.luts.push_back(std::move(lut));
    }
    for (unsigned i = 0; i < desc->getNum3DTextures(); ++i) {
        const char *texture = nullptr, *sampler = nullptr;
        unsigned edge = 0;
        OCIO::Interpolation interpolation{};
        desc->get3DTexture(i, texture, sampler, edge, interpolation);
        // tetrahedral interpolation is OCIO's shader code over fetches at texel centres:
        // the sampler's own filtering would read 8 texels for each one it uses
        OcioLut lut;
        lut.sampler = sampler;
        lut.dimensions = 3;
        lut.width = lut.height = lut.depth = int(edge);
        lut.linear =
            interpolation != OCIO::INTERP_NEAREST && interpolation != OCIO::INTERP_TETRAHEDRAL;
        const float* values = nullptr;
        desc->get3DTextureValues(i, values);
        lut.values.assign(values, values + std::size_t(edge) * edge * edge * 3);
        shader.luts.push_back(std::move(lut));
    }
    return shader;
}

}  // namespace cslf
