// A linked GLSL program from the embedded shader sources; compile and link logs are checked
// and reported with the stage's name.
#pragma once

#include <string>

#include <epoxy/gl.h>
#include <glm/glm.hpp>

namespace cslf {

class GlProgram {
public:
    GlProgram(const std::string& vertexSource, const std::string& fragmentSource);
    ~GlProgram();
    GlProgram(const GlProgram&) = delete;
    GlProgram& operator=(const GlProgram&) = delete;

    void use() const { glUseProgram(id_); }
    GLint uniform(const char* name) const { return glGetUniformLocation(id_, name); }

private:
    GLuint id_ = 0;
};

}  // namespace cslf
