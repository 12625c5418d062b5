#include "egl_context.h"

#include <cstring>
#include <vector>

#include <epoxy/gl.h>

#include "cslf/error.h"

namespace cslf {

namespace {
bool hasExtension(const char* list, const char* name) {
    return list != nullptr && std::strstr(list, name) != nullptr;
}

EGLDisplay openDisplay(std::string& how) {
    const char* clientExts = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    if (hasExtension(clientExts, "EGL_EXT_platform_device")) {
        EGLint count = 0;
        eglQueryDevicesEXT(0, nullptr, &count);
        std::vector<EGLDeviceEXT> devices(static_cast<std::size_t>(count));
        if (count > 0 && eglQueryDevicesEXT(count, devices.data(), &count)) {
            for (EGLint k = 0; k < count; ++k) {
                EGLDisplay d =
                    eglGetPlatformDisplayEXT(EGL_PLATFORM_DEVICE_EXT, devices[k], nullptr);
                EGLint major = 0, minor = 0;
                if (d != EGL_NO_DISPLAY && eglInitialize(d, &major, &minor)) {
                    how = "EGL device " + std::to_string(k) + " of " + std::to_string(count);
                    return d;
                }
            }
        }
    }
    if (hasExtension(clientExts, "EGL_MESA_platform_surfaceless")) {
        EGLDisplay d =
            eglGetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
        EGLint major = 0, minor = 0;
        if (d != EGL_NO_DISPLAY && eglInitialize(d, &major, &minor)) {
            how = "EGL surfaceless";
            return d;
        }
    }
    throw Error(
        "headless OpenGL: no EGL display (need EGL_EXT_platform_device or "
        "EGL_MESA_platform_surfaceless; on Debian install libegl-mesa0 libgl1-mesa-dri)");
}
}  // namespace

EglContext::EglContext() {
    display_ = openDisplay(description_);
    if (!eglBindAPI(EGL_OPENGL_API)) throw Error("headless OpenGL: eglBindAPI failed");
    EGLConfig config = EGL_NO_CONFIG_KHR;
    if (!hasExtension(eglQueryString(display_, EGL_EXTENSIONS), "EGL_KHR_no_config_context")) {
        const EGLint attributes[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_SURFACE_TYPE,
                                     EGL_DONT_CARE, EGL_NONE};
        EGLint found = 0;
        if (!eglChooseConfig(display_, attributes, &config, 1, &found) || found < 1) {
            throw Error("headless OpenGL: no EGL config for desktop OpenGL");
        }
    }
    const EGLint attributes[] = {EGL_CONTEXT_MAJOR_VERSION,
                                 4,
                                 EGL_CONTEXT_MINOR_VERSION,
                                 5,
                                 EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                 EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                                 EGL_NONE};
    context_ = eglCreateContext(display_, config, EGL_NO_CONTEXT, attributes);
    if (context_ == EGL_NO_CONTEXT) {
        throw Error("headless OpenGL: cannot create an OpenGL 4.5 core context (EGL error " +
                    std::to_string(eglGetError()) + ")");
    }
    if (!eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_)) {
        throw Error("headless OpenGL: eglMakeCurrent failed");
    }
    description_ += ", " + std::string(reinterpret_cast<const char*>(glGetString(GL_RENDERER)));
}

EglContext::~EglContext() {
    if (display_ != EGL_NO_DISPLAY) {
        eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
        if (context_ != EGL_NO_CONTEXT) eglDestroyContext(display_, context_);
        eglTerminate(display_);
    }
}

}  // namespace cslf
