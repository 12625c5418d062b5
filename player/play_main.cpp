// cslf-play: the interactive player. A GLFW window (OpenGL 4.5 core through libepoxy), the
// ray-casting renderer, Blender-like navigation, and a Dear ImGui overlay.
//
//   middle mouse: orbit     Shift + middle mouse: pan     wheel: zoom
//   F: fly mode on/off (WASD, Q/E down/up, right mouse: look)
//   1-5: NNI, LI, BLI, BCI, CBSI     C: depth correction on/off     6: edge-aware EBLI on/off
//   (C and 6: files with depth)
//   P: play the camera path     Home: back to the start view (the scene camera, if recorded)
//   V: stereo off, side by side, over-under, anaglyph     F1: overlay on/off
//   L: depth of field on/off (left click focuses on the surface under the cursor)
//   F12: screenshot     Esc: quit
//   drop a .cslf file on the window to open it
//   the overlay's colour section: the Blender view transform (OpenColorIO) and exposure
#include <chrono>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <memory>
#include <numeric>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <epoxy/gl.h>
#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <imgui.h>

#include "cslf/analytic_scene.h"
#include "cslf/display_transform.h"
#include "cslf/error.h"
#include "cslf/focus_pick.h"
#include "cslf/image.h"
#include "cslf/ocio_config.h"
#include "cslf/colour_flags.h"
#include "display_pass.h"
#include "key_presses.h"
#include "light_field_renderer.h"
#include "light_field_source.h"
#include "navigation.h"
#include "pass_accumulator.h"
#include "path_recorder.h"
#include "stereo_draw.h"
#include "view_effect_flags.h"

namespace {

using namespace cslf;

struct Options {
    std::filesystem::path scene;
    std::string analytic = "glossy";
    int angular = 8;
    int spatial = 32;
    std::filesystem::path path;        // camera path JSON
    std::filesystem::path recordPath;  // where the walk is written on exit
    StereoFlags stereo;                // start in stereo (V cycles)
    LensFlags lens;                    // start with depth of field (L toggles)
    bool antialias = true;             // Cycles' pixel filter, pass by pass while still
    int width = 1280;
    int height = 800;
    int frames = 0;  // > 0: render this many frames, screenshot, exit (tests)
    std::filesystem::path screenshot;
    bool overlay = true;        // F1 toggles it; --no-overlay starts without (clean screenshots)
    std::string mode = "auto";  // DBLI when the light field has depth, else BLI
    std::string layout = "auto";
    ColourFlags colour;
};

// The colour the overlay switches: the config (Blender's, found as cslf-render finds it), the
// views it offers, and the pass when a view transform is on (colour_choice.h).
struct Colour {
    DisplayTransform base;
    std::vector<std::string> views;     // base.views(), once: each is a processor built
    std::unique_ptr<DisplayPass> pass;  // null: off
    std::string error;                  // the last switch that failed, and why

    Colour(const Options& o, const LightFieldFile* file)
        : Colour(chooseDisplayTransform(o.colour, file, "cslf-play")) {}
    explicit Colour(std::optional<DisplayTransform> chosen)
        : base(chosen ? *chosen : DisplayTransform::load({}, blenderConfigCandidates({}), false)),
          views(base.views()) {
        if (chosen) pass = std::make_unique<DisplayPass>(base);
    }
    // Another view (and look: kept where the config has it for that view, else None).
    void switchTo(const std::string& view, const std::string& look, float exposure) {
        ColourSettings s = base.settings();
        s.view = view;
        s.look = look;
        s.exposure = exposure;
        try {
            pass = std::make_unique<DisplayPass>(base.with(s));
            error.clear();
        } catch (const std::exception& e) {
            error = e.what();
        }
    }
};

// Blender's Color Management panel in the overlay: the view transform (or off: the plain sRGB
// curve, clipped at 1), the exposure slider, and what the transform came from.
void colourControls(Colour& colour, float& exposure) {
    const std::string current = colour.pass ? colour.pass->transform().settings().view : "Off";
    if (ImGui::BeginCombo("view transform", current.c_str())) {
        if (ImGui::Selectable("Off (sRGB curve)", !colour.pass)) colour.pass.reset();
        for (const std::string& v : colour.views) {
            if (ImGui::Selectable(v.c_str(), colour.pass && v == current)) {
                // the look where the new view's config has it, else none
                const std::string look =
                    colour.pass ? colour.pass->transform().settings().look : "None";
                colour.switchTo(v, look, exposure);
                if (!colour.error.empty()) colour.switchTo(v, "None", exposure);
            }
        }
        ImGui::EndCombo();
    }
    if (colour.pass) {
        ImGui::SliderFloat("exposure (EV)", &exposure, -10.0f, 10.0f, "%+.2f");
        const DisplayTransform& t = colour.pass->transform();
        const std::string from =
            t.baked()            ? "the table " + t.baked()->bakedWith + " baked at capture"
            : t.config().empty() ? std::string("built-in sRGB (no Blender config found)")
                                 : t.config().string();
        ImGui::TextDisabled("look %s, gamma %.2f, %s", t.settings().look.c_str(),
                            t.settings().gamma, from.c_str());
    }
    if (!colour.error.empty()) {
        ImGui::TextColored(ImVec4(1, 0.3f, 0.3f, 1), "%s", colour.error.c_str());
    }
}

// GPU frame time without stalls: a ring of timer queries, read a few frames late.
class GpuTimer {
public:
    GpuTimer() { glCreateQueries(GL_TIME_ELAPSED, kRing, queries_); }
    ~GpuTimer() { glDeleteQueries(kRing, queries_); }
    void begin() { glBeginQuery(GL_TIME_ELAPSED, queries_[frame_ % kRing]); }
    void end() {
        glEndQuery(GL_TIME_ELAPSED);
        ++frame_;
        if (frame_ >= kRing) {
            GLuint64 ns = 0;
            glGetQueryObjectui64v(queries_[frame_ % kRing], GL_QUERY_RESULT, &ns);
            lastMs_ = double(ns) * 1e-6;
        }
    }
    double lastMs() const { return lastMs_; }

private:
    static constexpr int kRing = 4;
    GLuint queries_[kRing] = {};
    long frame_ = 0;
    double lastMs_ = 0.0;
};

// The window's back buffer holds sRGB-encoded values; Image holds linear ones.
Image readWindow(int width, int height) {
    glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
    glReadBuffer(GL_BACK);
    Image image = readPixels(width, height);
    for (glm::vec4& p : image.pixels) p = {srgbDecode(p.r), srgbDecode(p.g), srgbDecode(p.b), 1.0f};
    return image;
}

struct PathPlayer {
    std::vector<Camera> views;
    double viewsPerSecond = 1.0;  // a recorded walk's own rate, else one view a second
    bool playing = false;
    double t = 0.0;  // in segments
    std::optional<Camera> advance(double seconds) {
        if (!playing || views.empty()) return std::nullopt;
        t += seconds * viewsPerSecond;
        if (t >= double(views.size() - 1)) {
            t = 0.0;
            playing = false;
            return views.back();
        }
        const std::size_t k = std::size_t(t);
        const double f = t - double(k);
        Camera c = views[k];
        c.eye = glm::mix(views[k].eye, views[k + 1].eye, f);
        c.target = glm::mix(views[k].target, views[k + 1].target, f);
        return c;
    }
};

// One light field on the GPU and what its empty rays show: the file's environment map, else
// its world colour; an analytic scene: dark blue. A file dropped on the window replaces it.
struct Loaded {
    LightFieldSource source;
    std::unique_ptr<GpuLightField> gpu;
    std::unique_ptr<GpuEnvironment> environment;
    GpuBackground background{glm::vec3(0.02f, 0.02f, 0.03f)};
};

std::unique_ptr<Loaded> load(const Options& o, const std::filesystem::path& file) {
    auto l = std::make_unique<Loaded>();
    l->source = file.empty() ? analyticSource(o.analytic, {o.angular, o.spatial}, std::nullopt)
                             : fileSource(file);
    l->gpu = upload(l->source, resolveLayout(*parseLayoutChoice(o.layout), l->source));
    if (l->source.file) {
        if (l->source.file->environmentWidth > 0) {
            l->environment = std::make_unique<GpuEnvironment>(*l->source.file);
            l->background = GpuBackground(*l->environment);
        } else {
            l->background = GpuBackground(l->source.file->background);
        }
    }
    return l;
}

std::string windowTitle(const Loaded& l) { return "cslf: " + l.source.description; }

// What the window's callbacks collect between two frames.
struct WindowEvents {
    KeyPresses keys;
    std::optional<std::filesystem::path> dropped;
};

int run(const Options& o) {
    if (!glfwInit())
        throw Error("cannot initialise GLFW (is there a display? use cslf-render headless)");
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 4);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 5);
    glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
    glfwWindowHint(GLFW_SRGB_CAPABLE, GLFW_TRUE);
    GLFWwindow* window = glfwCreateWindow(o.width, o.height, "cslf", nullptr, nullptr);
    if (!window) {
        glfwTerminate();
        throw Error("cannot open an OpenGL 4.5 core window");
    }
    glfwMakeContextCurrent(window);
    glfwSwapInterval(o.frames > 0 ? 0 : 1);

    int exitCode = 0;
    {
        std::unique_ptr<Loaded> loaded = load(o, o.scene);
        glfwSetWindowTitle(window, windowTitle(*loaded).c_str());
        LightFieldRenderer renderer;
        const auto fileOf = [](const Loaded& l) {
            return l.source.file ? &*l.source.file : nullptr;
        };
        auto colour = std::make_unique<Colour>(o, fileOf(*loaded));
        float exposure = colour->base.settings().exposure;
        GpuTimer timer;
        PathPlayer path;
        if (!o.path.empty()) {
            path.views = loadCameras(o.path);
            path.viewsPerSecond = pathViewsPerSecond(o.path);
        }
        PathRecorder recorder;
        // Where the player starts, and Home returns: the path's first view, else the scene
        // camera the file recorded (version 5), else a view of the whole box at 40 degrees.
        const auto startCamera = [&path](const Loaded& l) -> std::optional<Camera> {
            if (!path.views.empty()) return path.views.front();
            if (l.source.file && l.source.file->sceneCamera) return *l.source.file->sceneCamera;
            return std::nullopt;
        };
        double fovDeg = 40.0;
        const auto startView = [&](const Loaded& l) {
            const Box box = l.gpu->box();
            Navigation start(box.center, 3.5 * glm::length(box.halfExtents));
            const std::optional<Camera> camera = startCamera(l);
            if (camera) start.setView(*camera);
            fovDeg = camera ? camera->fovDeg : 40.0;
            return start;
        };
        Navigation nav = startView(*loaded);
        const auto sayStart = [&](const Loaded& l) {
            std::printf("start view: %s\n", !path.views.empty() ? "the camera path's first view"
                                            : startCamera(l)
                                                ? "the scene camera the file recorded"
                                                : "the whole box (no scene camera recorded)");
        };
        sayStart(*loaded);
        bool overlay = o.overlay;
        StereoSettings stereo = o.stereo.settings;
        stereo.convergence = *parseStereoConvergence(o.stereo.convergence);
        std::optional<StereoLayout> stereoLayout;
        if (!o.stereo.layout.empty()) stereoLayout = parseStereoLayout(o.stereo.layout);
        Interp mode = o.mode == "auto" ? (loaded->gpu->hasDepth() ? Interp::DBLI : Interp::BLI)
                                       : *parseInterp(o.mode);
        bool fly = false;
        int screenshots = 0;
        std::string loadError;  // the last dropped file that could not be opened, and why
        // Depth of field: L toggles it, a click focuses on the surface under the cursor.
        // Antialiasing adds one pass a frame while the camera stands still; a moving frame is
        // the single centre pass, drawn directly at the cost it had without.
        PassAccumulator accumulator;
        bool antialias = o.antialias;
        Camera lastCamera;
        bool dof = o.lens.fStop > 0.0 || o.lens.apertureRadius > 0.0;
        ThinLens lens{o.lens.apertureRadius,
                      o.lens.focusDistance > 0.0
                          ? o.lens.focusDistance
                          : 3.5 * glm::length(loaded->gpu->box().halfExtents)};
        std::string focusNote;

        // Installed before ImGui's callbacks, which call them after their own.
        WindowEvents events;
        glfwSetWindowUserPointer(window, &events);
        glfwSetKeyCallback(window, [](GLFWwindow* w, int key, int, int action, int) {
            static_cast<WindowEvents*>(glfwGetWindowUserPointer(w))
                ->keys.onKey(key, action == GLFW_PRESS);
        });
        glfwSetDropCallback(window, [](GLFWwindow* w, int count, const char** paths) {
            if (count > 0)
                static_cast<WindowEvents*>(glfwGetWindowUserPointer(w))->dropped = paths[0];
        });
        IMGUI_CHECKVERSION();
        ImGui::CreateContext();
        ImGui::GetIO().IniFilename = nullptr;
        ImGui_ImplGlfw_InitForOpenGL(window, true);
        ImGui_ImplOpenGL3_Init("#version 450 core");

        glm::dvec2 lastMouse(0.0);
        glfwGetCursorPos(window, &lastMouse.x, &lastMouse.y);
        auto lastTime = std::chrono::steady_clock::now();
        std::deque<double> frameMs;
        for (int frame = 0; !glfwWindowShouldClose(window); ++frame) {
            glfwPollEvents();
            if (events.dropped) {  // a .cslf dropped on the window replaces the light field
                try {
                    loaded = load(o, *events.dropped);
                    // the new file's recorded view transform, the flags still overriding it
                    colour = std::make_unique<Colour>(o, fileOf(*loaded));
                    exposure = colour->base.settings().exposure;
                    glfwSetWindowTitle(window, windowTitle(*loaded).c_str());
                    path = PathPlayer{};
                    nav = startView(*loaded);
                    sayStart(*loaded);
                    if (needsDepth(mode) && !loaded->gpu->hasDepth()) mode = paperMode(mode);
                    loadError.clear();
                } catch (const std::exception& e) {
                    loadError = e.what();
                }
                events.dropped.reset();
            }
            const GpuLightField& lf = *loaded->gpu;
            const Box box = lf.box();
            const auto now = std::chrono::steady_clock::now();
            const double dt = std::chrono::duration<double>(now - lastTime).count();
            lastTime = now;
            frameMs.push_back(dt * 1e3);
            if (frameMs.size() > 60) frameMs.pop_front();

            ImGui_ImplOpenGL3_NewFrame();
            ImGui_ImplGlfw_NewFrame();
            ImGui::NewFrame();
            const ImGuiIO& io = ImGui::GetIO();
            glm::dvec2 mouse;
            glfwGetCursorPos(window, &mouse.x, &mouse.y);
            const glm::dvec2 delta = mouse - lastMouse;
            lastMouse = mouse;
            int fbWidth = 0, fbHeight = 0;
            glfwGetFramebufferSize(window, &fbWidth, &fbHeight);

            const bool clicked = !io.WantCaptureMouse && io.MouseClicked[0];
            int windowWidth = 1, windowHeight = 1;
            glfwGetWindowSize(window, &windowWidth, &windowHeight);
            if (!io.WantCaptureMouse) {
                const bool shift = glfwGetKey(window, GLFW_KEY_LEFT_SHIFT) == GLFW_PRESS ||
                                   glfwGetKey(window, GLFW_KEY_RIGHT_SHIFT) == GLFW_PRESS;
                if (glfwGetMouseButton(window, GLFW_MOUSE_BUTTON_MIDDLE) == GLFW_PRESS) {
                    if (shift) nav.pan(delta.x, delta.y, fbHeight, fovDeg);
                    else nav.orbit(delta.x, delta.y);
                }
                if (fly && glfwGetMouseButton(window, GLFW_MOUSE_BUTTON_RIGHT) == GLFW_PRESS) {
                    nav.look(delta.x, delta.y);
                }
                if (io.MouseWheel != 0.0f) nav.zoom(io.MouseWheel);
            }
            // every press since the last frame, each applied once (a toggle pressed twice
            // between two frames toggles twice); typed into the overlay, they are its own
            const auto pressed = events.keys.takeFrame();
            if (!io.WantCaptureKeyboard) {
                for (int k = 0; k < 5; ++k) {
                    for (int p = 0; p < pressed[GLFW_KEY_1 + k]; ++p) {
                        mode = isDepthCorrected(mode) ? depthCorrected(kAllInterps[k])
                                                      : kAllInterps[k];
                    }
                }
                for (int p = 0; p < pressed[GLFW_KEY_C] && lf.hasDepth(); ++p) {
                    mode = isDepthCorrected(mode) ? paperMode(mode) : depthCorrected(mode);
                }
                for (int p = 0; p < pressed[GLFW_KEY_6] && lf.hasDepth(); ++p) {
                    mode = mode == Interp::EBLI ? Interp::DBLI : Interp::EBLI;
                }
                if (pressed[GLFW_KEY_F] % 2) fly = !fly;
                if (pressed[GLFW_KEY_F1] % 2) overlay = !overlay;
                if (pressed[GLFW_KEY_L] % 2) dof = !dof;
                for (int p = 0; p < pressed[GLFW_KEY_V]; ++p) {  // off, sbs, ou, anaglyph, off, ...
                    stereoLayout = !stereoLayout ? std::optional(StereoLayout::SideBySide)
                                   : *stereoLayout == StereoLayout::SideBySide
                                       ? std::optional(StereoLayout::OverUnder)
                                   : *stereoLayout == StereoLayout::OverUnder
                                       ? std::optional(StereoLayout::Anaglyph)
                                       : std::nullopt;
                }
                if (pressed[GLFW_KEY_P] % 2) path.playing = !path.playing;
                if (pressed[GLFW_KEY_ESCAPE]) glfwSetWindowShouldClose(window, 1);
                if (pressed[GLFW_KEY_HOME]) {
                    nav = startView(*loaded);
                    path.playing = false;
                    fly = false;
                }
                if (fly) {
                    const double speed = 0.8 * glm::length(box.halfExtents) * dt;
                    const auto held = [&](int key) {
                        return glfwGetKey(window, key) == GLFW_PRESS ? 1.0 : 0.0;
                    };
                    nav.fly(speed * (held(GLFW_KEY_W) - held(GLFW_KEY_S)),
                            speed * (held(GLFW_KEY_D) - held(GLFW_KEY_A)),
                            speed * (held(GLFW_KEY_E) - held(GLFW_KEY_Q)));
                }
            }
            if (const auto c = path.advance(dt)) nav.setView(*c);

            const Camera camera = nav.camera(fovDeg, fbWidth, fbHeight);
            if (!o.recordPath.empty()) recorder.add(camera, frame == 0 ? 0.0 : dt);
            if (o.lens.fStop > 0.0 && frame == 0)
                lens.apertureRadius = apertureRadiusForFStop(camera, o.lens.fStop);
            if (clicked) {  // the cursor in framebuffer pixels (HiDPI windows differ)
                const glm::dvec2 pixel = mouse * glm::dvec2(double(fbWidth) / windowWidth,
                                                            double(fbHeight) / windowHeight);
                const std::optional<double> at =
                    loaded->source.file
                        ? focusDistanceAt(*loaded->source.file, camera, pixel.x, pixel.y)
                        : std::nullopt;
                char note[96];
                if (at && *at > 0.0) {
                    lens.focusDistance = *at;
                    std::snprintf(note, sizeof note,
                                  "focused at %.3g (the surface under the cursor)", *at);
                } else {
                    std::snprintf(note, sizeof note, "nothing to focus on there (no depth seen)");
                }
                focusNote = note;
            }
            timer.begin();
            bool drawn = false;
            GLuint frameTarget = 0;  // the window, or the view transform's scene-linear frame
            // a mean (depth of field, antialiasing) or a pair of eyes is transformed after it
            // is made, by the pass (as is every frame of a transform the table cannot follow);
            // a plain frame inside its own shaders
            const bool lensOn = dof && lens.apertureRadius > 0.0;
            const bool still = frame > 0 && camera == lastCamera;
            lastCamera = camera;
            const bool accumulated = lensOn || (antialias && still);
            if (stereoLayout) stereo.layout = *stereoLayout;
            const bool averaged =
                accumulated || stereoLayout || (colour->pass && !colour->pass->lut().inShader());
            if (colour->pass) colour->pass->setExposure(exposure);
            if (colour->pass && averaged) {
                colour->pass->bindScene(fbWidth, fbHeight);
                GLint bound = 0;
                glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &bound);
                frameTarget = GLuint(bound);
            } else {
                glBindFramebuffer(GL_FRAMEBUFFER, 0);
                glEnable(GL_FRAMEBUFFER_SRGB);
            }
            if (accumulated) {
                const ThinLens passLens{lensOn ? lens.apertureRadius : 0.0, lens.focusDistance};
                drawn = accumulator.draw(
                    renderer, lf, camera, passLens, antialias, mode, loaded->background,
                    stereoLayout ? std::optional(stereo) : std::nullopt, frameTarget);
            } else if (stereoLayout) {
                drawn = drawStereo(renderer, lf, camera, mode, loaded->background, stereo);
            } else {
                if (colour->pass) glDisable(GL_FRAMEBUFFER_SRGB);  // display-referred out
                drawn = renderer.draw(lf, camera, mode, loaded->background, glm::ivec2(0),
                                      colour->pass && !averaged ? &colour->pass->lut() : nullptr);
            }
            if (colour->pass && averaged) colour->pass->resolve(0);
            timer.end();
            glDisable(GL_FRAMEBUFFER_SRGB);  // ImGui's colours are already display-referred

            if (overlay) {  // hidden: nothing of it is drawn or takes the mouse
                ImGui::SetNextWindowPos(ImVec2(10, 10), ImGuiCond_FirstUseEver);
                ImGui::Begin("cslf", nullptr, ImGuiWindowFlags_AlwaysAutoResize);
                const double meanMs =
                    std::accumulate(frameMs.begin(), frameMs.end(), 0.0) / double(frameMs.size());
                ImGui::Text("%.1f FPS  (frame %.2f ms, GPU %.2f ms)", 1e3 / meanMs, meanMs,
                            timer.lastMs());
                ImGui::Text("render %d x %d", fbWidth, fbHeight);
                ImGui::Text(
                    "light field N=%d%s W=%d, %s, %.1f MiB on the GPU", lf.resolution().angular,
                    lf.resolution().uniform() ? "" : " (per-face grids)", lf.resolution().spatial,
                    loaded->source.description.c_str(), double(lf.gpuBytes()) / (1 << 20));
                // the overlay changes the mode only when clicked (EBLI has no radio button of its
                // own)
                int modeIndex = static_cast<int>(paperMode(mode));
                bool changed = false;
                for (int k = 0; k < 5; ++k) {
                    if (k) ImGui::SameLine();
                    changed |= ImGui::RadioButton(std::string(interpName(kAllInterps[k])).c_str(),
                                                  &modeIndex, k);
                }
                bool corrected = isDepthCorrected(mode);
                bool edgeAware = isEdgeAware(mode);
                if (lf.hasDepth()) {
                    changed |= ImGui::Checkbox("depth-corrected (C)", &corrected);
                    ImGui::SameLine();
                    if (ImGui::Checkbox("edge-aware EBLI (6)", &edgeAware)) {
                        mode = edgeAware ? Interp::EBLI : Interp::DBLI;
                    }
                } else {
                    ImGui::TextDisabled("depth-corrected: this light field has no depth");
                }
                if (changed)
                    mode =
                        corrected ? depthCorrected(kAllInterps[modeIndex]) : kAllInterps[modeIndex];
                colourControls(*colour, exposure);
                ImGui::Checkbox("depth of field (L; click to focus)", &dof);
                if (dof) {
                    const float size = float(glm::length(box.halfExtents));
                    float radius = float(lens.apertureRadius), focus = float(lens.focusDistance);
                    if (ImGui::SliderFloat("aperture radius", &radius, 0.0f, 0.2f * size, "%.4f"))
                        lens.apertureRadius = radius;
                    if (ImGui::SliderFloat("focus distance", &focus, 0.01f * size, 20.0f * size,
                                           "%.3f", ImGuiSliderFlags_Logarithmic)) {
                        lens.focusDistance = focus;
                    }
                    if (!focusNote.empty()) ImGui::TextDisabled("%s", focusNote.c_str());
                }
                ImGui::Checkbox("antialiasing while still (Cycles' pixel filter)", &antialias);
                if (accumulated) {
                    ImGui::Text("%d of %d passes%s", accumulator.passes(),
                                PassAccumulator::kMaxPasses,
                                lensOn ? (antialias ? " (lens and pixel)" : " (lens)") : "");
                }
                if (stereoLayout) {
                    ImGui::Text("stereo %s (V): interocular %.3g, convergence %.3g",
                                std::string(stereoLayoutName(*stereoLayout)).c_str(),
                                stereo.interocularDistance, stereo.convergenceDistance);
                } else {
                    ImGui::TextDisabled("V: stereo (side by side, over-under, anaglyph)");
                }
                ImGui::Text("eye %.3f %.3f %.3f   %s", camera.eye.x, camera.eye.y, camera.eye.z,
                            fly ? "[fly: WASD QE, right mouse looks]" : "[orbit: middle mouse]");
                if (!path.views.empty())
                    ImGui::Text("camera path: %zu views, P to %s", path.views.size(),
                                path.playing ? "stop" : "play");
                ImGui::TextDisabled(
                    "Home: back to the start view; drop a .cslf on the window to open it");
                if (!loadError.empty())
                    ImGui::TextColored(ImVec4(1, 0.3f, 0.3f, 1), "%s", loadError.c_str());
                if (!drawn) {
                    ImGui::TextColored(ImVec4(1, 0.3f, 0.3f, 1),
                                       "The eye is inside the light-field box:");
                    ImGui::TextColored(ImVec4(1, 0.3f, 0.3f, 1),
                                       "the light field only answers from outside. Zoom out.");
                }
                ImGui::End();
            }
            ImGui::Render();
            ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());

            const bool last = o.frames > 0 && frame + 1 >= o.frames;
            if (pressed[GLFW_KEY_F12] || (last && !o.screenshot.empty())) {
                const std::filesystem::path file =
                    o.screenshot.empty()
                        ? std::filesystem::path("cslf-screenshot-" + std::to_string(screenshots++) +
                                                ".png")
                        : o.screenshot;
                writePng(file, readWindow(fbWidth, fbHeight));
                std::printf("screenshot: %s\n", file.c_str());
            }
            glfwSwapBuffers(window);
            if (last) glfwSetWindowShouldClose(window, 1);
        }
        ImGui_ImplOpenGL3_Shutdown();
        ImGui_ImplGlfw_Shutdown();
        ImGui::DestroyContext();
        if (!o.recordPath.empty()) {
            recorder.save(o.recordPath);
            std::printf("recorded the walk: %zu views at %.0f per second (%.1f s) to %s\n",
                        recorder.size(), kRecordedViewsPerSecond,
                        double(recorder.size()) / kRecordedViewsPerSecond, o.recordPath.c_str());
        }
    }
    glfwDestroyWindow(window);
    glfwTerminate();
    return exitCode;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"cslf-play: walk around a light field"};
    Options o;
    app.add_option("scene", o.scene, "light-field file (.cslf); without it, an analytic scene")
        ->check(CLI::ExistingFile);
    app.add_option("--analytic", o.analytic,
                   "analytic scene: matte, glossy, matte-offset, glossy-offset, glossy-wide");
    app.add_option("--angular", o.angular, "analytic light field: N")->check(CLI::Range(1, 64));
    app.add_option("--spatial", o.spatial, "analytic light field: W")->check(CLI::Range(4, 1024));
    app.add_option("--path", o.path, "camera path JSON to start at and play (P)")
        ->check(CLI::ExistingFile);
    addStereoFlags(app, o.stereo);  // the player starts in stereo with it; V cycles
    addLensFlags(app, o.lens);      // the player starts with depth of field with it; L toggles
    app.add_flag(
        "--antialias,!--no-antialias", o.antialias,
        "while the camera stands still, add one pass a frame through Cycles' pixel "
        "filter (Blackman-Harris, 1.5 px): frame K + 1 is cslf-render --aa K's (default on)");
    app.add_option("--record-path", o.recordPath,
                   "write the walk to this camera path JSON on exit (30 views a second)");
    app.add_option("--width", o.width, "window width")->check(CLI::Range(64, 8192));
    app.add_option("--height", o.height, "window height")->check(CLI::Range(64, 8192));
    app.add_option("--interp", o.mode,
                   "start mode: NNI LI BLI BCI CBSI, or D + one of them (depth-corrected); "
                   "default auto: DBLI with depth, else BLI");
    app.add_option("--layout", o.layout, "GPU layout: auto, atlas (the paper's way), volume")
        ->check(CLI::IsMember({"auto", "atlas", "volume"}));
    app.add_option("--frames", o.frames,
                   "render this many frames, then exit (with --screenshot: save the last)");
    app.add_option("--screenshot", o.screenshot, "PNG of the last frame when --frames is given");
    app.add_flag("!--no-overlay", o.overlay, "start with the overlay hidden (F1 shows it)");
    addColourFlags(app, o.colour);
    CLI11_PARSE(app, argc, argv);
    if (o.mode != "auto" && !parseInterp(o.mode)) {
        std::fprintf(stderr, "cslf-play: unknown interpolation mode '%s'\n", o.mode.c_str());
        return 1;
    }
    try {
        return run(o);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "cslf-play: %s\n", e.what());
        return 1;
    }
}
