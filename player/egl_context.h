// A headless OpenGL 4.5 core context through EGL: the device platform first (NVIDIA, Mesa),
// then Mesa's surfaceless platform. No X server, no window.
#pragma once

#include <string>

#include <epoxy/egl.h>

namespace cslf {

class EglContext {
public:
    EglContext();  // throws Error with what EGL said
    ~EglContext();
    EglContext(const EglContext&) = delete;
    EglContext& operator=(const EglContext&) = delete;

    const std::string& description() const { return description_; }

private:
    EGLDisplay display_ = EGL_NO_DISPLAY;
    EGLContext context_ = EGL_NO_CONTEXT;
    std::string description_;
};

}  // namespace cslf
